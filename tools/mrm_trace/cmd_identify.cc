// SPDX-License-Identifier: Apache-2.0
// mrm-trace identify: each module of a bench identified from an
// identification trace (identify/identify_joint.h). The bench gives only
// what the modules declare (joint count, gear ratio, period); its true
// friction, sensors and links are never read into the fit.
#include <cstdio>
#include <filesystem>

#include "bench_config/bench_loader.h"
#include "identify/identify_joint.h"
#include "identify/report.h"
#include "tools/mrm_trace/commands.h"
#include "trace/trace_input.h"

namespace mrm::trace {

int run_identify(const IdentifyArgs& a) {
  sim::BenchConfig bench;
  std::string error;
  config::LoadOptions lo;
  lo.estimates_optional = true;
  if (!config::load_bench(a.config, &bench, &error, lo)) {
    std::fprintf(stderr, "mrm-trace identify: %s\n", error.c_str());
    return 2;
  }
  std::string text;
  if (!read_input(a.file, &text, &error)) {
    std::fprintf(stderr, "mrm-trace identify: %s\n", error.c_str());
    return 2;
  }
  const int n = bench.plant.n;
  const identify::TraceSeries series = identify::read_series(text, n, bench.period_s);
  if (!series.ok) {
    std::fprintf(stderr, "mrm-trace identify: %s: %s\n", a.file.c_str(), series.error.c_str());
    return 2;
  }
  std::vector<identify::JointIdentification> joints;
  int status = 0;
  for (int i = 0; i < n; ++i) {
    identify::ModuleDeclared m;
    m.gear_ratio = bench.control.begin()->second[static_cast<size_t>(i)].gear_ratio;
    m.period_s = bench.period_s;
    joints.push_back(identify::identify_joint(series, i, m));
    if (!joints.back().ok) {
      std::fprintf(stderr, "mrm-trace identify: %s: %s\n", a.file.c_str(),
                   joints.back().error.c_str());
      status = 1;
    }
  }
  if (status != 0) return status;
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  const std::string yaml = (std::filesystem::path(a.out) / "controller.yaml").string();
  if (!identify::write_file(yaml, identify::controller_yaml(joints, a.file), &error) ||
      !identify::write_report(a.out, joints, a.file, &error)) {
    std::fprintf(stderr, "mrm-trace identify: %s\n", error.c_str());
    return 2;
  }
  for (int i = 0; i < n; ++i) {
    const identify::JointIdentification& j = joints[static_cast<size_t>(i)];
    const identify::FrictionFit& f = j.friction;
    std::printf(
        "joint %d: bf %.4g +- %.2g  fc %.4g +- %.2g  fs %.4g +- %.2g  f_tau %.4g +- %.2g  "
        "v_s %.3g  bias %.4g +- %.2g Nm\n",
        i + 1, f.bf.value, f.bf.ci95, f.fc.value, f.fc.ci95, f.fs.value, f.fs.ci95, f.ftau.value,
        f.ftau.ci95, f.vs.value, j.bias_nm.value, j.bias_nm.ci95);
    std::printf("  sensors: encoder step %.3g rad (noise %.3g rad rms), torque noise %.3g Nm rms\n",
                j.noise.encoder_step_rad, j.noise.noise.encoder_rms_rad,
                j.noise.noise.torque_rms_nm);
    for (const identify::PostureInertia& p : j.inertia) {
      std::printf(
          "  motor-side inertia %.4g +- %.2g kg*m^2 (rotor %.4g +- %.2g) at t %.1f-%.1f s\n",
          p.motor_inertia.value, p.motor_inertia.ci95, p.rotor_inertia.value, p.rotor_inertia.ci95,
          p.t0, p.t1);
    }
  }
  std::printf("wrote %s and %s/report.md\n", yaml.c_str(), a.out.c_str());
  return 0;
}

}  // namespace mrm::trace
