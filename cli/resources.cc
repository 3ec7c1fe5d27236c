// SPDX-License-Identifier: Apache-2.0
#include "cli/resources.h"

#include <cstdio>
#include <fstream>

namespace mrm::cli {

double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (f >> key >> kib >> unit) {
    if (key == "MemAvailable:") return kib * 1024.0;
  }
  return -1.0;
}

std::string memory_problem(double need, double available, const std::string& what) {
  if (available < 0 || need <= available) return "";
  char b[160];
  std::snprintf(b, sizeof b, "needs %.2f GB for %s, %.2f GB of memory is available", need / 1e9,
                what.c_str(), available / 1e9);
  return b;
}

bool run_fits_in_memory(const char* program, double duration_s, double need) {
  const std::string p =
      memory_problem(need, available_memory_bytes(), "the metrics' records of every cycle");
  if (p.empty()) return true;
  std::fprintf(stderr, "%s: --duration %g s: %s\n", program, duration_s, p.c_str());
  return false;
}

}  // namespace mrm::cli
