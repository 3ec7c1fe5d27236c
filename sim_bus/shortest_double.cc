// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/shortest_double.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace mrm::sim {

namespace {

constexpr uint64_t kPow10[20] = {1ULL,
                                 10ULL,
                                 100ULL,
                                 1000ULL,
                                 10000ULL,
                                 100000ULL,
                                 1000000ULL,
                                 10000000ULL,
                                 100000000ULL,
                                 1000000000ULL,
                                 10000000000ULL,
                                 100000000000ULL,
                                 1000000000000ULL,
                                 10000000000000ULL,
                                 100000000000000ULL,
                                 1000000000000000ULL,
                                 10000000000000000ULL,
                                 100000000000000000ULL,
                                 1000000000000000000ULL,
                                 10000000000000000000ULL};

// Decimal digits of v >= 1: floor(log10 2^bits) from the bit length, then one compare.
int digit_count(uint64_t v) {
  const int t = (64 - __builtin_clzll(v)) * 1233 >> 12;
  return t + (v >= kPow10[t] ? 1 : 0);
}

// Exactly n digits of v (v < 10^n, leading zeros written): 8 at a time from
// the end, then the rest one by one.
void put_digits(char* out, uint64_t v, int n) {
  char* p = out + n;
  for (; n >= 8; n -= 8) {
    const uint64_t q = v / 100000000;
    p -= 8;
    write_8_digits(p, static_cast<uint32_t>(v - 100000000 * q));
    v = q;
  }
  for (; n > 0; --n) {
    *--p = static_cast<char>('0' + v % 10);
    v /= 10;
  }
}

}  // namespace

char* write_shortest(char* out, double v) noexcept {
  const double a = std::fabs(v);
  // Zero, inf, nan, subnormals and |v| >= 2^53 (where a fixed form's digits
  // beyond the shortest could be the exact integer's): the library's own.
  if (v == 0.0 && !std::signbit(v)) {  // the most frequent value of a series' contact column
    *out = '0';
    return out + 1;
  }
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
      put_digits(out, sig / kPow10[-e], whole);
      out[whole] = '.';
      put_digits(out + whole + 1, sig % kPow10[-e], -e);
      return out + n + 1;
    }
    out[0] = '0';
    out[1] = '.';
    const int zeros = -e - n;
    std::memset(out + 2, '0', static_cast<size_t>(zeros));
    put_digits(out + 2 + zeros, sig, n);
    return out + 2 - e;
  }
  put_digits(out, sig / kPow10[n - 1], 1);
  ++out;
  if (n > 1) {
    *out++ = '.';
    put_digits(out, sig % kPow10[n - 1], n - 1);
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
