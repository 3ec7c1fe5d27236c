// SPDX-License-Identifier: Apache-2.0
// SocketCanPort at setup time: open() with its checks and socket options, the
// filters, the socket's lifetime.
#include "hal/socketcan_port.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cstring>
#include <utility>

#include "hal/socketcan_internal.h"

namespace mrm {
namespace {

static_assert(SocketCanPort::kMaxFilters == CAN_RAW_FILTER_MAX, "CAN_RAW_FILTER_MAX changed");

std::string errno_text(int err) {
  return std::string(strerror(err)) + " (errno " + std::to_string(err) + ")";
}

void set_error(std::string* error, std::string message) {
  if (error) *error = std::move(message);
}

// Setup-time setsockopt with a message naming the option on failure.
bool set_option(int fd, int level, int name, const char* what, int value, std::string* error) {
  if (setsockopt(fd, level, name, &value, sizeof(value)) == 0) return true;
  set_error(error, std::string("setsockopt(") + what + "): " + errno_text(errno));
  return false;
}

// SO_*BUFFORCE lifts the rmem_max/wmem_max cap but needs CAP_NET_ADMIN; fall back to the
// capped variant so an unprivileged joint process still gets the largest buffer allowed.
bool set_buffer(int fd, int force_name, int name, const char* what, int bytes, std::string* error) {
  if (bytes <= 0) return true;
  if (setsockopt(fd, SOL_SOCKET, force_name, &bytes, sizeof(bytes)) == 0) return true;
  return set_option(fd, SOL_SOCKET, name, what, bytes, error);
}

// The kernel keeps SO_RCVTIMEO in scheduler ticks, rounding up: set 1 us and read back
// one tick (1/HZ: 1 ms to 10 ms). Leaves SO_RCVTIMEO at one tick. 0 on failure.
int64_t receive_timeout_tick_ns(int fd) {
  timeval tv = socketcan::to_timeval(1000);
  socklen_t len = sizeof(tv);
  if (setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv)) != 0 ||
      getsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, &len) != 0) {
    return 0;
  }
  return static_cast<int64_t>(tv.tv_sec) * 1000000000 + static_cast<int64_t>(tv.tv_usec) * 1000;
}

}  // namespace

std::unique_ptr<SocketCanPort> SocketCanPort::open(const char* ifname,
                                                   const SocketCanOptions& options,
                                                   std::string* error) {
  if (ifname == nullptr || ifname[0] == '\0' || strlen(ifname) >= IFNAMSIZ) {
    set_error(error, std::string("invalid CAN interface name '") + (ifname ? ifname : "") +
                         "' (1 to " + std::to_string(IFNAMSIZ - 1) + " characters)");
    return nullptr;
  }
  const std::string name(ifname);
  // Blocking, so that one recvmmsg can wait (bounded by SO_RCVTIMEO); every call that must
  // not wait passes MSG_DONTWAIT.
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    std::string message = "socket(PF_CAN, SOCK_RAW, CAN_RAW): " + errno_text(err);
    if (err == EAFNOSUPPORT) {
      message += ": this kernel has no CAN; run under tools/with-vcan";
    } else if (err == EPROTONOSUPPORT) {
      message += ": CAN_RAW is not loaded; modprobe can-raw";
    }
    set_error(error, message);
    return nullptr;
  }
  // From here on every failure closes the socket; a tiny guard keeps that in one place.
  struct Closer {
    int fd;
    ~Closer() {
      if (fd >= 0) close(fd);
    }
  } guard{fd};

  ifreq ifr{};
  memcpy(ifr.ifr_name, name.c_str(), name.size() + 1);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    const int err = errno;
    if (err == ENODEV) {
      set_error(error, "interface " + name + " not found: create it with `ip link add dev " + name +
                           " type vcan && ip link set up " + name +
                           "`, or run under tools/with-vcan");
    } else {
      set_error(error, "ioctl(SIOCGIFINDEX, " + name + "): " + errno_text(err));
    }
    return nullptr;
  }
  const int ifindex = ifr.ifr_ifindex;

  if (ioctl(fd, SIOCGIFHWADDR, &ifr) == 0 && ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    set_error(error, "interface " + name + " is not a CAN interface");
    return nullptr;
  }
  if (ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP)) {
    set_error(error, "interface " + name + " is down: ip link set up " + name);
    return nullptr;
  }
  int mtu = CAN_MTU;
  if (ioctl(fd, SIOCGIFMTU, &ifr) == 0) mtu = ifr.ifr_mtu;
  if (options.fd_frames && mtu < static_cast<int>(CANFD_MTU)) {
    set_error(error, "interface " + name + " is not CAN FD capable (MTU " + std::to_string(mtu) +
                         "); configure it for FD (e.g. `ip link set " + name +
                         " type can ... fd on`) or open with fd_frames = false");
    return nullptr;
  }

  if (!set_option(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, "CAN_RAW_FD_FRAMES",
                  options.fd_frames ? 1 : 0, error) ||
      !set_option(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, "CAN_RAW_LOOPBACK", options.loopback ? 1 : 0,
                  error) ||
      !set_option(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, "CAN_RAW_RECV_OWN_MSGS",
                  options.receive_own_messages ? 1 : 0, error)) {
    return nullptr;
  }
  const can_err_mask_t err_mask = options.error_mask & CAN_ERR_MASK;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
    set_error(error, "setsockopt(CAN_RAW_ERR_FILTER): " + errno_text(errno));
    return nullptr;
  }
  if ((options.timestamps &&
       !set_option(fd, SOL_SOCKET, SO_TIMESTAMPNS, "SO_TIMESTAMPNS", 1, error)) ||
      (options.drop_counter && !set_option(fd, SOL_SOCKET, SO_RXQ_OVFL, "SO_RXQ_OVFL", 1, error)) ||
      !set_buffer(fd, SO_RCVBUFFORCE, SO_RCVBUF, "SO_RCVBUF", options.rcvbuf_bytes, error) ||
      !set_buffer(fd, SO_SNDBUFFORCE, SO_SNDBUF, "SO_SNDBUF", options.sndbuf_bytes, error)) {
    return nullptr;
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    set_error(error, "bind(" + name + "): " + errno_text(errno));
    return nullptr;
  }
  const int64_t tick_ns = receive_timeout_tick_ns(fd);
  if (tick_ns <= 0) {
    set_error(error, "setsockopt/getsockopt(SO_RCVTIMEO): " + errno_text(errno));
    return nullptr;
  }
  guard.fd = -1;
  return std::unique_ptr<SocketCanPort>(new SocketCanPort(fd, name, options, mtu, tick_ns));
}

SocketCanPort::SocketCanPort(int fd, std::string ifname, const SocketCanOptions& options, int mtu,
                             int64_t tick_ns)
    : fd_(fd),
      ifname_(std::move(ifname)),
      options_(options),
      mtu_(mtu),
      tick_ns_(tick_ns),
      receive_timeout_ns_(tick_ns) {}

SocketCanPort::~SocketCanPort() { close(fd_); }

bool SocketCanPort::set_filters(const CanFilter* filters, size_t n) noexcept {
  if (n > kMaxFilters || (n > 0 && filters == nullptr)) return false;
  if (n == 0) return setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) == 0;
  can_filter raw[kMaxFilters];  // 4 KiB on the stack: no allocation even at setup
  for (size_t i = 0; i < n; ++i) {
    // CAN_EFF_FLAG in the mask makes a filter match one id format only, as CanFilter means.
    // CAN_RTR_FLAG stays out of the mask: data and remote frames both pass.
    if (filters[i].extended) {
      raw[i].can_id = (filters[i].id & CAN_EFF_MASK) | CAN_EFF_FLAG;
      raw[i].can_mask = (filters[i].mask & CAN_EFF_MASK) | CAN_EFF_FLAG;
    } else {
      raw[i].can_id = filters[i].id & CAN_SFF_MASK;
      raw[i].can_mask = (filters[i].mask & CAN_SFF_MASK) | CAN_EFF_FLAG;
    }
  }
  return setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, raw, n * sizeof(can_filter)) == 0;
}

}  // namespace mrm
