// SPDX-License-Identifier: Apache-2.0
// parse() and parse_file() of dbc.h: BU_, BO_ with its SG_, CM_, VAL_ and
// BA_ statements on TokenReader; every other statement skipped.
#include "dbc/dbc.h"

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "dbc/tokens.h"

namespace mrm {
namespace dbc {
namespace {

using detail::is_digit;
using detail::Tok;
using detail::Token;

// Statement by statement into a Database; VAL_, CM_ and BA_ may name a message
// before its BO_, so they wait in pending_ until the end (resolve()).
class Parser : private detail::TokenReader {
 public:
  Parser(std::vector<Token> toks, ParseError* err) : TokenReader(std::move(toks), err) {}

  bool run(Database* db) {
    db_ = db;
    while (peek().kind != Tok::kEnd) {
      if (!statement()) return false;
    }
    return resolve();
  }

 private:
  struct Pending {  // VAL_ / CM_ SG_ / BA_ referring to a message, applied after parsing
    int line;
    uint32_t id;
    std::string signal;  // empty: the message itself
    enum Kind { kValues, kComment, kAttribute } kind;
    std::map<int64_t, std::string> values;
    std::string text;
    std::string attribute;
  };

  static void split_id(uint64_t raw, uint32_t* id, bool* extended) {
    *extended = (raw & 0x80000000u) != 0;
    *id = static_cast<uint32_t>(raw & 0x1FFFFFFFu);
  }

  bool statement() {
    const Token kw = next();
    if (kw.kind != Tok::kIdent) return fail_at(kw, "a keyword");
    const std::string& k = kw.text;
    if (k == "VERSION") return expect_string(&db_->version);
    if (k == "NS_") {
      if (!expect_punct(':')) return false;
      // The symbol list runs on indented lines (its entries are keywords too).
      while (peek().kind != Tok::kEnd && (peek().line == kw.line || peek().col > 0)) next();
      return true;
    }
    if (k == "BS_") {
      if (!expect_punct(':')) return false;
      skip_line(kw.line);
      return true;
    }
    if (k == "BU_") {
      if (!expect_punct(':')) return false;
      while (peek().kind == Tok::kIdent && peek().line == kw.line)
        db_->nodes.push_back(next().text);
      return true;
    }
    if (k == "BO_") return message(kw);
    if (k == "SG_") return fail(kw.line, "SG_ outside a BO_");
    if (k == "CM_") return comment(kw);
    if (k == "VAL_") return values(kw);
    if (k == "BA_") return attribute(kw);
    // BA_DEF_, BA_DEF_DEF_, VAL_TABLE_, SIG_VALTYPE_, BO_TX_BU_, EV_, SG_MUL_VAL_, ...
    return skip_to_semicolon(kw.line);
  }

  bool message(const Token& kw) {
    Message m;
    uint64_t raw_id = 0, dlc = 0;
    if (!expect_uint(&raw_id) || !expect_ident(&m.name) || !expect_punct(':') ||
        !expect_uint(&dlc)) {
      return false;
    }
    split_id(raw_id, &m.id, &m.extended);
    if (dlc > 64) return fail(kw.line, "DLC " + std::to_string(dlc) + " > 64");
    m.dlc = static_cast<uint32_t>(dlc);
    if (peek().kind == Tok::kIdent && peek().line == kw.line) m.transmitter = next().text;
    while (peek().kind == Tok::kIdent && peek().text == "SG_") {
      Signal s;
      if (!signal(&s, m.dlc)) return false;
      if (m.signal(s.name)) return fail(last_line(), "duplicate signal " + s.name);
      m.signals.push_back(std::move(s));
    }
    bool has_mux = false, has_muxed = false;
    for (const Signal& s : m.signals) {
      has_mux |= s.is_multiplexer;
      has_muxed |= s.multiplexer_value.has_value();
    }
    if (has_muxed && !has_mux)
      return fail(kw.line, "message " + m.name + " has mN signals but no M");
    if (db_->message(m.id, m.extended)) {
      return fail(kw.line, "duplicate message id " + std::to_string(m.id));
    }
    db_->messages.push_back(std::move(m));
    return true;
  }

  bool signal(Signal* s, uint32_t dlc) {
    const Token kw = next();  // SG_
    if (!expect_ident(&s->name)) return false;
    if (peek().kind == Tok::kIdent) {
      const std::string mux = next().text;
      if (mux == "M") {
        s->is_multiplexer = true;
      } else if (mux.size() >= 2 && mux[0] == 'm' && is_digit(mux[1])) {
        size_t n = 1;
        while (n < mux.size() && is_digit(mux[n])) ++n;
        s->multiplexer_value =
            static_cast<uint32_t>(std::strtoul(mux.substr(1, n - 1).c_str(), nullptr, 10));
        if (n == mux.size() - 1 && mux[n] == 'M') {
          s->is_multiplexer = true;
        } else if (n != mux.size()) {
          return fail(kw.line, "bad multiplexer indicator '" + mux + "'");
        }
      } else {
        return fail(kw.line, "bad multiplexer indicator '" + mux + "'");
      }
    }
    uint64_t start = 0, len = 0, order = 0;
    if (!expect_punct(':') || !expect_uint(&start) || !expect_punct('|') || !expect_uint(&len) ||
        !expect_punct('@') || !expect_uint(&order)) {
      return false;
    }
    const Token sign = next();
    if (!is_punct(sign, '+') && !is_punct(sign, '-')) return fail_at(sign, "'+' or '-'");
    if (order > 1) return fail(kw.line, "byte order must be 0 or 1");
    if (len < 1 || len > 64) return fail(kw.line, "signal " + s->name + ": length must be 1..64");
    if (start >= 512) return fail(kw.line, "signal " + s->name + ": start bit beyond 64 bytes");
    s->start_bit = static_cast<uint32_t>(start);
    s->length = static_cast<uint32_t>(len);
    s->byte_order = order == 1 ? ByteOrder::kLittleEndian : ByteOrder::kBigEndian;
    s->is_signed = sign.text[0] == '-';
    if (!expect_punct('(') || !expect_double(&s->factor) || !expect_punct(',') ||
        !expect_double(&s->offset) || !expect_punct(')') || !expect_punct('[') ||
        !expect_double(&s->minimum) || !expect_punct('|') || !expect_double(&s->maximum) ||
        !expect_punct(']') || !expect_string(&s->unit)) {
      return false;
    }
    // Receivers: names separated by ',' up to the end of the line.
    const int line = last_line();
    while (peek().kind == Tok::kIdent && peek().line == line) {
      s->receivers.push_back(next().text);
      if (is_punct(peek(), ',') && peek().line == line) next();
    }
    // Every bit must fit in the message's DLC.
    std::vector<uint8_t> probe(dlc, 0);
    if (!extract_raw(*s, probe.data(), probe.size())) {
      return fail(kw.line,
                  "signal " + s->name + " does not fit in " + std::to_string(dlc) + " bytes");
    }
    return true;
  }

  bool comment(const Token& kw) {
    Pending p{kw.line, 0, "", Pending::kComment, {}, "", ""};
    if (peek().kind == Tok::kString) {
      if (!expect_string(&db_->comment)) return false;
      return expect_punct(';');
    }
    std::string what;
    if (!expect_ident(&what)) return false;
    uint64_t raw = 0;
    if (what == "BO_" || what == "SG_") {
      if (!expect_uint(&raw)) return false;
      p.id = static_cast<uint32_t>(raw & 0x1FFFFFFFu);
      if (what == "SG_" && !expect_ident(&p.signal)) return false;
      if (!expect_string(&p.text)) return false;
      pending_.push_back(std::move(p));
      return expect_punct(';');
    }
    return skip_to_semicolon(kw.line);  // BU_ / EV_ comments are not kept
  }

  bool values(const Token& kw) {
    if (peek().kind != Tok::kNumber) return skip_to_semicolon(kw.line);  // environment variable
    Pending p{kw.line, 0, "", Pending::kValues, {}, "", ""};
    uint64_t raw = 0;
    if (!expect_uint(&raw) || !expect_ident(&p.signal)) return false;
    p.id = static_cast<uint32_t>(raw & 0x1FFFFFFFu);
    while (!is_punct(peek(), ';')) {
      int64_t v = 0;
      std::string desc;
      if (!expect_int(&v) || !expect_string(&desc)) return false;
      p.values[v] = desc;
    }
    next();
    pending_.push_back(std::move(p));
    return true;
  }

  bool attribute(const Token& kw) {
    Pending p{kw.line, 0, "", Pending::kAttribute, {}, "", ""};
    if (!expect_string(&p.attribute)) return false;
    if (!(peek().kind == Tok::kIdent && peek().text == "BO_")) return skip_to_semicolon(kw.line);
    next();
    uint64_t raw = 0;
    if (!expect_uint(&raw)) return false;
    p.id = static_cast<uint32_t>(raw & 0x1FFFFFFFu);
    const Token v = next();
    if (v.kind != Tok::kNumber && v.kind != Tok::kString) return fail_at(v, "an attribute value");
    p.text = v.text;
    pending_.push_back(std::move(p));
    return expect_punct(';');
  }

  Message* find_message(uint32_t id) {
    for (Message& m : db_->messages) {
      if (m.id == id) return &m;
    }
    return nullptr;
  }

  bool resolve() {
    for (Pending& p : pending_) {
      Message* m = find_message(p.id);
      if (!m) return fail(p.line, "no message with id " + std::to_string(p.id));
      if (p.kind == Pending::kAttribute) {
        m->attributes[p.attribute] = p.text;
        continue;
      }
      if (p.signal.empty()) {
        m->comment = p.text;
        continue;
      }
      Signal* s = nullptr;
      for (Signal& c : m->signals) {
        if (c.name == p.signal) s = &c;
      }
      if (!s) return fail(p.line, "message " + m->name + " has no signal " + p.signal);
      if (p.kind == Pending::kValues) {
        s->value_table = std::move(p.values);
      } else {
        s->comment = p.text;
      }
    }
    return true;
  }

  Database* db_ = nullptr;
  std::vector<Pending> pending_;
};

}  // namespace

ParseResult parse(std::string_view text) {
  ParseResult r;
  std::vector<Token> toks;
  ParseError err;
  if (!detail::lex(text, &toks, &err) || !Parser(std::move(toks), &err).run(&r.db)) r.error = err;
  return r;
}

ParseResult parse_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ParseResult r;
    r.error = ParseError{0, "cannot open " + path};
    return r;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str());
}

}  // namespace dbc
}  // namespace mrm
