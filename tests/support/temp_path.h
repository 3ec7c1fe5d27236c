// SPDX-License-Identifier: Apache-2.0
// A temporary file path that belongs to the running test alone.
//
// ctest runs tests in parallel (-j2), and each gtest case is its own ctest
// test, so two cases of one binary run at once; a fixed name under TempDir()
// is then written by both (the .tmp -> final rename of one case found the
// other's file gone). The path names the test suite, the test and the process.
#ifndef MRM_TESTS_SUPPORT_TEMP_PATH_H_
#define MRM_TESTS_SUPPORT_TEMP_PATH_H_

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

namespace mrm::test {

// TempDir()/<stem>_<suite>.<test>_<pid><ext>; `stem` tells cases of one test
// apart when a test writes more than one file.
inline std::string TempPath(const std::string& stem, const std::string& ext) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string dir = ::testing::TempDir();
  if (!dir.empty() && dir.back() != '/') dir += '/';
  const std::string test =
      info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("no_test");
  return dir + stem + "_" + test + "_" + std::to_string(::getpid()) + ext;
}

}  // namespace mrm::test

#endif  // MRM_TESTS_SUPPORT_TEMP_PATH_H_
