// SPDX-License-Identifier: Apache-2.0
// The DBC reader's tokens (for dbc/*.cc only): lex() splits the text, and
// TokenReader walks the tokens with the checks every statement needs, each
// failure an "expected ..." ParseError at the token's line.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dbc/dbc.h"

namespace mrm {
namespace dbc {
namespace detail {

enum class Tok : uint8_t { kIdent, kNumber, kString, kPunct, kEnd };

struct Token {
  Tok kind = Tok::kEnd;
  std::string text;  // string tokens: unescaped contents
  int line = 0;
  int col = 0;  // 0-based column of the first character
};

inline bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Splits the text into tokens, the last one kEnd. A sign belongs to a number
// only when a digit or '.' follows it, so "@1-" lexes as '@' 1 '-' and
// "[-5|5]" keeps -5 whole.
bool lex(std::string_view s, std::vector<Token>* out, ParseError* err);

class TokenReader {
 public:
  TokenReader(std::vector<Token> toks, ParseError* err) : t_(std::move(toks)), err_(err) {}

  const Token& peek(size_t k = 0) const { return t_[std::min(pos_ + k, t_.size() - 1)]; }
  const Token& next() {
    const Token& t = t_[pos_];
    if (pos_ + 1 < t_.size()) ++pos_;
    return t;
  }
  // The line of the token next() returned last.
  int last_line() const { return t_[pos_ - 1].line; }

  // Each sets the error and returns false.
  bool fail(int line, const std::string& msg);
  bool fail_at(const Token& t, const std::string& what);

  bool expect_punct(char c);
  bool expect_ident(std::string* out);
  bool expect_string(std::string* out);
  bool expect_double(double* out);
  bool expect_int(int64_t* out);
  bool expect_uint(uint64_t* out);
  bool is_punct(const Token& t, char c) const { return t.kind == Tok::kPunct && t.text[0] == c; }

  bool skip_to_semicolon(int from_line);
  void skip_line(int line);

 private:
  // The next token as a number: the whole token read by convert (a strto*).
  template <typename T, typename Convert>
  bool expect_number(T* out, const char* what, bool allow_minus, Convert convert);

  std::vector<Token> t_;
  size_t pos_ = 0;
  ParseError* err_;
};

}  // namespace detail
}  // namespace dbc
}  // namespace mrm
