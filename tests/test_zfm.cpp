// The ZFM back-end: Zienkiewicz-Zhu recovery, the volume correction, and the scenes of
// the SLS issue (Couette sandwich, rigid motion) with solid.backend = "zfm".
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "catch.hpp"
#include "mesh_generation.hpp"
#include "patch_recovery.hpp"
#include "simulation.hpp"
#include "solid_coupling.hpp"
#include "solid_factory.hpp"
#include "test_support.hpp"
#include "volume_correction.hpp"
#include "zfm_solid.hpp"

using namespace fsiv;

namespace {

Grid unit_box(int n) { return Grid(n, n, 0.0, 1.0, 0.0, 1.0, Coordinates::planar); }

TriangleMesh disk_mesh(double h) {
  Grid g = unit_box(16);
  return mesh_region(*make_disk({0.5, 0.5}, 0.3), g, h, 25.0);
}

/// Max over nodes of |recovered - exact| and max over elements of |element value -
/// exact| over the element's nodes, for the field f sampled at the centroids.
std::array<double, 2> recovery_errors(const TriangleMesh& m, const std::function<double(double, double)>& f) {
  std::vector<double> element(m.elements());
  double raw = 0;
  for (size_t e = 0; e < m.elements(); ++e) {
    Point2 c = (m.x[m.tri[e][0]] + m.x[m.tri[e][1]] + m.x[m.tri[e][2]]) / 3.0;
    element[e] = f(c.x(), c.y());
    for (int n : m.tri[e]) raw = std::max(raw, std::fabs(element[e] - f(m.x[n].x(), m.x[n].y())));
  }
  std::vector<double> nodal = PatchRecovery(m).recover(element);
  double rec = 0;
  for (size_t n = 0; n < m.nodes(); ++n) rec = std::max(rec, std::fabs(nodal[n] - f(m.x[n].x(), m.x[n].y())));
  return {rec, raw};
}

}  // namespace

TEST_CASE("ZFM mesh: a disk meshed by CGAL keeps its area and the angle bound", "[zfm]") {
  TriangleMesh m = disk_mesh(0.02);
  double area = 0, qmin = 1;
  for (size_t e = 0; e < m.elements(); ++e) {
    area += element_geometry(m, e, false).area;
    qmin = std::min(qmin, element_quality(m, e));
  }
  std::printf("disk mesh h = 0.02: %zu nodes, %zu triangles, area error %.2e, min quality %.3f\n", m.nodes(),
              m.elements(), area / (M_PI * 0.09) - 1, qmin);
  CHECK(std::fabs(area / (M_PI * 0.09) - 1) < 2e-3);
  CHECK(qmin > 0.3);
  // A ring (a disk minus a disk) stays empty inside.
  Grid g = unit_box(16);
  TriangleMesh ring = mesh_region(*make_combination(ShapeSet::difference_of, {make_disk({0.5, 0.5}, 0.3), make_disk({0.5, 0.5}, 0.15)}), g, 0.02, 25.0);
  double ring_area = 0;
  for (size_t e = 0; e < ring.elements(); ++e) ring_area += element_geometry(ring, e, false).area;
  CHECK(std::fabs(ring_area / (M_PI * (0.09 - 0.0225)) - 1) < 3e-3);
}

TEST_CASE("ZFM re-mesh: a folded boundary with a crushed edge is made simple before CGAL sees it", "[zfm]") {
  // A square whose top edge folds over itself (points 2..5 make a bow tie) and carries
  // an edge of 1e-3; the square's corner 0 is locked, as a node on a domain side is.
  Loop loop{{0, 0}, {1, 0}, {1, 1}, {0.4, 1.2}, {0.6, 1.2}, {0.0, 1.0}, {0.0, 0.9995}};
  std::vector<bool> locked{true, false, false, false, false, false, false};
  Loop clean = clean_loop(loop, locked, 0.01);
  auto crosses = [](const Loop& l) {
    auto orient = [](const Point2& p, const Point2& q, const Point2& r) {
      return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
    };
    const size_t n = l.size();
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 2; j < n; ++j) {
        if ((j + 1) % n == i) continue;
        const Point2 &a = l[i], &b = l[i + 1], &c = l[j], &d = l[(j + 1) % n];
        if (orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0) return true;
      }
    return false;
  };
  REQUIRE(crosses(loop));
  CHECK_FALSE(crosses(clean));
  // the crushed edge's second node and the fold's two nodes are gone: the square is left
  REQUIRE(clean.size() == 4);
  CHECK(clean[0] == Point2(0, 0));
  CHECK(clean[3] == Point2(0, 1));
  double shortest = 1e9;
  for (size_t k = 0; k < clean.size(); ++k) shortest = std::min(shortest, (clean[k] - clean[(k + 1) % clean.size()]).norm());
  CHECK(shortest >= 0.01);
}

TEST_CASE("ZFM re-mesh: a crease the deformation made is cut off, a corner the shape has at rest stays", "[zfm]") {
  // A circle of 32 nodes (edges 0.059) at rest; now node 8 is pushed 0.075 inward, its
  // neighbours 7 and 9 left where they were: corners at 7 and 9 that turn 55 degrees more
  // than at rest (the droplet's dented pole). A square's corners turn 90 degrees at rest
  // and as much now.
  Loop circle, dented;
  for (int k = 0; k < 32; ++k) {
    const double a = 2 * M_PI * k / 32;
    circle.emplace_back(0.3 * std::cos(a), 0.3 * std::sin(a));
  }
  dented = circle;
  dented[8] *= 0.75;
  Loop reference = circle;
  std::vector<bool> locked(32, false);
  cut_creases(dented, reference, locked, M_PI / 4, 0.1);
  CHECK(dented.size() == 30);
  CHECK(reference.size() == dented.size());
  CHECK(locked.size() == dented.size());
  CHECK(std::find(dented.begin(), dented.end(), circle[8] * 0.75) != dented.end());  // the dent itself is concave
  CHECK(std::find(dented.begin(), dented.end(), circle[7]) == dented.end());
  CHECK(std::find(dented.begin(), dented.end(), circle[9]) == dented.end());

  Loop square{{0, 0}, {0.05, 0}, {0.05, 0.05}, {0, 0.05}}, square_reference = square;
  std::vector<bool> free(4, false);
  cut_creases(square, square_reference, free, M_PI / 4, 0.1);
  CHECK(square.size() == 4);
  // the same crease on a node held by a domain side stays
  Loop held = circle, held_reference = circle;
  held[8] *= 0.75;
  std::vector<bool> lock(32, false);
  lock[7] = lock[9] = true;
  cut_creases(held, held_reference, lock, M_PI / 4, 0.1);
  CHECK(held.size() == 32);
}

TEST_CASE("ZFM re-mesh: a folded transferred reference is smoothed until no element is stretched past the limit", "[zfm]") {
  const Loop square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  TriangleMesh m = mesh_loops({square}, [](const Point2&) { return true; }, 0.1, 20);
  std::vector<std::array<bool, 2>> fixed(m.nodes(), {false, false});
  for (size_t n = 0; n < m.nodes(); ++n)
    if (std::min({m.x[n].x(), m.x[n].y(), 1 - m.x[n].x(), 1 - m.x[n].y()}) < 1e-12) fixed[n] = {true, true};
  struct Fold {
    double stretch = 1;
    int inverted = 0;
  };
  auto measure = [&] {
    Fold f;
    for (size_t e = 0; e < m.elements(); ++e) {
      ElementStrain st = element_strain(m, e, false);
      const Eigen::Matrix2d B = st.A * st.A.transpose();
      f.stretch = std::max(f.stretch, principal_stretch(B(0, 0), B(0, 1), B(1, 1)));
      f.inverted += st.A(0, 0) * st.A(1, 1) - st.A(0, 1) * st.A(1, 0) <= 0;
    }
    return f;
  };
  CHECK(smooth_folded_reference(m, fixed, false, 3.0, 50) == 0);  // nothing folded: nothing moves
  // A fold: the node nearest the centre was given a reference point 0.38 away (3.8
  // elements), as a transfer across a folded old mesh does: its elements are inverted
  // or stretched against their reference.
  size_t c = 0;
  for (size_t n = 0; n < m.nodes(); ++n)
    if ((m.x[n] - Point2(0.5, 0.5)).norm() < (m.x[c] - Point2(0.5, 0.5)).norm()) c = n;
  m.X[c] += Point2(0.35, 0.15);
  const std::vector<Point2> before = m.X;
  const Fold folded = measure();
  const int moves = smooth_folded_reference(m, fixed, false, 3.0, 50);
  const Fold after = measure();
  std::printf("folded reference: %d elements inverted, max stretch %.2f -> %d, %.2f after %d node moves\n", folded.inverted,
              folded.stretch, after.inverted, after.stretch, moves);
  CHECK(folded.inverted > 0);
  CHECK(moves > 0);
  CHECK(after.inverted == 0);
  CHECK(after.stretch <= 3.0);
  for (size_t n = 0; n < m.nodes(); ++n) {
    if (fixed[n][0]) CHECK(m.X[n] == before[n]);                          // held nodes stay
    if ((m.x[n] - m.x[c]).norm() > 0.4) CHECK((m.X[n] - before[n]).norm() == 0.0);  // far nodes stay
  }
}

TEST_CASE("ZZ recovery: exact for a linear field, one order above the element values for a quadratic", "[zfm]") {
  auto linear = [](double x, double y) { return 1.5 - 2.0 * x + 0.7 * y; };
  auto quadratic = [](double x, double y) { return std::sin(2 * x) * std::cos(3 * y) + x * y; };
  CHECK(recovery_errors(disk_mesh(0.05), linear)[0] < 1e-12);
  std::array<double, 2> coarse = recovery_errors(disk_mesh(0.04), quadratic), fine = recovery_errors(disk_mesh(0.02), quadratic);
  double rec_order = test::order(coarse[0], fine[0]), raw_order = test::order(coarse[1], fine[1]);
  std::printf("ZZ on a smooth field: recovered %.3e -> %.3e (order %.2f), element %.3e -> %.3e (order %.2f)\n", coarse[0],
              fine[0], rec_order, coarse[1], fine[1], raw_order);
  CHECK(fine[0] < 0.25 * fine[1]);
  CHECK(rec_order > raw_order + 0.5);
}

TEST_CASE("Volume correction: a dilated mesh returns to det A = 1, and an area-preserving one is left alone", "[zfm]") {
  TriangleMesh m = disk_mesh(0.03);
  std::vector<std::array<bool, 2>> free(m.nodes(), {false, false});
  for (size_t n = 0; n < m.nodes(); ++n) {  // a non-uniform dilation, up to 3 % in area
    Point2 d = m.X[n] - Point2(0.5, 0.5);
    m.x[n] = m.X[n] + 0.015 * d * (1 + d.x());
  }
  VolumeCorrectionReport rep = correct_volume(m, free, false, VolumeMeasure::element);
  std::printf("dilation: ||det A - 1|| %.3e -> %.3e in %d iterations, max correction %.3e\n", rep.initial_error,
              rep.final_error, rep.iterations, rep.max_displacement);
  CHECK(rep.initial_error > 1e-2);
  CHECK(rep.final_error < 1e-10);

  TriangleMesh s = disk_mesh(0.03);  // a simple shear keeps every element's area
  for (size_t n = 0; n < s.nodes(); ++n) s.x[n] = s.X[n] + Point2(0.3 * s.X[n].y(), 0.0);
  CHECK(correct_volume(s, free, false, VolumeMeasure::element).max_displacement < 1e-13);

  // A small divergence-free displacement (from a stream function): its P1 interpolant
  // changes the element areas only by the interpolation error, so the correction must
  // be a small fraction of the displacement and shrink as the mesh is refined. (The
  // max over the nodes shrinks at order about 0.7 here, measured, slower than the O(h)
  // of the interior estimate: the largest corrections sit at the boundary.)
  std::vector<double> ratio;
  for (double h : {0.04, 0.02, 0.01}) {
    TriangleMesh w = disk_mesh(h);
    std::vector<std::array<bool, 2>> none(w.nodes(), {false, false});
    const double a = 1e-3;
    double moved = 0;
    for (size_t n = 0; n < w.nodes(); ++n) {
      double x = w.X[n].x(), y = w.X[n].y();
      Point2 d(a * M_PI * std::sin(M_PI * x) * std::cos(M_PI * y), -a * M_PI * std::cos(M_PI * x) * std::sin(M_PI * y));
      w.x[n] = w.X[n] + d;
      moved = std::max(moved, d.norm());
    }
    VolumeCorrectionReport wr = correct_volume(w, none, false, VolumeMeasure::element);
    std::printf("divergence-free displacement %.2e, h = %.2f: correction %.2e\n", moved, h, wr.max_displacement);
    ratio.push_back(wr.max_displacement / moved);
  }
  for (size_t k = 0; k < ratio.size(); ++k) {
    CHECK(ratio[k] < 0.05);
    if (k > 0) CHECK(ratio[k] < 0.8 * ratio[k - 1]);
  }
}

TEST_CASE("ZFM volume from det A: a uniform dilation reads the same change from the mesh and from its elements", "[zfm]") {
  // x = x_c + (X - x_c) / (1 - c): det A = (1 - c)^-d on every element (d = 3 on the axis),
  // exact for linear triangles, so both figures are the change to round-off.
  const double c = 0.05;
  for (bool axi : {false, true}) {
    Scene sc = parse_scene(test::body_in_box_scene("zfm", axi), axi ? "sphere.toml" : "disk.toml");
    const double xc = axi ? 0.0 : 0.5, exact = std::pow(1 - c, axi ? -3 : -2) - 1, k = 1 / (1 - c) - 1;
    ZfmSolid s(sc);
    s.set_displacement(0, [&](double X, double Y) { return std::array<double, 2>{k * (X - xc), k * (Y - 0.5)}; });
    SolidDiagnostics d = s.diagnostics(false);
    std::printf("%s dilation by %.2f: volume change %.12f, from det A %.12f, exact %.12f\n",
                axi ? "axisymmetric" : "planar", c, d.volume_change, d.volume_change_det, exact);
    CHECK(std::fabs(d.volume_change - exact) <= 1e-12);
    CHECK(std::fabs(d.volume_change_det - exact) <= 1e-12);
  }
}

TEST_CASE("ZFM Couette sandwich: within 2 % of V at 64 cells", "[zfm]") {
  auto e64 = test::couette_errors(64, "zfm");
  std::printf("Couette sandwich (ZFM), 64 cells: |u - u_exact|max / V = %.4f at t = 4, %.4f at t = 4.8\n", e64[0], e64[1]);
  CHECK(e64[0] <= 0.02);
  CHECK(e64[1] <= 0.02);
}

TEST_CASE("ZFM with the paper's stress transfer: the Couette sandwich within 2 % of V at 64 cells", "[zfm]") {
  // The default is the spread transfer with the divergence-free fit; the paper's path
  // keeps the same bound.
  auto e = test::couette_errors(64, "zfm", 0.5, {"solid.zfm.transfer=\"stress\""});
  std::printf("Couette sandwich (ZFM, stress), 64 cells: |u - u_exact|max / V = %.4f at t = 4, %.4f at t = 4.8\n", e[0],
              e[1]);
  CHECK(e[0] <= 0.02);
  CHECK(e[1] <= 0.02);
}

TEST_CASE("ZFM elastic-wall cavity, 33^2 to t = 40: the divergence-free fit of the node velocity slows the wall's creep",
          "[zfm]") {
  // zfm/README.md: fitted (the default, 2 cells) the nodes' velocity is divergence-free
  // where they read the extension, and the volume correction no longer cancels a flow
  // through the surface each step. Measured: max |u| in the wall at t = 40 3.86e-5 with
  // the fit, 6.69e-5 without (4.9e-4 with the stress transfer); at 101^2 and t = 69.6,
  // 1.0e-5 against 4.6e-5 (zfm/README.md).
  auto final_creep = [](const std::string& fit) {
    Scene sc = test::scene("cavity_elastic_wall", {"grid.nx=33", "grid.ny=33", "time.end=40", "solid.backend=zfm",
                                                   "solid.bodies.0.zfm.divergence_free_outside=" + fit});
    Simulation sim(sc, make_solid(sc));
    StepRecord r;
    while (sim.time() < sc.t_end - 1e-9) r = sim.step(sim.next_dt());
    return r.solid_at(SolidColumn::max_velocity_inside);
  };
  double fitted = final_creep("2"), unfitted = final_creep("0");
  std::printf("cavity 33^2, ZFM: max |u| in the wall at t = 40: %.3e with the fit, %.3e without\n", fitted, unfitted);
  CHECK(fitted < 5e-5);
  CHECK(fitted < 0.7 * unfitted);
}

TEST_CASE("ZFM Couette sandwich: order >= 0.9 from 64 to 128 cells", "[zfm][long]") {
  // The error sits at the interface and changes sign as the layer oscillates, so at one
  // instant it can be near a zero: at t = 4.8 it read 1.4e-4 at 64 cells (4.6e-4 at 4.6,
  // 9.4e-4 at 4.2), and the ratio of two such values is not the scheme's order. Its
  // largest over t in [3.6, 4.8], every 0.2, is.
  const std::vector<double> times{3.6, 3.8, 4.0, 4.2, 4.4, 4.6, 4.8};
  const std::vector<double> e64 = test::couette_error_history(64, "zfm", times);
  const std::vector<double> e128 = test::couette_error_history(128, "zfm", times);
  std::printf("Couette sandwich (ZFM), |u - u_exact|max / V\n      t     64 cells    128 cells   order\n");
  for (size_t k = 0; k < times.size(); ++k)
    std::printf("  %5.1f    %.3e    %.3e   %.3f\n", times[k], e64[k], e128[k], test::order(e64[k], e128[k]));
  const double worst64 = *std::max_element(e64.begin(), e64.end()), worst128 = *std::max_element(e128.begin(), e128.end());
  std::printf("  largest  %.3e    %.3e   %.3f\n", worst64, worst128, test::order(worst64, worst128));
  CHECK(test::order(worst64, worst128) >= 0.9);
  CHECK(test::order(worst64, worst128) <= 2.5);
}

namespace {

/// Max |sigma| / mu_s over one turn of the rigid rotation at each grid; the area drift
/// at the end of each is checked.
std::vector<double> rotation_stress(const std::vector<int>& grids) {
  std::vector<double> worst;
  for (int n : grids) {
    test::RigidMotion m = test::rigid_rotation("zfm", n);
    worst.push_back(m.max_stress);
    CHECK(std::fabs(m.final_drift) <= 1e-3);
  }
  return worst;
}

}  // namespace

TEST_CASE("ZFM rigid rotation: no stress, no area drift over one turn (32 and 64 cells)", "[zfm]") {
  auto worst = rotation_stress({32, 64});
  CHECK(worst[1] <= 1e-2);
  CHECK(worst[1] < worst[0]);
}

TEST_CASE("ZFM rigid rotation: the issue's bound at 128 cells", "[zfm][long]") {
  auto worst = rotation_stress({64, 128});
  CHECK(worst[1] <= 1e-2);
  CHECK(worst[1] < worst[0]);
}
