// SPDX-License-Identifier: Apache-2.0
// The argument layer's checks, value by value (cli/): what each refuses and
// says; the programs' tables (tests/tools/*/bad_input.txt) run them whole.
#include <gtest/gtest.h>

#include "cli/args.h"
#include "cli/paths.h"
#include "cli/resources.h"

namespace mrm::cli {
namespace {

TEST(Numbers, RefusedWithTheReason) {
  const Range seconds{0, 3600, "s", true, "every cycle is kept"};
  EXPECT_EQ(number_problem("12.5", seconds, false), "");
  EXPECT_EQ(number_problem("3600", seconds, false), "");
  EXPECT_EQ(number_problem("nan", seconds, false), "is not a number (NaN)");
  EXPECT_EQ(number_problem("-inf", seconds, false), "is not a finite number in (0, 3600] s");
  EXPECT_EQ(number_problem("1e999", seconds, false), "is not a finite number in (0, 3600] s");
  EXPECT_EQ(number_problem("3600.5", seconds, false),
            "is above the maximum 3600 s (every cycle is kept)");
  EXPECT_EQ(number_problem("0", seconds, false), "must be above 0 s");
  EXPECT_EQ(number_problem("10s", seconds, false), "is not a number");
  EXPECT_EQ(number_problem("", seconds, false), "is not a number");
}

TEST(Numbers, WholeNumbersOnlyWhereTheFlagCountsThings) {
  const Range node{1, 63, ""};
  EXPECT_EQ(number_problem("7", node, true), "");
  EXPECT_EQ(number_problem("1.5", node, true), "is not a whole number");
  EXPECT_EQ(number_problem("1e3", node, true), "is not a whole number");
  EXPECT_EQ(number_problem("-1", node, true), "is below the minimum 1");
  EXPECT_EQ(number_problem("99999999999999999999999", node, true), "is far outside [1, 63]");
  // The bound prints as the number it is, not as 300 digits.
  EXPECT_EQ(describe({0, 1 << 20, "KiB"}), "[0, 1048576] KiB");
}

TEST(Choices, ListTheNames) {
  EXPECT_EQ(choice_problem("stale", {"crc", "stale"}), "");
  EXPECT_EQ(choice_problem("Stale", {"crc", "stale"}), "is not one of crc, stale");
}

TEST(Paths, OutputsAndInputs) {
  EXPECT_EQ(output_file_problem("/nonexistent/x.json"),
            "cannot be written: the folder /nonexistent does not exist");
  EXPECT_EQ(output_file_problem("/"), "is a folder, not a file");
  EXPECT_EQ(output_file_problem(""), "is empty: a file name is needed");
  EXPECT_EQ(output_folder_problem("/dev/null"), "is a file, not a folder");
  EXPECT_EQ(output_folder_problem("/dev/null/sub"), "cannot be made: /dev/null is not a folder");
  EXPECT_EQ(input_file_problem("/nonexistent"), "does not exist");
  EXPECT_EQ(input_file_problem("/"), "is a folder, not a file");
}

TEST(Memory, ARunThatDoesNotFitIsSaidWithBothFigures) {
  EXPECT_EQ(memory_problem(1e9, 2e9, "x"), "");
  EXPECT_EQ(memory_problem(1e9, -1, "x"), "");  // unknown: not refused
  EXPECT_EQ(memory_problem(3e9, 2e9, "the records"),
            "needs 3.00 GB for the records, 2.00 GB of memory is available");
  EXPECT_GT(available_memory_bytes(), 0);  // Linux: /proc/meminfo
}

}  // namespace
}  // namespace mrm::cli
