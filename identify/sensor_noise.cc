// SPDX-License-Identifier: Apache-2.0
#include "identify/sensor_noise.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace mrm::identify {

namespace {

constexpr int kWindow = 64;  // samples per torque-noise fit

double median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  const size_t mid = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + static_cast<long>(mid), x.end());
  return x[mid];
}

}  // namespace

MeasuredNoise measure_noise(const std::vector<double>& q, const std::vector<double>& y,
                            const std::vector<double>& tau_prev, const std::vector<char>& steady,
                            double gear_ratio) {
  MeasuredNoise out;
  const size_t n = q.size();
  double step = 0.0;
  std::vector<double> third;
  for (size_t k = 1; k < n; ++k) {
    const double d = std::fabs(q[k] - q[k - 1]);
    if (d > 1e-12 && (step == 0.0 || d < step)) step = d;
    if (k >= 3 && steady[k] && steady[k - 3])
      third.push_back(q[k] - 3.0 * q[k - 1] + 3.0 * q[k - 2] - q[k - 3]);
  }
  out.encoder_step_rad = step;
  for (double& t : third) t = std::fabs(t);
  const double robust = 1.4826 * median(third) / std::sqrt(20.0);
  out.noise.encoder_rms_rad = std::max(step / std::sqrt(12.0), robust);
  // The torque sensor: y = a tau_prev + b + c t on each steady window.
  double ss = 0.0;
  long dof = 0;
  for (size_t k0 = 0; k0 + kWindow <= n;) {
    bool all = true;
    for (size_t k = k0; k < k0 + kWindow && all; ++k) all = steady[k] != 0;
    if (!all) {
      ++k0;
      continue;
    }
    Eigen::MatrixXd x(kWindow, 3);
    Eigen::VectorXd b(kWindow);
    for (int i = 0; i < kWindow; ++i) {
      x(i, 0) = tau_prev[k0 + static_cast<size_t>(i)];
      x(i, 1) = 1.0;
      x(i, 2) = i;
      b(i) = y[k0 + static_cast<size_t>(i)];
    }
    const Eigen::VectorXd th = x.colPivHouseholderQr().solve(b);
    ss += (b - x * th).squaredNorm();
    dof += kWindow - 3;
    k0 += kWindow;
  }
  if (dof > 0) out.noise.torque_rms_nm = gear_ratio * std::sqrt(ss / static_cast<double>(dof));
  return out;
}

}  // namespace mrm::identify
