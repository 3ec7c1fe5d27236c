// SPDX-License-Identifier: Apache-2.0
// The joint bus as JSON-schema channels, generated from the wire table
// (firmware/protocol/wire_table.h): one kind of message per frame of the table
// (per page for a multiplexed frame: status_drive, status_timing), one channel
// per kind and node (/joint3/sensor, /sync), every signal of the frame a field
// named as the DBC's, in its unit, a value table's signals with their name
// beside them (DriveState_name). Plus the raw frames (/can/frames). Used by
// `mrm-trace export --mcap` and by the live bridge (bridge/), so a log and a
// live view carry the same fields.
//
// Only frames the codec accepts are decoded (FrameDecoder's verdict: an
// unknown id, a wrong length, a bad CRC or field is refused and counted by the
// caller; it is still a raw frame). Not for the real-time path: allocates.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/ports/can_frame.h"
#include "firmware/protocol/wire_table.h"
#include "trace/frame_decoder.h"

namespace mrm::trace {

struct WireKind {
  const wire::Message* msg;
  int8_t page;              // the multiplexer's value, or -1 for a frame without pages
  std::string name;         // "sensor", "status_drive": the topic's last part
  std::string schema_name;  // "mrm.SENSOR", "mrm.STATUS.drive"
  std::string schema;       // JSON Schema text
};

// Every kind of the table, in table order (built once).
const std::vector<WireKind>& wire_kinds();
// "/joint<node>/<kind>" for a per-node frame, "/<kind>" for NMT and SYNC.
std::string wire_topic(const WireKind& k, uint8_t node);

// The kind of an accepted frame (-1 when the verdict refuses it) and its JSON
// object in *json.
int wire_json(const CanFrame& f, const FrameVerdict& v, std::string* json);
// True when the verdict leaves the frame's fields trustworthy (alive-counter
// and DBC findings are reported in the message, not refused).
bool wire_accepts(const FrameVerdict& v);

// The raw frame channel: every frame as logged.
inline constexpr const char* kRawTopic = "/can/frames";
inline constexpr const char* kRawSchemaName = "mrm.CanFrame";
const std::string& raw_frame_schema();
std::string raw_frame_json(const CanFrame& f, const std::string& iface, const FrameVerdict& v);

}  // namespace mrm::trace
