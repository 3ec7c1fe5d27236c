// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_wire_gen/value_tables.h"

#include "firmware/protocol/wire_values.h"

namespace mrm::wire_gen {
namespace {

#define MRM_ROW(e, v, name, meaning) {v, name, meaning},
#define MRM_FAULT_ROW(e, v, name, emcy, reg, meaning) {v, name, meaning},

const std::vector<ValueRow> kNmtCommand = {MRM_WIRE_NMT_COMMANDS(MRM_ROW)};
const std::vector<ValueRow> kNmtState = {MRM_WIRE_NMT_STATES(MRM_ROW)};
const std::vector<ValueRow> kDriveState = {MRM_WIRE_DRIVE_STATES(MRM_ROW)};
const std::vector<ValueRow> kFaultCode = {MRM_WIRE_FAULT_CODES(MRM_FAULT_ROW)};
const std::vector<ValueRow> kStatusPage = {MRM_WIRE_STATUS_PAGES(MRM_ROW)};
const std::vector<ValueRow> kEmcyCode = {MRM_WIRE_EMCY_CODES(MRM_ROW)};
const std::vector<ValueRow> kNone = {};

}  // namespace

const std::vector<ValueRow>& value_rows(wire::Values v) {
  switch (v) {
    case wire::Values::kNmtCommand:
      return kNmtCommand;
    case wire::Values::kNmtState:
      return kNmtState;
    case wire::Values::kDriveState:
      return kDriveState;
    case wire::Values::kFaultCode:
      return kFaultCode;
    case wire::Values::kStatusPage:
      return kStatusPage;
    case wire::Values::kEmcyCode:
      return kEmcyCode;
    case wire::Values::kNone:
      break;
  }
  return kNone;
}

}  // namespace mrm::wire_gen
