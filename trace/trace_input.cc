// SPDX-License-Identifier: Apache-2.0
#include "trace/trace_input.h"

#include <cerrno>
#include <cstdio>

namespace mrm::trace {

bool read_input(const std::string& path, std::string* text, std::string* error) {
  FILE* f = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
  if (!f) {
    *error = path + ": " + std::strerror(errno);
    return false;
  }
  text->clear();
  // Block reads work the same for a file and for stdin (size unknown).
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text->append(buf, n);
  const bool bad = std::ferror(f);
  if (f != stdin) std::fclose(f);
  if (bad) {
    *error = path + ": read error";
    return false;
  }
  return true;
}

}  // namespace mrm::trace
