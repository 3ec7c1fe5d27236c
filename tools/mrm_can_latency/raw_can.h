// SPDX-License-Identifier: Apache-2.0
// A blocking CAN_RAW socket for the latency benchmark: one write() and one
// read() per frame, nothing else on the path, so the floor it measures is the
// kernel's and the scheduler's, not a library's. Both measurements (the bare
// ping-pong and the mrm-joint exchange) go through this same class.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/ports/can_frame.h"

namespace mrm::latency {

class RawCan {
 public:
  RawCan() = default;
  ~RawCan();
  RawCan(const RawCan&) = delete;
  RawCan& operator=(const RawCan&) = delete;

  // Opens and binds a blocking socket on iface receiving only `ids` (11-bit).
  // recv_own: also receive this socket's own frames (their kernel timestamp
  // is the moment the frame went onto the bus).
  bool open(const std::string& iface, const std::vector<uint32_t>& ids, bool recv_own,
            std::string* error);
  bool write(const CanFrame& f);
  // One recvmsg(): blocking (up to 3 s, SO_RCVTIMEO, so no poll() call on
  // the timed path, as in a bare ping-pong) or, with wait false, only what is
  // queued. False on timeout or error. *kernel_ns is the SO_TIMESTAMPNS
  // receive time (CLOCK_REALTIME), 0 if the kernel gave none.
  bool read(CanFrame* f, int64_t* kernel_ns, bool wait = true);

 private:
  int fd_ = -1;
};

// CLOCK_MONOTONIC in ns.
int64_t now_ns();

}  // namespace mrm::latency
