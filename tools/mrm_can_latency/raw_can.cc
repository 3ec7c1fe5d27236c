// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_can_latency/raw_can.h"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mrm::latency {

namespace {
// Blocking reads give up after this (SO_RCVTIMEO): no poll() on the timed path.
constexpr timeval kReadTimeout{3, 0};

std::string errno_text(const char* what) {
  return std::string(what) + ": " + std::strerror(errno) + " (errno " + std::to_string(errno) + ")";
}
}  // namespace

int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

RawCan::~RawCan() {
  if (fd_ >= 0) ::close(fd_);
}

bool RawCan::open(const std::string& iface, const std::vector<uint32_t>& ids, bool recv_own,
                  std::string* error) {
  fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd_ < 0) {
    *error =
        errno_text("socket(PF_CAN, SOCK_RAW, CAN_RAW)") +
        (errno == EAFNOSUPPORT ? ": this kernel has no CAN; run through tools/can-latency" : "");
    return false;
  }
  std::vector<can_filter> filters;
  for (uint32_t id : ids) filters.push_back({id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
  const int own = recv_own ? 1 : 0, on = 1;
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                 static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0 ||
      setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) != 0 ||
      setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0 ||
      setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &kReadTimeout, sizeof kReadTimeout) != 0) {
    *error = errno_text("setsockopt");
    return false;
  }
  const unsigned idx = if_nametoindex(iface.c_str());
  if (idx == 0) {
    *error = "interface " + iface + " not found (run through tools/can-latency or tools/with-vcan)";
    return false;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(idx);
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    *error = errno_text(("bind(" + iface + ")").c_str());
    return false;
  }
  return true;
}

bool RawCan::write(const CanFrame& f) {
  can_frame cf{};
  cf.can_id = f.id;
  cf.len = f.len;
  std::memcpy(cf.data, f.data, f.len);
  for (;;) {
    const ssize_t n = ::write(fd_, &cf, sizeof cf);
    if (n == static_cast<ssize_t>(sizeof cf)) return true;
    if (n < 0 && errno == EINTR) continue;
    // vcan's queue can be momentarily full (ENOBUFS): yield and retry.
    if (n < 0 && errno == ENOBUFS) {
      usleep(50);
      continue;
    }
    return false;
  }
}

bool RawCan::read(CanFrame* f, int64_t* kernel_ns, bool wait) {
  can_frame cf{};
  char ctrl[CMSG_SPACE(sizeof(timespec))];
  iovec iov{&cf, sizeof cf};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = ctrl;
  msg.msg_controllen = sizeof ctrl;
  ssize_t n;
  do {
    n = recvmsg(fd_, &msg, wait ? 0 : MSG_DONTWAIT);
  } while (n < 0 && errno == EINTR);
  if (n != static_cast<ssize_t>(sizeof cf)) return false;
  *kernel_ns = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      *kernel_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    }
  }
  f->id = cf.can_id & CAN_SFF_MASK;
  f->len = cf.len;
  f->flags = 0;
  std::memcpy(f->data, cf.data, cf.len);
  return true;
}

}  // namespace mrm::latency
