// SPDX-License-Identifier: Apache-2.0
// The plant's symmetric positive-definite solves, A x = b by Cholesky on the
// lower triangle of a square array (row stride kStride: room for the spring
// model's 2 kMaxJoints). Inline: the plant's inner loop calls them for every
// derivative.
#pragma once

#include <cmath>
#include <type_traits>
#include <utility>

#include "sim_bus/plant_params.h"

namespace mrm::sim::cholesky {

constexpr int kStride = 2 * kMaxJoints;

// The Cholesky loops are written once, for an order N fixed at compile time
// (N > 0, so that the compiler unrolls them: a 6-joint chain factors ~7 times a
// cycle, the 2-joint bench's ROS2 twice) or given at run time (N = 0). Each sum runs in the same
// order either way, so the bits do not depend on which one ran.

// Factors a symmetric positive-definite A in place: the lower triangle becomes L, A = L L^T.
template <int N>
inline void factor_loops(double (*a)[kStride], int order) {
  const int n = N > 0 ? N : order;
#pragma GCC unroll 8
  for (int j = 0; j < n; ++j) {
    double d = a[j][j];
#pragma GCC unroll 8
    for (int k = 0; k < j; ++k) d -= a[j][k] * a[j][k];
    const double ljj = std::sqrt(d);
    a[j][j] = ljj;
    const double inv = 1.0 / ljj;
#pragma GCC unroll 8
    for (int i = j + 1; i < n; ++i) {
      double s = a[i][j];
#pragma GCC unroll 8
      for (int k = 0; k < j; ++k) s -= a[i][k] * a[j][k];
      a[i][j] = s * inv;
    }
  }
}

// Solves L L^T x = b in place (b becomes x) with the factor of factor().
template <int N>
inline void substitute_loops(const double (*a)[kStride], double* b, int order) {
  const int n = N > 0 ? N : order;
#pragma GCC unroll 8
  for (int i = 0; i < n; ++i) {  // L y = b
    double s = b[i];
#pragma GCC unroll 8
    for (int k = 0; k < i; ++k) s -= a[i][k] * b[k];
    b[i] = s / a[i][i];
  }
#pragma GCC unroll 8
  for (int i = n - 1; i >= 0; --i) {  // L^T x = y
    double s = b[i];
#pragma GCC unroll 8
    for (int k = i + 1; k < n; ++k) s -= a[k][i] * b[k];
    b[i] = s / a[i][i];
  }
}

// Calls f(std::integral_constant<int, N>{}) with N = n for the orders the
// plant unrolls (2 to 7), N = 0 (n at run time) for the others.
template <typename F, int... N>
inline void with_order_of(int n, F& f, std::integer_sequence<int, N...>) {
  const bool unrolled = ((n == N && (f(std::integral_constant<int, N>{}), true)) || ...);
  if (!unrolled) f(std::integral_constant<int, 0>{});
}

template <typename F>
inline void with_order(int n, F&& f) {
  with_order_of(n, f, std::integer_sequence<int, 2, 3, 4, 5, 6, 7>{});
}

inline void factor(double (*a)[kStride], int n) {
  with_order(n, [&](auto order) { factor_loops<decltype(order)::value>(a, n); });
}

inline void substitute(const double (*a)[kStride], double* b, int n) {
  with_order(n, [&](auto order) { substitute_loops<decltype(order)::value>(a, b, n); });
}

// Solves A x = b in place for a symmetric positive-definite A (lower triangle
// used and overwritten by the Cholesky factor L, A = L L^T); b becomes x.
inline void solve(double (*a)[kStride], double* b, int n) {
  factor(a, n);
  substitute(a, b, n);
}

}  // namespace mrm::sim::cholesky
