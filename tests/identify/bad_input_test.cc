// SPDX-License-Identifier: Apache-2.0
// What an identification refuses, each with a message naming what is
// missing: a trace without excitation, a joint that lagged or faulted in the
// trace, limits too tight to excite the friction; and a joint that leaves its
// limits goes to its safe state (torque off) in the run.
#include <gtest/gtest.h>

#include <sstream>

#include "firmware/module/excitation.h"
#include "tests/identify/identify_run.h"

namespace mrm {
namespace {

// The trace's lines that pass keep(line index, line).
template <typename Keep>
std::string filter_lines(const std::string& text, Keep keep) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  for (size_t i = 0; std::getline(in, line); ++i) {
    if (keep(i, line)) out << line << '\n';
  }
  return out.str();
}

double line_time(const std::string& line) { return std::stod(line.substr(1, 17)); }

class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    good_ = new test::IdentifiedMember;
    test::identify_member(MRM_SOURCE_DIR "/config/bench_2joint.yaml", {}, good_);
  }
  static void TearDownTestSuite() { delete good_; }
  // The bench's trace, filtered, fitted again.
  template <typename Keep>
  test::IdentifiedMember refit(Keep keep) {
    test::IdentifiedMember m;
    m.bench = good_->bench;
    m.trace_text = filter_lines(good_->trace_text, keep);
    test::fit_trace(&m);
    return m;
  }
  static test::IdentifiedMember* good_;
};
test::IdentifiedMember* BadInput::good_ = nullptr;

TEST_F(BadInput, TheCleanTraceIsAccepted) {
  ASSERT_TRUE(good_->joints[0].ok) << good_->joints[0].error;
  ASSERT_TRUE(good_->joints[1].ok) << good_->joints[1].error;
}

TEST_F(BadInput, ATraceWithoutExcitationIsRefused) {
  // Before the NMT enter_identification: the amplifiers never on.
  test::IdentifiedMember off =
      refit([](size_t, const std::string& l) { return line_time(l) < 0.005; });
  ASSERT_FALSE(off.joints[0].ok);
  EXPECT_NE(off.joints[0].error.find("joint 1: its amplifier was never enabled"), std::string::npos)
      << off.joints[0].error;
  // The first second: the slowest sweep one way only.
  test::IdentifiedMember early =
      refit([](size_t, const std::string& l) { return line_time(l) < 1.0; });
  ASSERT_FALSE(early.joints[0].ok);
  EXPECT_NE(early.joints[0].error.find("joint 1: no constant-velocity sweeps"), std::string::npos)
      << early.joints[0].error;
  // Sweeps but no multi-sine: the inertia is missing.
  module::Excitation plan;
  plan.plan({}, 0, 2);
  const double end = plan.sweeps_end_s();
  test::IdentifiedMember sweeps =
      refit([end](size_t, const std::string& l) { return line_time(l) < end; });
  ASSERT_FALSE(sweeps.joints[0].ok);
  EXPECT_NE(sweeps.joints[0].error.find("no periodic excitation"), std::string::npos)
      << sweeps.joints[0].error;
}

TEST_F(BadInput, AJointThatLaggedIsRefused) {
  // Every 50th SENSOR frame of joint 1 lost: 2 % of its cycles.
  size_t seen = 0;
  test::IdentifiedMember m = refit([&](size_t, const std::string& l) {
    return l.find(" 181#") == std::string::npos || ++seen % 50 != 0;
  });
  ASSERT_FALSE(m.joints[0].ok);
  EXPECT_NE(m.joints[0].error.find("joint 1: lagged"), std::string::npos) << m.joints[0].error;
  EXPECT_TRUE(m.joints[1].ok) << m.joints[1].error;
}

TEST_F(BadInput, LimitsTooTightToExciteTheFrictionAreRefused) {
  module::IdentificationParams slow;
  slow.velocity_max_rad_s = 0.3;
  EXPECT_NE(lab::check_identification_limits(good_->bench, slow).find("--velocity-max"),
            std::string::npos);
  module::IdentificationParams short_span;
  short_span.span_rad = 0.05;
  const std::string why = lab::check_identification_limits(good_->bench, short_span);
  EXPECT_NE(why.find("--span"), std::string::npos) << why;
  EXPECT_NE(why.find("too short for a constant-velocity sweep"), std::string::npos) << why;
  EXPECT_EQ(lab::check_identification_limits(good_->bench, {}), "");
}

TEST_F(BadInput, AJointLeavingItsLimitsGoesToItsSafeStateAndItsTraceIsRefused) {
  // A 5 kg load at the tip and too little torque to hold it: joint 1 falls
  // out of its span.
  module::IdentificationParams weak;
  weak.torque_max_nm = 0.05;
  test::IdentifiedMember m;
  test::identify_member(MRM_SOURCE_DIR "/config/bench_2joint.yaml", weak, &m, 5.0);
  ASSERT_FALSE(HasFatalFailure());
  const lab::JointOutcome& j1 = m.run.joints[0];
  EXPECT_TRUE(j1.entered);
  EXPECT_TRUE(j1.fault == FaultCode::kPositionLimit || j1.fault == FaultCode::kVelocityLimit)
      << to_string(j1.fault);
  // The safe state (the bench's fallback: zero torque) from the cycle after.
  const identify::JointSeries& s = m.series.joints[0];
  const size_t after = static_cast<size_t>(j1.fault_t / m.bench.period_s) + 2;
  ASSERT_LT(after, s.enabled.size());
  EXPECT_GT(j1.fault_t, 0.01) << "the fault came after the entry";
  for (size_t k = after; k < s.enabled.size(); ++k) ASSERT_FALSE(s.enabled[k]) << "cycle " << k;
  ASSERT_FALSE(m.joints[0].ok);
  EXPECT_NE(
      m.joints[0].error.find("joint 1: faulted in the trace (" + std::string(to_string(j1.fault))),
      std::string::npos)
      << m.joints[0].error;
}

}  // namespace
}  // namespace mrm
