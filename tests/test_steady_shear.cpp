// A steady shear: the Couette layer of data/scenes/couette_elastic_layer.toml under a
// top wall moving at a constant V = 1 instead of V sin(pi t). The exact steady state has
// the solid at rest, the fluid sheared at V / Lf, the traction mu_f V / Lf carried by the
// solid's shear stress G gamma (exact for a neo-Hookean solid in simple shear), so the
// interface is displaced by gamma Ls = mu_f V Ls / (Lf G) = 0.2.
//
// The solid's velocity must relax to rest exponentially (Kelvin-Voigt: the solid's
// pseudo-viscosity equals mu_f). With sigma_xy averaged to the nodes from four cells
// the shear force was blind to a velocity alternating cell by cell, and max |u| inside
// fell like 1/t instead (solid_coupling.hpp): 2.2e-5 (SLS) and 1.8e-5 (ZFM) at t = 8
// before sigma_xy was taken at the nodes.
#include <cmath>
#include <cstdio>
#include <string>

#include "catch.hpp"
#include "solid_factory.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

struct SteadyShear {
  double max_velocity_inside = 0, displacement = 0;
};

SteadyShear steady_shear(const std::string& backend, double t_end) {
  Scene sc = test::scene("couette_elastic_layer", {"grid.nx=8", "grid.ny=64", "solid.backend=" + backend,
                                                   "boundary.top.velocity=\"1\"", "time.end=" + test::num(t_end)});
  Simulation sim(sc, make_solid(sc));
  test::run_to_end(sim);
  SolidDiagnostics d = sim.solid().diagnostics(false);
  return {d.max_velocity_inside, d.max_displacement};
}

}  // namespace

TEST_CASE("Steady shear: the Couette layer comes to rest, displaced by the exact 0.2", "[sls][zfm]") {
  const double exact = 0.2;
  // bound on max |u| inside at t = 8 (V = 1), three to four decades below the 1/t creep:
  // SLS 2.2e-9 measured (1.6e-12 when its map was extended from phi_s < 0; the first
  // cells outside now keep their advected map and relax more slowly, sls/README.md);
  // ZFM keeps a slower tail near the interface (1.1e-6 measured), where sigma_xy is
  // still the average of the cells (zfm/README.md says why).
  for (auto [backend, bound] : {std::pair<const char*, double>{"sls", 1e-8}, {"zfm", 3e-6}}) {
    SteadyShear s = steady_shear(backend, 8.0);
    std::printf("steady shear (%s), 64 cells, t = 8: max |u| inside %.3e, interface displacement %.5f (exact %.1f)\n",
                backend, s.max_velocity_inside, s.displacement, exact);
    CHECK(s.max_velocity_inside < bound);
    CHECK(std::fabs(s.displacement - exact) < 0.03 * exact);
  }
}
