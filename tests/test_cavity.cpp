// Lid-driven cavity at Re = 100 (data/scenes/cavity_re100.toml) against Ghia, Ghia &
// Shin (1982), and the grid convergence of its centreline extrema.
//
// Ghia's 129-point solution is itself a second-order solution with a weaker primary
// vortex than the grid-converged one (u_min -0.2109 against -0.2140). A converged
// solver therefore sits about 2.5e-3 (u) and 5e-3 (v) RMS from Ghia's tables and no
// closer: the RMS bounds checked below are those of the scene file (3e-3, 6e-3), set
// from that gap, and the convergence of the extrema is what shows the solver is right.
// The Richardson extrapolation is also bounded, to 5e-4, against the grid-converged
// extrema that high-accuracy (spectral and very fine grid) studies report for Re = 100,
// u_min -0.21404, v_max 0.17957, v_min -0.25380 (quoted from that literature, not from
// a shipped table): a solver that converges to a wrong answer fails here.
#include <cstdio>

#include "catch.hpp"
#include "run_driver.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

struct Extrema {
  double u_min, v_max, v_min;
};

/// Parabola through the three samples around the extreme value.
double vertex(const std::vector<SamplePoint>& pts, bool minimum) {
  size_t k = 1;
  for (size_t i = 1; i + 1 < pts.size(); ++i)
    if (minimum ? pts[i].value < pts[k].value : pts[i].value > pts[k].value) k = i;
  double a = pts[k - 1].value, b = pts[k].value, c = pts[k + 1].value;
  double s = 0.5 * (a - c) / (a - 2 * b + c);
  return b - 0.25 * (a - c) * s;
}

Extrema run_cavity(int n, std::unique_ptr<Simulation>* keep = nullptr) {
  Scene sc = test::scene("cavity_re100", {"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n)});
  auto sim = std::make_unique<Simulation>(sc, nullptr);
  RunOptions opt;
  RunSummary s = run_simulation(*sim, opt);
  REQUIRE(s.status == "completed");
  REQUIRE(s.reason.find("steady state") != std::string::npos);
  auto u = sample_line(sim->grid(), sim->velocity().u, parse_grid_line("x=0.5"));
  auto v = sample_line(sim->grid(), sim->velocity().v, parse_grid_line("y=0.5"));
  Extrema e{vertex(u, true), vertex(v, false), vertex(v, true)};
  if (keep) *keep = std::move(sim);
  return e;
}

}  // namespace

TEST_CASE("Cavity Re = 100: centreline extrema converge at second order", "[cavity][convergence]") {
  std::vector<int> n{32, 64, 128};
  std::vector<Extrema> e;
  std::unique_ptr<Simulation> fine;
  for (int k : n) e.push_back(run_cavity(k, k == 128 ? &fine : nullptr));
  std::printf("cavity Re=100 %6s %10s %10s %10s\n", "cells", "u_min", "v_max", "v_min");
  for (size_t k = 0; k < n.size(); ++k)
    std::printf("              %6d %10.6f %10.6f %10.6f\n", n[k], e[k].u_min, e[k].v_max, e[k].v_min);
  auto p = [&](double Extrema::*f) {
    return test::order(std::fabs(e[0].*f - e[1].*f), std::fabs(e[1].*f - e[2].*f));
  };
  auto rich = [&](double Extrema::*f, double order) {
    return e[2].*f + (e[2].*f - e[1].*f) / (std::pow(2.0, order) - 1);
  };
  std::printf("observed order  u_min %.3f  v_max %.3f  v_min %.3f\n", p(&Extrema::u_min), p(&Extrema::v_max),
              p(&Extrema::v_min));
  std::printf("Richardson (p=2) u_min %.5f  v_max %.5f  v_min %.5f  (Ghia: -0.21090, 0.17527, -0.24533)\n",
              rich(&Extrema::u_min, 2), rich(&Extrema::v_max, 2), rich(&Extrema::v_min, 2));
  for (auto f : {&Extrema::u_min, &Extrema::v_max, &Extrema::v_min}) {
    CHECK(p(f) >= 1.6);
    CHECK(p(f) <= 2.5);
  }
  CHECK(rich(&Extrema::u_min, 2) == Approx(-0.21404).margin(5e-4));
  CHECK(rich(&Extrema::v_max, 2) == Approx(0.17957).margin(5e-4));
  CHECK(rich(&Extrema::v_min, 2) == Approx(-0.25380).margin(5e-4));
  // The 128 x 128 profiles against Ghia's tables (bounds from the scene file).
  for (const auto& ref : fine->scene().references) {
    ReferenceResult r = check_reference(*fine, ref);
    std::printf("Ghia %s on %s at 128^2: RMS %.3e, max %.3e over %d points (bound %.1e)\n", ref.field.c_str(),
                ref.line.c_str(), r.error.rms, r.error.max, r.error.points, ref.rms_max.value_or(0));
    CHECK(r.error.points == 15);
    CHECK(r.ok);
  }
}
