// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/shortest_double.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace mrm::sim {

namespace {

int digit_count(uint64_t v) {
  int n = 1;
  while (v >= 10) {
    v /= 10;
    ++n;
  }
  return n;
}

// The n decimal digits of v at out.
void put_digits(char* out, uint64_t v, int n) {
  for (int i = n - 1; i >= 0; --i) {
    out[i] = static_cast<char>('0' + v % 10);
    v /= 10;
  }
}

}  // namespace

char* write_shortest(char* out, double v) noexcept {
  const double a = std::fabs(v);
  // Zero, inf, nan, subnormals and |v| >= 2^53 (where a fixed form's digits
  // beyond the shortest could be the exact integer's): the library's own.
  if (!(a >= 2.2250738585072014e-308 && a < 9007199254740992.0)) {
    return std::to_chars(out, out + 32, v).ptr;
  }
  const auto dec = fmt::detail::dragonbox::to_decimal(a);  // trailing zeros removed
  const uint64_t sig = dec.significand;
  const int e = dec.exponent;  // a = sig 10^e
  const int n = digit_count(sig);
  if (std::signbit(v)) *out++ = '-';
  const int e10 = e + n - 1;  // scientific exponent
  const int abs_e10 = e10 < 0 ? -e10 : e10;
  const int sci_len = n + (n > 1 ? 1 : 0) + 2 + (abs_e10 >= 100 ? 3 : 2);
  const int fixed_len = e >= 0 ? n + e : (n > -e ? n + 1 : 2 - e);
  if (fixed_len <= sci_len) {
    if (e >= 0) {
      put_digits(out, sig, n);
      std::memset(out + n, '0', static_cast<size_t>(e));
      return out + n + e;
    }
    if (n > -e) {  // the point inside the digits
      const int whole = n + e;
      char digits[20];
      put_digits(digits, sig, n);
      std::memcpy(out, digits, static_cast<size_t>(whole));
      out[whole] = '.';
      std::memcpy(out + whole + 1, digits + whole, static_cast<size_t>(n - whole));
      return out + n + 1;
    }
    out[0] = '0';
    out[1] = '.';
    const int zeros = -e - n;
    std::memset(out + 2, '0', static_cast<size_t>(zeros));
    put_digits(out + 2 + zeros, sig, n);
    return out + 2 - e;
  }
  char digits[20];
  put_digits(digits, sig, n);
  *out++ = digits[0];
  if (n > 1) {
    *out++ = '.';
    std::memcpy(out, digits + 1, static_cast<size_t>(n - 1));
    out += n - 1;
  }
  *out++ = 'e';
  *out++ = e10 < 0 ? '-' : '+';
  if (abs_e10 >= 100) *out++ = static_cast<char>('0' + abs_e10 / 100);
  *out++ = static_cast<char>('0' + abs_e10 / 10 % 10);
  *out++ = static_cast<char>('0' + abs_e10 % 10);
  return out;
}

}  // namespace mrm::sim
