// SPDX-License-Identifier: Apache-2.0
#include "dbc/tokens.h"

#include <cctype>
#include <cstdlib>
#include <utility>

namespace mrm {
namespace dbc {
namespace detail {
namespace {

bool is_ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

}  // namespace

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

bool TokenReader::fail(int line, const std::string& msg) {
  *err_ = {line, msg};
  return false;
}

bool TokenReader::fail_at(const Token& t, const std::string& what) {
  return fail(t.line, "expected " + what +
                          (t.kind == Tok::kEnd ? " at end of file" : ", got '" + t.text + "'"));
}

bool TokenReader::expect_punct(char c) {
  const Token& t = next();
  if (t.kind != Tok::kPunct || t.text[0] != c) return fail_at(t, std::string("'") + c + "'");
  return true;
}

bool TokenReader::expect_ident(std::string* out) {
  const Token& t = next();
  if (t.kind != Tok::kIdent) return fail_at(t, "a name");
  *out = t.text;
  return true;
}

bool TokenReader::expect_string(std::string* out) {
  const Token& t = next();
  if (t.kind != Tok::kString) return fail_at(t, "a string");
  *out = t.text;
  return true;
}

template <typename T, typename Convert>
bool TokenReader::expect_number(T* out, const char* what, bool allow_minus, Convert convert) {
  const Token& t = next();
  if (t.kind != Tok::kNumber || (!allow_minus && t.text[0] == '-')) return fail_at(t, what);
  char* end = nullptr;
  *out = convert(t.text.c_str(), &end);
  if (end == t.text.c_str() || *end != '\0') return fail_at(t, what);
  return true;
}

bool TokenReader::expect_double(double* out) {
  return expect_number(out, "a number", true,
                       [](const char* s, char** end) { return std::strtod(s, end); });
}

bool TokenReader::expect_int(int64_t* out) {
  return expect_number(out, "an integer", true, [](const char* s, char** end) {
    return static_cast<int64_t>(std::strtoll(s, end, 0));
  });
}

bool TokenReader::expect_uint(uint64_t* out) {
  return expect_number(out, "an unsigned integer", false,
                       [](const char* s, char** end) { return std::strtoull(s, end, 0); });
}

bool TokenReader::skip_to_semicolon(int from_line) {
  while (peek().kind != Tok::kEnd) {
    if (is_punct(next(), ';')) return true;
  }
  return fail(from_line, "statement not terminated by ';'");
}

void TokenReader::skip_line(int line) {
  while (peek().kind != Tok::kEnd && peek().line == line) next();
}

}  // namespace detail
}  // namespace dbc
}  // namespace mrm
