#include "hal/socketcan_port.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <cstring>
#include <utility>

namespace mrm {
namespace {

static_assert(SocketCanPort::kMaxFilters == CAN_RAW_FILTER_MAX, "CAN_RAW_FILTER_MAX changed");

std::string errno_text(int err) {
  return std::string(strerror(err)) + " (errno " + std::to_string(err) + ")";
}

void set_error(std::string* error, std::string message) {
  if (error) *error = std::move(message);
}

int64_t monotonic_ns() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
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

timeval to_timeval(int64_t ns) {
  return timeval{static_cast<time_t>(ns / 1000000000),
                 static_cast<suseconds_t>((ns % 1000000000) / 1000)};
}

// The kernel keeps SO_RCVTIMEO in scheduler ticks, rounding up: set 1 us and read back
// one tick (1/HZ: 1 ms to 10 ms). Leaves SO_RCVTIMEO at one tick. 0 on failure.
int64_t receive_timeout_tick_ns(int fd) {
  timeval tv = to_timeval(1000);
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

// HARD-REAL-TIME: stack buffers only, one syscall, no errno-to-string work.
CanTxResult SocketCanPort::hrt_send(const CanFrame& frame) noexcept {
  const bool extended = frame.flags & CanFrame::kFlagExtended;
  const bool is_error = frame.flags & CanFrame::kFlagError;
  canid_t can_id;
  bool valid;
  if (is_error) {
    valid = options_.allow_error_frame_tx && (frame.id & ~CAN_ERR_MASK) == 0 &&
            !(frame.flags & CanFrame::kFlagFd);
    can_id = frame.id | CAN_ERR_FLAG;
  } else if (extended) {
    valid = frame.id <= CAN_EFF_MASK;
    can_id = frame.id | CAN_EFF_FLAG;
  } else {
    valid = frame.id <= CAN_SFF_MASK;
    can_id = frame.id;
  }
  union {
    can_frame classic;
    canfd_frame fd;
  } buf;
  size_t size;
  if (frame.flags & CanFrame::kFlagFd) {
    // CAN FD has no remote frames; lengths that are no DLC value are padded by the driver.
    valid = valid && options_.fd_frames && frame.len <= CANFD_MAX_DLEN &&
            !(frame.flags & CanFrame::kFlagRemote);
    memset(&buf.fd, 0, sizeof(buf.fd));
    buf.fd.can_id = can_id;
    buf.fd.len = frame.len;
    buf.fd.flags = (frame.flags & CanFrame::kFlagBrs) ? CANFD_BRS : 0;
    if (valid) memcpy(buf.fd.data, frame.data, frame.len);
    size = CANFD_MTU;
  } else {
    valid = valid && frame.len <= CAN_MAX_DLEN;
    memset(&buf.classic, 0, sizeof(buf.classic));
    buf.classic.can_id = can_id | ((frame.flags & CanFrame::kFlagRemote) ? CAN_RTR_FLAG : 0);
    buf.classic.len = frame.len;
    if (valid) memcpy(buf.classic.data, frame.data, frame.len);
    size = CAN_MTU;
  }
  if (!valid) {
    tx_errors_.fetch_add(1, std::memory_order_relaxed);
    return CanTxResult::kError;
  }
  for (int attempt = 0; attempt < 3; ++attempt) {  // EINTR only; never waits for space
    const ssize_t n = ::send(fd_, &buf, size, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(size)) {
      tx_frames_.fetch_add(1, std::memory_order_relaxed);
      return CanTxResult::kOk;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
      tx_queue_full_.fetch_add(1, std::memory_order_relaxed);
      return CanTxResult::kQueueFull;
    }
    break;
  }
  tx_errors_.fetch_add(1, std::memory_order_relaxed);
  return CanTxResult::kError;
}

// HARD-REAL-TIME: one received message (len bytes in buf, its control data in msg) into
// *out; counters and bus state as it goes.
SocketCanPort::ReadOutcome SocketCanPort::decode(const void* data, int64_t n, const msghdr& msg,
                                                 RxFrame* out) noexcept {
  if (msg.msg_flags & MSG_TRUNC) return ReadOutcome::kSkip;
  union {
    can_frame classic;
    canfd_frame fd;
  } buf;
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

// HARD-REAL-TIME: a few atomic operations.
void SocketCanPort::on_error_frame(const CanFrame& frame) noexcept {
  error_frames_.fetch_add(1, std::memory_order_relaxed);
  const auto old_state = static_cast<CanBusState>(bus_state_.load(std::memory_order_relaxed));
  const CanBusState state = decode_error_frame_state(frame, old_state);
  if (state == CanBusState::kBusOff && old_state != CanBusState::kBusOff) {
    bus_off_.fetch_add(1, std::memory_order_relaxed);
  }
  bus_state_.store(static_cast<uint8_t>(state), std::memory_order_relaxed);
}

// HARD-REAL-TIME: one setsockopt, and only when the value changes.
bool SocketCanPort::set_receive_timeout(int64_t ns) noexcept {
  if (ns == receive_timeout_ns_) return true;
  const timeval tv = to_timeval(ns);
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
  union Buffer {
    can_frame classic;
    canfd_frame fd;
  };
  // Room for SCM_TIMESTAMPNS and SO_RXQ_OVFL; aligned for cmsghdr.
  struct Control {
    alignas(cmsghdr) char bytes[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t))];
  };
  Buffer buf[kRxBatch];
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
      iov[i] = iovec{&buf[i], sizeof(Buffer)};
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

// HARD-REAL-TIME: one atomic load.
CanBusState SocketCanPort::hrt_bus_state() const noexcept {
  return static_cast<CanBusState>(bus_state_.load(std::memory_order_relaxed));
}

// HARD-REAL-TIME: atomic loads.
CanCounters SocketCanPort::counters() const noexcept {
  CanCounters c;
  c.tx_frames = tx_frames_.load(std::memory_order_relaxed);
  c.tx_queue_full = tx_queue_full_.load(std::memory_order_relaxed);
  c.tx_errors = tx_errors_.load(std::memory_order_relaxed);
  c.rx_frames = rx_frames_.load(std::memory_order_relaxed);
  c.rx_overflow = rx_overflow_.load(std::memory_order_relaxed);
  c.error_frames = error_frames_.load(std::memory_order_relaxed);
  c.bus_off = bus_off_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace mrm
