// The level-set toolkit on its own: transport of Zalesak's disk and of a disk in the
// single-vortex flow (prescribed velocity, no flow solve), re-initialization, and the
// curvature of a disk and a sphere.
#include <cmath>
#include <cstdio>

#include "catch.hpp"
#include "contour.hpp"
#include "fluid_model.hpp"
#include "level_set.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

const FluidLayers& layers(const Simulation& sim) { return dynamic_cast<const FluidLayers&>(sim.fluid()); }

struct TransportError {
  double area_loss;    ///< |A(T) - A(0)| / A(0)
  double shape_error;  ///< integral |H(phi_T) - H(phi_0)| / perimeter (Enright et al. 2002), a length
  double dx;
};

/// Runs a prescribed-velocity scene whose exact final shape is its initial one.
TransportError run_and_compare(const std::string& scene, int n, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets{"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n),
                                "interface.half_width=" + test::num(1.0 / n)};
  sets.insert(sets.end(), extra.begin(), extra.end());
  Simulation sim(test::scene(scene, sets), nullptr);
  const Grid& g = sim.grid();
  const CellField initial = layers(sim).level_set(0);
  double eps = g.dx, a0 = layers(sim).tools().enclosed_volume(initial, eps);
  double perimeter = total_length(zero_contours(g, initial));
  test::run_to_end(sim);
  const CellField& final_phi = layers(sim).level_set(0);
  double diff = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      diff += std::fabs(smoothed_heaviside(final_phi(i, j), eps) - smoothed_heaviside(initial(i, j), eps)) * g.dx * g.dy;
  double a1 = layers(sim).tools().enclosed_volume(final_phi, eps);
  return {std::fabs(a1 - a0) / a0, diff / perimeter, g.dx};
}

}  // namespace

TEST_CASE("Zalesak's disk, one turn: area loss and shape error fall with h", "[level_set]") {
  TransportError c = run_and_compare("zalesak", 100), f = run_and_compare("zalesak", 200);
  std::printf("Zalesak  %5s %12s %14s %14s\n", "cells", "area loss", "shape error", "shape / dx");
  std::printf("         %5d %12.3e %14.3e %14.3f\n", 100, c.area_loss, c.shape_error, c.shape_error / c.dx);
  std::printf("         %5d %12.3e %14.3e %14.3f\n", 200, f.area_loss, f.shape_error, f.shape_error / f.dx);
  CHECK(f.area_loss < c.area_loss);
  CHECK(f.shape_error < c.shape_error);
  CHECK(f.area_loss < 5e-3);
}

TEST_CASE("Single vortex, T = 8, 128^2: the disk comes back", "[level_set]") {
  // At t = T/2 the filament is thinner than 2 dx over much of its length and a level
  // set without particles or mass correction loses it (Enright et al. 2002 show the
  // same for the level set alone). Measured: 44 % of the area, shape error 4.3 dx. The
  // bounds catch a regression; they are not an accuracy claim.
  TransportError e = run_and_compare("vortex", 128, {"interface.half_width=0.01171875"});
  std::printf("vortex 128^2, T = 8: area error %.3e, shape error %.3e (%.3f dx)\n", e.area_loss, e.shape_error,
              e.shape_error / e.dx);
  CHECK(e.area_loss < 0.5);
  CHECK(e.shape_error < 5.0 * e.dx);
}

TEST_CASE("Re-initialization: |grad phi| = 1 in the band, the zero contour stays", "[level_set]") {
  Grid g(64, 64, 0, 1, 0, 1, Coordinates::planar);
  BoundaryConditions bc(g, {});
  LevelSetTools tools(g, bc);
  const double r0 = 0.3;
  // A level set with the right zero contour and a badly wrong gradient (0.1 to 0.6).
  CellField distorted(g);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      double x = g.x_cell(i) - 0.5, y = g.y_cell(j) - 0.5;
      distorted(i, j) = (std::hypot(x, y) - r0) * (0.1 + x * x + y * y + 0.5 * (x + 0.5));
    }
  bc.fill_ghosts(distorted);
  for (bool fix : {false, true}) {
    CellField phi = distorted;
    tools.reinitialize(phi, 40, fix);
    double move = 0, worst_gradient = 0;
    for (const Polyline& l : zero_contours(g, phi))
      for (size_t k = 0; k < l.x.size(); ++k) move = std::max(move, std::fabs(std::hypot(l.x[k] - 0.5, l.y[k] - 0.5) - r0));
    for (int j = 1; j + 1 < g.ny; ++j)
      for (int i = 1; i + 1 < g.nx; ++i) {
        if (std::fabs(phi(i, j)) > 3 * g.dx) continue;
        double gx = (phi(i + 1, j) - phi(i - 1, j)) / (2 * g.dx), gy = (phi(i, j + 1) - phi(i, j - 1)) / (2 * g.dy);
        worst_gradient = std::max(worst_gradient, std::fabs(std::hypot(gx, gy) - 1.0));
      }
    std::printf("re-initialization (subcell fix %s): contour moved %.3f dx, max ||grad phi| - 1| = %.3f in |phi| < 3 dx\n",
                fix ? "on " : "off", move / g.dx, worst_gradient);
    if (!fix) {  // the default; the subcell fix is optional (level_set.hpp)
      CHECK(worst_gradient <= 0.05);
      CHECK(move < 0.1 * g.dx);
    }
  }
}

TEST_CASE("Re-initialization tolerance: a drop at rest is left alone, a stretched interface is not", "[level_set]") {
  // distance_defect measures how far phi is from a distance where the interface forces
  // read it; a scheduled re-initialization runs only above interface.reinit_tolerance.
  Grid g(64, 64, 0, 1, 0, 1, Coordinates::planar);
  BoundaryConditions bc(g, {});
  LevelSetTools tools(g, bc);
  CellField circle(g), squashed(g);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      double r = std::hypot(g.x_cell(i) - 0.5, g.y_cell(j) - 0.5) - 0.3;
      circle(i, j) = r;
      squashed(i, j) = 0.5 * r;
    }
  bc.fill_ghosts(circle);
  bc.fill_ghosts(squashed);
  const double width = 1.5 * g.dx;
  std::printf("distance defect within 1.5 dx: circle %.2e, half-slope circle %.3f\n", tools.distance_defect(circle, width),
              tools.distance_defect(squashed, width));
  CHECK(tools.distance_defect(circle, width) < 0.01);
  CHECK(tools.distance_defect(squashed, width) == Approx(0.5).margin(0.01));

  auto count = [](const std::string& scene, const std::vector<std::string>& sets) {
    Simulation sim(test::scene(scene, sets), nullptr);
    for (int k = 0; k < 200; ++k) sim.step(sim.next_dt());
    return layers(sim).reinitializations();
  };
  long at_rest = count("static_drop", {"grid.nx=32", "grid.ny=32", "interface.reinit_tolerance=0.05"});
  long stretched = count("vortex", {"grid.nx=64", "grid.ny=64", "interface.reinit_tolerance=0.05"});
  std::printf("re-initializations in 200 steps (100 scheduled): drop at rest %ld, disk in the vortex %ld\n", at_rest,
              stretched);
  CHECK(at_rest == 0);
  CHECK(stretched >= 25);  // measured 50: after each one phi is a distance again, and the next is skipped
}

TEST_CASE("Curvature of a disk and a sphere: carried to the zero contour it is 1/R across the band, second order",
          "[level_set]") {
  // phi is the exact signed distance of the static drop (R = 0.4). Read at its own level
  // set, a cell at distance d sees 1 / (R + d) per principal curvature, an O(eps / R)
  // spread; carried to the zero contour, every cell of the band sees 1 / R up to the
  // differences' O(dx^2).
  const double R = 0.4;
  for (bool axi : {false, true}) {
    double error[2][2];  // [carried][grid]
    for (int level = 0; level < 2; ++level) {
      int n = 40 << level;
      std::vector<std::string> sets{"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n)};
      if (axi)
        sets.insert(sets.end(), {"domain.coordinates=axisymmetric", "boundary.left.type=axis",
                                 "fluids.1.region.center=[0.0, 0.5]"});
      Simulation sim(test::scene("static_drop", sets), nullptr);
      const Grid& g = sim.grid();
      const CellField& phi = layers(sim).level_set(0);
      const double exact = (axi ? 2.0 : 1.0) / R;
      for (int carried = 0; carried < 2; ++carried) {
        CellField kappa(g);
        layers(sim).tools().curvature(phi, kappa, carried == 1);
        double worst = 0;
        for (int j = 0; j < g.ny; ++j)
          for (int i = 0; i < g.nx; ++i)
            if (std::fabs(phi(i, j)) < 1.5 * g.dx) worst = std::max(worst, std::fabs(kappa(i, j) / exact - 1));
        error[carried][level] = worst;
      }
    }
    std::printf("%s curvature in |phi| < 1.5 dx, max |kappa R - 1|, 40^2 and 80^2: at the cell %.2e %.2e (order %.2f), "
                "carried %.2e %.2e (order %.2f)\n",
                axi ? "sphere" : "disk", error[0][0], error[0][1], std::log2(error[0][0] / error[0][1]), error[1][0],
                error[1][1], std::log2(error[1][0] / error[1][1]));
    CHECK(error[1][0] < 0.2 * error[0][0]);
    CHECK(std::log2(error[0][0] / error[0][1]) == Approx(1.0).margin(0.3));
    CHECK(std::log2(error[1][0] / error[1][1]) > 1.7);
    CHECK(std::log2(error[1][0] / error[1][1]) < 2.6);
  }
}
