#pragma once
/// \file capillary_mode.hpp
/// Linear normal modes of a viscous drop in a passive surrounding: the complex rate s
/// (the shape goes as exp(s t), s = -gamma + i omega) of mode n, for a sphere
/// (axisymmetric) and for a circular column (planar).
///
/// Inviscid limit: Lamb (1932), Hydrodynamics, section 275,
///   sphere   omega^2 = n (n - 1) (n + 2) sigma / (rho R^3)
///   column   omega^2 = n (n^2 - 1) sigma / (rho R^3).
/// Small viscosity: the energy dissipated by the irrotational flow (Lamb, section 355)
/// gives the decay rate
///   sphere   gamma = (n - 1) (2 n + 1) nu / R^2
///   column   gamma = 2 n (n - 1) nu / R^2   (the same argument with r^n cos n theta).
/// Both are the first terms of an expansion in sqrt(nu / (omega R^2)); at the Ohnesorge
/// numbers of the tests the next term moves gamma by several per cent, so the rates
/// here are the exact roots of the linearized problem: u = grad phi + a vortical part
/// (sphere: the poloidal field curl curl (r psi) with psi = i_n(k r) P_n; column:
/// curl (psi z) with psi = I_n(k r) sin n theta), k^2 = s / nu, with the kinematic
/// condition, no tangential stress, and the normal stress balancing the capillary
/// pressure of the displaced surface (curvature change (n - 1)(n + 2) eta / R^2 for the
/// sphere, (n^2 - 1) eta / R^2 for the column): for the sphere the eigenvalue problem of
/// Reid (1960, Q. Appl. Math. 18, 86) and Chandrasekhar (1961, Hydrodynamic and
/// Hydromagnetic Stability); the column's is its planar analogue, derived the same way.
/// Checked (test_capillary_oscillation): as mu -> 0 the roots tend to Lamb's omega and
/// gamma; with R = 0.5, sigma = rho = 1 the decay is below Lamb's by 0.28 % (sphere) and
/// 0.42 % (column) at mu = 1e-4, 1.9 % and 1.7 % at 1e-3, 6.2 % and 5.6 % at 1e-2: from
/// 1e-3 to 1e-2 the next term grows as sqrt(mu).
/// The surrounding fluid enters only through its inertia in the inviscid limit: rho is
/// replaced by rho_in + n rho_out / (n + 1) (sphere) or rho_in + rho_out (column).
#include <cmath>
#include <complex>
#include <stdexcept>

namespace fsiv {

struct DropMode {
  double rho_in = 1.0, rho_out = 0.0, mu = 0.0, sigma = 1.0, radius = 0.5;
  int n = 2;
  bool sphere = true;

  using C = std::complex<double>;

  double effective_density() const { return rho_in + (sphere ? n / (n + 1.0) : 1.0) * rho_out; }
  double lamb_omega() const {
    double shape = sphere ? n * (n - 1.0) * (n + 2.0) : n * (n * n - 1.0);
    return std::sqrt(shape * sigma / (effective_density() * radius * radius * radius));
  }
  double lamb_decay() const {
    double nu = mu / rho_in;
    return (sphere ? (n - 1.0) * (2.0 * n + 1.0) : 2.0 * n * (n - 1.0)) * nu / (radius * radius);
  }

  /// The root near Lamb's (-gamma + i omega), by secant iterations on the determinant.
  C rate() const {
    C s0(-lamb_decay(), lamb_omega());
    if (mu == 0.0) return C(0.0, lamb_omega());
    C s1 = s0 * C(1.001, 0.0005), f0 = determinant(s0), f1 = determinant(s1);
    for (int it = 0; it < 100; ++it) {
      C s2 = s1 - f1 * (s1 - s0) / (f1 - f0);
      s0 = s1, f0 = f1, s1 = s2, f1 = determinant(s1);
      if (std::abs(s1 - s0) < 1e-13 * std::abs(s1)) return s1;
    }
    throw std::runtime_error("capillary_mode: the normal-mode root did not converge");
  }

 private:
  /// z^n-scaled series of the modified Bessel functions: sphere i_n(z), column I_n(z),
  /// and z times their derivative, each divided by the function (ratios stay O(z)).
  void bessel_ratios(C z, C& dlog) const {
    // f(z) = z^n sum_k a_k (z^2)^k; z f'/f = n + 2 sum_k k a_k z^2k / sum_k a_k z^2k.
    C term = 1.0, sum = 0.0, dsum = 0.0, z2 = z * z;
    for (int k = 0; k < 400; ++k) {
      if (k > 0) term *= sphere ? z2 / (2.0 * k * (2.0 * n + 2.0 * k + 1.0)) : z2 / (4.0 * k * (n + k));
      sum += term;
      dsum += 2.0 * k * term;
      if (k > 4 && std::abs(term) < 1e-17 * std::abs(sum)) break;
    }
    dlog = static_cast<double>(n) + dsum / sum;
  }

  /// det of the 2x2 system in the potential amplitude A R^n and the vortical amplitude
  /// B f(kR) (the kinematic condition used to remove the displacement).
  C determinant(C s) const {
    const double R = radius, nu = mu / rho_in, m = n;
    C k = std::sqrt(s / nu), z = k * R, g;  // g = z f'(z) / f(z)
    if (std::abs(z) > 300)
      throw std::runtime_error("capillary_mode: |k R| > 300, the series loses its digits; Lamb's limits hold there");
    bessel_ratios(z, g);
    const double curv = sphere ? (m - 1) * (m + 2) : (m * m - 1);
    const double l = sphere ? m * (m + 1) : m;  // u_r of the vortical part: l f / r
    const double rho = effective_density();
    // Row 1: normal stress times s, with s eta = u_r.
    C a11 = rho * s * s + 2.0 * mu * s * m * (m - 1) / (R * R) + sigma * curv * m / (R * R * R);
    C a12 = (2.0 * mu * s * l * (g - 1.0) + sigma * curv * l / R) / (R * R);
    // Row 2: no tangential stress.
    C a21 = 2.0 * (sphere ? 1.0 : m) * (m - 1) / (R * R);
    C a22;
    if (sphere) {
      // (k^2 + 2 n (n + 1) / R^2) i - 2 (r i)' / R^2, (r i)' = i (1 + g).
      a22 = k * k + 2.0 * m * (m + 1) / (R * R) - 2.0 * (1.0 + g) / (R * R);
    } else {
      // (k^2 + 2 n^2 / R^2) I - 2 I' / R, R I' = g I.
      a22 = k * k + 2.0 * m * m / (R * R) - 2.0 * g / (R * R);
    }
    return a11 * a22 - a12 * a21;
  }
};

}  // namespace fsiv
