#include "zfm_solid.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "divergence_free_band.hpp"
#include "force_spreading.hpp"
#include "mesh_generation.hpp"
#include "parallel.hpp"
#include "phase_timer.hpp"
#include "patch_recovery.hpp"
#include "restart_state.hpp"

namespace fsiv {
namespace {

double segment_distance(const Point2& p, const Point2& a, const Point2& b) {
  Point2 ab = b - a;
  double l2 = ab.squaredNorm();
  double s = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - a - s * ab).norm();
}

}  // namespace

ZfmSolid::ZfmSolid(const Scene& scene)
    : grid_(scene.grid), bc_(scene.grid, scene.boundary), tools_(grid_, bc_), eps_(scene.interface_half_width),
      settings_(settings_as<ZfmSettings>(scene.solid_settings)), h_(settings_.mesh_size * scene.grid.min_spacing()),
      split_coupling_(scene.solid_coupling == "split") {
  if (split_coupling_ && grid_.axisymmetric())
    throw SceneError(scene.file, 0, "solid.coupling", "the split form is planar only; use \"conservative\"");
  if (split_coupling_ && settings_.transfer == "spread")
    throw SceneError(scene.file, 0, "solid.coupling",
                     "the split form takes the stress; solid.zfm.transfer = \"spread\" carries nodal forces instead");
  for (const SolidBodySpec& spec : scene.solid_bodies) {
    Body b{spec, settings_as<ZfmBodySettings>(spec.settings), {}, {}, {}, VolumeCorrector(0.02 * h_, VolumeMeasure::nodal), {}, 0, 0, CellField(grid_), CellStress(grid_), {}, {}, {}, 0, 0, 0, 0, {}, {}};
    try {
      b.mesh = mesh_region(*spec.region, grid_, h_, settings_.min_angle);
    } catch (const std::runtime_error& e) {
      throw SceneError(scene.file, 0, "solid.bodies." + spec.name + ".region", e.what());
    }
    set_topology(b);
    refresh(b);
    b.volume0 = body_volume(b);
    bodies_.push_back(std::move(b));
  }
}

double ZfmSolid::max_stable_dt(const CellField& density) const {
  double dt = std::numeric_limits<double>::infinity();
  for (const Body& b : bodies_) {
    const double rho = min_density_in_solid(grid_, b.phi_s, eps_, density, b.spec.density);
    dt = std::min(dt, elastic_dt(grid_.min_spacing(), rho, b.spec.shear_modulus));
  }
  return dt;
}

std::array<bool, 2> ZfmSolid::held(unsigned bits) const {
  // A node on a no-slip wall is held in both coordinates; on a free-slip wall or the axis
  // in the normal one; on a periodic or outflow side it is free.
  std::array<bool, 2> fixed{false, false};
  for (Side s : all_sides()) {
    if (!(bits & (1u << static_cast<int>(s)))) continue;
    BoundaryKind k = bc_.side(s).kind;
    int normal = (s == Side::left || s == Side::right) ? 0 : 1;
    if (k == BoundaryKind::no_slip || k == BoundaryKind::moving_wall) fixed = {true, true};
    if (k == BoundaryKind::free_slip || k == BoundaryKind::axis) fixed[normal] = true;
  }
  return fixed;
}

std::vector<std::array<bool, 2>> ZfmSolid::held_coordinates(const TriangleMesh& m) const {
  std::vector<std::array<bool, 2>> fixed(m.nodes());
  for (size_t n = 0; n < m.nodes(); ++n) fixed[n] = held(m.side[n]);
  return fixed;
}

std::vector<Point2> ZfmSolid::image_shifts(const TriangleMesh& m) const {
  // Every periodic copy of the mesh that overlaps the domain: a body sheared across a
  // periodic side can travel more than one period (the Couette sandwich's top does).
  Point2 lo = m.x.front(), hi = m.x.front();
  for (const Point2& p : m.x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  auto range = [](bool periodic, double a, double b, double lo_m, double hi_m) {
    std::vector<double> out{0.0};
    if (!periodic) return out;
    const double L = b - a;
    out.clear();
    for (long k = static_cast<long>(std::floor((a - hi_m) / L)); k <= static_cast<long>(std::ceil((b - lo_m) / L)); ++k)
      out.push_back(k * L);
    return out;
  };
  std::vector<Point2> shifts;
  for (double ox : range(bc_.periodic_x(), grid_.x0, grid_.x1(), lo.x(), hi.x()))
    for (double oy : range(bc_.periodic_y(), grid_.y0, grid_.y1(), lo.y(), hi.y())) shifts.emplace_back(ox, oy);
  return shifts;
}

Point2 ZfmSolid::velocity_at(const CellField& uc, const CellField& vc, const Point2& p) const {
  return interpolate_cell_velocity(cell_stencil(grid_, bc_, p), uc, vc);
}

void ZfmSolid::set_topology(Body& b) const {
  b.edges = boundary_edges(b.mesh);
  b.around = node_elements(b.mesh);
  b.corrector.reset();
}

void ZfmSolid::refresh(Body& b) {
  update_signed_distance(b);
  update_stress(b);
}

void ZfmSolid::update_signed_distance(Body& b) {
  Stopwatch sw(timings_.transfer);
  const Grid& g = grid_;
  const TriangleMesh& m = b.mesh;
  const double band = 2 * eps_ + 4 * std::max(g.dx, g.dy);
  CellField& phi = b.phi_s;
  phi.fill(band);
  const auto& edges = b.edges;
  const std::vector<Point2> shifts = image_shifts(m);
  for (const auto& e : edges) {
    if (m.side[e[0]] & m.side[e[1]]) continue;  // on a domain side: not a solid-fluid interface
    for (const Point2& shift : shifts) {
      Point2 a = m.x[e[0]] + shift, c = m.x[e[1]] + shift;
      int i0 = std::max(0, static_cast<int>(std::floor((std::min(a.x(), c.x()) - band - g.x0) / g.dx)));
      int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((std::max(a.x(), c.x()) + band - g.x0) / g.dx)));
      int j0 = std::max(0, static_cast<int>(std::floor((std::min(a.y(), c.y()) - band - g.y0) / g.dy)));
      int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((std::max(a.y(), c.y()) + band - g.y0) / g.dy)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          phi(i, j) = std::min(phi(i, j), segment_distance(Point2(g.x_cell(i), g.y_cell(j)), a, c));
    }
  }
  // Inside where a cell centre lies in a triangle (of any periodic image): the same
  // cells the stress transfer fills. (A crossing-parity test failed where the two seams
  // of a body across a periodic side were split at different points: a sliver between
  // the images read as outside.)
  b.covering.assign(static_cast<size_t>(g.nx) * g.ny, {-1, {0, 0, 0}});
  b.node_covering.assign(static_cast<size_t>(g.nx + 1) * (g.ny + 1), {-1, {0, 0, 0}});
  for (size_t e = 0; e < m.elements(); ++e) {
    const auto& t = m.tri[e];
    for (const Point2& shift : shifts) {
      Point2 lo = m.x[t[0]].cwiseMin(m.x[t[1]]).cwiseMin(m.x[t[2]]) + shift;
      Point2 hi = m.x[t[0]].cwiseMax(m.x[t[1]]).cwiseMax(m.x[t[2]]) + shift;
      int i0 = std::max(0, static_cast<int>(std::ceil((lo.x() - g.x0) / g.dx - 0.5)));
      int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((hi.x() - g.x0) / g.dx - 0.5)));
      int j0 = std::max(0, static_cast<int>(std::ceil((lo.y() - g.y0) / g.dy - 0.5)));
      int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((hi.y() - g.y0) / g.dy - 0.5)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          auto l = barycentric(m, e, Point2(g.x_cell(i), g.y_cell(j)) - shift);
          if (std::min({l[0], l[1], l[2]}) < -1e-9) continue;
          b.covering[static_cast<size_t>(j) * g.nx + i] = {static_cast<int>(e), l};
          phi(i, j) = -std::abs(phi(i, j));
        }
      int n0 = std::max(0, static_cast<int>(std::ceil((lo.x() - g.x0) / g.dx)));
      int n1 = std::min(g.nx, static_cast<int>(std::floor((hi.x() - g.x0) / g.dx)));
      int m0 = std::max(0, static_cast<int>(std::ceil((lo.y() - g.y0) / g.dy)));
      int m1 = std::min(g.ny, static_cast<int>(std::floor((hi.y() - g.y0) / g.dy)));
      for (int j = m0; j <= m1; ++j)
        for (int i = n0; i <= n1; ++i) {
          auto l = barycentric(m, e, Point2(g.x_node(i), g.y_node(j)) - shift);
          if (std::min({l[0], l[1], l[2]}) < -1e-9) continue;
          b.node_covering[static_cast<size_t>(j) * (g.nx + 1) + i] = {static_cast<int>(e), l};
        }
    }
  }
}

void ZfmSolid::update_stress(Body& b) {
  const TriangleMesh& m = b.mesh;
  const bool axi = grid_.axisymmetric();
  const double mu = b.spec.shear_modulus;
  std::array<std::vector<double>, 4> element;
  for (auto& c : element) c.resize(m.elements());
  {
    Stopwatch sw(timings_.fe_stress);
    for (size_t e = 0; e < m.elements(); ++e) {
      ElementStrain s = element_strain(m, e, axi);
      Eigen::Matrix2d AAt = s.A * s.A.transpose();
      element[0][e] = mu * (AAt(0, 0) - 1);
      element[1][e] = mu * (AAt(1, 1) - 1);
      element[2][e] = mu * AAt(0, 1);
      element[3][e] = axi ? mu * (s.hoop * s.hoop - 1) : 0.0;
    }
  }
  {
    Stopwatch sw(timings_.recovery);
    if (b.zz) b.zz->update(m, b.around, b.edges);
    else b.zz.emplace(m, b.around, b.edges);
    b.nodal_stress.assign(m.nodes(), {0, 0, 0, 0});
    for (int c = 0; c < (axi ? 4 : 3); ++c) {  // planar: no hoop stress
      std::vector<double> nodal = b.zz->recover(element[c]);
      for (size_t n = 0; n < m.nodes(); ++n) b.nodal_stress[n][c] = nodal[n];
    }
  }
  // The spread transfer takes its forces from the elements (force_spreading.hpp); the
  // recovered nodal stress is then for the diagnostics and snapshots only.
  if (settings_.transfer == "spread") return;
  Stopwatch sw(timings_.transfer);
  const Grid& g = grid_;
  CellStress& s = b.cell_stress;
  for (CellField* f : {&s.xx, &s.yy, &s.xy, &s.tt}) f->fill(0.0);
  std::array<CellField*, 4> comp{&s.xx, &s.yy, &s.xy, &s.tt};
  // Component c of the recovered stress at barycentric l of element e (P1).
  auto sample = [&](int e, const std::array<double, 3>& l, int c) {
    const auto& t = m.tri[static_cast<size_t>(e)];
    return l[0] * b.nodal_stress[t[0]][c] + l[1] * b.nodal_stress[t[1]][c] + l[2] * b.nodal_stress[t[2]][c];
  };
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const auto& [e, l] = b.covering[static_cast<size_t>(j) * g.nx + i];
      if (e < 0) continue;
      for (int c = 0; c < 4; ++c) (*comp[c])(i, j) = sample(e, l, c);
    }
  const double band = eps_ + 2 * std::max(g.dx, g.dy);
  const int sweeps = static_cast<int>(std::ceil(2 * band / g.min_spacing())) + 2;
  for (CellField* f : comp) tools_.extend(b.phi_s, *f, band, sweeps);
  CellField xy = s.xy;
  bc_.fill_ghosts(xy);
  // The node's four cells (clamped at the domain's sides) all inside the solid.
  auto cells_inside = [&](int i, int j) {
    const int i0 = std::max(i - 1, 0), i1 = std::min(i, g.nx - 1), j0 = std::max(j - 1, 0), j1 = std::min(j, g.ny - 1);
    return std::max({b.phi_s(i0, j0), b.phi_s(i1, j0), b.phi_s(i0, j1), b.phi_s(i1, j1)}) < 0;
  };
  NodeField& xn = s.xy_node.emplace(g);
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i <= g.nx; ++i) {
      const auto& [e, l] = b.node_covering[static_cast<size_t>(j) * (g.nx + 1) + i];
      xn(i, j) = e >= 0 && cells_inside(i, j) ? sample(e, l, 2) : cell_average_at_node(xy, i, j);
    }
}

double ZfmSolid::body_volume(const Body& b) const {
  double v = 0;
  for (size_t e = 0; e < b.mesh.elements(); ++e) {
    ElementGeometry eg = element_geometry(b.mesh, e, grid_.axisymmetric());
    v += eg.area * eg.rbar;
  }
  return grid_.axisymmetric() ? 2 * M_PI * v : v;
}

void ZfmSolid::signed_distance(CellField& phi_s) const {
  phi_s.fill(std::numeric_limits<double>::max());
  for (const Body& b : bodies_)
    for_each_cell(grid_, [&](int i, int j) { phi_s(i, j) = std::min(phi_s(i, j), b.phi_s(i, j)); });
}

void ZfmSolid::add_coupling_force(const FluidState& state, VelocityField& accel) const {
  for (const Body& b : bodies_) {
    if (settings_.transfer == "spread")
      spread_nodal_forces(grid_, bc_, b.mesh.x,
                          elastic_nodal_forces(b.mesh, b.spec.shear_modulus, grid_.axisymmetric()),
                          held_coordinates(b.mesh), state.density, accel);
    else
      add_coupling(grid_, bc_, b.cell_stress, b.phi_s, eps_, state.density, split_coupling_, accel);
  }
}

void ZfmSolid::advance(const FluidState& state, double dt) {
  CellField uc(grid_), vc(grid_);
  cell_velocity(grid_, state.velocity, uc, vc);
  max_velocity_inside_ = 0.0;
  for (Body& b : bodies_) {
    max_velocity_inside_ = max_speed_inside(grid_, uc, vc, b.phi_s, max_velocity_inside_);
    TriangleMesh& m = b.mesh;
    {
      Stopwatch sw(timings_.interpolation);
      // The solid side's velocity, extended across the interface: the velocity gradient
      // jumps there (the solid carries part of the shear), and interpolating across that
      // kink would shear the outermost element layer by O(1).
      CellField ue = uc, ve = vc;
      const double band = 3 * std::max(grid_.dx, grid_.dy);
      parallel_invoke([&] { tools_.extend(b.phi_s, ue, band, 16, true); },
                      [&] { tools_.extend(b.phi_s, ve, band, 16, true); });
      if (b.own.divergence_free_outside > 0)
        b.fit.apply(grid_, bc_, state.velocity, b.phi_s, b.own.divergence_free_outside, ue, ve);
      std::vector<Point2> velocity(m.nodes());
      auto constrained = [&](size_t n, Point2 u) {
        auto fixed = held(m.side[n]);
        for (int c = 0; c < 2; ++c)
          if (fixed[c]) u[c] = 0.0;
        return u;
      };
      for (size_t n = 0; n < m.nodes(); ++n) velocity[n] = constrained(n, velocity_at(ue, ve, m.x[n]));
      if (b.velocity_prev.size() == m.nodes() && b.dt_prev > 0) {
        double r = dt / b.dt_prev;
        for (size_t n = 0; n < m.nodes(); ++n) m.x[n] += dt * ((1 + 0.5 * r) * velocity[n] - 0.5 * r * b.velocity_prev[n]);
      } else {
        for (size_t n = 0; n < m.nodes(); ++n)
          m.x[n] += dt * constrained(n, velocity_at(ue, ve, m.x[n] + 0.5 * dt * velocity[n]));
      }
      b.velocity_prev = std::move(velocity);
      b.dt_prev = dt;
    }
    for (const Point2& p : m.x)
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
        throw std::runtime_error("ZFM: a node of body '" + b.spec.name + "' is not finite at t = " +
                                 std::to_string(state.t + dt));
    if (settings_.volume_correction) {
      Stopwatch sw(timings_.volume_correction);
      VolumeCorrectionReport rep = b.corrector.correct(m, held_coordinates(m), grid_.axisymmetric(), 1e-10, 2);
      b.last_correction = rep.max_displacement;
      b.last_volume_error = rep.final_error;
    } else {
      b.last_volume_error = volume_error(m, grid_.axisymmetric(), VolumeMeasure::nodal);
    }
    maintain_quality(b, state.t + dt);
    refresh(b);
  }
}

void ZfmSolid::maintain_quality(Body& b, double t) {
  Stopwatch sw(timings_.quality);
  const TriangleMesh& m = b.mesh;
  size_t worst = 0;
  double q = std::numeric_limits<double>::infinity();
  for (size_t e = 0; e < m.elements(); ++e)
    if (double qe = element_quality(m, e); qe < q) {
      q = qe;
      worst = e;
    }
  if (q >= settings_.remesh_quality) return;
  if (!settings_.remesh)
    throw std::runtime_error("ZFM: element " + std::to_string(worst) + " of body '" + b.spec.name + "' has quality " +
                             std::to_string(q) + (q <= 0 ? " (inverted)" : "") + " at t = " + std::to_string(t) +
                             ", below solid.zfm.remesh_quality = " + std::to_string(settings_.remesh_quality) +
                             ", and solid.zfm.remesh = false");
  const double volume_before = body_volume(b);
  remesh(b);
  // The boundary is cleaned before CGAL meshes it (clean_loop, cut_creases): a fold's arc
  // is cut out. Cutting more than a sliver is a tear, not a clean-up (the droplet's sphere
  // lost 31 % of its volume so at one re-mesh with solid.zfm.remesh_quality = 0.4): stop.
  if (double lost = 1.0 - body_volume(b) / volume_before; !(std::fabs(lost) <= max_remesh_volume_change))
    throw std::runtime_error("ZFM: re-meshing body '" + b.spec.name + "' at t = " + std::to_string(t) + " changed its volume by " +
                             std::to_string(-100.0 * lost) + " % (the cleaned boundary cut off a fold larger than " +
                             std::to_string(100.0 * max_remesh_volume_change) + " %)");
  // The new nodes' reference positions are interpolated from the old mesh, so the new
  // elements' reference volumes miss their current ones (by 7e-3 in the L2 norm of
  // det A - 1 at the 51^2 cavity's re-mesh). Left to the volume correction, that gap was
  // closed by moving the nodes, a few 1e-4 a step for tens of steps: a kick that raised
  // max |u| inside the wall fourfold. The same correction is applied to the reference
  // positions instead, with the current ones as its target: a re-mesh moves no node, and
  // the kick is 2.5-fold (what is left comes from the re-meshed stress).
  // Where the old mesh had folded, the transferred reference is smoothed first
  // (solid.zfm.fold_stretch, smooth_folded_reference); the correction can stretch a smoothed
  // patch again, so the two alternate, at most three rounds.
  for (int round = 0; round < 3; ++round) {
    int moves = settings_.fold_stretch > 0 ? smooth_folded_reference(b.mesh, held_coordinates(b.mesh), grid_.axisymmetric(),
                                                                     settings_.fold_stretch, max_fold_passes)
                                           : 0;
    b.reference_smoothed += moves;
    if (round > 0 && moves == 0) break;
    TriangleMesh swapped = b.mesh;
    std::swap(swapped.x, swapped.X);
    VolumeCorrector(0.1 * h_, VolumeMeasure::nodal)
        .correct(swapped, held_coordinates(swapped), grid_.axisymmetric(), 1e-12, 20);
    b.mesh.X = std::move(swapped.x);
  }
  // The new nodes' reference positions come from the old mesh; where that was crushed
  // (the droplet's sphere, its pole drawn onto the axis by the collapsing neck), they
  // can give an element no reference area: the solid is torn, and the run stops here
  // rather than in the next linear solve.
  for (size_t e = 0; e < b.mesh.elements(); ++e) {
    ElementStrain st = element_strain(b.mesh, e, grid_.axisymmetric());
    double lambda = largest_stretch(st);
    if (!(st.A.determinant() > 0))
      throw std::runtime_error("ZFM: after re-meshing body '" + b.spec.name + "' at t = " + std::to_string(t) +
                               ", element " + std::to_string(e) +
                               " is inverted against its transferred reference shape (the old mesh was folded there; quality " +
                               std::to_string(q) + " before)");
    if (!(lambda < max_remesh_stretch))
      throw std::runtime_error("ZFM: after re-meshing body '" + b.spec.name + "' at t = " + std::to_string(t) +
                               ", element " + std::to_string(e) + " has " +
                               (std::isfinite(lambda) ? "a stretch of " + std::to_string(lambda) : std::string("no area")) +
                               " against its transferred reference shape (the old mesh was crushed there; quality " +
                               std::to_string(q) + " before" +
                               (settings_.fold_stretch > 0 ? ", after smoothing the folded reference" : "") + ")");
  }
  set_topology(b);
  ++b.remeshes;
  b.velocity_prev.clear();
}

void ZfmSolid::remesh(Body& b) const {
  const TriangleMesh& old = b.mesh;
  // The current boundary, as loops of its nodes (each boundary node has one outgoing edge).
  const auto& edges = b.edges;
  std::map<int, int> next;
  for (const auto& e : edges) next[e[0]] = e[1];
  std::vector<Loop> loops;
  std::map<int, bool> used;
  for (const auto& e : edges) {
    if (used[e[0]]) continue;
    Loop loop, reference;
    std::vector<bool> on_side;
    for (int n = e[0]; !used[n]; n = next.at(n)) {
      used[n] = true;
      loop.push_back(old.x[n]);
      reference.push_back(old.X[n]);
      on_side.push_back(old.side[n] != 0);
    }
    cut_creases(loop, reference, on_side, max_crease_sharpening, h_);
    loop = clean_loop(loop, on_side, 0.2 * h_);
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  // Point location in the old mesh through a bucket grid of its triangles.
  Point2 lo = old.x.front(), hi = old.x.front();
  for (const Point2& p : old.x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const int nb = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(old.elements())) / 2));
  const Point2 cell = (hi - lo) / nb + Point2(1e-12, 1e-12);
  std::vector<std::vector<int>> bucket(static_cast<size_t>(nb) * nb);
  auto bucket_of = [&](const Point2& p, int& bi, int& bj) {
    bi = std::clamp(static_cast<int>((p.x() - lo.x()) / cell.x()), 0, nb - 1);
    bj = std::clamp(static_cast<int>((p.y() - lo.y()) / cell.y()), 0, nb - 1);
  };
  for (size_t e = 0; e < old.elements(); ++e) {
    int i0, j0, i1, j1;
    Point2 a = old.x[old.tri[e][0]].cwiseMin(old.x[old.tri[e][1]]).cwiseMin(old.x[old.tri[e][2]]);
    Point2 c = old.x[old.tri[e][0]].cwiseMax(old.x[old.tri[e][1]]).cwiseMax(old.x[old.tri[e][2]]);
    bucket_of(a, i0, j0);
    bucket_of(c, i1, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) bucket[static_cast<size_t>(j) * nb + i].push_back(static_cast<int>(e));
  }
  // The element whose smallest barycentric coordinate at p is largest (>= 0: p inside).
  auto locate = [&](const Point2& p, std::array<double, 3>& l) {
    int bi, bj, best = -1;
    bucket_of(p, bi, bj);
    double best_min = -std::numeric_limits<double>::infinity();
    for (int e : bucket[static_cast<size_t>(bj) * nb + bi]) {
      auto le = barycentric(old, e, p);
      double mn = std::min({le[0], le[1], le[2]});
      if (mn > best_min) {
        best_min = mn;
        best = e;
        l = le;
      }
    }
    return std::make_pair(best, best_min);
  };
  auto inside = [&](const Point2& c) {
    std::array<double, 3> l;
    return locate(c, l).second >= -1e-9;
  };
  TriangleMesh m;
  try {
    m = mesh_loops(loops, inside, h_, settings_.min_angle);
  } catch (const std::exception& e) {  // CGAL's precondition failures are logic_errors
    throw std::runtime_error("ZFM: re-meshing body '" + b.spec.name +
                             "' failed: its current boundary is not a simple polygon (CGAL: " + e.what() + ")");
  }
  if (m.elements() == 0) throw std::runtime_error("ZFM: re-meshing body '" + b.spec.name + "' gave no triangle");
  for (size_t n = 0; n < m.nodes(); ++n) {
    std::array<double, 3> l{};
    auto [e, inside_by] = locate(m.x[n], l);
    if (e < 0) throw std::runtime_error("ZFM: re-meshing body '" + b.spec.name + "': a new node lies outside the old mesh");
    if (inside_by < 0) {  // outside the old mesh (a fold cut from the boundary): its nearest element's value
      double sum = 0;
      for (double& c : l) sum += (c = std::max(c, 0.0));
      for (double& c : l) c /= sum;
    }
    const auto& t = old.tri[e];
    m.X[n] = l[0] * old.X[t[0]] + l[1] * old.X[t[1]] + l[2] * old.X[t[2]];
  }
  mark_sides(m, grid_);
  b.mesh = std::move(m);
}

SolidDiagnostics ZfmSolid::diagnostics(bool with_interface) const {
  SolidDiagnostics d;
  d.max_velocity_inside = max_velocity_inside_;
  double v0 = 0, rest = 0, q = std::numeric_limits<double>::infinity(), correction = 0, error = 0;
  int remeshes = 0, smoothed = 0;
  for (const Body& b : bodies_) {
    d.volume += body_volume(b);
    v0 += b.volume0;
    for (const auto& s : b.nodal_stress)
      d.max_stress = std::max(d.max_stress, std::sqrt(s[0] * s[0] + s[1] * s[1] + 2 * s[2] * s[2] + s[3] * s[3]));
    for (size_t e = 0; e < b.mesh.elements(); ++e) {
      q = std::min(q, element_quality(b.mesh, e));
      // W = (mu_s / 2)(tr(A A^T) - d) on the element's current area (volume)
      const bool axi = grid_.axisymmetric();
      ElementStrain st = element_strain(b.mesh, e, axi);
      ElementGeometry eg = element_geometry(b.mesh, e, axi);
      const Eigen::Matrix2d B = st.A * st.A.transpose();
      double tr = B.trace() + (axi ? st.hoop * st.hoop - 1 : 0.0) - 2;
      d.max_stretch = std::max(d.max_stretch, largest_stretch(st));
      d.elastic_energy += 0.5 * b.spec.shear_modulus * tr * eg.area * eg.rbar * (axi ? 2 * M_PI : 1.0);
      rest += eg.area0 * eg.rbar0 * (axi ? 2 * M_PI : 1.0);  // the element's resting volume
    }
    for (size_t n = 0; n < b.mesh.nodes(); ++n)
      d.max_displacement = std::max(d.max_displacement, (b.mesh.x[n] - b.mesh.X[n]).norm());
    correction = std::max(correction, b.last_correction);
    error = std::max(error, b.last_volume_error);
    remeshes += b.remeshes;
    smoothed += b.reference_smoothed;
    if (!with_interface) continue;
    auto lines = zero_contours(grid_, b.phi_s);
    d.interface.insert(d.interface.end(), lines.begin(), lines.end());
  }
  d.volume_change = v0 > 0 ? (d.volume - v0) / v0 : 0.0;
  d.volume_change_det = rest > 0 ? (d.volume - rest) / rest : 0.0;  // differs after a re-mesh
  d.extra = {q, correction, error, static_cast<double>(remeshes), static_cast<double>(smoothed)};
  return d;
}

std::vector<std::string> ZfmSolid::extra_series() {
  return {"min_quality", "volume_correction", "volume_error", "remeshes", "reference_smoothed"};
}

void ZfmSolid::set_displacement(size_t k, const std::function<std::array<double, 2>(double, double)>& d) {
  Body& b = bodies_.at(k);
  for (size_t n = 0; n < b.mesh.nodes(); ++n) {
    auto u = d(b.mesh.X[n].x(), b.mesh.X[n].y());
    b.mesh.x[n] = b.mesh.X[n] + Point2(u[0], u[1]);
  }
  b.velocity_prev.clear();
  refresh(b);
}

namespace {
/// The node fields `write` puts beside each mesh, as snapshot_meshes names them.
constexpr std::array<const char*, 2> reference_names{"reference_X", "reference_Y"};
constexpr std::array<const char*, 4> stress_names{"stress_xx", "stress_yy", "stress_xy", "stress_hoop"};
}  // namespace

std::vector<SnapshotMesh> ZfmSolid::snapshot_meshes() const {
  std::vector<std::string> fields(reference_names.begin(), reference_names.end());
  fields.insert(fields.end(), stress_names.begin(), stress_names.end());
  std::vector<SnapshotMesh> out;
  for (const Body& b : bodies_) out.push_back({"zfm_" + b.spec.name, b.mesh.nodes(), b.mesh.elements(), fields});
  return out;
}

void ZfmSolid::write(Hdf5Group& snapshot) const {
  const std::vector<hsize_t> dims{static_cast<hsize_t>(grid_.ny), static_cast<hsize_t>(grid_.nx)};
  for (const Body& b : bodies_) {
    const TriangleMesh& m = b.mesh;
    std::vector<double> x, X(m.nodes()), Y(m.nodes());
    std::array<std::vector<double>, 4> stress;
    for (auto& c : stress) c.resize(m.nodes());
    std::vector<int> tri;
    for (size_t n = 0; n < m.nodes(); ++n) {
      x.insert(x.end(), {m.x[n].x(), m.x[n].y()});
      X[n] = m.X[n].x();
      Y[n] = m.X[n].y();
      for (int c = 0; c < 4; ++c) stress[static_cast<size_t>(c)][n] = b.nodal_stress[n][static_cast<size_t>(c)];
    }
    for (const auto& t : m.tri) tri.insert(tri.end(), t.begin(), t.end());
    const std::string base = "zfm_" + b.spec.name + "_";
    snapshot.write(base + "nodes", x, {m.nodes(), 2});
    snapshot.write(base + "triangles", tri, {m.elements(), 3});
    snapshot.write(base + reference_names[0], X);
    snapshot.write(base + reference_names[1], Y);
    for (size_t c = 0; c < stress_names.size(); ++c) snapshot.write(base + stress_names[c], stress[c]);
    snapshot.write(base + "phi_s", b.phi_s.interior(), dims);
  }
}

namespace {

std::vector<double> flat(const std::vector<Point2>& points) {
  std::vector<double> out;
  out.reserve(2 * points.size());
  for (const Point2& p : points) out.insert(out.end(), {p.x(), p.y()});
  return out;
}

std::vector<Point2> points_of(const std::vector<double>& values, size_t expected, const std::string& what) {
  if (values.size() != 2 * expected)
    throw RestartError("the restart state's " + what + " holds " + std::to_string(values.size()) + " values, not " +
                       std::to_string(2 * expected));
  std::vector<Point2> out(expected);
  for (size_t n = 0; n < expected; ++n) out[n] = Point2(values[2 * n], values[2 * n + 1]);
  return out;
}

}  // namespace

void ZfmSolid::write_state(Hdf5Group& state) const {
  state.set_attribute("max_velocity_inside", max_velocity_inside_);
  for (const Body& b : bodies_) {
    Hdf5Group g = state.create_group(b.spec.name);
    const TriangleMesh& m = b.mesh;
    g.write("x", flat(m.x));
    g.write("X", flat(m.X));
    std::vector<int> tri, side;
    for (const auto& t : m.tri) tri.insert(tri.end(), t.begin(), t.end());
    for (unsigned bits : m.side) side.push_back(static_cast<int>(bits));
    g.write("triangles", tri);
    g.write("sides", side);
    g.write("velocity_prev", flat(b.velocity_prev));
    g.set_attribute("dt_prev", b.dt_prev);
    g.set_attribute("volume0", b.volume0);
    g.set_attribute("last_correction", b.last_correction);
    g.set_attribute("last_volume_error", b.last_volume_error);
    g.set_attribute("remeshes", b.remeshes);
    g.set_attribute("reference_smoothed", b.reference_smoothed);
    b.corrector.write_state(g);
  }
}

void ZfmSolid::read_state(const Hdf5Group& state) {
  max_velocity_inside_ = read_state_number(state, "max_velocity_inside");
  for (Body& b : bodies_) {
    if (!state.has(b.spec.name)) throw RestartError("the restart state has no ZFM body " + b.spec.name);
    const Hdf5Group g = state.open_group(b.spec.name);
    const std::string where = g.path() + "/";
    const std::vector<double> sides = read_state_values(g, "sides"), tri = read_state_values(g, "triangles");
    if (tri.size() % 3 != 0) throw RestartError("the restart state's " + where + "triangles is not a list of triples");
    TriangleMesh m;
    m.x = points_of(read_state_values(g, "x"), sides.size(), where + "x");
    m.X = points_of(read_state_values(g, "X"), sides.size(), where + "X");
    for (double bits : sides) m.side.push_back(static_cast<unsigned>(bits));
    for (size_t k = 0; k < tri.size(); k += 3) {
      std::array<int, 3> t{static_cast<int>(tri[k]), static_cast<int>(tri[k + 1]), static_cast<int>(tri[k + 2])};
      for (int n : t)
        if (n < 0 || static_cast<size_t>(n) >= sides.size())
          throw RestartError("the restart state's " + where + "triangles names node " + std::to_string(n));
      m.tri.push_back(t);
    }
    const std::vector<double> previous = read_state_values(g, "velocity_prev");
    b.velocity_prev = previous.empty() ? std::vector<Point2>{} : points_of(previous, sides.size(), where + "velocity_prev");
    b.mesh = std::move(m);
    b.dt_prev = read_state_number(g, "dt_prev");
    b.volume0 = read_state_number(g, "volume0");
    b.last_correction = read_state_number(g, "last_correction");
    b.last_volume_error = read_state_number(g, "last_volume_error");
    b.remeshes = static_cast<int>(read_state_number(g, "remeshes"));
    b.reference_smoothed = static_cast<int>(read_state_number(g, "reference_smoothed"));
    set_topology(b);
    b.corrector.read_state(g);
    refresh(b);
  }
}

}  // namespace fsiv
