// SPDX-License-Identifier: Apache-2.0
// Linux SocketCAN backend of mrm::CanPort: one CAN_RAW socket bound to one interface
// (vcan0, can0, ...). This is the only code in the project that speaks to a CAN socket.
//
// Threading: one thread may call send() while another calls receive(); counters() and
// bus_state() may be read from any thread (they are lock-free atomics).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "firmware/ports/can_port.h"
#include "hal/can_error.h"

struct msghdr;  // <sys/socket.h>

namespace mrm {

struct SocketCanOptions {
  bool fd_frames = false;             // CAN_RAW_FD_FRAMES: send and receive CAN FD frames
  bool receive_own_messages = false;  // CAN_RAW_RECV_OWN_MSGS (SocketCAN default: off)
  bool loopback = true;               // CAN_RAW_LOOPBACK: other sockets on this host see our frames
  uint32_t error_mask = kCanErrDefaultMask;  // CAN_RAW_ERR_FILTER; 0 = no error frames
  bool timestamps = true;                    // SO_TIMESTAMPNS: kernel receive time, ns
  bool drop_counter = true;                  // SO_RXQ_OVFL: frames the kernel dropped for us
  int rcvbuf_bytes = 0;                      // SO_RCVBUF(FORCE); 0 = kernel default
  int sndbuf_bytes = 0;                      // SO_SNDBUF(FORCE); 0 = kernel default
  // Sending kFlagError frames is only meaningful on vcan, where a simulator uses it to
  // inject controller errors; on a real controller it would put a bogus id on the wire.
  bool allow_error_frame_tx = false;
};

class SocketCanPort final : public CanPort {
 public:
  // Setup time. Opens a CAN_RAW socket on `ifname` with `options`.
  // Returns nullptr and fills *error (if given) with a message naming the failing call,
  // the errno and what to do, e.g. "socket(PF_CAN, SOCK_RAW, CAN_RAW): Address family not
  // supported by protocol (errno 97): this kernel has no CAN; run under tools/with-vcan".
  static std::unique_ptr<SocketCanPort> open(const char* ifname, const SocketCanOptions& options,
                                             std::string* error);
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  // HARD-REAL-TIME. One send(MSG_DONTWAIT): never waits. ENOBUFS (tx queue full) and
  // EAGAIN (socket send buffer full) return kQueueFull and count tx_queue_full; a frame
  // the port cannot represent (len > 8 without FD, FD on a classic socket, id too wide)
  // and any other errno (ENETDOWN, ...) return kError and count tx_errors.
  CanTxResult hrt_send(const CanFrame& frame) noexcept override;
  // HARD-REAL-TIME. One system call per wake-up: hrt_receive_burst with room for one frame.
  CanRxResult hrt_receive(RxFrame* out, int64_t timeout_ns) noexcept override;
  // HARD-REAL-TIME. One recvmmsg: MSG_DONTWAIT for timeout_ns <= 0; else a blocking
  // MSG_WAITFORONE call bounded by SO_RCVTIMEO, which the kernel counts in scheduler
  // ticks (tick_ns()): the port sets it to the whole ticks that fit in the time left
  // (a setsockopt only when that value changes: a constant wait costs none) and waits
  // the sub-tick rest, if any, with ppoll. It never waits past timeout_ns. A timeout of
  // whole ticks (a caller's constant wait, e.g. 100 ms) needs no clock read (on user-mode
  // Linux clock_gettime is a system call): it ends when SO_RCVTIMEO does, and a signal
  // (EINTR) ends it early as kTimeout; the kernel ends it within its last tick (early,
  // never late). Any other timeout takes the time once: EINTR and
  // an expired SO_RCVTIMEO go round again against that absolute deadline. Fills each frame's
  // kernel receive timestamp (CLOCK_REALTIME, ns), updates rx_overflow from SO_RXQ_OVFL
  // and decodes error frames into bus_state(); error frames are returned too, with
  // kFlagError. Takes at most kRxBatch frames per call.
  CanRxResult hrt_receive_burst(RxFrame* out, size_t max, size_t* n,
                                int64_t timeout_ns) noexcept override;
  // Setup time. CAN_RAW_FILTER with up to 512 filters; n == 0 receives no data frames
  // (error frames still follow options.error_mask). Returns false on n > 512 or failure.
  bool set_filters(const CanFilter* filters, size_t n) noexcept override;
  CanBusState hrt_bus_state() const noexcept override;
  CanCounters counters() const noexcept override;

  // For tools (poll loops, epoll): the socket (a blocking one: read it with MSG_DONTWAIT).
  // The port keeps ownership.
  int fd() const noexcept { return fd_; }
  const std::string& ifname() const noexcept { return ifname_; }
  // Interface MTU at open(): 16 (classic only) or 72 (CAN FD capable).
  int mtu() const noexcept { return mtu_; }

  // The kernel's granularity of SO_RCVTIMEO (one scheduler tick, 1/HZ), read at open().
  int64_t tick_ns() const noexcept { return tick_ns_; }

  static constexpr size_t kMaxFilters = 512;
  static constexpr size_t kRxBatch = 16;

 private:
  SocketCanPort(int fd, std::string ifname, const SocketCanOptions& options, int mtu,
                int64_t tick_ns);
  // What one received message is: a frame, or one to skip (truncated, CAN XL).
  enum class ReadOutcome : uint8_t { kFrame, kSkip };
  // HARD-REAL-TIME helpers of hrt_receive_burst().
  ReadOutcome decode(const void* buf, int64_t len, const msghdr& msg, RxFrame* out) noexcept;
  void on_error_frame(const CanFrame& frame) noexcept;
  bool set_receive_timeout(int64_t ns) noexcept;  // SO_RCVTIMEO, only when it changes

  int fd_;
  std::string ifname_;
  SocketCanOptions options_;
  int mtu_;
  std::atomic<uint8_t> bus_state_{static_cast<uint8_t>(CanBusState::kErrorActive)};
  std::atomic<uint64_t> tx_frames_{0};
  std::atomic<uint64_t> tx_queue_full_{0};
  std::atomic<uint64_t> tx_errors_{0};
  std::atomic<uint64_t> rx_frames_{0};
  std::atomic<uint64_t> rx_overflow_{0};
  std::atomic<uint64_t> error_frames_{0};
  std::atomic<uint64_t> bus_off_{0};
  // Last cumulative SO_RXQ_OVFL value seen; the kernel's counter is a wrapping uint32.
  uint32_t last_kernel_drops_ = 0;
  int64_t tick_ns_;
  int64_t receive_timeout_ns_;  // SO_RCVTIMEO as last set on the socket
};

}  // namespace mrm
