// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_wire_gen/dbc_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "firmware/protocol/wire_table.h"
#include "tools/mrm_wire_gen/value_tables.h"

namespace mrm::wire_gen {
namespace {

using wire::Message;
using wire::Sender;
using wire::Signal;

// 10 significant digits: exact for every factor and limit of the table.
std::string num(double x) { return fmt::format("{:.10g}", x); }

std::string node_name(Sender s, int node) {
  switch (s) {
    case Sender::kMaster:
      return "MASTER";
    case Sender::kController:
      return fmt::format("CTRL_J{}", node);
    case Sender::kModule:
      return fmt::format("MODULE_J{}", node);
  }
  return "Vector__XXX";
}

// The other end of a point-to-point frame (SENSOR, COMMAND).
std::string receiver_name(const Message& m, const Signal& s, int node) {
  if (!s.to_receiver) return "Vector__XXX";
  return node_name(m.sender == Sender::kModule ? Sender::kController : Sender::kModule, node);
}

std::string mux_tag(const Signal& s) {
  if (s.page == wire::kMultiplexer) return " M";
  if (s.page >= 0) return fmt::format(" m{}", s.page);
  return "";
}

std::string signal_line(const Message& m, const Signal& s, int node) {
  return fmt::format(
      " SG_ {}{} : {}|{}@1{} ({},0) [{}|{}] \"{}\" {}", s.name, mux_tag(s), s.start_bit, s.bits,
      s.is_signed ? "-" : "+", num(s.lsb), num(static_cast<double>(s.min_raw) * s.lsb),
      num(static_cast<double>(s.max_raw) * s.lsb), s.unit, receiver_name(m, s, node));
}

struct Instance {  // one frame of one node
  const Message* m;
  int node;  // 0 for the frames of the master
  uint32_t id() const { return m->base_id + (m->per_node ? node : 0); }
  std::string name() const { return m->per_node ? fmt::format("{}_J{}", m->name, node) : m->name; }
  std::string comment() const {
    return m->per_node ? fmt::format("Joint {} {}", node, m->doc) : m->doc;
  }
};

std::vector<Instance> instances() {
  std::vector<Instance> out;
  for (const Message& m : wire::kMessages) {
    if (!m.per_node) out.push_back({&m, 0});
  }
  for (int n = 1; n <= kDbcNodes; ++n) {
    for (const Message& m : wire::kMessages) {
      if (m.per_node) out.push_back({&m, n});
    }
  }
  return out;
}

}  // namespace

std::string dbc_text(wire::BusFormat fmt, bool authenticated) {
  const bool fd = fmt == wire::BusFormat::kFd || authenticated;
  const bool auth = authenticated;
  std::string o;
  auto line = [&o](const std::string& s) {
    o += s;
    o += '\n';
  };
  line("VERSION \"mrm 1\"");
  line("");
  line("NS_ :");
  for (const char* k : {"CM_", "BA_DEF_", "BA_", "VAL_", "BA_DEF_DEF_"})
    line(fmt::format("\t{}", k));
  line("");
  line("BS_:");
  line("");
  std::string nodes = "BU_: MASTER";
  for (int n = 1; n <= kDbcNodes; ++n) nodes += fmt::format(" CTRL_J{}", n);
  for (int n = 1; n <= kDbcNodes; ++n) nodes += fmt::format(" MODULE_J{}", n);
  line(nodes);
  line("");
  const std::vector<Instance> all = instances();
  for (const Instance& f : all) {
    const bool protect = auth && f.m->auth_dlc != 0;
    line(fmt::format("BO_ {} {}: {} {}", f.id(), f.name(),
                     protect ? f.m->auth_dlc : wire::dlc_for(*f.m, fmt),
                     node_name(f.m->sender, f.node)));
    for (uint8_t i = 0; i < f.m->signal_count; ++i)
      line(signal_line(*f.m, f.m->signals[i], f.node));
    for (uint8_t i = 0; protect && i < f.m->auth_signal_count; ++i)
      line(signal_line(*f.m, f.m->auth_signals[i], f.node));
    line("");
  }
  line(fmt::format(
      "CM_ \"Modular robot manipulator joint bus, {}, 1 kHz SYNC. Generated "
      "by mrm-wire-gen (tools/mrm_wire_gen) from firmware/protocol/wire_table.h: do not edit. "
      "Joints 1..{} are written out; the pattern continues to node 63: EMCY 0x80+N, SENSOR "
      "0x180+N, COMMAND 0x200+N, STATUS 0x280+N, HEARTBEAT 0x700+N. See "
      "firmware/protocol/PROTOCOL.md.\";",
      auth ? "CAN FD with bit-rate switching, every frame FD, NMT SYNC SENSOR COMMAND EMCY "
             "authenticated (bench bus.authenticate: AES-128-CMAC, firmware/auth)"
      : fd ? "CAN FD with bit-rate switching (bench bus.format fd, e.g. 1M/5M), every frame FD"
           : "classic CAN 1 Mbit/s",
      kDbcNodes));
  line("CM_ BU_ MASTER \"SYNC producer and NMT master.\";");
  for (int n = 1; n <= kDbcNodes; ++n) {
    line(fmt::format("CM_ BU_ CTRL_J{} \"Joint {} controller process.\";", n, n));
    line(fmt::format(
        "CM_ BU_ MODULE_J{} \"Joint {} sensor board and amplifier (or its simulation).\";", n, n));
  }
  for (const Instance& f : all) line(fmt::format("CM_ BO_ {} \"{}\";", f.id(), f.comment()));
  for (const Instance& f : all) {
    for (uint8_t i = 0; i < f.m->signal_count; ++i) {
      line(fmt::format("CM_ SG_ {} {} \"{}\";", f.id(), f.m->signals[i].name, f.m->signals[i].doc));
    }
    for (uint8_t i = 0; auth && i < f.m->auth_signal_count; ++i) {
      const Signal& s = f.m->auth_signals[i];
      line(fmt::format("CM_ SG_ {} {} \"{}\";", f.id(), s.name, s.doc));
    }
  }
  line("BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;");
  if (fd) {
    // Vector's FD attributes (CANdb++, cantools): the frame format and BRS per message.
    line("BA_DEF_ \"BusType\" STRING ;");
    line(
        "BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\",\"reserved\","
        "\"J1939PG\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\","
        "\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"StandardCAN_FD\","
        "\"ExtendedCAN_FD\";");
    line("BA_DEF_ BO_ \"CANFD_BRS\" ENUM \"0\",\"1\";");
  }
  line("BA_DEF_DEF_ \"GenMsgCycleTime\" 0;");
  if (fd) {
    line("BA_DEF_DEF_ \"BusType\" \"CAN\";");
    line("BA_DEF_DEF_ \"VFrameFormat\" \"StandardCAN\";");
    line("BA_DEF_DEF_ \"CANFD_BRS\" \"1\";");
    line("BA_ \"BusType\" \"CAN FD\";");
    for (const Instance& f : all) {
      line(fmt::format("BA_ \"VFrameFormat\" BO_ {} 14;", f.id()));
      line(fmt::format("BA_ \"CANFD_BRS\" BO_ {} 1;", f.id()));
    }
  }
  for (const Instance& f : all) {
    if (f.m->cycle_ms)
      line(fmt::format("BA_ \"GenMsgCycleTime\" BO_ {} {};", f.id(), f.m->cycle_ms));
  }
  for (const Instance& f : all) {
    for (uint8_t i = 0; i < f.m->signal_count; ++i) {
      const Signal& s = f.m->signals[i];
      std::vector<ValueRow> rows = value_rows(s.values);
      if (rows.empty()) continue;
      std::sort(rows.begin(), rows.end(),
                [](const ValueRow& a, const ValueRow& b) { return a.value > b.value; });
      std::string entries;
      for (const ValueRow& r : rows) entries += fmt::format("{} \"{}\" ", r.value, r.name);
      line(fmt::format("VAL_ {} {} {};", f.id(), s.name, entries));
    }
  }
  return o;
}

}  // namespace mrm::wire_gen
