// SPDX-License-Identifier: Apache-2.0
// The directory for temporary files of the binaries without GoogleTest
// (benchmarks, fuzz targets): $TMPDIR, else /tmp, as mktemp(1) picks it.
// GoogleTest binaries use temp_path.h (::testing::TempDir() reads TMPDIR).
#ifndef MRM_TESTS_SUPPORT_TEMP_DIR_H_
#define MRM_TESTS_SUPPORT_TEMP_DIR_H_

#include <cstdlib>
#include <string>

namespace mrm::test {

inline std::string TempDir() {
  const char* dir = std::getenv("TMPDIR");
  return dir != nullptr && dir[0] != '\0' ? std::string(dir) : std::string("/tmp");
}

}  // namespace mrm::test

#endif  // MRM_TESTS_SUPPORT_TEMP_DIR_H_
