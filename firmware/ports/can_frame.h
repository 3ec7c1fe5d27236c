// SPDX-License-Identifier: Apache-2.0
// A CAN frame as the firmware sees it: plain data, no OS types.
// Classic CAN (len <= 8) and CAN FD (len <= 64, kFlagFd) share one struct so
// one code path serves both; the HAL maps it to struct can_frame/canfd_frame.
#pragma once

#include <cstdint>

namespace mrm {

struct CanFrame {
  static constexpr uint8_t kFlagExtended = 0x01;  // 29-bit identifier
  static constexpr uint8_t kFlagFd = 0x02;        // CAN FD frame
  static constexpr uint8_t kFlagBrs = 0x04;       // CAN FD bit-rate switch
  static constexpr uint8_t kFlagRemote = 0x08;    // remote transmission request
  static constexpr uint8_t kFlagError = 0x10;     // error frame (id carries CAN_ERR_* class bits)

  uint32_t id = 0;    // 11- or 29-bit identifier, no flag bits
  uint8_t len = 0;    // payload bytes: 0..8 classic, 0..64 FD
  uint8_t flags = 0;  // kFlag* bits
  uint8_t data[64] = {};
};

// A received frame with the kernel's receive timestamp (CLOCK_REALTIME domain
// for SO_TIMESTAMP; 0 when the backend has none).
struct RxFrame {
  CanFrame frame;
  int64_t timestamp_ns = 0;
};

}  // namespace mrm
