// Surface tension (balanced-force CSF on the level set): Laplace's law for a static drop,
// planar and axisymmetric; its spurious currents under refinement; their decay with
// gravity off. Oscillating drops: test_capillary_oscillation.cpp.
#include <cmath>
#include <cstdio>

#include "catch.hpp"
#include "fluid_model.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

struct DropResult {
  double jump, max_u_end, max_u_run, max_u_first_half, max_u_second_half;
};

DropResult static_drop(int n, bool axisymmetric) {
  std::vector<std::string> sets{"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n),
                                "interface.half_width=" + test::num(1.5 / n)};
  if (axisymmetric)
    sets.insert(sets.end(), {"domain.coordinates=axisymmetric", "boundary.left.type=axis", "fluids.1.region.center=[0.0, 0.5]"});
  Simulation sim(test::scene("static_drop", sets), nullptr);
  DropResult r{0, 0, 0, 0, 0};
  const double t_end = sim.scene().t_end;
  while (sim.time() < t_end - 1e-12) {
    double m = sim.step(sim.next_dt()).max_velocity;
    r.max_u_run = std::max(r.max_u_run, m);
    (sim.time() <= 0.5 * t_end ? r.max_u_first_half : r.max_u_second_half) =
        std::max(sim.time() <= 0.5 * t_end ? r.max_u_first_half : r.max_u_second_half, m);
    r.max_u_end = m;
  }
  const auto& phi = dynamic_cast<const FluidLayers&>(sim.fluid()).level_set(0);
  double in = 0, out = 0;
  int n_in = 0, n_out = 0;
  for (int j = 0; j < sim.grid().ny; ++j)
    for (int i = 0; i < sim.grid().nx; ++i) {
      if (phi(i, j) < -0.1) { in += sim.pressure()(i, j); ++n_in; }
      if (phi(i, j) > 0.1) { out += sim.pressure()(i, j); ++n_out; }
    }
  r.jump = in / n_in - out / n_out;
  return r;
}

}  // namespace

TEST_CASE("Static drop: Laplace jump within 0.2 % at R/dx = 16, planar and axisymmetric", "[surface_tension]") {
  const double R = 0.4, sigma = 1.0;
  for (bool axi : {false, true}) {
    DropResult r = static_drop(40, axi);
    double exact = (axi ? 2.0 : 1.0) * sigma / R;
    std::printf("static drop %s, 40^2 (R/dx = 16): p_in - p_out = %.4f, Laplace %.4f, error %.2f %%\n",
                axi ? "axisymmetric" : "planar", r.jump, exact, 100 * (r.jump / exact - 1));
    CHECK(r.jump == Approx(exact).epsilon(0.002));  // measured -0.02 % and -0.01 %
  }
}

TEST_CASE("Static drop at La = 12000: spurious currents fall under refinement and stay bounded", "[surface_tension]") {
  const double D = 0.8, sigma = 1.0, rho = 1.0, scale = std::sqrt(rho * D / sigma);
  DropResult coarse = static_drop(20, false), fine = static_drop(40, false);
  std::printf("spurious velocity max|u| sqrt(rho D / sigma) at t = 0.5: 20^2 %.3e, 40^2 %.3e (Gerris: ~3e-6 at 64^2); "
              "40^2 largest over t in (0, 0.25] %.3e, (0.25, 0.5] %.3e\n",
              coarse.max_u_end * scale, fine.max_u_end * scale, fine.max_u_first_half * scale,
              fine.max_u_second_half * scale);
  CHECK(fine.max_u_end < coarse.max_u_end);
  // Bounded: well below the capillary velocity scale; and falling in time.
  CHECK(fine.max_u_run * scale < 1e-2);
  CHECK(fine.max_u_second_half < fine.max_u_first_half);
}

namespace {

/// Max |u| over the windows (0, 1], (1, 2], (2, 4], (4, 8] of a viscous drop (mu = 0.1,
/// viscous time rho D^2 / mu = 6.4) at n^2 (eps = 1.5 dx), run to t_end (windows past it
/// stay 0).
std::vector<double> viscous_drop_history(const std::string& reinit_every, const std::vector<std::string>& extra = {},
                                         int n = 32, double t_end = 8) {
  std::vector<std::string> sets{"fluids.0.viscosity=0.1",
                                "fluids.1.viscosity=0.1",
                                "time.end=" + test::num(t_end),
                                "grid.nx=" + std::to_string(n),
                                "grid.ny=" + std::to_string(n),
                                "interface.half_width=" + test::num(1.5 / n),
                                "interface.reinit_every=" + reinit_every};
  sets.insert(sets.end(), extra.begin(), extra.end());
  Simulation sim(test::scene("static_drop", sets), nullptr);
  std::vector<double> windows(4, 0.0);
  const double edges[] = {1, 2, 4, 8};
  while (sim.time() < sim.scene().t_end - 1e-12) {
    double m = sim.step(sim.next_dt()).max_velocity;
    int w = 0;
    while (sim.time() > edges[w] + 1e-12) ++w;
    windows[static_cast<size_t>(w)] = std::max(windows[static_cast<size_t>(w)], m);
  }
  std::printf("viscous drop %d^2, reinit_every = %s%s: max|u| over (0,1] (1,2] (2,4] (4,8]: %.3e %.3e %.3e %.3e\n", n,
              reinit_every.c_str(), extra.empty() ? "" : (", " + extra.front()).c_str(), windows[0], windows[1],
              windows[2], windows[3]);
  return windows;
}

}  // namespace

TEST_CASE("Balanced force: with the interface left alone, spurious currents decay", "[surface_tension]") {
  // The pressure balances the CSF force of the discrete interface: without
  // re-initialization the drop relaxes towards its discrete equilibrium and the
  // currents die away on the viscous time (measured 2.6e-4 to 1.7e-6 over t = 8).
  std::vector<double> w = viscous_drop_history("0");
  CHECK(w[3] < 0.5 * w[0]);
  CHECK(w[1] < w[0]);
  CHECK(w[2] < w[1]);
  CHECK(w[3] < w[2]);
}

TEST_CASE("Balanced force with the defaults: currents fall from the start and do not grow", "[surface_tension]") {
  // With re-initialization every 2 steps phi is held at a discrete distance, whose CSF
  // force is balanced only up to the O(dx^2) error of the curvature: the currents fall
  // from their start-up value to a plateau (measured 2.6e-4, then 3.8e-5 from t = 1 to 8;
  // 8.1e-7 at 64^2). With the curvature read at each cell's own level set instead, the
  // imbalance is O(eps) and the currents stayed at 3.6e-4 throughout.
  std::vector<double> w = viscous_drop_history("2");
  CHECK(w[3] < 0.2 * w[0]);
  CHECK(w[3] < 1.01 * w[1]);
  std::vector<double> cell = viscous_drop_history("2", {"interface.curvature=\"cell\""});
  CHECK(w[3] < 0.2 * cell[3]);
}

TEST_CASE("Balanced force with the defaults: the plateau falls at least as dx^2", "[surface_tension]") {
  // The largest |u| over t in (1, 2], when the plateau has been reached (t = 0.5 at
  // 64^2): measured 3.76e-5 at 32^2 and 8.1e-7 at 64^2.
  auto plateau = [](int n) { return viscous_drop_history("2", {}, n, 2.0)[1]; };
  double coarse = plateau(32), fine = plateau(64);
  std::printf("viscous drop at rest, defaults: max|u| over t in (1, 2] at 32^2 %.3e, 64^2 %.3e (order %.2f)\n", coarse,
              fine, std::log2(coarse / fine));
  CHECK(fine < 0.25 * coarse);
}

TEST_CASE("Balanced force with interface.reinit_tolerance = 0.05: currents decay", "[surface_tension]") {
  // Re-initialization scheduled every 2 steps but skipped while phi is still a distance
  // within eps (the option's bound is the re-initialization test's own): the drop at
  // rest is left alone and relaxes, as with no re-initialization at all.
  std::vector<double> w = viscous_drop_history("2", {"interface.reinit_tolerance=0.05"});
  CHECK(w[3] < 0.5 * w[0]);
  CHECK(w[3] < w[2]);
}

TEST_CASE("Static drop at La = 12000, 64^2: spurious currents below 1e-5 after the start-up", "[surface_tension]") {
  // max |u| sqrt(rho D / sigma), measured: 1.4e-4 over t in (0, 0.25] (the start-up), 1.5e-5
  // at t = 0.5, 1.5e-5 largest over (1, 2] and 2.2e-6 over (2, 3]; the viscous time
  // rho D^2 / mu is 78.
  const double scale = std::sqrt(0.8);
  Simulation sim(test::scene("static_drop", {"grid.nx=64", "grid.ny=64", "time.end=3"}), nullptr);
  double startup = 0, late = 0;
  while (sim.time() < sim.scene().t_end - 1e-12) {
    double m = sim.step(sim.next_dt()).max_velocity * scale;
    if (sim.time() <= 0.25) startup = std::max(startup, m);
    if (sim.time() > 2.0) late = std::max(late, m);
  }
  std::printf("static drop 64^2, La = 12000: max|u| sqrt(rho D / sigma) over t in (0, 0.25] %.3e, (2, 3] %.3e\n", startup,
              late);
  CHECK(late < 1e-5);
  CHECK(late < 0.1 * startup);
}
