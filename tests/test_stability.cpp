// Stability on stiff and extreme cases (the droplet issue, item 3) and "a scene pays only
// for the physics it declares" (item 4).
//
// Stiff walls: the elastic-wall cavity (data/scenes/cavity_elastic_wall.toml) at 33^2
// with mu_s = 0.2 x 10 and x 100, stepped at the eq. (29) bound; the wall is loaded by
// the fluid's shear, which does not depend on mu_s once the wall is stiff, so its
// displacement scales like 1 / mu_s. ZFM runs with solid.velocity_extension = "core":
// with the default ("interface") its boundary nodes creep (zfm_solid.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <regex>
#include <sstream>

#include "cli.hpp"
#include "fluid_model.hpp"
#include "run_driver.hpp"
#include "run_file.hpp"
#include "solid_factory.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

/// Max displacement of the wall at t = 3 (the series' last value) and whether the run completed.
struct WallRun {
  double displacement = 0, stretch = 0, dt_over_bound = 0;
  std::string status;
};

WallRun stiff_wall(const std::string& backend, double mu_s) {
  std::vector<std::string> set{"grid.nx=33",    "grid.ny=33", "time.end=3", "solid.backend=" + backend,
                               "output.interval=0", "solid.bodies.0.shear_modulus=" + test::num(mu_s)};
  if (backend == "zfm") set.push_back("solid.velocity_extension=core");
  Scene sc = test::scene("cavity_elastic_wall", set);
  Simulation sim(sc, make_solid(sc));
  WallRun w;
  w.status = "completed";
  while (sim.time() < sc.t_end - 1e-12) {
    StepRecord r = sim.step(sim.next_dt());
    w.dt_over_bound = std::max(w.dt_over_bound, r.dt / r.dt_stable);
    if (!std::isfinite(r.max_velocity) || r.max_velocity > 10) {
      w.status = "blew_up";
      break;
    }
  }
  SolidDiagnostics d = sim.solid().diagnostics(false);
  w.displacement = d.max_displacement;
  w.stretch = d.max_stretch;
  return w;
}

std::string capture(const std::vector<std::string>& args, int& code, std::string& err) {
  std::stringstream out, errs;
  auto* old_out = std::cout.rdbuf(out.rdbuf());
  auto* old_err = std::cerr.rdbuf(errs.rdbuf());
  code = cli_main(args);
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  err = errs.str();
  return out.str();
}

}  // namespace

TEST_CASE("Stiff walls: stable at the eq. (29) step and the displacement scales like 1 / mu_s", "[stability]") {
  for (const std::string backend : {"sls", "zfm"}) {
    WallRun x10 = stiff_wall(backend, 2.0), x100 = stiff_wall(backend, 20.0);
    double ratio = x10.displacement / x100.displacement;
    std::printf("stiff wall %s, 33^2, t = 3: max displacement %.4e (mu_s = 2), %.4e (mu_s = 20), ratio %.3f; "
                "max stretch %.5f / %.5f; dt up to %.2f of eq. (29)\n",
                backend.c_str(), x10.displacement, x100.displacement, ratio, x10.stretch, x100.stretch,
                std::max(x10.dt_over_bound, x100.dt_over_bound));
    INFO(backend);
    CHECK(x10.status == "completed");
    CHECK(x100.status == "completed");
    CHECK(std::max(x10.dt_over_bound, x100.dt_over_bound) <= 1.0);
    CHECK(std::fabs(ratio - 10.0) <= 2.0);  // within 20 % of 10
  }
}

TEST_CASE("A time step beyond the eq. (29) bound stops with exit 3 and says so, for either back-end", "[stability]") {
  for (const std::string backend : {"sls", "zfm"}) {
    std::string dir = test::scratch_dir("dt_" + backend);
    std::string out = dir + "/run.h5", err;
    int code = 0;
    // mu_s = 20 at 33^2: the elastic bound is (dx / 3) sqrt(rho / mu_s) = 4.5e-3; 0.03 is 6.6 times it.
    capture({"run", test::scene_path("cavity_elastic_wall"), "--set", "grid.nx=33", "--set", "grid.ny=33", "--set",
             "solid.bodies.0.shear_modulus=20", "--set", "time.dt=0.03", "--set", "time.end=10", "--set",
             "solid.backend=" + backend, "--out", out, "--json"},
            code, err);
    INFO(backend << ": " << err);
    CHECK(code == exit_blew_up);
    CHECK(std::regex_search(err, std::regex(R"(warning: time\.dt = 0\.03 is 6\.6\d times the eq\. \(29\) bound)")));
    CHECK(std::regex_search(err, std::regex(R"(error: .*step \d+, t = [0-9.e+-]+: .*its solid term)")));
    REQUIRE(std::filesystem::exists(out));
    RunFile run(out);
    CHECK(run.attribute("status") == "blew_up");
    for (const std::string f : {"u", "v", "p"})
      for (double x : run.field(run.snapshot_at(-1), f).values) REQUIRE(std::isfinite(x));
  }
}

TEST_CASE("A fluid-only scene builds no solid and no level set, and its absent phases take no time", "[stability]") {
  Scene sc = test::scene("cavity_re100", {"grid.nx=16", "grid.ny=16", "time.end=0.2"});
  Simulation sim(sc, make_solid(sc));
  CHECK(sim.solid().name() == "none");
  CHECK_FALSE(sim.solid().present());
  CHECK(dynamic_cast<const SingleFluid*>(&sim.fluid()) != nullptr);
  PhaseTimes total{};
  while (sim.time() < sc.t_end - 1e-12) {
    StepRecord r = sim.step(sim.next_dt());
    for (int k = 0; k < phase_count; ++k) total[k] += r.phase_s[k];
    CHECK(r.solid.empty());
    CHECK(r.region_volumes.empty());
  }
  for (Phase p : {Phase::coupling, Phase::interfaces, Phase::solid, Phase::properties, Phase::forces}) {
    INFO(phase_names[static_cast<int>(p)]);
    CHECK(total[static_cast<int>(p)] == 0.0);
  }
  CHECK(total[static_cast<int>(Phase::advection)] > 0.0);  // cavity_re100 advects momentum
  CHECK(total[static_cast<int>(Phase::projection)] > 0.0);

  std::string out = test::scratch_dir("fluid_only") + "/run.h5";
  RunOptions opt;
  opt.out_path = out;
  Simulation again(sc, make_solid(sc));
  run_simulation(again, opt);
  RunFile run(out);
  CHECK_FALSE(run.has_series("solid_volume"));
  CHECK(run.snapshot_dataset(run.snapshot_at(-1), "solid_phi_s").empty());
  CHECK(run.series("phase_solid_s") == std::vector<double>(run.series("t").size(), 0.0));
}
