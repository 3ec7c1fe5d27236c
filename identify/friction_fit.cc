// SPDX-License-Identifier: Apache-2.0
#include "identify/friction_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <functional>

namespace mrm::identify {

double FrictionModel::stribeck(double v) const {
  return bf * v + (fc + fs * std::exp(-ftau * v * v)) * std::tanh(v / vs);
}

double FrictionModel::at(double v, double q) const {
  return stribeck(v) + ripple_sin * std::sin(ripple_k * q) + ripple_cos * std::cos(ripple_k * q) +
         offset;
}

namespace {

constexpr int kLinear = 6;  // bf, fc, fs, A, B, c

struct Nonlinear {
  double ftau, vs, k;
};

Eigen::MatrixXd regressors(const std::vector<SteadyBlock>& b, const Nonlinear& p) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(b.size()), kLinear);
  for (size_t i = 0; i < b.size(); ++i) {
    const double t = std::tanh(b[i].v / p.vs);
    const auto r = static_cast<Eigen::Index>(i);
    X(r, 0) = b[i].v;
    X(r, 1) = t;
    X(r, 2) = std::exp(-p.ftau * b[i].v * b[i].v) * t;
    X(r, 3) = std::sin(p.k * b[i].q);
    X(r, 4) = std::cos(p.k * b[i].q);
    X(r, 5) = 1.0;
  }
  return X;
}

Eigen::VectorXd targets(const std::vector<SteadyBlock>& b) {
  Eigen::VectorXd y(static_cast<Eigen::Index>(b.size()));
  for (size_t i = 0; i < b.size(); ++i) y(static_cast<Eigen::Index>(i)) = b[i].y;
  return y;
}

// Linear least squares at fixed nonlinear parameters: coefficients, SSE.
double solve(const std::vector<SteadyBlock>& b, const Eigen::VectorXd& y, const Nonlinear& p,
             Eigen::VectorXd* theta) {
  const Eigen::MatrixXd X = regressors(b, p);
  *theta = X.colPivHouseholderQr().solve(y);
  return (X * *theta - y).squaredNorm();
}

// Golden-section search of f over [lo, hi] (in the search variable).
double golden(const std::function<double(double)>& f, double lo, double hi, int iters) {
  const double g = 0.6180339887498949;
  double a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < iters; ++i) {
    if (fc < fd) {
      b = d, d = c, fd = fc, c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + g * (b - a), fd = f(d);
    }
  }
  return fc < fd ? c : d;
}

FrictionModel model_of(const Nonlinear& p, const Eigen::VectorXd& th) {
  FrictionModel m;
  m.bf = th(0), m.fc = th(1), m.fs = th(2), m.ripple_sin = th(3), m.ripple_cos = th(4);
  m.offset = th(5), m.ftau = p.ftau, m.vs = p.vs, m.ripple_k = p.k;
  return m;
}

}  // namespace

FrictionFit fit_friction(const std::vector<SteadyBlock>& blocks) {
  FrictionFit fit;
  if (blocks.size() < 40) {
    fit.error = "too few constant-velocity samples (" + std::to_string(blocks.size()) +
                " blocks, at least 40)";
    return fit;
  }
  const Eigen::VectorXd y = targets(blocks);
  Eigen::VectorXd th;
  Nonlinear p{10.0, 2e-3, 3.0};
  auto sse = [&](const Nonlinear& q) { return solve(blocks, y, q, &th); };
  // The ripple's wavenumber: a grid first (the SSE has a minimum per
  // wavelength), then golden section around the best.
  auto search_k = [&] {
    double best = p.k, best_sse = 1e300;
    for (double k = 0.25; k <= 30.0; k += 0.05) {
      const double s = sse({p.ftau, p.vs, k});
      if (s < best_sse) best_sse = s, best = k;
    }
    p.k = golden([&](double k) { return sse({p.ftau, p.vs, k}); }, best - 0.05, best + 0.05, 30);
  };
  // The grid again once f_tau and v_s are near: at first the ripple's terms
  // soak up the Stribeck curve's misfit.
  for (int round = 0; round < 6; ++round) {
    if (round == 0 || round == 3) search_k();
    p.ftau = std::exp(golden(
        [&](double l) {
          return sse({std::exp(l), p.vs, p.k});
        },
        std::log(0.05), std::log(5e3), 60));
    p.vs = std::exp(golden(
        [&](double l) {
          return sse({p.ftau, std::exp(l), p.k});
        },
        std::log(1e-5), std::log(0.1), 60));
    p.k = golden([&](double k) { return sse({p.ftau, p.vs, k}); }, p.k - 0.05, p.k + 0.05, 30);
  }
  const double s = sse(p);
  fit.model = model_of(p, th);
  const auto m = static_cast<Eigen::Index>(blocks.size());
  const double sigma2 = s / static_cast<double>(m - 9);
  fit.residual_rms = std::sqrt(s / static_cast<double>(m));
  // Jacobian of the model in all nine parameters (the nonlinear three by
  // central differences).
  Eigen::MatrixXd J(m, 9);
  J.leftCols(kLinear) = regressors(blocks, p);
  const double steps[3] = {1e-4 * p.ftau, 1e-4 * p.vs, 1e-5};
  for (int c = 0; c < 3; ++c) {
    Nonlinear hi = p, lo = p;
    double* ph = c == 0 ? &hi.ftau : (c == 1 ? &hi.vs : &hi.k);
    double* pl = c == 0 ? &lo.ftau : (c == 1 ? &lo.vs : &lo.k);
    *ph += steps[c];
    *pl -= steps[c];
    J.col(kLinear + c) =
        (regressors(blocks, hi) * th - regressors(blocks, lo) * th) / (2.0 * steps[c]);
  }
  const Eigen::MatrixXd cov = sigma2 * (J.transpose() * J).inverse();
  auto ci = [&](int i) { return 1.96 * std::sqrt(std::fmax(0.0, cov(i, i))); };
  fit.bf = {th(0), ci(0)};
  fit.fc = {th(1), ci(1)};
  fit.fs = {th(2), ci(2)};
  fit.offset = {th(5), ci(5)};
  fit.ftau = {p.ftau, ci(6)};
  fit.vs = {p.vs, ci(7)};
  fit.ripple_k = {p.k, ci(8)};
  const double amp = std::hypot(th(3), th(4));
  fit.ripple_amplitude = {
      amp,
      amp > 0
          ? 1.96 * std::sqrt(std::fmax(
                       0.0, (th(3) * th(3) * cov(3, 3) + th(4) * th(4) * cov(4, 4)) / (amp * amp)))
          : 0.0};
  const Eigen::VectorXd r = regressors(blocks, p) * th - y;
  fit.residuals.assign(r.data(), r.data() + r.size());
  fit.ok = true;
  return fit;
}

}  // namespace mrm::identify
