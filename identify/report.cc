// SPDX-License-Identifier: Apache-2.0
#include "identify/report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mrm::identify {

namespace {

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.5g", v);
  return b;
}

std::string pm(const Estimate& e) { return num(e.value) + " +- " + num(e.ci95); }

}  // namespace

std::string controller_yaml(const std::vector<JointIdentification>& joints,
                            const std::string& source) {
  std::ostringstream o;
  o << "# SPDX-License-Identifier: Apache-2.0\n"
    << "# Identified by mrm-trace identify from " << source << "\n"
    << "# (95 % intervals from the least-squares covariance in the comments).\n"
    << "joints:\n";
  for (size_t i = 0; i < joints.size(); ++i) {
    const JointIdentification& j = joints[i];
    const FrictionFit& f = j.friction;
    o << "  - # joint " << i + 1 << ": torque sensor bias " << pm(j.bias_nm) << " Nm; stiction "
      << "velocity " << pm(f.vs) << " rad/s; ripple " << num(f.ripple_amplitude.value) << " Nm at "
      << num(f.ripple_k.value) << " 1/rad\n";
    for (const PostureInertia& p : j.inertia) {
      o << "    # motor-side inertia " << pm(p.motor_inertia) << " kg*m^2 (rotor "
        << pm(p.rotor_inertia) << ") at angles [";
      for (size_t k = 0; k < p.angles.size(); ++k) o << (k ? ", " : "") << num(p.angles[k]);
      o << "] rad\n";
    }
    o << "    controller:\n"
      << "      bf_hat_nms_per_rad: " << num(f.bf.value) << "    # +- " << num(f.bf.ci95) << "\n"
      << "      fc_hat_nm: " << num(f.fc.value) << "    # +- " << num(f.fc.ci95) << "\n"
      << "      fs_hat_nm: " << num(f.fs.value) << "    # +- " << num(f.fs.ci95) << "\n"
      << "      ftau_hat_s2_per_rad2: " << num(f.ftau.value) << "    # +- " << num(f.ftau.ci95)
      << "\n"
      << "    identified:    # what mrm-lab tune sizes the robust terms from\n"
      << "      ripple_amplitude_nm: " << num(f.ripple_amplitude.value) << "\n"
      << "      ripple_amplitude_ci95_nm: " << num(f.ripple_amplitude.ci95) << "\n"
      << "      fc_ci95_nm: " << num(f.fc.ci95) << "\n"
      << "      fs_ci95_nm: " << num(f.fs.ci95) << "\n"
      << "      stiction_velocity_rad_s: " << num(f.vs.value) << "\n"
      << "      torque_bias_nm: " << num(j.bias_nm.value) << "\n"
      << "      encoder_step_rad: " << num(j.noise.encoder_step_rad) << "\n"
      << "      encoder_noise_rms_rad: " << num(j.noise.noise.encoder_rms_rad) << "\n"
      << "      torque_noise_rms_nm: " << num(j.noise.noise.torque_rms_nm) << "\n";
  }
  return o.str();
}

bool write_file(const std::string& path, const std::string& text, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
    if (!f.flush()) {
      *error = tmp + ": cannot write";
      std::remove(tmp.c_str());
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = path + ": cannot rename " + tmp + " to it";
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

bool write_report(const std::string& dir, const std::vector<JointIdentification>& joints,
                  const std::string& source, std::string* error) {
  namespace fs = std::filesystem;
  std::ostringstream md;
  md << "# Identification of " << source << "\n\n"
     << "From the trace alone (SENSOR and COMMAND frames), by least squares; 95 % intervals "
        "from the least-squares covariance.\n\n"
     << "| joint | bf [Nm s/rad] | fc [Nm] | fs [Nm] | f_tau [s^2/rad^2] | stiction v [rad/s] | "
        "sensor bias [Nm] | Stribeck rms residual [Nm] |\n|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < joints.size(); ++i) {
    const FrictionFit& f = joints[i].friction;
    md << "| " << i + 1 << " | " << pm(f.bf) << " | " << pm(f.fc) << " | " << pm(f.fs) << " | "
       << pm(f.ftau) << " | " << pm(f.vs) << " | " << pm(joints[i].bias_nm) << " | "
       << num(f.residual_rms) << " |\n";
  }
  md << "\nThe motor-side inertia (rotor plus reflected link) in each posture of the multi-sine, "
        "and the rotor's own from the sensed torque:\n\n"
     << "| joint | angles [rad] | motor-side [kg m^2] | rotor [kg m^2] |\n|---|---|---|---|\n";
  const bool plot = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  for (size_t i = 0; i < joints.size(); ++i) {
    for (const PostureInertia& p : joints[i].inertia) {
      md << "| " << i + 1 << " | ";
      for (size_t k = 0; k < p.angles.size(); ++k) md << (k ? ", " : "") << num(p.angles[k]);
      md << " | " << pm(p.motor_inertia) << " | " << pm(p.rotor_inertia) << " |\n";
    }
  }
  for (size_t i = 0; i < joints.size(); ++i) {
    const JointIdentification& j = joints[i];
    const std::string base = (fs::path(dir) / ("joint" + std::to_string(i + 1))).string();
    std::ostringstream data;
    data << "# v [rad/s]  y - ripple - offset [Nm]  model [Nm]  residual [Nm]\n";
    for (size_t b = 0; b < j.blocks.size(); ++b) {
      const SteadyBlock& s = j.blocks[b];
      const FrictionModel& m = j.friction.model;
      const double ripple = m.at(s.v, s.q) - m.stribeck(s.v) - m.offset;
      data << s.v << ' ' << s.y - ripple - m.offset << ' ' << m.stribeck(s.v) << ' '
           << j.friction.residuals[b] << '\n';
    }
    if (!write_file(base + "_stribeck.dat", data.str(), error)) return false;
    const std::string png = "joint" + std::to_string(i + 1) + "_stribeck.png";
    if (plot) {
      const FrictionModel& m = j.friction.model;
      std::ostringstream gp;
      gp << "set terminal pngcairo size 1000,700 font 'DejaVu Sans,10' noenhanced\n"
         << "set output '" << base << "_stribeck.png.tmp'\n"
         << "set multiplot layout 2,1 title 'joint " << i + 1
         << ": friction at constant velocity'\n"
         << "set grid\nset xlabel 'link velocity [rad/s]'\nset ylabel 'motor-side torque [Nm]'\n"
         << "f(x) = " << num(m.bf) << " * x + (" << num(m.fc) << " + " << num(m.fs) << " * exp(-"
         << num(m.ftau) << " * x * x)) * tanh(x / " << num(m.vs) << ")\n"
         << "set samples 4000\n"
         << "plot '" << base
         << "_stribeck.dat' using 1:2 with points pt 7 ps 0.4 title 'measured "
            "(ripple and bias removed)', f(x) with lines lw 2 title 'fitted Stribeck curve'\n"
         << "set ylabel 'residual [Nm]'\n"
         << "plot '" << base << "_stribeck.dat' using 1:4 with points pt 7 ps 0.4 notitle\n"
         << "unset multiplot\n";
      if (!write_file(base + "_stribeck.gp", gp.str(), error)) return false;
      const std::string cmd = "gnuplot '" + base + "_stribeck.gp' && mv '" + base +
                              "_stribeck.png.tmp' '" + base + "_stribeck.png'";
      if (std::system(cmd.c_str()) != 0) {
        *error = base + "_stribeck.png: gnuplot failed";
        return false;
      }
      md << "\n![joint " << i + 1 << ": fitted Stribeck curve and residuals](" << png << ")\n";
    } else {
      md << "\n(joint " << i + 1 << ": gnuplot is not installed; the curve's data are in joint"
         << i + 1 << "_stribeck.dat)\n";
    }
  }
  return write_file((fs::path(dir) / "report.md").string(), md.str(), error);
}

}  // namespace mrm::identify
