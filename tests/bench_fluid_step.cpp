// Benchmark of the shared fluid step (lid-driven cavity, Re = 100) and of the
// constant-coefficient pressure Poisson solve alone, at 128^2, 256^2 and 512^2.
//
// Sample runs:
//   build/tests/bench_fluid_step
//   build/tests/bench_fluid_step --benchmark_filter=256
//
// Each fluid-step row reports the per-phase split (ms per step) as counters and the
// throughput in cell-steps per second; the Poisson rows are one solve, by CHOLMOD with
// its factor reused and by fast transforms (separable_solver.hpp, what the step uses
// here), the figures the step is measured against.
#include <benchmark/benchmark.h>

#include "scene.hpp"
#include "solid_factory.hpp"
#include "simulation.hpp"

using namespace fsiv;

namespace {

Scene cavity(int n) {
  std::string path = std::string(FSIV_SOURCE_DIR) + "/data/scenes/cavity_re100.toml";
  return load_scene(path, {"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n), "time.steady_tol=0"});
}

void fluid_step(benchmark::State& state) {
  int n = static_cast<int>(state.range(0));
  Simulation sim(cavity(n), nullptr);
  for (int k = 0; k < 20; ++k) sim.step(sim.next_dt());  // past start-up: factors built, dt settled
  PhaseTimes total{};
  long steps = 0;
  for (auto _ : state) {
    StepRecord r = sim.step(sim.next_dt());
    for (int k = 0; k < phase_count; ++k) total[k] += r.phase_s[k];
    ++steps;
  }
  for (int k = 0; k < phase_count; ++k)
    if (total[k] > 0) state.counters[std::string(phase_names[k]) + "_ms"] = 1e3 * total[k] / steps;
  state.counters["Mcell_steps_per_s"] =
      benchmark::Counter(static_cast<double>(n) * n * steps / 1e6, benchmark::Counter::kIsRate);
}

void poisson_solve(benchmark::State& state, bool transforms) {
  int n = static_cast<int>(state.range(0));
  Scene sc = cavity(n);
  BoundaryConditions bc(sc.grid, sc.boundary);
  MacOperators ops(sc.grid, bc);
  SpdSolver solver("benchmark Poisson");
  if (transforms) solver.set_block_shape({n, n});
  solver.set_matrix(ops.projection_matrix(ops.layout().face_volume().cwiseInverse()));
  Vector b = Vector::LinSpaced(sc.grid.cell_count(), -1.0, 1.0);
  Vector x = Vector::Zero(b.size());
  b.array() -= b.mean();
  solver.solve(b, x);  // analyse + factor once, or plan the transforms
  if (solver.uses_transforms() != transforms) state.SkipWithError("the solver is not the one asked for");
  for (auto _ : state) {
    solver.solve(b, x);
    benchmark::DoNotOptimize(x.data());
  }
}

}  // namespace

BENCHMARK(fluid_step)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(poisson_solve, cholmod, false)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(poisson_solve, transforms, true)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
