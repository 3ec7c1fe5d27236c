// SPDX-License-Identifier: Apache-2.0
// A member identified end to end in-process for the tests: the bench loaded
// in full (the test may look at the plant's true values; the fit never
// does: it gets the trace and ModuleDeclared only), the identification run
// recorded to a temporary trace, the trace read back and fitted.
#ifndef MRM_TESTS_IDENTIFY_IDENTIFY_RUN_H_
#define MRM_TESTS_IDENTIFY_IDENTIFY_RUN_H_

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bench_config/bench_loader.h"
#include "identify/identify_joint.h"
#include "lab/identify_run.h"
#include "tests/support/temp_path.h"
#include "trace/trace_input.h"

namespace mrm::test {

struct IdentifiedMember {
  sim::BenchConfig bench;
  lab::IdentifyRunResult run;
  std::string trace_text;
  identify::TraceSeries series;
  std::vector<identify::JointIdentification> joints;
};

inline identify::ModuleDeclared declared(const sim::BenchConfig& b, int i) {
  identify::ModuleDeclared m;
  m.gear_ratio = b.control.begin()->second[static_cast<size_t>(i)].gear_ratio;
  m.period_s = b.period_s;
  return m;
}

// Fits every joint of a recorded trace text into m->joints.
inline void fit_trace(IdentifiedMember* m) {
  m->series = identify::read_series(m->trace_text, m->bench.plant.n, m->bench.period_s);
  m->joints.clear();
  for (int i = 0; i < m->bench.plant.n; ++i)
    m->joints.push_back(identify::identify_joint(m->series, i, declared(m->bench, i)));
}

// `payload` (kg, 0: none) is added to the last link's mass: a load the
// module was not told of.
inline void identify_member(const std::string& config, const module::IdentificationParams& limits,
                            IdentifiedMember* m, double payload = 0.0) {
  std::string error;
  ASSERT_TRUE(config::load_bench(config, &m->bench, &error)) << error;
  m->bench.plant.joints[m->bench.plant.n - 1].link_mass_kg += payload;
  lab::IdentifyRunSpec spec;
  spec.bench = &m->bench;
  spec.limits = limits;
  // TempPath's name without the '/' of a parameterised test's name.
  std::string path = TempPath("identification", ".log");
  const size_t dir = path.rfind('/', path.rfind("identification_"));
  for (size_t i = dir + 1; i < path.size(); ++i) path[i] = path[i] == '/' ? '_' : path[i];
  spec.trace_path = path;
  m->run = lab::run_identification(spec);
  ASSERT_TRUE(m->run.ok) << m->run.error;
  ASSERT_TRUE(trace::read_input(spec.trace_path, &m->trace_text, &error)) << error;
  std::remove(spec.trace_path.c_str());
  fit_trace(m);
}

}  // namespace mrm::test

#endif  // MRM_TESTS_IDENTIFY_IDENTIFY_RUN_H_
