#pragma once
/// \file level_set_kernels.hpp
/// Point kernels of the level-set toolkit (level_set.hpp), apart from the loops.
#include <algorithm>
#include <cmath>

namespace fsiv::kernels {

/// WENO5 reconstruction of a one-sided derivative from the five one-sided differences
/// v1..v5 of its upwind stencil (Jiang & Peng 2000, eq. 2.3-2.9 of their paper). The
/// weights are invariant under a common scale of v1..v5 (eps scales with them), so the
/// callers pass undivided differences and divide the result by the spacing once. The
/// sixths are products with 1/6: the kernel's constant divisions were most of the cost
/// of the re-initialization and the map's advection.
inline double weno5(double v1, double v2, double v3, double v4, double v5) {
  double s1 = 13.0 / 12.0 * (v1 - 2 * v2 + v3) * (v1 - 2 * v2 + v3) + 0.25 * (v1 - 4 * v2 + 3 * v3) * (v1 - 4 * v2 + 3 * v3);
  double s2 = 13.0 / 12.0 * (v2 - 2 * v3 + v4) * (v2 - 2 * v3 + v4) + 0.25 * (v2 - v4) * (v2 - v4);
  double s3 = 13.0 / 12.0 * (v3 - 2 * v4 + v5) * (v3 - 2 * v4 + v5) + 0.25 * (3 * v3 - 4 * v4 + v5) * (3 * v3 - 4 * v4 + v5);
  double eps = 1e-6 * std::max({v1 * v1, v2 * v2, v3 * v3, v4 * v4, v5 * v5}) + 1e-99;
  double a1 = 0.1 / ((s1 + eps) * (s1 + eps));
  double a2 = 0.6 / ((s2 + eps) * (s2 + eps));
  double a3 = 0.3 / ((s3 + eps) * (s3 + eps));
  constexpr double sixth = 1.0 / 6.0;
  double p1 = (2 * v1 - 7 * v2 + 11 * v3) * sixth;
  double p2 = (-v2 + 5 * v3 + 2 * v4) * sixth;
  double p3 = (2 * v3 + 5 * v4 - v5) * sixth;
  return (a1 * p1 + a2 * p2 + a3 * p3) / (a1 + a2 + a3);
}

/// Backward and forward WENO5 derivatives at the middle of seven samples q[0..6]
/// (q[3] is the point), spacing h.
inline void weno5_derivatives(const double* q, double h, double& minus, double& plus) {
  double d[6];
  for (int k = 0; k < 6; ++k) d[k] = q[k + 1] - q[k];  // d[k] between q[k] and q[k+1], undivided
  minus = weno5(d[0], d[1], d[2], d[3], d[4]) / h;
  plus = weno5(d[5], d[4], d[3], d[2], d[1]) / h;
}

/// The upwind WENO5 derivative only: backward if a >= 0, forward otherwise.
inline double weno5_upwind(const double* q, double h, double a) {
  if (a >= 0) return weno5(q[1] - q[0], q[2] - q[1], q[3] - q[2], q[4] - q[3], q[5] - q[4]) / h;
  return weno5(q[6] - q[5], q[5] - q[4], q[4] - q[3], q[3] - q[2], q[2] - q[1]) / h;
}

/// Godunov's |grad phi| for the re-initialization equation moving at sign s
/// (Peng et al. 1999): a, b the backward and forward x-derivatives, c, d in y.
inline double godunov_gradient(double s, double a, double b, double c, double d) {
  double gx, gy;
  if (s > 0) {
    gx = std::max(std::max(a, 0.0) * std::max(a, 0.0), std::min(b, 0.0) * std::min(b, 0.0));
    gy = std::max(std::max(c, 0.0) * std::max(c, 0.0), std::min(d, 0.0) * std::min(d, 0.0));
  } else {
    gx = std::max(std::min(a, 0.0) * std::min(a, 0.0), std::max(b, 0.0) * std::max(b, 0.0));
    gy = std::max(std::min(c, 0.0) * std::min(c, 0.0), std::max(d, 0.0) * std::max(d, 0.0));
  }
  return std::sqrt(gx + gy);
}

}  // namespace fsiv::kernels
