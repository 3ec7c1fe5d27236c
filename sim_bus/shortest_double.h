// SPDX-License-Identifier: Apache-2.0
// A double's shortest round-trip text, byte for byte what std::to_chars(first,
// last, v) writes (the plain overload: the shortest of fixed and scientific,
// fixed on a tie), at about half its cost: the digits come from fmt's
// Dragonbox (libfmt), the layout is written here. Values whose fixed form
// could be an exact integer beyond 2^53, zeros and non-finite values go to
// std::to_chars itself. tests/sim_bus/shortest_double_test.cc compares the two.
#pragma once

namespace mrm::sim {

// Writes v at out (at least 32 bytes); returns the end.
char* write_shortest(char* out, double v) noexcept;

}  // namespace mrm::sim
