// SPDX-License-Identifier: Apache-2.0
// The codec's STATUS, EMCY and heartbeat frames (codec.h).
#include "firmware/protocol/codec.h"

#include "firmware/protocol/codec_fields.h"

namespace mrm {

using namespace codec_detail;  // NOLINT: the codec's own internals

// ---- STATUS ------------------------------------------------------------------

EncodeResult encode_status(uint8_t node, const StatusMsg& in, CanFrame* out,
                           BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  const uint8_t page = static_cast<uint8_t>(in.page);
  if (in.alive > kAliveMax || page >= kStatusPageCount) return EncodeResult::kBadField;
  bool sat = false;
  CanFrame f = begin(status_id(node), kStatus, fmt);
  if (in.page == StatusPage::kDrive) {
    const StatusDrive& d = in.drive;
    if (!is_valid_drive_state(static_cast<uint8_t>(d.state)) ||
        !is_valid_fault_code(static_cast<uint8_t>(d.fault)) ||
        (d.active_limits & ~kStatusActiveLimitsMask)) {
      return EncodeResult::kBadField;
    }
    put(f.data, kStatusDriveState, static_cast<uint8_t>(d.state));
    put(f.data, kStatusFaultCode, static_cast<uint8_t>(d.fault));
    f.data[kStatusReservedByte] = 0;
    f.data[kStatusActiveLimitsByte] = d.active_limits;
    put(f.data, kStatusMissedCycles, saturated(kStatusMissedCycles, d.missed_cycles, &sat));
    put(f.data, kStatusRejectedFrames, saturated(kStatusRejectedFrames, d.rejected_frames, &sat));
  } else {
    const StatusTiming& t = in.timing;
    put(f.data, kStatusWakeP99, saturated(kStatusWakeP99, t.wake_latency_p99_us, &sat));
    put(f.data, kStatusWakeMax, saturated(kStatusWakeMax, t.wake_latency_max_us, &sat));
    put(f.data, kStatusComputeMax, saturated(kStatusComputeMax, t.compute_max_us, &sat));
  }
  put(f.data, kStatusAlive, in.alive);
  put(f.data, kStatusPage, page);
  seal(&f, kStatusCrcByte);
  return finish(f, sat, out);
}

DecodeResult decode_status(const CanFrame& f, uint8_t node, StatusMsg* out,
                           BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kStatus, node, fmt);
  if (r != DecodeResult::kOk) return r;
  if (!crc_ok(f, kStatusCrcByte)) return DecodeResult::kBadCrc;
  const uint8_t page = get(f.data, kStatusPage);
  if (page >= kStatusPageCount) return DecodeResult::kBadField;
  StatusMsg m;
  m.page = static_cast<StatusPage>(page);
  m.alive = get(f.data, kStatusAlive);
  if (m.page == StatusPage::kDrive) {
    const uint8_t state = static_cast<uint8_t>(get(f.data, kStatusDriveState));
    const uint8_t fault = static_cast<uint8_t>(get(f.data, kStatusFaultCode));
    const uint8_t limits = f.data[kStatusActiveLimitsByte];
    if (!is_valid_drive_state(state) || !is_valid_fault_code(fault) ||
        f.data[kStatusReservedByte] != 0 || (limits & ~kStatusActiveLimitsMask)) {
      return DecodeResult::kBadField;
    }
    m.drive.state = static_cast<DriveState>(state);
    m.drive.fault = static_cast<FaultCode>(fault);
    m.drive.active_limits = limits;
    m.drive.missed_cycles = static_cast<uint32_t>(get(f.data, kStatusMissedCycles));
    m.drive.rejected_frames = static_cast<uint32_t>(get(f.data, kStatusRejectedFrames));
  } else {
    m.timing.wake_latency_p99_us = static_cast<uint32_t>(get(f.data, kStatusWakeP99));
    m.timing.wake_latency_max_us = static_cast<uint32_t>(get(f.data, kStatusWakeMax));
    m.timing.compute_max_us = static_cast<uint32_t>(get(f.data, kStatusComputeMax));
  }
  *out = m;
  return DecodeResult::kOk;
}

// ---- EMCY --------------------------------------------------------------------

EncodeResult encode_emcy(uint8_t node, const EmcyMsg& in, CanFrame* out, BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  if (!is_valid_fault_code(static_cast<uint8_t>(in.fault))) return EncodeResult::kBadField;
  bool sat = false;
  CanFrame f = begin(emcy_id(node), kEmcy, fmt);
  put(f.data, kEmcyErrorCode, in.error_code);
  put(f.data, kEmcyErrorRegister, in.error_register);
  put(f.data, kEmcyFaultCode, static_cast<uint8_t>(in.fault));
  put(f.data, kEmcyCycle, in.cycle);
  put(f.data, kEmcyDetail, saturated(kEmcyDetail, in.detail, &sat));
  return finish(f, sat, out);
}

DecodeResult decode_emcy(const CanFrame& f, uint8_t node, EmcyMsg* out, BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kEmcy, node, fmt);
  if (r != DecodeResult::kOk) return r;
  const uint8_t fault = static_cast<uint8_t>(get(f.data, kEmcyFaultCode));
  if (!is_valid_fault_code(fault)) return DecodeResult::kBadField;
  out->error_code = static_cast<uint16_t>(get(f.data, kEmcyErrorCode));
  out->error_register = static_cast<uint8_t>(get(f.data, kEmcyErrorRegister));
  out->fault = static_cast<FaultCode>(fault);
  out->cycle = static_cast<uint8_t>(get(f.data, kEmcyCycle));
  out->detail = static_cast<uint32_t>(get(f.data, kEmcyDetail));
  return DecodeResult::kOk;
}

// ---- HEARTBEAT ---------------------------------------------------------------

EncodeResult encode_heartbeat(uint8_t node, const HeartbeatMsg& in, CanFrame* out,
                              BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  if (!is_valid_nmt_state(static_cast<uint8_t>(in.state))) return EncodeResult::kBadField;
  CanFrame f = begin(heartbeat_id(node), kHeartbeat, fmt);
  put(f.data, kHeartbeatState, static_cast<uint8_t>(in.state));
  return finish(f, false, out);
}

DecodeResult decode_heartbeat(const CanFrame& f, uint8_t node, HeartbeatMsg* out,
                              BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kHeartbeat, node, fmt);
  if (r != DecodeResult::kOk) return r;
  const uint8_t state = static_cast<uint8_t>(get(f.data, kHeartbeatState));
  if (!is_valid_nmt_state(state)) return DecodeResult::kBadField;
  out->state = static_cast<NmtState>(state);
  return DecodeResult::kOk;
}

}  // namespace mrm
