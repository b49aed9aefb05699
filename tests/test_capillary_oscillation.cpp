// Capillary oscillations of a viscous drop, mode n = 2, density ratio 1000: the period and
// the decay rate against the linear normal mode (compare/capillary_mode.hpp), axisymmetric (a
// sphere) and planar (a column), at 12.5, 25 and 50 cells across the diameter.
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "capillary_mode.hpp"
#include "catch.hpp"
#include "damped_oscillation.hpp"
#include "fluid_model.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

/// The mode-2 amplitude of the interface about the origin: r(theta) fitted by least
/// squares to the modes 0, 2, 4, 6 (sphere: Legendre P_n(cos theta), theta from the
/// axis, weighted by sin theta; column: cos n theta) over the cells within 1.5 dx of the
/// zero contour, each giving r = |x| - phi (phi is a distance there).
double mode_2_amplitude(const Simulation& sim) {
  const Grid& g = sim.grid();
  const CellField& phi = dynamic_cast<const FluidLayers&>(sim.fluid()).level_set(0);
  const bool sphere = g.axisymmetric();
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      if (std::fabs(phi(i, j)) >= 1.5 * g.dx) continue;
      double x = g.x_cell(i), y = g.y_cell(j), r = std::hypot(x, y);
      Eigen::Vector4d basis;
      double weight = 1.0;
      if (sphere) {
        double mu = y / r, mu2 = mu * mu;
        basis << 1.0, 0.5 * (3 * mu2 - 1), (35 * mu2 * mu2 - 30 * mu2 + 3) / 8,
            (231 * mu2 * mu2 * mu2 - 315 * mu2 * mu2 + 105 * mu2 - 5) / 16;
        weight = x / r;
      } else {
        double th = std::atan2(y, x);
        basis << 1.0, std::cos(2 * th), std::cos(4 * th), std::cos(6 * th);
      }
      normal += weight * basis * basis.transpose();
      rhs += weight * basis * (r - phi(i, j));
    }
  return normal.ldlt().solve(rhs)(1);
}

struct Oscillation {
  double omega, decay, omega_exact, decay_exact;
  double period_error() const { return omega_exact / omega - 1; }
  double decay_error() const { return decay / decay_exact - 1; }
};

/// The drop of data/scenes/NAME.toml (R = 0.5 in a box of side 1.2) with `across` cells
/// across its diameter, fitted from t = 0 to the scene's end.
Oscillation oscillation(const std::string& name, double across, const std::vector<std::string>& extra = {}) {
  const int n = static_cast<int>(std::lround(1.2 * across));
  std::vector<std::string> sets{"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n)};
  sets.insert(sets.end(), extra.begin(), extra.end());
  Simulation sim(test::scene(name, sets), nullptr);
  const Scene& sc = sim.scene();
  DropMode mode;
  mode.sphere = sim.grid().axisymmetric();
  mode.rho_in = sc.fluids[1].density;
  mode.rho_out = sc.fluids[0].density;
  mode.mu = sc.fluids[1].viscosity;
  mode.sigma = sc.fluids[1].surface_tension;
  mode.radius = 0.5;
  std::complex<double> s = mode.rate();
  std::vector<double> t{0.0}, a{mode_2_amplitude(sim)};
  while (sim.time() < sc.t_end - 1e-12) {
    sim.step(sim.next_dt());
    t.push_back(sim.time());
    a.push_back(mode_2_amplitude(sim));
  }
  DampedFit f = fit_damped_cosine(t, a, -s.real());
  Oscillation o{f.omega, f.decay, s.imag(), -s.real()};
  std::printf("%s, %.1f cells across: omega %.5f (exact %.5f), period error %+.3f %%; decay %.5f (exact %.5f), "
              "error %+.2f %%\n",
              name.c_str(), across, o.omega, o.omega_exact, 100 * o.period_error(), o.decay, o.decay_exact,
              100 * o.decay_error());
  return o;
}

/// What a ladder must show: the errors at 25 and 50 cells below these bounds, the period
/// error at 25 cells positive (the drop oscillates too slowly), and both orders from 25 to
/// 50 within [order_min, 2.4].
struct LadderBounds {
  double period_25, decay_25, period_50, decay_50, order_min;
};

/// The ladder 12.5, 25, 50 cells across, its errors and their orders printed and checked.
void check_ladder(const std::string& name, const LadderBounds& bound) {
  std::vector<Oscillation> o;
  for (double across : {12.5, 25.0, 50.0}) o.push_back(oscillation(name, across));
  auto period_order = [&](size_t k) { return test::order(o[k].period_error(), o[k + 1].period_error()); };
  auto decay_order = [&](size_t k) {
    return test::order(std::fabs(o[k].decay_error()), std::fabs(o[k + 1].decay_error()));
  };
  std::printf("%s: orders 12.5 -> 25 -> 50: period %.2f, %.2f; decay %.2f, %.2f\n", name.c_str(), period_order(0),
              period_order(1), decay_order(0), decay_order(1));
  CHECK(o[1].period_error() > 0);
  CHECK(o[1].period_error() < bound.period_25);
  CHECK(o[2].period_error() < bound.period_50);
  CHECK(std::fabs(o[1].decay_error()) < bound.decay_25);
  CHECK(std::fabs(o[2].decay_error()) < bound.decay_50);
  for (double order : {period_order(1), decay_order(1)}) {
    CHECK(order > bound.order_min);
    CHECK(order < 2.4);
  }
}

}  // namespace

TEST_CASE("Normal-mode theory: the exact roots tend to Lamb's as the viscosity vanishes", "[surface_tension]") {
  for (bool sphere : {true, false}) {
    std::vector<double> off;
    for (double mu : {1e-4, 1e-3, 1e-2}) {
      DropMode m;
      m.sphere = sphere;
      m.mu = mu;
      std::complex<double> s = m.rate();
      off.push_back(1 - -s.real() / m.lamb_decay());
      std::printf("%s, mu = %.0e: omega %.6f (Lamb %.6f), decay %.6f (Lamb %.6f)\n", sphere ? "sphere" : "column", mu,
                  s.imag(), m.lamb_omega(), -s.real(), m.lamb_decay());
      CHECK(s.imag() < m.lamb_omega());
      CHECK(s.imag() > (1 - 0.5 * mu) * m.lamb_omega());
    }
    // Below Lamb's, by a next term that grows as sqrt(mu) from 1e-3 to 1e-2 (a ratio of
    // sqrt(10) = 3.16; measured 3.26 and 3.27) and is under 0.5 % at 1e-4 (0.28 %, 0.42 %).
    CHECK(off[0] > 0);
    CHECK(off[2] / off[1] == Approx(std::sqrt(10.0)).epsilon(0.15));
    CHECK(off[0] < 0.005);
  }
}

TEST_CASE("Capillary oscillation of a sphere (axisymmetric, Oh = 0.01): period and decay converge", "[surface_tension]") {
  // Measured: period +3.68, +1.09, +0.34 %; decay -18.4, -6.4, -2.1 % (orders 1.68 and 1.65).
  check_ladder("oscillating_drop_axisym", {0.015, 0.08, 0.005, 0.03, 1.4});
}

TEST_CASE("Capillary oscillation of a column (planar, Oh = 0.01): period and decay converge", "[surface_tension]") {
  // Measured: period +2.88, +0.92, +0.34 %; decay -10.7, -4.2, -1.4 % (orders 1.45 and 1.53).
  check_ladder("oscillating_drop", {0.015, 0.05, 0.005, 0.03, 1.2});
}

TEST_CASE("Capillary oscillation, nearly inviscid: the time step adds little damping", "[surface_tension]") {
  // nu = 1e-4 (Lamb's decay 0.002). With the surface tension of phi^n over the n-1/2
  // densities (before the interfaces moved) the fitted decay was 0.14, halving with dt;
  // read after the move, 0.0067.
  Oscillation o = oscillation("oscillating_drop_axisym", 25.0, {"fluids.0.viscosity=1e-7", "fluids.1.viscosity=1e-4"});
  CHECK(o.decay < 0.01);
  CHECK(o.decay > -0.01);
  CHECK(std::fabs(o.period_error()) < 0.02);
}
