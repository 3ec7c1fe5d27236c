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
  // Setup time. Opens a non-blocking CAN_RAW socket on `ifname` with `options`.
  // Returns nullptr and fills *error (if given) with a message naming the failing call,
  // the errno and what to do, e.g. "socket(PF_CAN, SOCK_RAW, CAN_RAW): Address family not
  // supported by protocol (errno 97): this kernel has no CAN; run under tools/with-vcan".
  static std::unique_ptr<SocketCanPort> open(const char* ifname, const SocketCanOptions& options,
                                             std::string* error);
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  // HARD-REAL-TIME. One write() on the non-blocking socket. ENOBUFS (tx queue full) and
  // EAGAIN (socket send buffer full) return kQueueFull and count tx_queue_full; a frame
  // the port cannot represent (len > 8 without FD, FD on a classic socket, id too wide)
  // and any other errno (ENETDOWN, ...) return kError and count tx_errors.
  CanTxResult send(const CanFrame& frame) noexcept override;
  // HARD-REAL-TIME. recvmsg(MSG_DONTWAIT) first; when empty, ppoll() for at most
  // timeout_ns (0 or negative = do not wait) and recvmsg again. Fills the kernel receive
  // timestamp (CLOCK_REALTIME, ns), updates rx_overflow from SO_RXQ_OVFL and decodes error
  // frames into bus_state(); error frames are returned too, with kFlagError.
  CanRxResult receive(RxFrame* out, int64_t timeout_ns) noexcept override;
  // Setup time. CAN_RAW_FILTER with up to 512 filters; n == 0 receives no data frames
  // (error frames still follow options.error_mask). Returns false on n > 512 or failure.
  bool set_filters(const CanFilter* filters, size_t n) noexcept override;
  CanBusState bus_state() const noexcept override;
  CanCounters counters() const noexcept override;

  // For tools (poll loops, epoll): the socket. The port keeps ownership.
  int fd() const noexcept { return fd_; }
  const std::string& ifname() const noexcept { return ifname_; }
  // Interface MTU at open(): 16 (classic only) or 72 (CAN FD capable).
  int mtu() const noexcept { return mtu_; }

  static constexpr size_t kMaxFilters = 512;

 private:
  SocketCanPort(int fd, std::string ifname, const SocketCanOptions& options, int mtu);
  // What one recvmsg produced: a frame, nothing queued, a frame to skip (truncated, CAN XL),
  // or a socket error (ENETDOWN, ...).
  enum class ReadOutcome : uint8_t { kFrame, kEmpty, kSkip, kError };
  // HARD-REAL-TIME helpers of receive().
  ReadOutcome read_one(RxFrame* out) noexcept;
  void on_error_frame(const CanFrame& frame) noexcept;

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
};

}  // namespace mrm
