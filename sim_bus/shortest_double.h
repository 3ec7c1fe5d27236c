// SPDX-License-Identifier: Apache-2.0
// A double's shortest round-trip text, byte for byte what std::to_chars(first,
// last, v) writes (the plain overload: the shortest of fixed and scientific,
// fixed on a tie), at about half its cost: the digits come from fmt's
// Dragonbox (libfmt), the layout is written here. Values whose fixed form
// could be an exact integer beyond 2^53, zeros and non-finite values go to
// std::to_chars itself. tests/sim_bus/shortest_double_test.cc compares the two.
#pragma once

#include <cstdint>
#include <cstring>

namespace mrm::sim {

inline constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The 8 digits of v < 10^8 at out (leading zeros written), two at a time:
// y is v / 10^6 in 32.32 fixed point, rounded up (the + 1), and each step
// multiplies its fraction by 100 to bring up the next pair; no division.
// tests/sim_bus/shortest_double_test.cc checks every v < 10^8.
inline void write_8_digits(char* out, uint32_t v) noexcept {
  uint64_t y = ((uint64_t{v} * 281474977ULL) >> 16) + 1;
  std::memcpy(out, kDigitPairs + 2 * (y >> 32), 2);
  y = (y & 0xFFFFFFFFULL) * 100;
  std::memcpy(out + 2, kDigitPairs + 2 * (y >> 32), 2);
  y = (y & 0xFFFFFFFFULL) * 100;
  std::memcpy(out + 4, kDigitPairs + 2 * (y >> 32), 2);
  y = (y & 0xFFFFFFFFULL) * 100;
  std::memcpy(out + 6, kDigitPairs + 2 * (y >> 32), 2);
}

// Writes v at out (at least 32 bytes); returns the end.
char* write_shortest(char* out, double v) noexcept;

}  // namespace mrm::sim
