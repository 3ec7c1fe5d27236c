// SPDX-License-Identifier: Apache-2.0
// What the SocketCanPort's files (hal/socketcan_*.cc) share; not for other code.
#pragma once

#include <linux/can.h>
#include <sys/time.h>

#include <cstdint>

namespace mrm {
namespace socketcan {

// One frame as the socket reads and writes it: CAN_MTU or CANFD_MTU bytes.
union FrameBuffer {
  can_frame classic;
  canfd_frame fd;
};

inline timeval to_timeval(int64_t ns) {
  return timeval{static_cast<time_t>(ns / 1000000000),
                 static_cast<suseconds_t>((ns % 1000000000) / 1000)};
}

}  // namespace socketcan
}  // namespace mrm
