// Balanced hydrostatics: two fluid layers at rest, density ratio 1000, gravity on.
// The projection must balance rho g with the discrete pressure gradient exactly.
#include <cmath>
#include <cstdio>

#include "catch.hpp"
#include "test_support.hpp"

using namespace fsiv;

TEST_CASE("Two layers at rest, density ratio 1000: no spurious current over 100 steps", "[hydrostatic]") {
  Scene sc = test::scene("two_layers_hydrostatic");
  REQUIRE(sc.fluids.size() == 2);
  REQUIRE(sc.fluids[1].density / sc.fluids[0].density == Approx(1000.0));
  Simulation sim(sc, nullptr);
  double worst = 0;
  int steps = 0;
  while (sim.time() < sc.t_end - 1e-12) {
    StepRecord r = sim.step(sim.next_dt());
    worst = std::max(worst, r.max_velocity);
    ++steps;
  }
  std::printf("hydrostatic layers: %d steps, max |u| over the run = %.3e\n", steps, worst);
  CHECK(steps == 100);
  // Measured 1.0e-14: round-off of the pressure solve at a density ratio of 1000 (its
  // CHOLMOD factor's BLAS kernels differ between CPUs, hence ten times above it).
  CHECK(worst <= 1e-13);
  // The pressure carries the weight of the column: p(bottom) - p(top) = g (rho_h + rho_l) / 2.
  const Grid& g = sim.grid();
  double jump = sim.pressure()(g.nx / 2, 0) - sim.pressure()(g.nx / 2, g.ny - 1);
  double expected = 9.81 * (1000.0 + 1.0) * 0.5 * (1.0 - g.dy);  // between the two cell centres
  CHECK(jump == Approx(expected).epsilon(0.02));
}

TEST_CASE("Open tank: an outflow top fixes p = 0 there and the layers stay at rest", "[hydrostatic][outflow]") {
  Scene sc = test::scene("two_layers_hydrostatic", {"boundary.top.type=outflow"});
  Simulation sim(sc, nullptr);
  double worst = 0;
  while (sim.time() < sc.t_end - 1e-12) worst = std::max(worst, sim.step(sim.next_dt()).max_velocity);
  const Grid& g = sim.grid();
  // From the top face (p = 0) down to the centre of the bottom cell.
  double expected = 9.81 * (1.0 * 0.5 + 1000.0 * (0.5 - 0.5 * g.dy));
  std::printf("open tank: max |u| = %.3e, p(bottom cell) = %.6f (hydrostatic %.6f)\n", worst,
              sim.pressure()(g.nx / 2, 0), expected);
  CHECK(worst <= 1e-13);  // measured 8.9e-18
  CHECK(sim.pressure()(g.nx / 2, 0) == Approx(expected).epsilon(0.01));
  CHECK(std::fabs(sim.pressure()(g.nx / 2, g.ny - 1) - 9.81 * 0.5 * g.dy) <= 0.05);
}

TEST_CASE("Open column: outflow top and bottom, the fluid falls freely (v = -g t, p = 0)", "[outflow]") {
  Scene sc = test::scene("two_layers_hydrostatic",
                         {"boundary.top.type=outflow", "boundary.bottom.type=outflow", "boundary.left.type=free_slip",
                          "boundary.right.type=free_slip", "fluids.1.density=1.0", "fluids.1.viscosity=0.01"});
  Simulation sim(sc, nullptr);
  while (sim.time() < sc.t_end - 1e-12) sim.step(sim.next_dt());
  double fall = -9.81 * sim.time();
  double err = 0;
  for (int j = 0; j <= sim.grid().ny; ++j)
    for (int i = 0; i < sim.grid().nx; ++i) err = std::max(err, std::fabs(sim.velocity().v(i, j) - fall));
  std::printf("open column: t = %.3f, v = -g t to %.3e, max |u| = %.3e, max |p| = %.3e\n", sim.time(), err,
              sim.velocity().u.max_abs(), sim.pressure().max_abs());
  CHECK(err <= 1e-10);
  CHECK(sim.velocity().u.max_abs() <= 1e-10);
  CHECK(sim.pressure().max_abs() <= 1e-8);
}
