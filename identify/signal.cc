// SPDX-License-Identifier: Apache-2.0
#include "identify/signal.h"

#include <algorithm>

namespace mrm::identify {

namespace {
std::vector<double> box(const std::vector<double>& x, int half) {
  const int n = static_cast<int>(x.size());
  std::vector<double> prefix(x.size() + 1, 0.0), out(x.size(), 0.0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - half), hi = std::min(n - 1, i + half);
    out[i] = (prefix[hi + 1] - prefix[lo]) / (hi - lo + 1);
  }
  return out;
}
}  // namespace

std::vector<double> smooth(const std::vector<double>& x, int half) {
  return box(box(box(x, half), half), half);
}

std::vector<double> first_difference(const std::vector<double>& x, double h) {
  std::vector<double> d(x.size(), 0.0);
  for (size_t i = 1; i + 1 < x.size(); ++i) d[i] = (x[i + 1] - x[i - 1]) / (2.0 * h);
  if (x.size() >= 3) {
    d.front() = d[1];
    d.back() = d[x.size() - 2];
  }
  return d;
}

std::vector<double> second_difference(const std::vector<double>& x, double h) {
  std::vector<double> d(x.size(), 0.0);
  for (size_t i = 1; i + 1 < x.size(); ++i) d[i] = (x[i + 1] - 2.0 * x[i] + x[i - 1]) / (h * h);
  if (x.size() >= 3) {
    d.front() = d[1];
    d.back() = d[x.size() - 2];
  }
  return d;
}

}  // namespace mrm::identify
