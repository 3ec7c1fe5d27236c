// SPDX-License-Identifier: Apache-2.0
#include "arm_ports/multi_can_port.h"

#include <poll.h>
#include <time.h>

#include <cerrno>
#include <cstring>

#include "firmware/protocol/codec.h"

namespace mrm {

namespace {

int64_t now_ns() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// A frame of the whole arm: NMT or SYNC (an 11-bit data frame of node 0).
bool arm_wide(const CanFrame& f) noexcept {
  if (f.flags & (CanFrame::kFlagError | CanFrame::kFlagRemote | CanFrame::kFlagExtended)) {
    return false;
  }
  const MessageType t = classify(f.id).type;
  return t == MessageType::kNmt || t == MessageType::kSync;
}

bool same(const CanFrame& a, const CanFrame& b) noexcept {
  return a.id == b.id && a.len == b.len && a.flags == b.flags &&
         std::memcmp(a.data, b.data, a.len) == 0;
}

}  // namespace

MultiCanPort::MultiCanPort(CanPort* const* ports, const int* fds, int n,
                           const int8_t* node_bus) noexcept
    : n_(n < 0 ? 0 : (n > kMaxBuses ? kMaxBuses : n)) {
  for (int i = 0; i < n_; ++i) {
    ports_[i] = ports[i];
    fds_[i] = fds ? fds[i] : -1;
  }
  for (int id = 0; id <= kMaxNode; ++id) node_bus_[id] = node_bus ? node_bus[id] : -1;
}

CanTxResult MultiCanPort::hrt_send(const CanFrame& f) noexcept {
  const FrameKind k = classify(f.id);
  if (!arm_wide(f) && k.node >= 1 && k.node <= kMaxNode) {
    const int bus = node_bus_[k.node];
    if (bus < 0 || bus >= n_) return CanTxResult::kError;
    return ports_[bus]->hrt_send(f);
  }
  // Every bus. A bus whose queue was full still owes this frame: the caller's
  // retry of the same frame goes to the buses that owe it only, so that no
  // bus carries a SYNC twice.
  uint32_t owed = (1u << n_) - 1;
  if (owed_ != 0 && same(f, owed_frame_)) owed = owed_;
  bool error = false;
  uint32_t still = 0;
  for (int i = 0; i < n_; ++i) {
    if (!(owed & (1u << i))) continue;
    const CanTxResult r = ports_[i]->hrt_send(f);
    if (r == CanTxResult::kQueueFull) still |= 1u << i;
    if (r == CanTxResult::kError) error = true;
  }
  owed_ = error ? 0 : still;
  if (owed_) owed_frame_ = f;
  if (error) return CanTxResult::kError;
  return still ? CanTxResult::kQueueFull : CanTxResult::kOk;
}

bool MultiCanPort::hold(int i, const RxFrame& rx, RxFrame* out) noexcept {
  if (n_ == 1) {
    *out = rx;
    return true;
  }
  Held& h = held_[i];
  if (h.size == kHold) {  // this bus ran far ahead of another: drop its oldest
    h.head = (h.head + 1) % kHold;
    --h.size;
    ++overflows_;
  }
  const int at = (h.head + h.size) % kHold;
  h.f[at] = rx.frame;
  h.t[at] = rx.timestamp_ns;
  ++h.size;
  for (int b = 0; b < n_; ++b) {
    if (held_[b].size == 0) return false;
  }
  out->frame = held_[0].f[held_[0].head];
  out->timestamp_ns = held_[0].t[held_[0].head];
  bool agree = true;
  for (int b = 0; b < n_; ++b) {
    Held& x = held_[b];
    agree = agree && same(x.f[x.head], out->frame);
    x.head = (x.head + 1) % kHold;
    --x.size;
  }
  if (!agree) ++mismatches_;
  return true;
}

CanRxResult MultiCanPort::hrt_receive(RxFrame* out, int64_t timeout_ns) noexcept {
  if (n_ == 0) return CanRxResult::kError;
  int64_t deadline = -1;  // read the clock only when a wait is needed
  for (;;) {
    bool any = true;
    while (any) {  // take everything queued, round robin, before waiting
      any = false;
      for (int k = 0; k < n_; ++k) {
        const int i = (next_ + k) % n_;
        RxFrame rx;
        const CanRxResult r = ports_[i]->hrt_receive(&rx, 0);
        if (r == CanRxResult::kError) return r;
        if (r != CanRxResult::kFrame) continue;
        any = true;
        if (!arm_wide(rx.frame)) {
          next_ = (i + 1) % n_;
          *out = rx;
          return CanRxResult::kFrame;
        }
        if (hold(i, rx, out)) {
          next_ = (i + 1) % n_;
          return CanRxResult::kFrame;
        }
      }
    }
    if (timeout_ns <= 0) return CanRxResult::kTimeout;
    const int64_t now = now_ns();
    if (deadline < 0) deadline = now + timeout_ns;
    const int64_t left = deadline - now;
    if (left <= 0) return CanRxResult::kTimeout;
    if (fds_[0] < 0) {  // ports without sockets (tests): a short nap, then poll again
      const timespec nap{0, left < 100'000 ? static_cast<long>(left) : 100'000L};
      nanosleep(&nap, nullptr);
      continue;
    }
    pollfd p[kMaxBuses];
    for (int i = 0; i < n_; ++i) p[i] = {fds_[i], POLLIN, 0};
    const timespec ts{static_cast<time_t>(left / 1'000'000'000),
                      static_cast<long>(left % 1'000'000'000)};
    if (ppoll(p, static_cast<nfds_t>(n_), &ts, nullptr) < 0 && errno != EINTR) {
      return CanRxResult::kError;
    }
  }
}

bool MultiCanPort::set_filters(const CanFilter* filters, size_t n) noexcept {
  bool ok = true;
  for (int i = 0; i < n_; ++i) ok = ports_[i]->set_filters(filters, n) && ok;
  return ok;
}

CanBusState MultiCanPort::hrt_bus_state() const noexcept {
  CanBusState worst = CanBusState::kErrorActive;
  for (int i = 0; i < n_; ++i) {
    const CanBusState s = ports_[i]->hrt_bus_state();
    if (static_cast<uint8_t>(s) > static_cast<uint8_t>(worst)) worst = s;
  }
  return worst;
}

CanCounters MultiCanPort::counters() const noexcept {
  CanCounters sum;
  for (int i = 0; i < n_; ++i) {
    const CanCounters c = ports_[i]->counters();
    sum.tx_frames += c.tx_frames;
    sum.tx_queue_full += c.tx_queue_full;
    sum.tx_errors += c.tx_errors;
    sum.rx_frames += c.rx_frames;
    sum.rx_overflow += c.rx_overflow;
    sum.error_frames += c.error_frames;
    sum.bus_off += c.bus_off;
  }
  return sum;
}

}  // namespace mrm
