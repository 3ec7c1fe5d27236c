// SPDX-License-Identifier: Apache-2.0
// A candump trace as an MCAP file (mcap/): every frame on the raw channel
// (/can/frames), every frame the codec accepts also decoded on its wire_json
// channel (/joint3/sensor, ...), stamped with the log's timestamp. Channels are
// made as their first frame comes. The counts (frames, decoded, refused per
// reason) go into the file as Metadata "mrm.export" and into the result.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "dbc/dbc.h"
#include "trace/frame_decoder.h"
#include "trace/shadow_joints.h"
#include "trace/trace_input.h"

namespace mrm::trace {

struct McapExportResult {
  bool ok = false;
  std::string error;  // a malformed line (error_line > 0) or the output
  int error_line = 0;
  bool output_error = false;  // the error is the output file's (it names it)
  WalkResult walk;
  uint64_t decoded = 0;                     // messages on the decoded channels
  uint64_t shadow = 0, shadow_in_step = 0;  // messages on the shadow channels
  std::map<std::string, uint64_t> refused;  // frames not decoded, by reason
  uint64_t messages = 0;                    // in the file: frames + decoded
  DecodeStats stats;
};

// db: cross-check every frame against this DBC (null: none). shadow: also
// the joints' inner signals on /joint<N>/shadow (null: none).
McapExportResult export_mcap(std::string_view log_text, const std::string& out_path,
                             const dbc::Database* db, const std::string& source_name,
                             ShadowJoints* shadow = nullptr);

}  // namespace mrm::trace
