// SPDX-License-Identifier: Apache-2.0
// What a run will need, said before it starts: a run whose records do not
// fit in the memory there is is refused with both figures, instead of
// failing (std::bad_alloc) after the joints are up.
#pragma once

#include <string>

namespace mrm::cli {

// The memory available to a new process (Linux /proc/meminfo MemAvailable),
// in bytes; negative when unknown.
double available_memory_bytes();

// "" when `need` bytes fit in `available` (a negative `available`: unknown,
// not refused), else "needs N GB for WHAT, M GB of memory is available".
std::string memory_problem(double need, double available, const std::string& what);

// A run of `duration_s` whose metrics keep `need` bytes: false, after
// "PROGRAM: --duration D s: needs ..." on stderr, when they do not fit.
bool run_fits_in_memory(const char* program, double duration_s, double need);

}  // namespace mrm::cli
