// Benchmark of a step of the elastic-wall cavity (the paper's section 4.1) with each solid
// back-end and with no solid (the fluid alone), at 101^2, 201^2 and 401^2.
//
// Sample runs:
//   build/tests/bench_solid_step
//   build/tests/bench_solid_step --benchmark_filter='/101'
//
// Each row reports the step's phase split (ms per step: "solid" is the solid's advance,
// "coupling" its force on the fluid) and, for ZFM, its own split: node
// velocity interpolation, volume correction, quality check, FE stress, ZZ recovery,
// transfer to the grid (signed distance and stress at the cells). All rows step with
// dt = 1.4 / n, just under the eq. (29) elastic bound. The SLS share of the
// step over the fluid alone is the difference to the "none" row of the same size.
#include <benchmark/benchmark.h>

#include "scene.hpp"
#include "simulation.hpp"
#include "solid_factory.hpp"
#include "zfm_solid.hpp"

using namespace fsiv;

namespace {

void wall_step(benchmark::State& state, const std::string& backend) {
  int n = static_cast<int>(state.range(0));
  std::string path = std::string(FSIV_SOURCE_DIR) + "/data/scenes/cavity_elastic_wall.toml";
  Scene sc = load_scene(path, {"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n),
                               "solid.backend=" + backend, "time.dt=" + std::to_string(1.4 / n)});
  Simulation sim(sc, make_solid(sc));
  for (int k = 0; k < 5; ++k) sim.step(sim.next_dt());  // past start-up: factors built
  const auto* zfm = dynamic_cast<const ZfmSolid*>(&sim.solid());
  ZfmTimings before = zfm ? zfm->timings() : ZfmTimings{};
  PhaseTimes total{};
  long steps = 0;
  for (auto _ : state) {
    StepRecord r = sim.step(sim.next_dt());
    for (int k = 0; k < phase_count; ++k) total[k] += r.phase_s[k];
    ++steps;
  }
  for (int k = 0; k < phase_count; ++k)
    if (total[k] > 0) state.counters[std::string(phase_names[k]) + "_ms"] = 1e3 * total[k] / steps;
  if (zfm) {
    const ZfmTimings& t = zfm->timings();
    auto per_step = [&](double now, double then) { return 1e3 * (now - then) / steps; };
    state.counters["zfm_interp_ms"] = per_step(t.interpolation, before.interpolation);
    state.counters["zfm_volume_ms"] = per_step(t.volume_correction, before.volume_correction);
    state.counters["zfm_quality_ms"] = per_step(t.quality, before.quality);
    state.counters["zfm_fe_ms"] = per_step(t.fe_stress, before.fe_stress);
    state.counters["zfm_zz_ms"] = per_step(t.recovery, before.recovery);
    state.counters["zfm_transfer_ms"] = per_step(t.transfer, before.transfer);
  }
}

}  // namespace

BENCHMARK_CAPTURE(wall_step, none, std::string("none"))->Arg(101)->Arg(201)->Arg(401)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(wall_step, sls, std::string("sls"))->Arg(101)->Arg(201)->Arg(401)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(wall_step, zfm, std::string("zfm"))->Arg(101)->Arg(201)->Arg(401)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
