// The kernels' threads change the speed, not the result: the same scene stepped on one
// and on two threads gives the same bits (common/parallel.hpp: no parallel loop
// reduces or shares a cell between iterations). Every loop is split here, however few
// cells it has (a run splits only loops of min_parallel_cells or more).
//
// The scene: a soft disk carried past a moving wall through a gap of one cell
// (data/scenes/disk_wall_gap.toml), at a quarter of its resolution and for 40 steps, with
// each solid back-end: it exercises the extensions, the map's advection, the
// re-initialization and the stress near a wall.
#include <omp.h>

#include <cstdio>
#include <set>

#include "catch.hpp"
#include "parallel.hpp"
#include "solid_factory.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

struct Stepped {
  VelocityField velocity;
  CellField phi_s;
};

Stepped step_with(int threads, const std::string& backend) {
  set_kernel_threads(threads, 1);  // every loop split, however small
  Scene sc = test::scene("disk_wall_gap", {"solid.backend=" + backend, "grid.nx=64", "grid.ny=32",
                                           "solid.bodies.0.region.center=[0.5, 0.76875]"});
  Simulation sim(sc, make_solid(sc));
  for (int k = 0; k < 40; ++k) sim.step(sim.next_dt());
  Stepped s{sim.velocity(), CellField(sc.grid)};
  sim.solid().signed_distance(s.phi_s);
  set_kernel_threads(1);
  return s;
}

template <class Field>
double largest_difference(const Field& a, const Field& b) {
  double d = 0;
  for (int j = 0; j < a.nj(); ++j)
    for (int i = 0; i < a.ni(); ++i) d = std::max(d, std::fabs(a(i, j) - b(i, j)));
  return d;
}

}  // namespace

TEST_CASE("Threads: one and two kernel threads step a scene to the same bits, SLS and ZFM") {
  // The loops do split: two blocks run on two threads (else the comparison is empty).
  set_kernel_threads(2, 1);
  std::vector<int> who(2, -1);
  parallel_for(2, min_parallel_cells(), [&](std::ptrdiff_t k) { who[static_cast<size_t>(k)] = omp_get_thread_num(); });
  set_kernel_threads(1);
  REQUIRE(std::set<int>(who.begin(), who.end()).size() == 2);
  for (const std::string backend : {"sls", "zfm"}) {
    const Stepped one = step_with(1, backend), two = step_with(2, backend);
    const double du = largest_difference(one.velocity.u, two.velocity.u);
    const double dv = largest_difference(one.velocity.v, two.velocity.v);
    const double dphi = largest_difference(one.phi_s, two.phi_s);
    std::printf("%s: 1 against 2 threads after 40 steps: |du| %.1e, |dv| %.1e, |dphi_s| %.1e\n", backend.c_str(), du,
                dv, dphi);
    CHECK(du == 0.0);
    CHECK(dv == 0.0);
    CHECK(dphi == 0.0);
  }
}
