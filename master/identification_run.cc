// SPDX-License-Identifier: Apache-2.0
#include "master/identification_run.h"

#include <cstdio>

#include "firmware/module/excitation.h"

namespace mrm::master {

double identification_duration(int joints, const module::IdentificationParams& limits) {
  module::Excitation e;
  e.plan(limits, 0, joints);
  return e.duration_s();
}

std::string check_identification_limits(const std::vector<control::JointControlParams>& joints,
                                        const module::IdentificationParams& l) {
  // The sweeps must pass the Stribeck dip (f_tau ~ 1..100 s^2/rad^2: 1/sqrt(f_tau)
  // up to 1 rad/s; 0.8 x 1.0 rad/s reaches 0.8 of it) and hold a constant
  // velocity long enough to average the sensor noise: a sweep at 0.8 vmax must
  // fit its ramps in 0.8 span.
  if (l.velocity_max_rad_s < 1.0)
    return "--velocity-max " + std::to_string(l.velocity_max_rad_s) +
           " rad/s: too slow to pass the Stribeck region (at least 1 rad/s)";
  const double v = 0.8 * l.velocity_max_rad_s;
  if (0.8 * l.span_rad < 1.5 * v * v / l.sweep_accel_rad_s2)
    return "--span " + std::to_string(l.span_rad) +
           " rad: too short for a constant-velocity sweep at " + std::to_string(v) +
           " rad/s (needs at least " + std::to_string(1.5 * v * v / l.sweep_accel_rad_s2 / 0.8) +
           " rad)";
  for (size_t i = 0; i < joints.size(); ++i) {
    if (l.torque_max_nm > joints[i].tau_max_nm)
      return "--torque-max " + std::to_string(l.torque_max_nm) + " Nm: above joint " +
             std::to_string(i + 1) + "'s motor limit (" + std::to_string(joints[i].tau_max_nm) +
             " Nm)";
  }
  return "";
}

int print_identification_outcome(const IdentifyRunResult& r,
                                 const module::IdentificationParams& limits,
                                 const std::string& trace_path, const char* prog) {
  int status = 0;
  for (size_t i = 0; i < r.joints.size(); ++i) {
    const JointOutcome& j = r.joints[i];
    if (!j.entered) {
      std::fprintf(stderr, "%s: joint %zu refused the identification mode\n", prog, i + 1);
      status = 1;
    } else if (j.fault != FaultCode::kNone) {
      std::fprintf(stderr,
                   "%s: joint %zu left its limits at t = %.3f s (%s; span %g rad, velocity %g "
                   "rad/s): it went to its safe state\n",
                   prog, i + 1, j.fault_t, to_string(j.fault), limits.span_rad,
                   limits.velocity_max_rad_s);
      status = 1;
    }
    std::printf("joint %zu: q - q0 in [%+.3f, %+.3f] rad, |tau| <= %.4f Nm%s\n", i + 1, j.q_min,
                j.q_max, j.tau_max, j.fault != FaultCode::kNone ? ", FAULT" : "");
  }
  std::printf("trace: %s (%.1f s)\n", trace_path.c_str(), r.duration_s);
  return status;
}

}  // namespace mrm::master
