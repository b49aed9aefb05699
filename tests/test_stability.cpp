// Stability on stiff and extreme cases (the droplet issue, item 3) and "a scene pays only
// for the physics it declares" (item 4).
//
// Stiff walls: the elastic-wall cavity (data/scenes/cavity_elastic_wall.toml) at 33^2
// with mu_s = 0.2 x 10 and x 100, stepped at the eq. (29) bound; the wall is loaded by
// the fluid's shear, which does not depend on mu_s once the wall is stiff, so its
// displacement scales like 1 / mu_s. Both back-ends must show it at 33^2; ZFM at 51^2
// to t = 10 is the long test below (x 1000 is in data/gates/stability.toml).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <regex>
#include <sstream>

#include "catch.hpp"
#include "cli.hpp"
#include "couette_sandwich.hpp"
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

WallRun stiff_wall(const std::string& backend, double mu_s, int cells = 33, double t_end = 3,
                   const std::vector<std::string>& extra = {}) {
  std::vector<std::string> set{"grid.nx=" + std::to_string(cells), "grid.ny=" + std::to_string(cells),
                               "time.end=" + test::num(t_end), "solid.backend=" + backend, "output.interval=0",
                               "solid.bodies.0.shear_modulus=" + test::num(mu_s)};
  set.insert(set.end(), extra.begin(), extra.end());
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

TEST_CASE("Stiff walls, ZFM at 51^2 to t = 10: the displacement scales like 1 / mu_s", "[stability][long]") {
  WallRun x10 = stiff_wall("zfm", 2.0, 51, 10), x100 = stiff_wall("zfm", 20.0, 51, 10);
  double ratio = x10.displacement / x100.displacement;
  std::printf("stiff wall zfm, 51^2, t = 10: max displacement %.4e, %.4e, ratio %.3f\n", x10.displacement,
              x100.displacement, ratio);
  CHECK(x10.status == "completed");
  CHECK(x100.status == "completed");
  CHECK(std::fabs(ratio - 10.0) <= 2.0);
}

TEST_CASE("A time step beyond the eq. (29) bound stops with exit 3 and says so, for either back-end", "[stability]") {
  for (const std::string backend : {"sls", "zfm"}) {
    std::string dir = test::scratch_dir("dt_" + backend);
    std::string out = dir + "/run.h5", err;
    int code = 0;
    // mu_s = 20 at 33^2: the elastic bound is (dx / 3) sqrt(rho / mu_s) = 4.5e-3; 0.03 is 6.6 times it.
    test::capture({"run", test::scene_path("cavity_elastic_wall"), "--set", "grid.nx=33", "--set", "grid.ny=33", "--set",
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

/// The Couette sandwich with a solid layer `thick` of `cells` cells: max |u - u_exact|
/// over the column at t = 4 and 4.8, relative to the solid's own signature there,
/// max |u_exact - u_fluid| (u_fluid: the same column with G = 0, all fluid). 1 means the
/// solid's effect is not resolved at all.
double thin_layer_error(const std::string& backend, int cells, int thick) {
  const double Ls = static_cast<double>(thick) / cells;
  Scene sc = test::scene("couette_elastic_layer", {"grid.ny=" + std::to_string(cells), "grid.nx=4", "solid.backend=" + backend,
                                                   "solid.bodies.0.region.point=[0.0, " + test::num(Ls) + "]"});
  Simulation sim(sc, make_solid(sc));
  CouetteSandwich exact, fluid;
  exact.Ls = fluid.Ls = Ls;
  exact.Lf = fluid.Lf = 1.0 - Ls;
  fluid.G = 0.0;
  double worst = 0;
  for (double t_check : {4.0, 4.8}) {
    while (sim.time() < t_check - 1e-12) sim.step(std::min(sim.next_dt(), t_check - sim.time()));
    double err = 0, signature = 0;
    for (int j = 0; j < sim.grid().ny; ++j) {
      double y = sim.grid().y_cell(j), ue = exact.velocity(y, sim.time());
      err = std::max(err, std::fabs(sim.velocity().u(0, j) - ue));
      signature = std::max(signature, std::fabs(ue - fluid.velocity(y, sim.time())));
    }
    worst = std::max(worst, err / signature);
  }
  return worst;
}

TEST_CASE("Extreme deformation: the soft disk in shear, 64 x 32, reaches t = 4 stretched as simple shear does, for either back-end",
          "[stability]") {
  // data/scenes/disk_soft_shear.toml: mu_s = mu_f / 100, so the disk deforms nearly as
  // the fluid does, and simple shear to gamma = 4 stretches it by 4.2. By t = 3.3 it is a
  // ribbon two to five cells thick; SLS's map tore at its tips there until a cell outside
  // was let come nearer the solid by a quarter cell a step, not a whole one
  // (sls_solid.cpp). Measured: stretch at t = 4 SLS 4.90, ZFM 5.02. Volume drift is in
  // data/gates/stability.toml (SLS +3.2 %, over its 1 % gate; ZFM 1e-11).
  for (const std::string backend : {"sls", "zfm"}) {
    Scene sc = test::scene("disk_soft_shear", {"grid.nx=64", "grid.ny=32", "output.interval=0", "solid.backend=" + backend});
    Simulation sim(sc, make_solid(sc));
    bool completed = true;
    while (sim.time() < sc.t_end - 1e-9) {
      StepRecord r = sim.step(sim.next_dt());
      if (!std::isfinite(r.max_velocity) || r.max_velocity > sc.max_velocity) {
        completed = false;
        std::printf("soft disk %s: stopped at t = %.2f (max |u| = %.3g)\n", backend.c_str(), r.t, r.max_velocity);
        break;
      }
    }
    const double stretch = sim.solid().diagnostics(false).max_stretch;
    std::printf("soft disk %s, 64 x 32: t = %.2f, largest stretch %.3f (simple shear: 4.2)\n", backend.c_str(),
                sim.time(), stretch);
    INFO(backend);
    CHECK(completed);
    CHECK(stretch >= 3.0);
    CHECK(stretch <= 6.0);
  }
}

TEST_CASE("Near a wall: a soft disk carried within a cell of a moving lid, 64^2, completes for either back-end",
          "[stability]") {
  // data/scenes/disk_lid_cavity.toml: the disk's top comes within a cell of the lid from
  // t = 4.8 to 5. SLS blew up there at t = 5.04 while the divergence-free fit held a
  // wall's face beside a cell outside to the wall's zero flux: the gap's velocity was then
  // fixed by the fluid's, sheared by the lid (divergence_free_band.hpp). Measured: SLS
  // area drift 0.28 % at most, ZFM 5.7e-5; the interface's nearest to the lid 1.56 dx
  // and 1.26 dx (the cell-centre phi_s of the top row plus half a cell).
  for (const std::string backend : {"sls", "zfm"}) {
    Scene sc = test::scene("disk_lid_cavity", {"output.interval=0", "solid.backend=" + backend});
    Simulation sim(sc, make_solid(sc));
    bool completed = true;
    double drift = 0, nearest = 1.0;
    while (sim.time() < sc.t_end - 1e-9) {
      StepRecord r = sim.step(sim.next_dt());
      if (!std::isfinite(r.max_velocity) || r.max_velocity > 10) {
        completed = false;
        std::printf("disk by the lid %s: stopped at t = %.2f (max |u| = %.3g)\n", backend.c_str(), r.t, r.max_velocity);
        break;
      }
      drift = std::max(drift, std::abs(r.solid_at(SolidColumn::volume_change)));
      CellField phi(sc.grid);
      sim.solid().signed_distance(phi);
      for (int i = 0; i < sc.grid.nx; ++i) nearest = std::min(nearest, phi(i, sc.grid.ny - 1) + 0.5 * sc.grid.dy);
    }
    std::printf("disk by the lid %s, 64^2: t = %.2f, area drift %.3g at most, nearest the lid %.2f dx\n",
                backend.c_str(), sim.time(), drift, nearest / sc.grid.dy);
    INFO(backend);
    CHECK(completed);
    CHECK(drift <= 5e-3);
    CHECK(nearest < 2.0 * sc.grid.dy);  // the case does bring the disk within two cells of the lid
    CHECK(nearest > 0.0);               // and the solid does not cross it
  }
}

TEST_CASE("Thin solids: the Couette sandwich with a layer 2, 4 and 8 cells thick", "[stability]") {
  // 32 cells across. The interface is smeared over 2 eps = 3 cells, so a layer of 2 cells
  // is all mixture zone: its error, relative to what the solid changes in the flow, is
  // the largest, and falls as the layer thickens (measured: SLS 0.100, 0.056, 0.033;
  // ZFM 0.045, 0.027, 0.018).
  const int cells = 32;
  for (const std::string backend : {"sls", "zfm"}) {
    std::array<double, 3> e{};
    int k = 0;
    for (int thick : {2, 4, 8}) e[k++] = thin_layer_error(backend, cells, thick);
    std::printf("thin layer %s, 32 cells: error / solid signature = %.3f (2 cells), %.3f (4), %.3f (8)\n",
                backend.c_str(), e[0], e[1], e[2]);
    INFO(backend);
    CHECK(e[2] <= 0.1);  // 8 cells: the solid's effect within 10 %
    CHECK(e[0] > e[1]);
    CHECK(e[1] > e[2]);
  }
}

TEST_CASE("Axisymmetric rigid translation along the axis: no stress and no volume drift, for either back-end",
          "[stability]") {
  // A sphere of radius 0.2 centred on the axis at z = 0.6, carried down at 0.1 for 2 time
  // units (6.4 cells at 32^2): the hoop stretch r / R stays 1 and no stress may appear.
  for (const std::string backend : {"sls", "zfm"}) {
    Scene sc = test::scene("disk_rigid_rotation",
                           {"domain.coordinates=axisymmetric", "boundary.left.type=axis", "solid.bodies.0.region.center=[0.0, 0.6]",
                            "prescribed.u=\"0\"", "prescribed.v=\"-0.1\"", "grid.nx=32", "grid.ny=32", "time.end=2",
                            "solid.backend=" + backend});
    Simulation sim(sc, make_solid(sc));
    test::RigidMotion m = test::rigid_motion(sim);
    const double stress = m.max_stress, drift = m.max_drift;
    SolidDiagnostics d = sim.solid().diagnostics(false);
    std::printf("axisymmetric translation %s, 32^2: max |sigma| / mu_s = %.3e, volume drift %.3e, displacement %.4f\n",
                backend.c_str(), stress, drift, d.max_displacement);
    INFO(backend);
    // Measured: SLS 1.16e-3 and 3.7e-8 (its map's advection error), ZFM 2.7e-10 and 8.8e-14
    // (round-off, the bound ten times above it as its node count grows).
    const bool sls = backend == "sls";
    CHECK(stress <= (sls ? 5e-3 : 3e-9));
    CHECK(drift <= (sls ? 3e-7 : 1e-12));
    CHECK(d.max_displacement == Approx(0.2).epsilon(0.02));
  }
}

TEST_CASE("Planar rigid translation across a periodic box: no stress and no area drift, for either back-end",
          "[stability]") {
  // The disk of radius 0.2 carried at (1, 1) for one time unit, once across the periodic
  // unit box in each direction: the map is a shift, so no stress may appear.
  for (const std::string backend : {"sls", "zfm"}) {
    Scene sc = test::scene("disk_rigid_rotation",
                           {"boundary.left.type=periodic", "boundary.right.type=periodic", "boundary.bottom.type=periodic",
                            "boundary.top.type=periodic", "prescribed.u=\"1\"", "prescribed.v=\"1\"", "grid.nx=64",
                            "grid.ny=64", "time.end=1", "solid.backend=" + backend});
    Simulation sim(sc, make_solid(sc));
    test::RigidMotion m = test::rigid_motion(sim);
    const double stress = m.max_stress, drift = m.max_drift;
    std::printf("planar translation %s, 64^2: max |sigma| / mu_s = %.3e, area drift %.3e\n", backend.c_str(), stress,
                drift);
    INFO(backend);
    // Measured: SLS 5.5e-4 and 5.5e-9 (its map's advection error), ZFM 3.4e-8 and 3.2e-12.
    const bool sls = backend == "sls";
    CHECK(stress <= (sls ? 3e-3 : 3e-7));
    CHECK(drift <= (sls ? 5e-8 : 3e-11));
  }
}

TEST_CASE("The droplet case without the sphere builds no solid", "[stability]") {
  Scene sc = test::scene("droplet_pool_sphere", {"grid.nx=20", "grid.ny=50", "interface.half_width=8",
                                                 "solid.backend=none", "time.end=0.5"});
  Simulation sim(sc, make_solid(sc));
  CHECK(sim.solid().name() == "none");
  CHECK_FALSE(sim.solid().present());
  CHECK(sim.fluid().has_interfaces());
  StepRecord r = sim.step(sim.next_dt());
  CHECK(r.solid.empty());
  CHECK(r.phase_s[static_cast<int>(Phase::solid)] == 0.0);
  CHECK(r.phase_s[static_cast<int>(Phase::coupling)] == 0.0);
  CHECK(r.phase_s[static_cast<int>(Phase::interfaces)] > 0.0);
}

namespace {

// The max water velocity over the droplet case, run to its end with one back-end.
struct DropletCurve {
  std::vector<double> t, umax;
  double volume_change = 0;
  bool completed = true;

  // The largest max velocity within [t0, t1] and its time.
  std::pair<double, double> peak(double t0, double t1) const {
    std::pair<double, double> best{0.0, 0.0};
    for (size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t0 && t[k] <= t1 && umax[k] > best.first) best = {umax[k], t[k]};
    return best;
  }
};

DropletCurve droplet_curve(const std::string& backend, const std::vector<std::string>& grid) {
  std::vector<std::string> sets = grid;
  sets.push_back("solid.backend=" + backend);
  Scene sc = test::scene("droplet_pool_sphere", sets);
  Simulation sim(sc, make_solid(sc));
  DropletCurve c;
  while (sim.time() < sc.t_end - 1e-9) {
    StepRecord r;
    try {
      r = sim.step(sim.next_dt());
    } catch (const std::exception& e) {  // a failed re-mesh, a non-finite solve
      c.completed = false;
      std::printf("droplet %s: stopped at t = %.2f us: %s\n", backend.c_str(), sim.time(), e.what());
      break;
    }
    if (!std::isfinite(r.max_velocity) || r.max_velocity > 100) {
      c.completed = false;
      std::printf("droplet %s: stopped at t = %.2f us (max |u| = %.3g m/s)\n", backend.c_str(), r.t, r.max_velocity);
      break;
    }
    c.t.push_back(r.t);
    c.umax.push_back(r.max_velocity);
    c.volume_change = std::max(c.volume_change, std::fabs(r.solid_at(SolidColumn::volume_change)));
  }
  return c;
}

}  // namespace

TEST_CASE("The droplet case, coarse: both back-ends complete and their curves agree within 1 % before the pinch-off",
          "[stability][long]") {
  // dx = 1.6 um (50 x 125), eps = 3.2 um, to t = 70 us: the issue's coarse acceptance.
  const std::vector<std::string> coarse{"grid.nx=50", "grid.ny=125", "interface.half_width=3.2"};
  DropletCurve sls = droplet_curve("sls", coarse), zfm = droplet_curve("zfm", coarse);
  // Up to 55 us, before the pinch-off, the gap measures how the two solids differ (0.3 to
  // 0.5 % at time.cfl 1 down to 0.125). At about 58 us the draining neck pinches off onto
  // the sphere's top, and the max velocity's spikes there move with the time step by as
  // much as with the back-end (data/README.md): over the pinch-off the gap is reported,
  // not bounded (the SLS issue withdrew its pointwise 10 %).
  const double before_pinch_off = 55.0;
  double worst = 0, worst_before = 0, worst_t = 0, worst_sls = 0, worst_zfm = 0;
  for (size_t k = 0, m = 0; k < sls.t.size(); ++k) {
    while (m + 1 < zfm.t.size() && zfm.t[m + 1] < sls.t[k]) ++m;
    if (m + 1 >= zfm.t.size()) break;
    double a = (sls.t[k] - zfm.t[m]) / (zfm.t[m + 1] - zfm.t[m]);
    double uz = (1 - a) * zfm.umax[m] + a * zfm.umax[m + 1];
    double gap = std::fabs(sls.umax[k] - uz) / std::max(sls.umax[k], uz);
    if (sls.t[k] <= before_pinch_off) worst_before = std::max(worst_before, gap);
    if (gap <= worst) continue;
    worst = gap;
    worst_t = sls.t[k];
    worst_sls = sls.umax[k];
    worst_zfm = uz;
  }
  std::printf("droplet, coarse: sphere volume change SLS %.3e, ZFM %.3e; max-velocity curves differ by %.1f %% to "
              "%.0f us, by up to %.1f %% over the run (at %.2f us: SLS %.2f, ZFM %.2f m/s)\n",
              sls.volume_change, zfm.volume_change, 100 * worst_before, before_pinch_off, 100 * worst, worst_t, worst_sls,
              worst_zfm);
  CHECK(sls.completed);
  CHECK(zfm.completed);
  // Measured 2.2e-6 (SLS, its volume correction) and 2.9e-4 (ZFM, across its re-meshes).
  CHECK(sls.volume_change < 2e-5);
  CHECK(zfm.volume_change < 2e-3);
  CHECK(worst_before <= 0.01);
}

TEST_CASE("The droplet case at dx = 0.8 um: the pinch-off's two velocity peaks agree within 1 %", "[stability][long]") {
  // 100 x 250, eps = 1.6 um, to t = 70 us; about 14 minutes a back-end. The draining neck
  // pinches off onto the sphere at about 56.4 us and again at about 60.5 us
  // (data/README.md); each pinch-off drives the max water velocity to a peak, 15.9 and
  // 18.7 m/s. Measured: 0.26 % and 2.1 % apart, so the second check does not hold yet.
  const std::vector<std::string> fine{"grid.nx=100", "grid.ny=250", "interface.half_width=1.6"};
  DropletCurve sls = droplet_curve("sls", fine), zfm = droplet_curve("zfm", fine);
  CHECK(sls.completed);
  CHECK(zfm.completed);
  CHECK(sls.volume_change < 1e-2);
  CHECK(zfm.volume_change < 1e-2);
  for (auto [t0, t1] : {std::pair{55.0, 58.0}, std::pair{59.0, 62.5}}) {
    auto [us, ts] = sls.peak(t0, t1);
    auto [uz, tz] = zfm.peak(t0, t1);
    const double gap = std::fabs(us - uz) / std::max(us, uz);
    std::printf("droplet, dx = 0.8 um, peak in [%.1f, %.1f] us: SLS %.3f m/s at %.2f, ZFM %.3f at %.2f: %.2f %% apart "
                "(sphere volume change SLS %.2e, ZFM %.2e)\n",
                t0, t1, us, ts, uz, tz, 100 * gap, sls.volume_change, zfm.volume_change);
    CHECK(us > 10.0);  // a pinch-off peak, not the drop's 4 m/s before it
    CHECK(gap <= 0.01);
  }
}
