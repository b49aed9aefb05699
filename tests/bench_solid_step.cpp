// Benchmark of a step of the elastic-wall cavity (the paper's section 4.1) with each solid
// back-end and with no solid (the fluid alone), at 101^2, 201^2 and 401^2.
//
// Sample runs:
//   build/tests/bench_solid_step
//   build/tests/bench_solid_step --benchmark_filter='/101/'
//   build/tests/bench_solid_step --benchmark_filter='disk'
//
// The second argument of each row is the kernels' thread count (common/parallel.hpp);
// CHOLMOD and BLAS stay on one thread. Run it on an idle machine: the threads sleep when
// they wait, but a busy core still delays each join.
//
// Each row reports the step's phase split (ms per step: "solid" is the solid's advance,
// "coupling" its force on the fluid) and each back-end's own split. ZFM: node velocity
// interpolation (with its divergence-free fit), volume correction, quality check, FE
// stress, ZZ recovery, transfer to the grid (the signed distance, and with the stress
// transfer the stress at the cells; the spread transfer's forces are in "coupling"). SLS: velocity extension, its
// divergence-free fit, map advection (WENO5, RK3), map extension, the new phi_s
// (interpolation and re-initialization), and the stress (in the coupling phase). All
// rows step with dt = 1.4 / n, just under the eq. (29) elastic bound. The SLS share of
// the step over the fluid alone is the difference to the "none" row of the same size.
#include <benchmark/benchmark.h>

#include <array>
#include <utility>

#include "parallel.hpp"
#include "scene.hpp"
#include "simulation.hpp"
#include "sls_solid.hpp"
#include "solid_factory.hpp"
#include "zfm_solid.hpp"

using namespace fsiv;

namespace {

void step_rows(benchmark::State& state, const Scene& sc);

void wall_step(benchmark::State& state, const std::string& backend) {
  int n = static_cast<int>(state.range(0));
  std::string path = std::string(FSIV_SOURCE_DIR) + "/data/scenes/cavity_elastic_wall.toml";
  Scene sc = load_scene(path, {"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n),
                               "solid.backend=" + backend, "time.dt=" + std::to_string(1.4 / n)});
  step_rows(state, sc);
}

/// A soft disk of radius 0.1 in the decaying vortex of a periodic unit box
/// (disk_taylor_green.toml): the solid's band is a small part of the grid, so its cost
/// should be too.
void disk_step(benchmark::State& state, const std::string& backend) {
  int n = static_cast<int>(state.range(0));
  std::string path = std::string(FSIV_SOURCE_DIR) + "/data/scenes/disk_taylor_green.toml";
  Scene sc = load_scene(path, {"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n),
                               "solid.backend=" + backend, "solid.bodies.0.region.radius=0.1"});
  step_rows(state, sc);
}

void step_rows(benchmark::State& state, const Scene& sc) {
  set_kernel_threads(static_cast<int>(state.range(1)));
  Simulation sim(sc, make_solid(sc));
  for (int k = 0; k < 5; ++k) sim.step(sim.next_dt());  // past start-up: factors built
  const auto* zfm = dynamic_cast<const ZfmSolid*>(&sim.solid());
  const auto* sls = dynamic_cast<const SlsSolid*>(&sim.solid());
  ZfmTimings before = zfm ? zfm->timings() : ZfmTimings{};
  SlsTimings sls_before = sls ? sls->timings() : SlsTimings{};
  PhaseTimes total{};
  long steps = 0;
  for (auto _ : state) {
    StepRecord r = sim.step(sim.next_dt());
    for (int k = 0; k < phase_count; ++k) total[k] += r.phase_s[k];
    ++steps;
  }
  for (int k = 0; k < phase_count; ++k)
    if (total[k] > 0) state.counters[std::string(phase_names[k]) + "_ms"] = 1e3 * total[k] / steps;
  // A back-end's own split: counter name and the member of its timings, ms per step.
  auto report = [&](const auto& parts, const auto& now, const auto& then) {
    for (const auto& [name, member] : parts) state.counters[name] = 1e3 * (now.*member - then.*member) / steps;
  };
  using SlsPart = std::pair<const char*, double SlsTimings::*>;
  using ZfmPart = std::pair<const char*, double ZfmTimings::*>;
  static const std::array<SlsPart, 6> sls_parts{{{"sls_vel_ext_ms", &SlsTimings::velocity_extension},
                                                 {"sls_div_free_ms", &SlsTimings::divergence_free},
                                                 {"sls_advect_ms", &SlsTimings::map_advection},
                                                 {"sls_map_ext_ms", &SlsTimings::map_extension},
                                                 {"sls_phi_s_ms", &SlsTimings::signed_distance},
                                                 {"sls_stress_ms", &SlsTimings::stress}}};
  static const std::array<ZfmPart, 6> zfm_parts{{{"zfm_interp_ms", &ZfmTimings::interpolation},
                                                 {"zfm_volume_ms", &ZfmTimings::volume_correction},
                                                 {"zfm_quality_ms", &ZfmTimings::quality},
                                                 {"zfm_fe_ms", &ZfmTimings::fe_stress},
                                                 {"zfm_zz_ms", &ZfmTimings::recovery},
                                                 {"zfm_transfer_ms", &ZfmTimings::transfer}}};
  if (sls) report(sls_parts, sls->timings(), sls_before);
  if (zfm) report(zfm_parts, zfm->timings(), before);
  state.counters["Mcell_steps_per_s"] =
      benchmark::Counter(static_cast<double>(sc.grid.cell_count()) * steps / 1e6, benchmark::Counter::kIsRate);
  set_kernel_threads(1);
}

}  // namespace

// Rows: {cells across, kernel threads}. A fixed count of steps, so that the rows of one
// size time the same steps whatever their thread count: the band's cells change as the
// wall starts to move, and each change refactors the divergence-free fit's matrix.
#define FSIV_ROWS ->ArgsProduct({{101, 201, 401}, {1, 2}})->Iterations(24)->Unit(benchmark::kMillisecond)->UseRealTime()
BENCHMARK_CAPTURE(wall_step, none, std::string("none")) FSIV_ROWS;
BENCHMARK_CAPTURE(wall_step, sls, std::string("sls")) FSIV_ROWS;
BENCHMARK_CAPTURE(wall_step, zfm, std::string("zfm")) FSIV_ROWS;
BENCHMARK_CAPTURE(disk_step, none, std::string("none"))->Args({256, 1})->Args({256, 2})->Iterations(24)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(disk_step, sls, std::string("sls"))->Args({256, 1})->Args({256, 2})->Iterations(24)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(disk_step, zfm, std::string("zfm"))->Args({256, 1})->Args({256, 2})->Iterations(24)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
