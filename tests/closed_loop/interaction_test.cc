// SPDX-License-Identifier: Apache-2.0
// The contact monitor on the simulated bench (config/bench_2joint.yaml, mode
// A, in-process through the wire codec): Table 2's taps, handshakes and
// beating found and classified, none in the quiet motion around them, and
// the yielding policy's effect on the sensed torque and on tracking. Prints
// its figures (ctest -R closed_loop.Interaction -V): docs/interaction.md
// quotes them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_config/bench_loader.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm {
namespace {

using interaction::ContactClass;

struct Episode {
  double onset_s, end_s;
  ContactClass klass;
  double peak_nm;
};

struct BenchRun {
  std::vector<Episode> episodes[2];
  std::vector<sim::CycleRecord> records;
};

BenchRun run(const std::string& situation, double seconds, bool yield) {
  sim::BenchConfig b;
  std::string error;
  EXPECT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &b, &error)) << error;
  for (auto& j : b.joints) j.interaction.yield_enable = yield ? 1.0 : 0.0;
  sim::RunSpec spec;
  spec.bench = &b;
  spec.situation = &b.situations.at(situation);
  spec.seed = spec.situation->seed;
  spec.duration_s = seconds;
  BenchRun out;
  bool was[2] = {false, false};
  spec.on_record = [&](const sim::CycleRecord& r) {
    out.records.push_back(r);
    for (int i = 0; i < 2; ++i) {
      const interaction::ContactReport& c = r.joint[i].contact;
      if (was[i] && !c.active) {
        out.episodes[i].push_back({c.onset_cycle * 1e-3, r.t, c.klass, c.peak_nm});
      }
      was[i] = c.active;
    }
  };
  const sim::RunResult res = sim::run_lockstep(spec);
  EXPECT_TRUE(res.ok) << res.error;
  EXPECT_LT(res.first_fault_s, 0.0) << "a joint faulted";
  return out;
}

void print(const char* what, const BenchRun& r) {
  for (int i = 0; i < 2; ++i) {
    std::printf("%s joint %d:", what, i + 1);
    for (const Episode& e : r.episodes[i]) {
      std::printf(" %.3f-%.2f s %s peak %.2f Nm;", e.onset_s, e.end_s, to_string(e.klass),
                  e.peak_nm);
    }
    std::printf("\n");
  }
}

// The episodes of joint i are exactly these (onset within 20 ms of the
// event's start, or within `late_s` for one that starts small), of these classes.
void expect_episodes(const BenchRun& r, const std::vector<std::pair<double, ContactClass>>& events,
                     double late_s) {
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(r.episodes[i].size(), events.size()) << "joint " << i + 1;
    for (size_t k = 0; k < events.size(); ++k) {
      const Episode& e = r.episodes[i][k];
      EXPECT_GE(e.onset_s, events[k].first) << "joint " << i + 1 << " episode " << k;
      EXPECT_LE(e.onset_s - events[k].first,
                events[k].second == ContactClass::kHandshake ? late_s : 0.02)
          << "joint " << i + 1 << " episode " << k;
      EXPECT_EQ(e.klass, events[k].second) << "joint " << i + 1 << " episode " << k;
    }
  }
}

TEST(Interaction, SadnessTapsAreTapsAndTheQuietMotionIsQuiet) {
  const BenchRun r = run("sadness", 120.0, false);
  print("sadness", r);
  expect_episodes(r, {{30.0, ContactClass::kTap}, {90.0, ContactClass::kTap}}, 0.0);
}

TEST(Interaction, DelightingHandshakesAreHandshakes) {
  // The handshakes ramp up over 1 s: onset once they exceed the threshold.
  const BenchRun r = run("delighting", 120.0, false);
  print("delighting", r);
  expect_episodes(r, {{20.0, ContactClass::kHandshake}, {70.0, ContactClass::kHandshake}}, 1.0);
}

TEST(Interaction, FusionBeatingIsABeating) {
  const BenchRun r = run("fusion", 59.0, false);
  print("fusion", r);
  for (int i = 0; i < 2; ++i) {
    const interaction::ContactReport& c = r.records.back().joint[i].contact;
    EXPECT_TRUE(c.active) << "the beating lasts to 59.6 s";
    EXPECT_EQ(c.klass, ContactClass::kBeating) << "joint " << i + 1;
    EXPECT_NEAR(c.onset_cycle * 1e-3, 20.0, 0.02) << "joint " << i + 1;
    EXPECT_TRUE(r.episodes[i].empty()) << "nothing before the beating, joint " << i + 1;
  }
}

// Yielding on Table 2's taps: the applied torque has no step (the blend's
// ramps: no cycle-to-cycle change beyond the law's own largest one), the
// joint is compliant for a while after each tap, and the tracking is back
// (within twice its quiet maximum) in a bounded time. Prints the figures.
TEST(Interaction, YieldingOnTapsReturnsToTheTrajectory) {
  const BenchRun off = run("sadness", 34.0, false), on = run("sadness", 34.0, true);
  for (int i = 0; i < 2; ++i) {
    double step_off = 0.0, step_on = 0.0, quiet = 0.0, peak_off = 0.0, peak_on = 0.0;
    double emax_on = 0.0, back_s = -1.0, yield_s = 0.0;
    const double pre = off.records[29990].joint[i].tau_sensor_nm;
    for (size_t k = 1; k < on.records.size(); ++k) {
      const sim::JointCycle &a = off.records[k].joint[i], &b = on.records[k].joint[i];
      const double t = on.records[k].t;
      step_off = std::fmax(step_off, std::fabs(a.tau_nm - off.records[k - 1].joint[i].tau_nm));
      if (t >= 29.99)  // the taps and the yield: against the law's largest step anywhere
        step_on = std::fmax(step_on, std::fabs(b.tau_nm - on.records[k - 1].joint[i].tau_nm));
      if (t > 20.0 && t < 29.99) quiet = std::fmax(quiet, std::fabs(a.q - a.q_des));
      if (t >= 30.0 && t <= 30.05) {
        peak_off = std::fmax(peak_off, std::fabs(a.tau_sensor_nm - pre));
        peak_on = std::fmax(peak_on, std::fabs(b.tau_sensor_nm - pre));
      }
      if (t >= 30.0) {
        emax_on = std::fmax(emax_on, std::fabs(b.q - b.q_des));
        if (b.yield_weight > 0.0) yield_s = t - 30.0;
      }
    }
    for (size_t k = 30000; k < on.records.size(); ++k) {  // the first time it stays back
      bool stays = true;
      for (size_t m = k; m < on.records.size() && stays; ++m) {
        const sim::JointCycle& b = on.records[m].joint[i];
        stays = std::fabs(b.q - b.q_des) <= 2.0 * quiet;
      }
      if (stays) {
        back_s = on.records[k].t - 30.0;
        break;
      }
    }
    std::printf(
        "yield joint %d: peak |tau_s - before| in the tap %.3f Nm off, %.3f Nm on; compliant "
        "until %.2f s after the tap; max |e| %.5f rad (quiet %.5f); back within 2x quiet %.2f s "
        "after the tap; largest torque step %.4f Nm off, %.4f Nm on\n",
        i + 1, peak_off, peak_on, yield_s, emax_on, quiet, back_s, step_off, step_on);
    EXPECT_GT(yield_s, 0.3) << "it yielded";
    EXPECT_LE(step_on, step_off) << "no step in torque beyond the law's own";
    EXPECT_GE(back_s, 0.0) << "back on the trajectory before the run's end";
    EXPECT_LT(back_s, 4.0);
  }
}

}  // namespace
}  // namespace mrm
