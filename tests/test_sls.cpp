// The SLS back-end: the exact periodic state of the Couette sandwich
// (data/scenes/couette_elastic_layer.toml; Sugiyama et al. 2011), the two coupling
// forms, rigid rotation (data/scenes/disk_rigid_rotation.toml) and the elastic-wall cavity.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "boundary.hpp"
#include "catch.hpp"
#include "divergence_free_band.hpp"
#include "level_set.hpp"
#include "sls_solid.hpp"
#include "solid_factory.hpp"
#include "test_support.hpp"

using namespace fsiv;

TEST_CASE("SLS Couette sandwich: within 2 % of V at 64 cells, order >= 0.9 to 128", "[sls]") {
  auto e64 = test::couette_errors(64, "sls"), e128 = test::couette_errors(128, "sls");
  std::printf("Couette sandwich (SLS)  cells   t = 4     t = 4.8   (|u - u_exact|max / V)\n");
  std::printf("                          64  %.4f    %.4f\n", e64[0], e64[1]);
  std::printf("                         128  %.4f    %.4f\n", e128[0], e128[1]);
  std::printf("observed order               %.3f     %.3f\n", test::order(e64[0], e128[0]), test::order(e64[1], e128[1]));
  for (int k = 0; k < 2; ++k) {
    CHECK(e64[k] <= 0.02);
    CHECK(test::order(e64[k], e128[k]) >= 0.9);
  }
}

TEST_CASE("SLS coupling: conservative div(chi sigma) and eq. 4 + eq. 20 agree to the discretization order", "[sls]") {
  // The smoothed model is held fixed (eps = 0.05 on every grid): with eps a fixed number
  // of cells the discrete grad H and delta(phi) grad phi differ by a fixed fraction (18 %
  // of the force at eps = 1.5 dx, measured), which no refinement removes.
  std::vector<double> diff;
  for (int n : {32, 64, 128}) {
    std::string text = R"(
[domain]
x = [0.0, 1.0]
y = [0.0, 1.0]
[grid]
nx = )" + std::to_string(n) + "\nny = " + std::to_string(n) + R"(
[[fluids]]
density = 1.0
viscosity = 1.0
[boundary]
left = { type = "no_slip" }
right = { type = "no_slip" }
bottom = { type = "no_slip" }
top = { type = "no_slip" }
[interface]
half_width = 0.05
[solid]
backend = "sls"
[[solid.bodies]]
region = { type = "disk", center = [0.5, 0.5], radius = 0.25 }
shear_modulus = 1.0
[time]
end = 1.0
)";
    auto field = [](double x, double y) {
      return std::array<double, 2>{0.03 * std::sin(M_PI * x) * std::sin(2 * M_PI * y), 0.02 * std::cos(M_PI * x) * std::sin(M_PI * y)};
    };
    Scene conservative = parse_scene(text, "disk.toml"), split = parse_scene(text, "disk.toml", {"solid.coupling=split"});
    SlsSolid a(conservative), b(split);
    a.set_displacement(0, field);
    b.set_displacement(0, field);
    const Grid& g = conservative.grid;
    VelocityField vel(g), fa(g), fb(g);
    CellField p(g), rho(g, 1.0);
    FluidState state{g, vel, p, rho, 0.0};
    a.add_coupling_force(state, fa);
    b.add_coupling_force(state, fb);
    double d = 0, norm = 0;
    for (int j = 0; j < fa.u.nj(); ++j)
      for (int i = 1; i + 1 < fa.u.ni(); ++i) {
        d += std::fabs(fa.u(i, j) - fb.u(i, j)) * g.dx * g.dy;
        norm += std::fabs(fa.u(i, j)) * g.dx * g.dy;
      }
    for (int j = 1; j + 1 < fa.v.nj(); ++j)
      for (int i = 0; i < fa.v.ni(); ++i) {
        d += std::fabs(fa.v(i, j) - fb.v(i, j)) * g.dx * g.dy;
        norm += std::fabs(fa.v(i, j)) * g.dx * g.dy;
      }
    std::printf("coupling forms, %3d^2: L1 |f_cons - f_split| = %.3e (L1 |f| = %.3e)\n", n, d, norm);
    diff.push_back(d / norm);
  }
  for (size_t k = 1; k < diff.size(); ++k) {
    std::printf("  order of the difference %.3f\n", test::order(diff[k - 1], diff[k]));
    CHECK(test::order(diff[k - 1], diff[k]) >= 0.8);
  }
}

TEST_CASE("SLS rigid rotation: the stress falls at second order from 32 to 64 cells", "[sls]") {
  auto coarse = test::rigid_rotation("sls", 32), fine = test::rigid_rotation("sls", 64);
  double p = test::order(coarse.max_stress, fine.max_stress);
  std::printf("  order of max |sigma| %.3f\n", p);
  CHECK(p >= 1.5);
  CHECK(p <= 3.0);
}

TEST_CASE("SLS divergence-free band: the fitted velocity has no node divergence and leaves rigid motion alone", "[sls]") {
  // A disk (radius 0.25) in a walled unit box at 64^2. The fluid's faces come from the
  // node differences of a stream function, so they are discretely divergence-free; the
  // cells outside get a velocity with a dilation added, as a linear extension of a
  // converging flow would. The fit must keep the cells inside, remove the node divergence
  // in the band (it is O(1) before), and change nothing when the extension is the fluid's
  // own linear field (rigid rotation).
  Scene sc = parse_scene(test::body_in_box_scene("sls", false), "disk.toml");
  const Grid& g = sc.grid;
  BoundaryConditions bc(g, sc.boundary);
  const double outside = 5.0, h = g.min_spacing();
  CellField phi_s(g);
  for_each_cell(g, [&](int i, int j) { phi_s(i, j) = std::hypot(g.x_cell(i) - 0.5, g.y_cell(j) - 0.5) - 0.25; });
  auto faces_from = [&](const std::function<double(double, double)>& psi) {
    VelocityField vel(g);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i <= g.nx; ++i) vel.u(i, j) = (psi(g.x_node(i), g.y_node(j + 1)) - psi(g.x_node(i), g.y_node(j))) / g.dy;
    for (int j = 0; j <= g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) vel.v(i, j) = -(psi(g.x_node(i + 1), g.y_node(j)) - psi(g.x_node(i), g.y_node(j))) / g.dx;
    return vel;
  };
  auto node_divergence = [&](const CellField& uc, const CellField& vc, int i, int j) {
    return (uc(i, j - 1) + uc(i, j) - uc(i - 1, j - 1) - uc(i - 1, j)) / (2 * g.dx) +
           (vc(i - 1, j) + vc(i, j) - vc(i - 1, j - 1) - vc(i, j - 1)) / (2 * g.dy);
  };
  // The largest node divergence over the nodes whose four cells are all within the band.
  auto band_divergence = [&](const CellField& uc, const CellField& vc) {
    double m = 0;
    for (int j = 1; j < g.ny; ++j)
      for (int i = 1; i < g.nx; ++i) {
        bool in = true;
        for (int c = 0; c < 4; ++c) in = in && phi_s(i - 1 + c % 2, j - 1 + c / 2) < outside * h;
        if (in) m = std::max(m, std::fabs(node_divergence(uc, vc, i, j)));
      }
    return m;
  };

  // A swirl that vanishes on the walls: psi = sin^2(pi x) sin^2(pi y) / pi.
  VelocityField swirl = faces_from([](double x, double y) { return std::pow(std::sin(M_PI * x) * std::sin(M_PI * y), 2) / M_PI; });
  CellField uc(g), vc(g);
  cell_velocity(g, swirl, uc, vc);
  for_each_cell(g, [&](int i, int j) {
    if (phi_s(i, j) < 0) return;
    uc(i, j) += 0.3 * (g.x_cell(i) - 0.5);
    vc(i, j) += 0.3 * (g.y_cell(j) - 0.5);
  });
  const CellField u0 = uc, v0 = vc;
  const double before = band_divergence(uc, vc);
  make_band_divergence_free(g, bc, swirl, phi_s, outside, uc, vc);
  const double after = band_divergence(uc, vc);
  double moved_inside = 0, moved_beyond = 0;
  for_each_cell(g, [&](int i, int j) {
    double d = std::hypot(uc(i, j) - u0(i, j), vc(i, j) - v0(i, j));
    if (phi_s(i, j) < 0) moved_inside = std::max(moved_inside, d);
    if (phi_s(i, j) >= outside * h) moved_beyond = std::max(moved_beyond, d);
  });
  std::printf("divergence-free band: max node divergence in the band %.3e before, %.3e after\n", before, after);
  // The faces of the cells inside are fitted with weight 1e6, not imposed: what is left is
  // of the order of 1e-6 of the misfit (measured 2.9e-7 of the divergence before).
  CHECK(before > 0.1);
  CHECK(after <= 1e-6 * before);
  CHECK(moved_inside == 0.0);
  CHECK(moved_beyond == 0.0);

  // Rigid rotation: the extension is the fluid's own linear field, which the fit keeps.
  VelocityField rotation = faces_from([](double x, double y) { return -0.5 * ((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5)); });
  for_each_cell(g, [&](int i, int j) {
    uc(i, j) = -(g.y_cell(j) - 0.5);
    vc(i, j) = g.x_cell(i) - 0.5;
  });
  const CellField ur = uc, vr = vc;
  make_band_divergence_free(g, bc, rotation, phi_s, outside, uc, vc);
  double change = 0;
  for_each_cell(g, [&](int i, int j) { change = std::max(change, std::hypot(uc(i, j) - ur(i, j), vc(i, j) - vr(i, j))); });
  std::printf("divergence-free band: rigid rotation changed by %.3e\n", change);
  CHECK(change <= 1e-9);
}

TEST_CASE("SLS rigid rotation: no stress, no area drift at 128 cells", "[sls][long]") {
  auto coarse = test::rigid_rotation("sls", 64), fine = test::rigid_rotation("sls", 128);
  CHECK(fine.max_stress <= 1e-2);
  CHECK(fine.max_stress < coarse.max_stress);
  CHECK(std::fabs(fine.final_drift) <= 1e-3);
}

namespace {

/// The elastic-wall cavity to t = 69.6 with SLS: the largest max |u| inside the wall
/// after t = 40 (the paper's steady state holds from there), and the volume change at
/// the end.
void check_wall_at_rest(const std::vector<std::string>& sets) {
  Scene sc = test::scene("cavity_elastic_wall", sets);
  Simulation sim(sc, make_solid(sc));
  double late = 0;
  while (sim.time() < sc.t_end - 1e-12) {
    StepRecord r = sim.step(sim.next_dt());
    if (sim.time() > 40) late = std::max(late, r.solid_at(SolidColumn::max_velocity_inside));
  }
  SolidDiagnostics d = sim.solid().diagnostics(false);
  std::printf("elastic wall %d^2, t = %.1f: max |u| inside %.3e, at most %.3e after t = 40 (paper < 3e-5), "
              "volume change %.3e (paper < 8e-4)\n",
              sc.grid.nx, sim.time(), d.max_velocity_inside, late, d.volume_change);
  CHECK(late < 3e-5);
  CHECK(d.max_velocity_inside < 3e-5);
  CHECK(std::fabs(d.volume_change) < 8e-4);
}

}  // namespace

TEST_CASE("SLS elastic wall in the cavity, 51^2: at rest after t = 40 as the paper has it", "[sls]") {
  check_wall_at_rest({"grid.nx=51", "grid.ny=51"});
}

TEST_CASE("SLS elastic wall in the cavity: the paper's steady state and volume change", "[sls][long]") {
  check_wall_at_rest({});
}

TEST_CASE("SLS volume from det A: a uniform dilation reads the same change from H(phi_s) and from det A", "[sls]") {
  // xi = c (x - x_c): X = x_c + (1 - c)(x - x_c), det A = (1 - c)^-d, d = 2 planar, 3 on
  // the axis (the hoop stretch r / R = 1 / (1 - c)); a translation changes neither.
  // (On the 51^2 cavity the two agree too, +0.164 % and +0.170 % at t = 69.6: the drift
  // is the map dilating in the interface band, not the interface leaving the material.)
  const double c = 0.05;
  for (bool axi : {false, true}) {
    Scene sc = parse_scene(test::body_in_box_scene("sls", axi), axi ? "sphere.toml" : "disk.toml");
    const double xc = axi ? 0.0 : 0.5, exact = std::pow(1 - c, axi ? -3 : -2) - 1;
    SlsSolid s(sc);
    s.set_displacement(0, [&](double x, double y) { return std::array<double, 2>{c * (x - xc), c * (y - 0.5)}; });
    SolidDiagnostics d = s.diagnostics(false);
    std::printf("%s dilation by %.2f: volume change from H %.5f, from det A %.5f, exact %.5f\n",
                axi ? "axisymmetric" : "planar", c, d.volume_change, d.volume_change_det, exact);
    // H(phi_s) carries the smoothed interface's curvature error (1.6e-3 and 3.1e-3 of the
    // change, measured); central differences of a linear map are exact.
    CHECK(std::fabs(d.volume_change - exact) <= 5e-3 * exact);
    CHECK(std::fabs(d.volume_change_det - exact) <= 1e-9);
    s.set_displacement(0, [&](double, double) { return std::array<double, 2>{axi ? 0.0 : 0.03, 0.03}; });
    d = s.diagnostics(false);
    std::printf("  translated: from H %.2e, from det A %.2e\n", d.volume_change, d.volume_change_det);
    CHECK(std::fabs(d.volume_change) <= 1e-3);
    CHECK(std::fabs(d.volume_change_det) <= 1e-3);
  }
}

TEST_CASE("SLS across a periodic seam: a disk placed across it keeps its whole area and stays stress-free", "[sls]") {
  // The resting shape is sampled as the union of its periodic images; sampled once, a
  // disk centred 0.1 from the seam lost the part beyond it, and its cut edge blew the run
  // up by t = 0.47 (data/scenes/disk_wall_gap.toml with the disk at (0.1, 0.5)).
  Scene sc = test::scene("disk_wall_gap", {"solid.bodies.0.region.center=[0.0, 0.5]", "output.interval=0"});
  Scene centred = test::scene("disk_wall_gap", {"solid.bodies.0.region.center=[1.0, 0.5]", "output.interval=0"});
  SlsSolid across(sc), inside(centred);
  const double a = across.diagnostics(false).volume, b = inside.diagnostics(false).volume;
  std::printf("disk across the seam: area %.6f, the same disk away from it %.6f\n", a, b);
  CHECK(std::fabs(a - b) <= 1e-9 * b);  // the same cells, half of them beyond the seam
  CHECK(across.diagnostics(false).max_stress <= 1e-12);
}

TEST_CASE("SLS volume correction: the disk carried past a moving wall keeps its area to 1e-6", "[sls]") {
  // data/scenes/disk_wall_gap.toml (a one-cell gap at 64 cells across) with the
  // defaults: the interface is moved back to the initial area after each step, so what is
  // left is the one Newton step's error (measured 6.7e-8 at most). Without the correction
  // the area drifts by 0.42 % (sls/README.md).
  Scene sc = test::scene("disk_wall_gap", {"output.interval=0"});
  Simulation sim(sc, make_solid(sc));
  double drift = 0;
  while (sim.time() < sc.t_end - 1e-9) {
    StepRecord r = sim.step(sim.next_dt());
    REQUIRE(r.max_velocity < 10);
    drift = std::max(drift, std::abs(r.solid_at(SolidColumn::volume_change)));
  }
  std::printf("disk past a moving wall with the volume correction: area drift %.3g at most\n", drift);
  CHECK(drift <= 1e-6);
}
