// The energy check of the solid coupling (data/scenes/disk_taylor_green.toml): a soft
// disk in a decaying Taylor-Green vortex. With no source of energy, kinetic plus elastic
// energy can only decay; a coupling that creates energy shows up as a rise.
#include <algorithm>
#include <cstdio>

#include "catch.hpp"
#include "solid_factory.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

struct EnergyHistory {
  double initial = 0, worst_rise = 0, peak_elastic = 0, final_elastic = 0, final_kinetic = 0;
};

EnergyHistory energy_history(const std::string& backend) {
  Scene sc = test::scene("disk_taylor_green", {"solid.backend=" + backend});
  Simulation sim(sc, make_solid(sc));
  EnergyHistory h;
  h.initial = sim.kinetic_energy() + sim.solid().diagnostics(false).elastic_energy;
  double lowest = h.initial;
  while (sim.time() < sc.t_end - 1e-12) {
    StepRecord r = sim.step(sim.next_dt());
    double elastic = r.solid_at(SolidColumn::elastic_energy), total = r.kinetic_energy + elastic;
    h.worst_rise = std::max(h.worst_rise, total - lowest);  // any rise above the lowest level so far
    lowest = std::min(lowest, total);
    h.peak_elastic = std::max(h.peak_elastic, elastic);
    h.final_elastic = elastic;
    h.final_kinetic = r.kinetic_energy;
  }
  std::printf("%s: E0 = %.5e, largest rise %.2e of E0, elastic peak %.3e, at t = 2: elastic %.3e, kinetic %.3e\n",
              backend.c_str(), h.initial, h.worst_rise / h.initial, h.peak_elastic, h.final_elastic, h.final_kinetic);
  return h;
}

void check(const EnergyHistory& h) {
  CHECK(h.worst_rise <= 1e-12 * h.initial);  // round-off only: measured 0 for both back-ends
  CHECK(h.peak_elastic > 1e-3 * h.initial);       // the disk takes up energy ...
  CHECK(h.final_elastic < 0.5 * h.peak_elastic);  // ... and gives it back
}

}  // namespace

TEST_CASE("Energy, ZFM: kinetic plus elastic energy never rises in a decaying vortex", "[energy][zfm]") {
  check(energy_history("zfm"));
}

TEST_CASE("Energy, SLS: kinetic plus elastic energy never rises in a decaying vortex", "[energy][sls]") {
  check(energy_history("sls"));
}
