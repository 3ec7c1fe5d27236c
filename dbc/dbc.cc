#include "dbc/dbc.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

namespace mrm {
namespace dbc {
namespace {

enum class Tok : uint8_t { kIdent, kNumber, kString, kPunct, kEnd };

struct Token {
  Tok kind = Tok::kEnd;
  std::string text;  // string tokens: unescaped contents
  int line = 0;
  int col = 0;  // 0-based column of the first character
};

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Splits the text into tokens. A sign belongs to a number only when a digit or
// '.' follows it, so "@1-" lexes as '@' 1 '-' and "[-5|5]" keeps -5 whole.
bool lex(std::string_view s, std::vector<Token>* out, ParseError* err) {
  int line = 1;
  size_t line_start = 0;
  size_t i = 0;
  auto at = [&](size_t k) { return k < s.size() ? s[k] : '\0'; };
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    Token t;
    t.line = line;
    t.col = static_cast<int>(i - line_start);
    if (c == '"') {
      ++i;
      while (i < s.size() && s[i] != '"') {
        if (s[i] == '\\' && i + 1 < s.size()) ++i;
        if (s[i] == '\n') {
          ++line;
          line_start = i + 1;
        }
        t.text += s[i++];
      }
      if (i >= s.size()) {
        *err = {t.line, "unterminated string"};
        return false;
      }
      ++i;
      t.kind = Tok::kString;
    } else if (is_ident_start(c)) {
      while (i < s.size() && is_ident_char(s[i])) t.text += s[i++];
      t.kind = Tok::kIdent;
    } else if (is_digit(c) ||
               ((c == '-' || c == '+' || c == '.') &&
                (is_digit(at(i + 1)) || (at(i + 1) == '.' && is_digit(at(i + 2)))))) {
      t.text += s[i++];
      while (i < s.size()) {
        const char d = s[i];
        if (is_digit(d) || d == '.' || d == 'x' || d == 'X' ||
            (std::isxdigit(static_cast<unsigned char>(d)) && t.text.size() > 1 &&
             (t.text[1] == 'x' || t.text[1] == 'X'))) {
          t.text += s[i++];
        } else if ((d == 'e' || d == 'E') &&
                   (is_digit(at(i + 1)) ||
                    ((at(i + 1) == '-' || at(i + 1) == '+') && is_digit(at(i + 2))))) {
          t.text += s[i++];
          t.text += s[i++];
        } else {
          break;
        }
      }
      t.kind = Tok::kNumber;
    } else {
      t.text = std::string(1, c);
      t.kind = Tok::kPunct;
      ++i;
    }
    out->push_back(std::move(t));
  }
  Token end;
  end.line = line;
  out->push_back(end);
  return true;
}

class Parser {
 public:
  explicit Parser(std::vector<Token> toks) : t_(std::move(toks)) {}

  bool run(Database* db, ParseError* err) {
    db_ = db;
    err_ = err;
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

  const Token& peek(size_t k = 0) const { return t_[std::min(pos_ + k, t_.size() - 1)]; }
  const Token& next() {
    const Token& t = t_[pos_];
    if (pos_ + 1 < t_.size()) ++pos_;
    return t;
  }

  bool fail(int line, const std::string& msg) {
    *err_ = {line, msg};
    return false;
  }
  bool fail_at(const Token& t, const std::string& what) {
    return fail(t.line, "expected " + what +
                            (t.kind == Tok::kEnd ? " at end of file" : ", got '" + t.text + "'"));
  }

  bool expect_punct(char c) {
    const Token& t = next();
    if (t.kind != Tok::kPunct || t.text[0] != c) return fail_at(t, std::string("'") + c + "'");
    return true;
  }
  bool expect_ident(std::string* out) {
    const Token& t = next();
    if (t.kind != Tok::kIdent) return fail_at(t, "a name");
    *out = t.text;
    return true;
  }
  bool expect_string(std::string* out) {
    const Token& t = next();
    if (t.kind != Tok::kString) return fail_at(t, "a string");
    *out = t.text;
    return true;
  }
  bool expect_double(double* out) {
    const Token& t = next();
    if (t.kind != Tok::kNumber) return fail_at(t, "a number");
    char* end = nullptr;
    *out = std::strtod(t.text.c_str(), &end);
    if (end == t.text.c_str() || *end != '\0') return fail_at(t, "a number");
    return true;
  }
  bool expect_int(int64_t* out) {
    const Token& t = next();
    if (t.kind != Tok::kNumber) return fail_at(t, "an integer");
    char* end = nullptr;
    *out = static_cast<int64_t>(std::strtoll(t.text.c_str(), &end, 0));
    if (end == t.text.c_str() || *end != '\0') return fail_at(t, "an integer");
    return true;
  }
  bool expect_uint(uint64_t* out) {
    const Token& t = next();
    if (t.kind != Tok::kNumber || t.text[0] == '-') return fail_at(t, "an unsigned integer");
    char* end = nullptr;
    *out = std::strtoull(t.text.c_str(), &end, 0);
    if (end == t.text.c_str() || *end != '\0') return fail_at(t, "an unsigned integer");
    return true;
  }
  bool is_punct(const Token& t, char c) const { return t.kind == Tok::kPunct && t.text[0] == c; }

  bool skip_to_semicolon(int from_line) {
    while (peek().kind != Tok::kEnd) {
      if (is_punct(next(), ';')) return true;
    }
    return fail(from_line, "statement not terminated by ';'");
  }
  void skip_line(int line) {
    while (peek().kind != Tok::kEnd && peek().line == line) next();
  }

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
      if (m.signal(s.name)) return fail(t_[pos_ - 1].line, "duplicate signal " + s.name);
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
    const int line = t_[pos_ - 1].line;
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

  std::vector<Token> t_;
  size_t pos_ = 0;
  Database* db_ = nullptr;
  ParseError* err_ = nullptr;
  std::vector<Pending> pending_;
};

}  // namespace

const Signal* Message::signal(std::string_view n) const {
  for (const Signal& s : signals) {
    if (s.name == n) return &s;
  }
  return nullptr;
}

const Signal* Message::multiplexer() const {
  for (const Signal& s : signals) {
    if (s.is_multiplexer) return &s;
  }
  return nullptr;
}

uint32_t Message::cycle_time_ms() const {
  auto it = attributes.find("GenMsgCycleTime");
  return it == attributes.end()
             ? 0
             : static_cast<uint32_t>(std::strtoul(it->second.c_str(), nullptr, 10));
}

const Message* Database::message(uint32_t id, bool extended) const {
  for (const Message& m : messages) {
    if (m.id == id && m.extended == extended) return &m;
  }
  return nullptr;
}

const Message* Database::message(std::string_view name) const {
  for (const Message& m : messages) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

ParseResult parse(std::string_view text) {
  ParseResult r;
  std::vector<Token> toks;
  ParseError err;
  if (!lex(text, &toks, &err) || !Parser(std::move(toks)).run(&r.db, &err)) r.error = err;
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

std::optional<int64_t> extract_raw(const Signal& s, const uint8_t* data, size_t len) {
  if (s.length < 1 || s.length > 64) return std::nullopt;
  uint64_t raw = 0;
  if (s.byte_order == ByteOrder::kLittleEndian) {
    // Intel: start_bit is the LSB; bits go up through the bytes.
    for (uint32_t i = 0; i < s.length; ++i) {
      const uint32_t bit = s.start_bit + i;
      if (bit / 8 >= len) return std::nullopt;
      raw |= static_cast<uint64_t>((data[bit / 8] >> (bit % 8)) & 1u) << i;
    }
  } else {
    // Motorola: start_bit is the MSB; within a byte go down, then to the next
    // byte's bit 7 (DBC "sawtooth" numbering).
    uint32_t bit = s.start_bit;
    for (uint32_t i = 0; i < s.length; ++i) {
      if (bit / 8 >= len) return std::nullopt;
      raw = (raw << 1) | ((data[bit / 8] >> (bit % 8)) & 1u);
      bit = (bit % 8 == 0) ? bit + 15 : bit - 1;
    }
  }
  if (s.is_signed && s.length < 64 && (raw >> (s.length - 1)) & 1u) {
    raw |= ~((uint64_t{1} << s.length) - 1);
  }
  return static_cast<int64_t>(raw);
}

std::vector<SignalValue> decode(const Message& m, const uint8_t* data, size_t len) {
  std::vector<SignalValue> out;
  std::optional<int64_t> mux;
  if (const Signal* ms = m.multiplexer()) mux = extract_raw(*ms, data, len);
  for (const Signal& s : m.signals) {
    if (s.multiplexer_value && (!mux || *mux != static_cast<int64_t>(*s.multiplexer_value))) {
      continue;
    }
    const std::optional<int64_t> raw = extract_raw(s, data, len);
    if (!raw) continue;
    SignalValue v;
    v.signal = &s;
    v.raw = *raw;
    v.physical = (s.is_signed ? static_cast<double>(*raw)
                              : static_cast<double>(static_cast<uint64_t>(*raw))) *
                     s.factor +
                 s.offset;
    out.push_back(v);
  }
  return out;
}

const SignalValue* find(const std::vector<SignalValue>& values, std::string_view name) {
  for (const SignalValue& v : values) {
    if (v.signal && v.signal->name == name) return &v;
  }
  return nullptr;
}

}  // namespace dbc
}  // namespace mrm
