#pragma once
/// \file couette_sandwich.hpp
/// The periodic state of the Couette sandwich (Sugiyama et al. 2011, first test), as the
/// SLS issue states it: series with K terms (converging like 1/K).
#include <cmath>
#include <complex>

namespace fsiv {

struct CouetteSandwich {
  double V = 1.0, omega = M_PI, Ls = 0.5, Lf = 0.5, rho = 1.0, mu_f = 1.0, G = 5.0, eta_s = 1.0;
  int K = 4000;

  std::complex<double> interface_velocity() const {
    using C = std::complex<double>;
    const C iw(0.0, omega);
    const double nu_f = mu_f / rho, nu_s = eta_s / rho;
    C sum_a_alt = 0, sum_a = 0, sum_b = 0;
    for (int k = 1; k <= K; ++k) {
      double kf = k * M_PI / Lf, ks = k * M_PI / Ls;
      C a = 2.0 * iw / (iw + nu_f * kf * kf);
      C b = 2.0 * iw / (iw + ks * ks * (G / (iw * rho) + nu_s));
      sum_a_alt += (k % 2 ? -1.0 : 1.0) * a;
      sum_a += a;
      sum_b += b;
    }
    return (mu_f * V / Lf) * (1.0 + sum_a_alt) / ((mu_f / Lf) * (1.0 + sum_a) + ((eta_s + G / iw) / Ls) * (1.0 + sum_b));
  }

  /// u(y, t) of the periodic state.
  double velocity(double y, double t) const {
    using C = std::complex<double>;
    const C iw(0.0, omega), VI = interface_velocity();
    const double nu_f = mu_f / rho, nu_s = eta_s / rho;
    C value;
    if (y >= Ls) {
      double e = y - Ls;
      value = VI + e * (V - VI) / Lf;
      for (int k = 1; k <= K; ++k) {
        double kf = k * M_PI / Lf;
        C a = 2.0 * iw / (iw + nu_f * kf * kf);
        value += ((k % 2 ? -1.0 : 1.0) * V - VI) * a / (k * M_PI) * std::sin(k * M_PI * e / Lf);
      }
    } else {
      value = VI * y / Ls;
      for (int k = 1; k <= K; ++k) {
        double ks = k * M_PI / Ls;
        C b = 2.0 * iw / (iw + ks * ks * (G / (iw * rho) + nu_s));
        value += (k % 2 ? -1.0 : 1.0) * VI * b / (k * M_PI) * std::sin(k * M_PI * y / Ls);
      }
    }
    return std::imag(std::exp(iw * t) * value);
  }
};

}  // namespace fsiv
