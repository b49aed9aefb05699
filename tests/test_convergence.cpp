// Spatial (and temporal, dt ~ h) order of the fluid solver against exact solutions:
// the planar Taylor-Green vortex (periodic) and an axisymmetric manufactured solution
// with the axis, a moving wall and advection (data/scenes/axisym_manufactured.toml).
#include <cmath>
#include <cstdio>

#include "catch.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

struct Ladder {
  std::vector<int> n;
  std::vector<double> l2, linf;
};

void print(const char* title, const Ladder& l) {
  std::printf("%s\n%6s %12s %7s %12s %7s\n", title, "cells", "L2", "order", "Linf", "order");
  for (size_t k = 0; k < l.n.size(); ++k) {
    if (k == 0)
      std::printf("%6d %12.4e %7s %12.4e %7s\n", l.n[k], l.l2[k], "", l.linf[k], "");
    else
      std::printf("%6d %12.4e %7.3f %12.4e %7.3f\n", l.n[k], l.l2[k], test::order(l.l2[k - 1], l.l2[k]),
                  l.linf[k], test::order(l.linf[k - 1], l.linf[k]));
  }
}

}  // namespace

namespace {

/// Taylor-Green on 32, 64, 128 cells with dt = 0.4 h (an exact number of steps to t = 1).
Ladder taylor_green(double nu, const char* limiter) {
  auto u = [nu](double x, double y, double t) { return -std::cos(x) * std::sin(y) * std::exp(-2 * nu * t); };
  auto v = [nu](double x, double y, double t) { return std::sin(x) * std::cos(y) * std::exp(-2 * nu * t); };
  Ladder l;
  for (int n : {32, 64, 128}) {
    int steps = static_cast<int>(std::ceil(1.0 / (0.4 * 2 * M_PI / n)));
    Scene sc = test::scene("taylor_green", {"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n),
                                            "time.dt=" + test::num(1.0 / steps), "fluids.0.viscosity=" + test::num(nu),
                                            std::string("physics.limiter=") + limiter});
    Simulation sim(sc, nullptr);
    test::run_to_end(sim);
    auto e = test::velocity_error(sim, u, v);
    l.n.push_back(n);
    l.l2.push_back(e.l2);
    l.linf.push_back(e.linf);
  }
  return l;
}

}  // namespace

TEST_CASE("Taylor-Green vortex: second order in space and time (dt ~ h)", "[convergence]") {
  // nu = 0.5 (the scene's value): the viscous truncation error dominates, and the
  // observed order is the scheme's asymptotic one from the first grids.
  Ladder l = taylor_green(0.5, "mc");
  print("Taylor-Green, nu = 0.5, t = 1, MC-limited MUSCL + AB2/CN", l);
  for (size_t k = 1; k < l.n.size(); ++k) {
    CHECK(test::order(l.l2[k - 1], l.l2[k]) >= 1.8);
    CHECK(test::order(l.l2[k - 1], l.l2[k]) <= 2.3);
  }
}

TEST_CASE("Taylor-Green, nearly inviscid: the advection scheme alone is at least second order", "[convergence]") {
  // With nu -> 0 only the advection error is left. On this flow the h^2 term of
  // the upwind-biased reconstruction cancels by symmetry: the unlimited scheme shows
  // order 3 and the MC-limited one about 2.4 (it clips at the extrema). Where the two
  // errors are of similar size (nu = 0.05) they partly cancel and the observed order
  // is pre-asymptotic; that is why the case above is viscous-dominated.
  Ladder mc = taylor_green(1e-6, "mc");
  Ladder fromm = taylor_green(1e-6, "none");
  print("Taylor-Green, nu = 1e-6, MC-limited", mc);
  print("Taylor-Green, nu = 1e-6, unlimited (Fromm)", fromm);
  for (size_t k = 1; k < mc.n.size(); ++k) {
    CHECK(test::order(mc.l2[k - 1], mc.l2[k]) >= 1.9);
    CHECK(test::order(mc.l2[k - 1], mc.l2[k]) <= 3.1);
    CHECK(test::order(fromm.l2[k - 1], fromm.l2[k]) >= 1.9);
    CHECK(test::order(fromm.l2[k - 1], fromm.l2[k]) <= 3.1);
  }
}

TEST_CASE("Axisymmetric manufactured solution: second order with axis, moving wall, advection", "[convergence]") {
  auto u = [](double r, double z, double t) {
    return -2 * M_PI * r * (1 - r * r) * std::exp(-t) * std::sin(M_PI * z) * std::cos(M_PI * z);
  };
  auto v = [](double r, double z, double t) {
    return (2 - 4 * r * r) * std::exp(-t) * std::pow(std::sin(M_PI * z), 2);
  };
  Ladder l;
  for (int n : {16, 32, 64}) {
    double h = 1.0 / n;
    Scene sc = test::scene("axisym_manufactured", {"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n),
                                                   "time.dt=" + test::num(0.25 * h)});
    Simulation sim(sc, nullptr);
    test::run_to_end(sim);
    auto e = test::velocity_error(sim, u, v);
    l.n.push_back(n);
    l.l2.push_back(e.l2);
    l.linf.push_back(e.linf);
  }
  print("Axisymmetric manufactured, t = 0.5, nu = 0.1", l);
  for (size_t k = 1; k < l.n.size(); ++k) {
    CHECK(test::order(l.l2[k - 1], l.l2[k]) >= 1.8);
    CHECK(test::order(l.l2[k - 1], l.l2[k]) <= 2.3);
  }
}
