// SPDX-License-Identifier: Apache-2.0
// SocketCAN error frames (<linux/can/error.h>) as the HAL maps them to mrm::CanBusState.
// Shared by SocketCanPort (decodes what the kernel reports) and InprocBus (builds what a
// controller would report), so fault handling tested on the in-process bus sees the same
// frames as on a real bus. The constants are spelled out to keep Linux headers out of
// the firmware's include path; can_error.cc checks them against the kernel's.
#pragma once

#include <cstdint>

#include "firmware/ports/can_frame.h"
#include "firmware/ports/can_port.h"

namespace mrm {

// Error classes: the id of an error frame (kFlagError) is a set of these bits.
inline constexpr uint32_t kCanErrTxTimeout = 0x001;  // CAN_ERR_TX_TIMEOUT
inline constexpr uint32_t kCanErrLostArb = 0x002;    // CAN_ERR_LOSTARB
inline constexpr uint32_t kCanErrCrtl = 0x004;       // CAN_ERR_CRTL: warning/passive/overflow
inline constexpr uint32_t kCanErrProt = 0x008;       // CAN_ERR_PROT: protocol violation
inline constexpr uint32_t kCanErrTrx = 0x010;        // CAN_ERR_TRX: transceiver status
inline constexpr uint32_t kCanErrAck = 0x020;        // CAN_ERR_ACK: no ACK on transmission
inline constexpr uint32_t kCanErrBusOff = 0x040;     // CAN_ERR_BUSOFF
inline constexpr uint32_t kCanErrBusError = 0x080;   // CAN_ERR_BUSERROR
inline constexpr uint32_t kCanErrRestarted = 0x100;  // CAN_ERR_RESTARTED: back from bus-off
inline constexpr uint32_t kCanErrCnt = 0x200;        // CAN_ERR_CNT: TEC/REC in data[6..7]
// What the HAL asks the kernel for by default: everything that says the bus is sick.
// Lost arbitration is normal traffic on a busy bus, so it is left out.
inline constexpr uint32_t kCanErrDefaultMask = kCanErrTxTimeout | kCanErrCrtl | kCanErrProt |
                                               kCanErrTrx | kCanErrAck | kCanErrBusOff |
                                               kCanErrBusError | kCanErrRestarted;

// data[1] of a kCanErrCrtl frame (CAN_ERR_CRTL_*).
inline constexpr uint8_t kCanErrCrtlRxOverflow = 0x01;
inline constexpr uint8_t kCanErrCrtlTxOverflow = 0x02;
inline constexpr uint8_t kCanErrCrtlRxWarning = 0x04;
inline constexpr uint8_t kCanErrCrtlTxWarning = 0x08;
inline constexpr uint8_t kCanErrCrtlRxPassive = 0x10;
inline constexpr uint8_t kCanErrCrtlTxPassive = 0x20;
inline constexpr uint8_t kCanErrCrtlActive = 0x40;

// HARD-REAL-TIME. The bus state an error frame reports, or `current` when it reports no
// change (a frame without kFlagError, a protocol error, an overflow-only report). Bus-off
// wins over everything; RESTARTED means error active again.
CanBusState decode_error_frame_state(const CanFrame& frame, CanBusState current) noexcept;

// HARD-REAL-TIME. The error frame a Linux CAN driver sends when its controller goes from
// `from` to `to` (8 bytes, kFlagError). Used by InprocBus and by simulators injecting
// faults over vcan.
CanFrame make_state_error_frame(CanBusState from, CanBusState to) noexcept;

}  // namespace mrm
