// SPDX-License-Identifier: Apache-2.0
#include "trace/wire_json.h"

#include <cctype>
#include <cinttypes>
#include <cstdio>

#include "firmware/protocol/codec.h"
#include "firmware/protocol/enums.h"

namespace mrm::trace {

namespace {

// JSON string contents: the table's texts are ASCII; quote and backslash escaped.
std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o.push_back('\\');
    o.push_back(c);
  }
  return o + "\"";
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

bool on_page(const wire::Signal& s, int8_t page) {
  return page < 0 || s.page == wire::kEveryPage || s.page == wire::kMultiplexer || s.page == page;
}

bool is_integer(const wire::Signal& s) { return s.lsb == 1.0; }

const char* value_name(wire::Values t, int64_t raw) {
  switch (t) {
    case wire::Values::kNone:
      return nullptr;
    case wire::Values::kNmtCommand:
      return to_string(static_cast<NmtCommand>(raw));
    case wire::Values::kNmtState:
      return to_string(static_cast<NmtState>(raw));
    case wire::Values::kDriveState:
      return to_string(static_cast<DriveState>(raw));
    case wire::Values::kFaultCode:
      return to_string(static_cast<FaultCode>(raw));
    case wire::Values::kStatusPage:
      return to_string(static_cast<StatusPage>(raw));
    case wire::Values::kEmcyCode:
      return to_string(static_cast<EmcyCode>(raw));
  }
  return nullptr;
}

std::string schema_of(const wire::Message& m, int8_t page, const std::string& title) {
  std::string props, req;
  auto add = [&](const std::string& name, const std::string& body) {
    props += (props.empty() ? "" : ",") + quoted(name) + ":{" + body + "}";
    req += (req.empty() ? "" : ",") + quoted(name);
  };
  if (m.per_node) add("node", "\"type\":\"integer\",\"minimum\":1,\"maximum\":63");
  for (uint8_t i = 0; i < m.signal_count; ++i) {
    const wire::Signal& s = m.signals[i];
    if (!on_page(s, page)) continue;
    const std::string unit = *s.unit ? std::string(" [") + s.unit + "]" : "";
    add(s.name, std::string("\"type\":") + (is_integer(s) ? "\"integer\"" : "\"number\"") +
                    ",\"minimum\":" + num(static_cast<double>(s.min_raw) * s.lsb) +
                    ",\"maximum\":" + num(static_cast<double>(s.max_raw) * s.lsb) +
                    ",\"description\":" + quoted(s.doc + unit));
    if (s.values != wire::Values::kNone) {
      add(std::string(s.name) + "_name",
          std::string("\"type\":\"string\",\"description\":") +
              quoted(std::string("name of ") + s.name + " (its value table)"));
    }
  }
  add("issue",
      "\"type\":\"string\",\"description\":\"ok, or what the receiver's checks found (alive "
      "counter, DBC)\"");
  return "{\"title\":" + quoted(title) + ",\"description\":" + quoted(m.doc) +
         ",\"type\":\"object\",\"properties\":{" + props + "},\"required\":[" + req +
         "],\"additionalProperties\":false}";
}

std::string lower(const char* s) {
  std::string o(s);
  for (char& c : o) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return o;
}

std::vector<WireKind> build_kinds() {
  std::vector<WireKind> out;
  for (const wire::Message& m : wire::kMessages) {
    int8_t max_page = -1;
    for (uint8_t i = 0; i < m.signal_count; ++i) {
      if (m.signals[i].page > max_page) max_page = m.signals[i].page;
    }
    for (int8_t p = (max_page < 0 ? -1 : 0); p <= max_page; ++p) {
      WireKind k{&m, p, lower(m.name), std::string("mrm.") + m.name, ""};
      if (p >= 0) {
        const char* pn = to_string(static_cast<StatusPage>(p));
        k.name += std::string("_") + pn;
        k.schema_name += std::string(".") + pn;
      }
      k.schema = schema_of(m, p, k.schema_name);
      out.push_back(std::move(k));
    }
  }
  return out;
}

// Little-endian bit field at the DBC's start bit.
int64_t raw_of(const wire::Signal& s, const CanFrame& f) {
  uint64_t v = 0;
  for (int b = 0; b < s.bits; ++b) {
    const int bit = s.start_bit + b;
    if ((f.data[bit / 8] >> (bit % 8)) & 1u) v |= uint64_t{1} << b;
  }
  if (s.is_signed && s.bits < 64 && ((v >> (s.bits - 1)) & 1u)) v |= ~uint64_t{0} << s.bits;
  return static_cast<int64_t>(v);
}

// The kind index of (message, page); kinds are in table order.
int kind_index(const wire::Message* m, int8_t page) {
  const auto& ks = wire_kinds();
  for (size_t i = 0; i < ks.size(); ++i) {
    if (ks[i].msg == m && (ks[i].page < 0 || ks[i].page == page)) return static_cast<int>(i);
  }
  return -1;
}

const wire::Message* message_of(MessageType t) {
  for (const wire::Message& m : wire::kMessages) {
    if (classify(m.base_id + (m.per_node ? 1 : 0)).type == t) return &m;
  }
  return nullptr;
}

}  // namespace

const std::vector<WireKind>& wire_kinds() {
  static const std::vector<WireKind> kinds = build_kinds();
  return kinds;
}

std::string wire_topic(const WireKind& k, uint8_t node) {
  return k.msg->per_node ? "/joint" + std::to_string(node) + "/" + k.name : "/" + k.name;
}

bool wire_accepts(const FrameVerdict& v) {
  switch (v.issue) {
    case FrameIssue::kNone:
    case FrameIssue::kAliveStale:
    case FrameIssue::kAliveLost:
    case FrameIssue::kAliveSequence:
    case FrameIssue::kDbcMismatch:
      return v.kind.type != MessageType::kUnknown;
    default:
      return false;
  }
}

int wire_json(const CanFrame& f, const FrameVerdict& v, std::string* json) {
  if (!wire_accepts(v)) return -1;
  const wire::Message* m = message_of(v.kind.type);
  if (!m) return -1;
  int8_t page = -1;
  for (uint8_t i = 0; i < m->signal_count; ++i) {
    if (m->signals[i].page == wire::kMultiplexer) {
      page = static_cast<int8_t>(raw_of(m->signals[i], f));
    }
  }
  const int kind = kind_index(m, page);
  if (kind < 0) return -1;
  std::string& o = *json;
  o = "{";
  if (m->per_node) o += "\"node\":" + std::to_string(v.kind.node) + ",";
  char b[48];
  for (uint8_t i = 0; i < m->signal_count; ++i) {
    const wire::Signal& s = m->signals[i];
    if (!on_page(s, page)) continue;
    const int64_t raw = raw_of(s, f);
    if (is_integer(s)) {
      std::snprintf(b, sizeof b, "%" PRId64, raw);
    } else {
      std::snprintf(b, sizeof b, "%.17g", static_cast<double>(raw) * s.lsb);
    }
    o += "\"";
    o += s.name;
    o += "\":";
    o += b;
    o += ",";
    if (const char* n = value_name(s.values, raw)) {
      o += "\"";
      o += s.name;
      o += "_name\":\"";
      o += n;
      o += "\",";
    }
  }
  o += "\"issue\":\"";
  o += to_string(v.issue);
  o += "\"}";
  return kind;
}

const std::string& raw_frame_schema() {
  static const std::string s =
      "{\"title\":\"mrm.CanFrame\",\"description\":\"A CAN frame as logged (candump), every "
      "frame of the bus\",\"type\":\"object\",\"properties\":{"
      "\"iface\":{\"type\":\"string\"},"
      "\"id\":{\"type\":\"integer\",\"minimum\":0,\"maximum\":536870911},"
      "\"extended\":{\"type\":\"boolean\"},\"fd\":{\"type\":\"boolean\"},"
      "\"brs\":{\"type\":\"boolean\"},\"remote\":{\"type\":\"boolean\"},"
      "\"error\":{\"type\":\"boolean\"},"
      "\"len\":{\"type\":\"integer\",\"minimum\":0,\"maximum\":64},"
      "\"data\":{\"type\":\"string\",\"pattern\":\"^([0-9A-F]{2})*$\","
      "\"description\":\"payload, hex\"},"
      "\"issue\":{\"type\":\"string\",\"description\":\"ok, or why the decoder refused or "
      "flagged it\"}},"
      "\"required\":[\"iface\",\"id\",\"extended\",\"fd\",\"brs\",\"remote\",\"error\",\"len\","
      "\"data\",\"issue\"],\"additionalProperties\":false}";
  return s;
}

std::string raw_frame_json(const CanFrame& f, const std::string& iface, const FrameVerdict& v) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string data;
  const unsigned len = f.len <= 64 ? f.len : 64;
  for (unsigned i = 0; i < len && !(f.flags & CanFrame::kFlagRemote); ++i) {
    data.push_back(kHex[f.data[i] >> 4]);
    data.push_back(kHex[f.data[i] & 15]);
  }
  auto flag = [&](uint8_t bit) { return (f.flags & bit) ? "true" : "false"; };
  char b[256];
  std::snprintf(b, sizeof b,
                ",\"id\":%u,\"extended\":%s,\"fd\":%s,\"brs\":%s,\"remote\":%s,\"error\":%s,"
                "\"len\":%u,\"data\":\"",
                static_cast<unsigned>(f.id), flag(CanFrame::kFlagExtended), flag(CanFrame::kFlagFd),
                flag(CanFrame::kFlagBrs), flag(CanFrame::kFlagRemote), flag(CanFrame::kFlagError),
                len);
  return "{\"iface\":" + quoted(iface) + b + data + "\",\"issue\":\"" + to_string(v.issue) + "\"}";
}

}  // namespace mrm::trace
