// SPDX-License-Identifier: Apache-2.0
// SocketCanPort's receive path: one recvmmsg per wake-up, bounded by
// SO_RCVTIMEO and ppoll; each message decoded with its timestamp and drops.
#include "hal/socketcan_port.h"

#include <errno.h>
#include <linux/can.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>

#include <cstring>

#include "hal/socketcan_internal.h"

namespace mrm {
namespace {

int64_t monotonic_ns() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

}  // namespace

// HARD-REAL-TIME: one received message (len bytes in buf, its control data in msg) into
// *out; counters and bus state as it goes.
SocketCanPort::ReadOutcome SocketCanPort::decode(const void* data, int64_t n, const msghdr& msg,
                                                 RxFrame* out) noexcept {
  if (msg.msg_flags & MSG_TRUNC) return ReadOutcome::kSkip;
  socketcan::FrameBuffer buf;
  memcpy(&buf, data, sizeof(buf));
  CanFrame& f = out->frame;
  canid_t can_id;
  if (n == static_cast<int64_t>(CAN_MTU)) {
    can_id = buf.classic.can_id;
    f.len = buf.classic.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : buf.classic.len;
    f.flags = (can_id & CAN_RTR_FLAG) ? CanFrame::kFlagRemote : 0;
    memcpy(f.data, buf.classic.data, CAN_MAX_DLEN);
    memset(f.data + CAN_MAX_DLEN, 0, sizeof(f.data) - CAN_MAX_DLEN);
  } else if (n == static_cast<int64_t>(CANFD_MTU)) {
    can_id = buf.fd.can_id;
    f.len = buf.fd.len > CANFD_MAX_DLEN ? CANFD_MAX_DLEN : buf.fd.len;
    f.flags = CanFrame::kFlagFd | ((buf.fd.flags & CANFD_BRS) ? CanFrame::kFlagBrs : 0);
    memcpy(f.data, buf.fd.data, CANFD_MAX_DLEN);
  } else {
    return ReadOutcome::kSkip;  // CAN XL or garbage: not ours
  }
  if (can_id & CAN_ERR_FLAG) {
    f.id = can_id & CAN_ERR_MASK;
    f.flags |= CanFrame::kFlagError;
  } else if (can_id & CAN_EFF_FLAG) {
    f.id = can_id & CAN_EFF_MASK;
    f.flags |= CanFrame::kFlagExtended;
  } else {
    f.id = can_id & CAN_SFF_MASK;
  }

  out->timestamp_ns = 0;
  msghdr* m = const_cast<msghdr*>(&msg);  // CMSG_NXTHDR takes a non-const header
  for (cmsghdr* c = CMSG_FIRSTHDR(m); c != nullptr; c = CMSG_NXTHDR(m, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts;
      memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      out->timestamp_ns = static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      // Cumulative per-socket drop count (wrapping uint32); only sent once non-zero.
      uint32_t drops;
      memcpy(&drops, CMSG_DATA(c), sizeof(drops));
      rx_overflow_.fetch_add(static_cast<uint32_t>(drops - last_kernel_drops_),
                             std::memory_order_relaxed);
      last_kernel_drops_ = drops;
    }
  }
  if (f.flags & CanFrame::kFlagError) {
    on_error_frame(f);
  } else {
    rx_frames_.fetch_add(1, std::memory_order_relaxed);
  }
  return ReadOutcome::kFrame;
}

// HARD-REAL-TIME: one setsockopt, and only when the value changes.
bool SocketCanPort::set_receive_timeout(int64_t ns) noexcept {
  if (ns == receive_timeout_ns_) return true;
  const timeval tv = socketcan::to_timeval(ns);
  if (setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv)) != 0) return false;
  receive_timeout_ns_ = ns;
  return true;
}

// HARD-REAL-TIME: one hrt_receive_burst.
CanRxResult SocketCanPort::hrt_receive(RxFrame* out, int64_t timeout_ns) noexcept {
  if (out == nullptr) return CanRxResult::kError;
  size_t n;
  return hrt_receive_burst(out, 1, &n, timeout_ns);
}

// HARD-REAL-TIME: stack buffers only; one recvmmsg per wake-up (see the header).
CanRxResult SocketCanPort::hrt_receive_burst(RxFrame* out, size_t max, size_t* n,
                                             int64_t timeout_ns) noexcept {
  if (n == nullptr) return CanRxResult::kError;
  *n = 0;
  if (out == nullptr || max == 0) return CanRxResult::kError;
  if (max > kRxBatch) max = kRxBatch;
  // Room for SCM_TIMESTAMPNS and SO_RXQ_OVFL; aligned for cmsghdr.
  struct Control {
    alignas(cmsghdr) char bytes[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t))];
  };
  socketcan::FrameBuffer buf[kRxBatch];
  Control control[kRxBatch];
  iovec iov[kRxBatch];
  mmsghdr msgs[kRxBatch];
  // The first wait is SO_RCVTIMEO's whole ticks of timeout_ns. When that is all of it (a
  // caller's constant wait, e.g. 100 ms) the port reads no clock: on user-mode Linux
  // clock_gettime is a system call. Otherwise it takes the time once, for the deadline.
  const int64_t first_wait = timeout_ns > 0 ? timeout_ns / tick_ns_ * tick_ns_ : 0;
  const bool whole_ticks = first_wait == timeout_ns;
  const int64_t deadline = whole_ticks ? 0 : monotonic_ns() + timeout_ns;
  // Skipped messages (truncated, CAN XL) and EINTR go round again; bounded so that a
  // flood of skips cannot pin the loop.
  for (int round = 0; round < 64; ++round) {
    int flags = MSG_DONTWAIT;
    if (timeout_ns > 0) {
      const int64_t remaining = round == 0 ? timeout_ns : deadline - monotonic_ns();
      const int64_t ticks = remaining > 0 ? remaining / tick_ns_ : 0;
      if (ticks > 0) {
        if (!set_receive_timeout(ticks * tick_ns_)) return CanRxResult::kError;
        flags = MSG_WAITFORONE;  // blocks for the first message only
      } else if (remaining > 0) {
        // Less than a tick left: SO_RCVTIMEO would round it up, ppoll (an hrtimer) does not.
        pollfd pfd{fd_, POLLIN, 0};
        const timespec ts{static_cast<time_t>(remaining / 1000000000),
                          static_cast<long>(remaining % 1000000000)};
        const int ready = ppoll(&pfd, 1, &ts, nullptr);
        if (ready < 0 && errno == EINTR) continue;  // not whole ticks: deadline is set
        if (ready < 0) return CanRxResult::kError;
        if (ready == 0) return CanRxResult::kTimeout;
        // Readable or POLLERR (ENETDOWN ...): the recvmmsg returns the frames or the error.
      }
    }
    for (size_t i = 0; i < max; ++i) {
      iov[i] = iovec{&buf[i], sizeof(socketcan::FrameBuffer)};
      msgs[i].msg_hdr = msghdr{};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
      msgs[i].msg_hdr.msg_control = control[i].bytes;
      msgs[i].msg_hdr.msg_controllen = sizeof(control[i].bytes);
      msgs[i].msg_len = 0;
    }
    const int got = recvmmsg(fd_, msgs, static_cast<unsigned>(max), flags, nullptr);
    if (got < 0) {
      const bool interrupted = errno == EINTR;
      if (!interrupted && errno != EAGAIN && errno != EWOULDBLOCK) return CanRxResult::kError;
      // Nothing queued (poll), SO_RCVTIMEO ran out, or a signal: the deadline decides.
      // A clock-free wait of whole ticks has no deadline to go back to: it ran out, or a
      // signal cut it short; either way the port returns (early, never late) and the
      // caller, who waits in a loop, decides.
      if (timeout_ns <= 0 || whole_ticks) {
        if (interrupted && timeout_ns <= 0) continue;
        return CanRxResult::kTimeout;
      }
      if (!interrupted && deadline - monotonic_ns() <= 0) return CanRxResult::kTimeout;
      continue;
    }
    for (int i = 0; i < got; ++i) {
      if (decode(&buf[i], msgs[i].msg_len, msgs[i].msg_hdr, &out[*n]) == ReadOutcome::kFrame) {
        ++*n;
      }
    }
    if (*n > 0) return CanRxResult::kFrame;
  }
  return CanRxResult::kTimeout;
}

}  // namespace mrm
