// SPDX-License-Identifier: Apache-2.0
#include "trace/mcap_export.h"

#include <map>
#include <utility>

#include "mcap/mcap_writer.h"
#include "trace/wire_json.h"

namespace mrm::trace {

McapExportResult export_mcap(std::string_view log_text, const std::string& out_path,
                             const dbc::Database* db, const std::string& source_name,
                             ShadowJoints* shadow) {
  McapExportResult r;
  mcap::Writer w;
  if (!w.open(out_path, mcap::WriterOptions{}, &r.error)) {
    r.output_error = true;
    return r;
  }
  const auto& kinds = wire_kinds();
  std::vector<uint16_t> schema_ids(kinds.size(), 0);
  std::map<std::pair<int, uint8_t>, uint16_t> channels;  // (kind, node) -> channel id
  const uint16_t raw_schema = w.add_schema(kRawSchemaName, "jsonschema", raw_frame_schema());
  const uint16_t raw_channel = w.add_channel(raw_schema, kRawTopic, "json");
  FrameDecoder dec(db);
  std::string json;
  std::vector<ShadowJoints::Message> shadow_out;
  uint16_t shadow_schema = 0;
  std::map<uint8_t, uint16_t> shadow_channels;
  r.walk = walk(log_text, [&](const candump::Entry& e, std::string_view) {
    const FrameVerdict v = dec.decode(e.frame, nullptr, 0);
    const auto t = static_cast<uint64_t>(e.timestamp_ns() < 0 ? 0 : e.timestamp_ns());
    const std::string raw = raw_frame_json(e.frame, e.iface, v);
    w.add_message(raw_channel, t, t, raw.data(), raw.size());
    if (shadow) {
      shadow_out.clear();
      shadow->feed(e.frame, &shadow_out);
      for (const ShadowJoints::Message& m : shadow_out) {
        if (shadow_schema == 0) {
          shadow_schema = w.add_schema(kShadowSchemaName, "jsonschema", ShadowJoints::schema());
        }
        uint16_t& cid = shadow_channels[m.node];
        if (cid == 0) {
          cid = w.add_channel(shadow_schema, "/joint" + std::to_string(m.node) + "/" + kShadowKind,
                              "json");
        }
        w.add_message(cid, t, t, m.json.data(), m.json.size());
        ++r.shadow;
      }
    }
    const int kind = wire_json(e.frame, v, &json);
    if (kind < 0) {
      ++r.refused[to_string(v.issue)];
      return;
    }
    uint16_t& sid = schema_ids[kind];
    if (sid == 0) sid = w.add_schema(kinds[kind].schema_name, "jsonschema", kinds[kind].schema);
    uint16_t& cid = channels[{kind, v.kind.node}];
    if (cid == 0) cid = w.add_channel(sid, wire_topic(kinds[kind], v.kind.node), "json");
    w.add_message(cid, t, t, json.data(), json.size());
    ++r.decoded;
  });
  r.stats = dec.stats();
  if (!r.walk.ok) {
    r.error = r.walk.error.message;
    r.error_line = r.walk.error.line;
    return r;  // the writer's destructor removes the partial file
  }
  if (r.walk.frames == 0) {
    r.error = "no CAN frames in it (not a candump log?)";
    return r;
  }
  mcap::KeyValues md = {{"source", source_name},
                        {"frames", std::to_string(r.walk.frames)},
                        {"decoded", std::to_string(r.decoded)}};
  if (shadow) {
    r.shadow_in_step = shadow->in_step();
    md.emplace_back("shadow", std::to_string(r.shadow));
    md.emplace_back("shadow in step", std::to_string(r.shadow_in_step));
  }
  for (const auto& [why, n] : r.refused) md.emplace_back("refused: " + why, std::to_string(n));
  w.add_metadata("mrm.export", md);
  r.messages = w.message_count();
  r.ok = w.close(&r.error);
  r.output_error = !r.ok;
  return r;
}

}  // namespace mrm::trace
