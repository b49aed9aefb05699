#pragma once
/// \file level_set_kernels.hpp
/// Point kernels of the level-set toolkit (level_set.hpp), apart from the loops.
#include <algorithm>
#include <cmath>

namespace fsiv::kernels {

/// WENO5 reconstructions of one-sided derivatives (Jiang & Peng 2000, eq. 2.3-2.9 of
/// their paper), L at once: lane l reads the five one-sided differences v[0..4][l] of
/// its upwind stencil and its spacing h[l]. The differences are undivided: the weights
/// are invariant under a common scale of v (eps scales with it), so the result is
/// divided by h once. The sixths are products with 1/6. Written as loops over the lanes,
/// the compiler issues them two to an instruction: the kernel is bound by the
/// throughput of its divisions, which were most of the cost of the re-initialization and
/// the map's advection. Each lane's bits are those of the same operations one at a time.
template <int L>
inline void weno5_lanes(const double (&v)[5][L], const double (&h)[L], double (&out)[L]) {
  constexpr double sixth = 1.0 / 6.0;
  for (int l = 0; l < L; ++l) {
    const double v1 = v[0][l], v2 = v[1][l], v3 = v[2][l], v4 = v[3][l], v5 = v[4][l];
    const double s1 = 13.0 / 12.0 * (v1 - 2 * v2 + v3) * (v1 - 2 * v2 + v3) + 0.25 * (v1 - 4 * v2 + 3 * v3) * (v1 - 4 * v2 + 3 * v3);
    const double s2 = 13.0 / 12.0 * (v2 - 2 * v3 + v4) * (v2 - 2 * v3 + v4) + 0.25 * (v2 - v4) * (v2 - v4);
    const double s3 = 13.0 / 12.0 * (v3 - 2 * v4 + v5) * (v3 - 2 * v4 + v5) + 0.25 * (3 * v3 - 4 * v4 + v5) * (3 * v3 - 4 * v4 + v5);
    const double largest = std::max(std::max(std::max(v1 * v1, v2 * v2), std::max(v3 * v3, v4 * v4)), v5 * v5);
    const double eps = 1e-6 * largest + 1e-99;
    const double a1 = 0.1 / ((s1 + eps) * (s1 + eps));
    const double a2 = 0.6 / ((s2 + eps) * (s2 + eps));
    const double a3 = 0.3 / ((s3 + eps) * (s3 + eps));
    const double p1 = (2 * v1 - 7 * v2 + 11 * v3) * sixth;
    const double p2 = (-v2 + 5 * v3 + 2 * v4) * sixth;
    const double p3 = (2 * v3 + 5 * v4 - v5) * sixth;
    out[l] = (a1 * p1 + a2 * p2 + a3 * p3) / (a1 + a2 + a3) / h[l];
  }
}

/// The four WENO5 derivatives of a point, backward and forward in x and in y, from the
/// seven samples along each line (qx[3] = qy[3] is the point).
inline void weno5_gradient(const double* qx, const double* qy, double dx, double dy, double (&out)[4]) {
  double v[5][4];
  for (int k = 0; k < 5; ++k) {
    v[k][0] = qx[k + 1] - qx[k];      // backward in x: d0 .. d4, d_k between q_k and q_k+1
    v[k][1] = qx[6 - k] - qx[5 - k];  // forward in x: d5 .. d1
    v[k][2] = qy[k + 1] - qy[k];
    v[k][3] = qy[6 - k] - qy[5 - k];
  }
  weno5_lanes<4>(v, {dx, dx, dy, dy}, out);
}

/// The upwind WENO5 derivative along a line of seven samples q[0..6] (q[3] is the
/// point), spacing h: backward if a >= 0, forward otherwise.
inline double weno5_upwind(const double* q, double h, double a) {
  double v[5][1], out[1];
  for (int k = 0; k < 5; ++k) v[k][0] = a >= 0 ? q[k + 1] - q[k] : q[6 - k] - q[5 - k];
  weno5_lanes<1>(v, {h}, out);
  return out[0];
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
