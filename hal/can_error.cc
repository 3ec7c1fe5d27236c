// SPDX-License-Identifier: Apache-2.0
#include "hal/can_error.h"

#include <linux/can/error.h>

namespace mrm {

static_assert(kCanErrTxTimeout == CAN_ERR_TX_TIMEOUT && kCanErrLostArb == CAN_ERR_LOSTARB &&
                  kCanErrCrtl == CAN_ERR_CRTL && kCanErrProt == CAN_ERR_PROT &&
                  kCanErrTrx == CAN_ERR_TRX && kCanErrAck == CAN_ERR_ACK &&
                  kCanErrBusOff == CAN_ERR_BUSOFF && kCanErrBusError == CAN_ERR_BUSERROR &&
                  kCanErrRestarted == CAN_ERR_RESTARTED && kCanErrCnt == CAN_ERR_CNT,
              "CAN_ERR_* mirror out of sync with <linux/can/error.h>");
static_assert(kCanErrCrtlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW &&
                  kCanErrCrtlTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW &&
                  kCanErrCrtlRxWarning == CAN_ERR_CRTL_RX_WARNING &&
                  kCanErrCrtlTxWarning == CAN_ERR_CRTL_TX_WARNING &&
                  kCanErrCrtlRxPassive == CAN_ERR_CRTL_RX_PASSIVE &&
                  kCanErrCrtlTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
                  kCanErrCrtlActive == CAN_ERR_CRTL_ACTIVE,
              "CAN_ERR_CRTL_* mirror out of sync with <linux/can/error.h>");

// HARD-REAL-TIME
CanBusState decode_error_frame_state(const CanFrame& frame, CanBusState current) noexcept {
  if (!(frame.flags & CanFrame::kFlagError)) return current;
  if (frame.id & kCanErrBusOff) return CanBusState::kBusOff;
  CanBusState state = current;
  if (frame.id & kCanErrRestarted) state = CanBusState::kErrorActive;
  if ((frame.id & kCanErrCrtl) && frame.len > 1) {
    const uint8_t crtl = frame.data[1];
    if (crtl & (kCanErrCrtlRxPassive | kCanErrCrtlTxPassive)) {
      state = CanBusState::kErrorPassive;
    } else if (crtl & (kCanErrCrtlRxWarning | kCanErrCrtlTxWarning)) {
      state = CanBusState::kErrorWarning;
    } else if (crtl & kCanErrCrtlActive) {
      state = CanBusState::kErrorActive;
    }
  }
  return state;
}

// HARD-REAL-TIME
CanFrame make_state_error_frame(CanBusState from, CanBusState to) noexcept {
  CanFrame f;
  f.flags = CanFrame::kFlagError;
  f.len = 8;  // CAN_ERR_DLC
  switch (to) {
    case CanBusState::kBusOff:
      f.id = kCanErrBusOff;
      break;
    case CanBusState::kErrorPassive:
      f.id = kCanErrCrtl;
      f.data[1] = kCanErrCrtlRxPassive | kCanErrCrtlTxPassive;
      break;
    case CanBusState::kErrorWarning:
      f.id = kCanErrCrtl;
      f.data[1] = kCanErrCrtlRxWarning | kCanErrCrtlTxWarning;
      break;
    case CanBusState::kErrorActive:
      // Leaving bus-off is a restart; leaving warning/passive a CRTL "active" report.
      if (from == CanBusState::kBusOff) {
        f.id = kCanErrRestarted;
      } else {
        f.id = kCanErrCrtl;
        f.data[1] = kCanErrCrtlActive;
      }
      break;
  }
  return f;
}

}  // namespace mrm
