#include "sls_solid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "divergence_free_band.hpp"
#include "fluid_model.hpp"
#include "parallel.hpp"
#include "restart_state.hpp"
#include "phase_timer.hpp"

namespace fsiv {

namespace {

struct PlaneStress {
  double xx, yy, xy;
};

/// sigma = mu_s (A A^T - I) in the plane, from A^-1 = [[a11, a12], [a21, a22]] (eq. 5, 6).
PlaneStress neo_hookean(double a11, double a12, double a21, double a22, double mu) {
  double det = a11 * a22 - a12 * a21;
  double f11 = a22 / det, f12 = -a12 / det, f21 = -a21 / det, f22 = a11 / det;  // A = (A^-1)^-1
  return {mu * (f11 * f11 + f12 * f12 - 1), mu * (f21 * f21 + f22 * f22 - 1), mu * (f11 * f21 + f12 * f22)};
}

/// A^-1 = dX/dx = I - grad xi at cell (i, j), by central differences (eq. 19); the ghosts
/// of xi filled.
std::array<double, 4> inverse_gradient(const Grid& g, const CellField& gx, const CellField& gy, int i, int j) {
  return {1 - (gx(i + 1, j) - gx(i - 1, j)) / (2 * g.dx), -(gx(i, j + 1) - gx(i, j - 1)) / (2 * g.dy),
          -(gy(i + 1, j) - gy(i - 1, j)) / (2 * g.dx), 1 - (gy(i, j + 1) - gy(i, j - 1)) / (2 * g.dy)};
}

}  // namespace

SlsSolid::SlsSolid(const Scene& scene)
    : grid_(scene.grid), bc_(scene.grid, scene.boundary), tools_(grid_, bc_), eps_(scene.interface_half_width),
      split_coupling_(scene.solid_coupling == "split") {
  if (split_coupling_ && grid_.axisymmetric())
    throw SceneError(scene.file, 0, "solid.coupling", "the split form is planar only; use \"conservative\"");
  for (const SolidBodySpec& spec : scene.solid_bodies) {
    Body b{spec, settings_as<SlsBodySettings>(spec.settings), CellField(grid_), CellField(grid_), CellField(grid_), {}, 0, 0, 0, 0, 0, {}, CellStress(grid_)};
    b.fine_nx = grid_.nx * b.own.reference_refinement;
    b.fine_ny = grid_.ny * b.own.reference_refinement;
    b.fine_dx = grid_.dx / b.own.reference_refinement;
    b.fine_dy = grid_.dy / b.own.reference_refinement;
    b.phi0.resize(static_cast<size_t>(b.fine_nx + 1) * (b.fine_ny + 1));
    // Across a periodic side the resting shape is the union of its periodic images, so a
    // body placed across the seam keeps the part beyond it (reference_distance wraps X).
    const double lx = grid_.x1() - grid_.x0, ly = grid_.y1() - grid_.y0;
    const int kx = bc_.periodic_x() ? 1 : 0, ky = bc_.periodic_y() ? 1 : 0;
    for (int j = 0; j <= b.fine_ny; ++j)
      for (int i = 0; i <= b.fine_nx; ++i) {
        double d = std::numeric_limits<double>::infinity();
        for (int p = -kx; p <= kx; ++p)
          for (int q = -ky; q <= ky; ++q)
            d = std::min(d, spec.region->distance(grid_.x0 + i * b.fine_dx + p * lx, grid_.y0 + j * b.fine_dy + q * ly));
        b.phi0[static_cast<size_t>(j) * (b.fine_nx + 1) + i] = d;
      }
    update_signed_distance(b);
    b.volume0 = tools_.enclosed_volume(b.phi_s, eps_);
    bodies_.push_back(std::move(b));
    refresh_stress(bodies_.size() - 1);
  }
}

double SlsSolid::reference_distance(const Body& b, double X, double Y) const {
  // Periodic sides wrap the reference point; other sides clamp it to the domain.
  auto place = [](double v, double lo, double hi, bool periodic) {
    if (periodic) {
      double len = hi - lo;
      v = lo + std::fmod(std::fmod(v - lo, len) + len, len);
    }
    return std::min(std::max(v, lo), hi);
  };
  X = place(X, grid_.x0, grid_.x1(), bc_.periodic_x());
  Y = place(Y, grid_.y0, grid_.y1(), bc_.periodic_y());
  double s = (X - grid_.x0) / b.fine_dx, t = (Y - grid_.y0) / b.fine_dy;
  int i = std::min(static_cast<int>(s), b.fine_nx - 1), j = std::min(static_cast<int>(t), b.fine_ny - 1);
  double a = s - i, c = t - j;
  auto at = [&](int p, int q) { return b.phi0[static_cast<size_t>(q) * (b.fine_nx + 1) + p]; };
  return (1 - a) * (1 - c) * at(i, j) + a * (1 - c) * at(i + 1, j) + (1 - a) * c * at(i, j + 1) + a * c * at(i + 1, j + 1);
}

void SlsSolid::update_signed_distance(Body& b, bool keep_far, double max_move) const {
  // Far out in the band (beyond half of it) the map is advected and extended only
  // approximately (the extension has not converged there and the reset past the band is a
  // jump): a fold there mapped cells back into the reference shape, a spurious solid
  // island (the droplet case blew up so at t = 11.7 us, dx = 0.8 um). There phi_s keeps
  // its last value, a distance the re-initialization below corrects.
  // Nearer, a strongly sheared map extrapolated along the normal can still land inside
  // the reference shape (the soft disk in shear grew four islands by stretch 1.8): a cell
  // outside cannot come nearer to the solid in one step than the solid moves, so its
  // phi_s may fall by at most max_move.
  const double far = 0.5 * b.own.band_cells * grid_.min_spacing();
  parallel_for_each_cell(grid_, [&](int i, int j) {
    const double old = b.phi_s(i, j);
    if (keep_far && old > far) return;
    double X = grid_.x_cell(i) - b.xi_x(i, j), Y = grid_.y_cell(j) - b.xi_y(i, j);
    if (!std::isfinite(X) || !std::isfinite(Y)) {  // reported below, outside the threads
      b.phi_s(i, j) = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    double phi = reference_distance(b, X, Y);
    if (keep_far && old > 0) phi = std::max(phi, old - max_move);
    b.phi_s(i, j) = phi;
  });
  for_each_cell(grid_, [&](int i, int j) {
    if (std::isnan(b.phi_s(i, j)))
      throw std::runtime_error("SLS: the reference map of body '" + b.spec.name + "' is not finite at cell (" +
                               std::to_string(i) + ", " + std::to_string(j) + ")");
  });
  // phi0(X) is a distance only where the map is isometric. The re-initialization runs
  // over the band and a margin, where phi_s is read as a distance.
  const double h = grid_.min_spacing(), reach = (b.own.band_cells + 4) * h;
  const CellRegion near = CellRegion::where(grid_, [&](int i, int j) { return std::fabs(b.phi_s(i, j)) < reach; });
  tools_.reinitialize(b.phi_s, 4, false, &near);
  if (!keep_far) return;
  // A cell outside beyond it keeps its last value, lowered to a neighbour's plus the
  // spacing where the solid has come nearer, so that it enters the re-initialized
  // margin as the solid approaches (the solid moves less than a cell a step).
  const CellField last = b.phi_s;
  for_each_cell(grid_, [&](int i, int j) {
    if (!(last(i, j) >= reach)) return;
    const double nearest = std::min({last(i - 1, j) + grid_.dx, last(i + 1, j) + grid_.dx, last(i, j - 1) + grid_.dy,
                                     last(i, j + 1) + grid_.dy});
    b.phi_s(i, j) = std::min(last(i, j), nearest);
  });
}

double SlsSolid::core_depth(const Body& b) const {
  // A body thinner than 2 eps has no core: its middle half serves instead.
  double deepest = 0.0;
  for_each_cell(grid_, [&](int i, int j) { deepest = std::min(deepest, b.phi_s(i, j)); });
  return std::min(eps_, -0.5 * deepest);
}

double SlsSolid::max_stable_dt(const CellField& density) const {
  double dt = std::numeric_limits<double>::infinity();
  for (const Body& b : bodies_) {
    const double rho = min_density_in_solid(grid_, b.phi_s, eps_, density, b.spec.density);
    dt = std::min(dt, elastic_dt(grid_.min_spacing(), rho, b.spec.shear_modulus));
  }
  return dt;
}

void SlsSolid::signed_distance(CellField& phi_s) const {
  phi_s.fill(std::numeric_limits<double>::max());
  for (const Body& b : bodies_)
    for_each_cell(grid_, [&](int i, int j) { phi_s(i, j) = std::min(phi_s(i, j), b.phi_s(i, j)); });
}

void SlsSolid::fill_displacement_ghosts(CellField& xi, int component, const CellField& phi_s, bool linear) const {
  // A no-slip wall holds the solid attached to it: where the cell beside the wall is
  // inside, or in the smeared band (phi_s < eps, where chi weighs its stress), xi = 0 on
  // the wall (odd ghosts). Counted as attached only where phi_s < 0, the cells of the
  // band beside the side walls of the elastic-wall cavity took the extension's ghosts
  // while the rows below them were attached, and the wall never came to rest: at 101^2
  // max |u| inside exceeded 1e-4 at 2716 of the steps after t = 20 and reached 0.275 at
  // t = 50.1; with the band attached, at most 8.1e-6 after t = 40 and 6.4e-7 at t = 69.6,
  // the paper's steady state.
  //
  // A moving wall holds no solid: a body slides along it, and the ghosts continue xi,
  // inside as outside. With zero-gradient ghosts inside, the wall row's normal
  // difference of xi halved each time a cell there crossed phi_s = 0, a jump in its
  // stress at each crossing: a disk carried past the moving wall through half a cell,
  // its top on the row's centres, grew a checkerboard there and blew up at t = 0.56
  // without the volume correction. It now completes (disk_wall_gap.toml).
  //
  // Beyond the band at a no-slip wall, xi is the extension, and the wall holds the
  // fluid, not the solid: the ghosts continue it there too. Continued linearly for the
  // map's advection and its differences (`linear`), constant for the extension's upwind
  // sweeps: a linear ghost there is read downwind wherever the normal points away from
  // the wall, and the sweeps amplified it (the cavity with extend_from = "core" reached
  // xi = 4e17 at the side wall in two steps). Odd there, a body's extension that reached
  // a wall met a jump of 2 xi across it, which the map's upwind stencils carried in
  // wherever the divergence-free fit let the extension's flux cross the wall (the
  // elastic-wall cavity at 201^2 with eps = 6 dx blew up at the side wall at t = 16.55).
  //
  // On the axis the radial displacement is odd (xi_r = 0 there) and the axial one even.
  // Elsewhere the boundary rule for cells (zero gradient, or periodic).
  if (component == 0) fill_odd_on_axis(xi);
  else bc_.fill_ghosts(xi);
  const int G = CellField::ghost;
  auto ghost = [&](Side side, double inner0, double inner1, double phi, int k) {
    const bool no_slip = bc_.side(side).kind == BoundaryKind::no_slip;
    if (!no_slip || phi >= eps_) return linear ? inner0 + k * (inner0 - inner1) : inner0;
    return -inner0;
  };
  auto wall = [&](Side side) {
    const BoundaryKind kind = bc_.side(side).kind;
    return kind == BoundaryKind::no_slip || kind == BoundaryKind::moving_wall;
  };
  for (int k = 1; k <= G; ++k) {
    const int i_last = grid_.nx - 1, j_last = grid_.ny - 1;
    if (wall(Side::left))
      for (int j = -G; j < grid_.ny + G; ++j) {
        const int jc = std::clamp(j, 0, j_last);
        xi(-k, j) = ghost(Side::left, xi(0, j), xi(1, j), phi_s(0, jc), k);
      }
    if (wall(Side::right))
      for (int j = -G; j < grid_.ny + G; ++j) {
        const int jc = std::clamp(j, 0, j_last);
        xi(i_last + k, j) = ghost(Side::right, xi(i_last, j), xi(i_last - 1, j), phi_s(i_last, jc), k);
      }
    if (wall(Side::bottom))
      for (int i = -G; i < grid_.nx + G; ++i) {
        const int ic = std::clamp(i, 0, i_last);
        xi(i, -k) = ghost(Side::bottom, xi(i, 0), xi(i, 1), phi_s(ic, 0), k);
      }
    if (wall(Side::top))
      for (int i = -G; i < grid_.nx + G; ++i) {
        const int ic = std::clamp(i, 0, i_last);
        xi(i, j_last + k) = ghost(Side::top, xi(i, j_last), xi(i, j_last - 1), phi_s(ic, j_last), k);
      }
  }
}

void SlsSolid::fill_odd_on_axis(CellField& f) const {
  bc_.fill_ghosts(f);
  if (bc_.side(Side::left).kind != BoundaryKind::axis) return;
  for (int k = 1; k <= CellField::ghost; ++k)
    for (int j = -CellField::ghost; j < grid_.ny + CellField::ghost; ++j) f(-k, j) = -f(k - 1, j);
}

std::array<CellField, 2> SlsSolid::displacement_with_ghosts(const Body& b) const {
  std::array<CellField, 2> g{b.xi_x, b.xi_y};
  fill_displacement_ghosts(g[0], 0, b.phi_s, true);
  fill_displacement_ghosts(g[1], 1, b.phi_s, true);
  return g;
}

void SlsSolid::refresh_stress(size_t k) {
  Stopwatch sw(timings_.stress);
  const std::array<CellField, 2> g = displacement_with_ghosts(bodies_[k]);
  bodies_[k].sigma = stress(k, g[0], g[1]);
}

CellStress SlsSolid::stress(size_t k, const CellField& gx, const CellField& gy) const {
  const Body& b = bodies_[k];
  CellStress s(grid_);
  CellField &xx = s.xx, &yy = s.yy, &xy = s.xy, &tt = s.tt;
  const double mu = b.spec.shear_modulus;
  parallel_for_each_cell(grid_, [&](int i, int j) {
    const auto [a11, a12, a21, a22] = inverse_gradient(grid_, gx, gy, i, j);
    PlaneStress p = neo_hookean(a11, a12, a21, a22, mu);
    xx(i, j) = p.xx;
    yy(i, j) = p.yy;
    xy(i, j) = p.xy;
    if (grid_.axisymmetric()) {
      double r = grid_.x_cell(i), hoop = r / (r - gx(i, j));
      tt(i, j) = mu * (hoop * hoop - 1);
    }
  });
  // Outside (phi_s >= 0) the map is an extrapolation, and near an axis r / X is singular
  // where it reaches X = 0 at r > 0: the droplet's sphere, its pole flattened by the
  // pinch-off jet, had a hoop stretch of 37 two cells outside, under the coupling force.
  // A cell outside stretched more than twice as far as any cell inside takes the
  // interior's stress, extended constant along the normal (over the force's support and
  // the divergence stencil beyond it); the others keep the map's, as the paper has it
  // (on the 51^2 cavity no cell is replaced). Replacing every cell stretched beyond the
  // interior's largest raised the cavity wall's velocity at t = 69.6 from 1.5e-4 to
  // 6.6e-4; extending the stress everywhere outside, to 1.6e-3 and its volume change
  // from 5.2e-3 to 7.2e-3; a linear extension, or the hoop stress alone, did not get
  // the droplet through.
  // sigma_xy at the nodes (solid_coupling.hpp says why), from the same formula with the
  // gradient of xi differenced compactly over the node's four cells.
  NodeField& xn = s.xy_node.emplace(grid_);
  parallel_for(grid_.ny + 1, static_cast<std::ptrdiff_t>(grid_.nx + 1) * (grid_.ny + 1), [&](std::ptrdiff_t row) {
    const int j = static_cast<int>(row);
    for (int i = 0; i <= grid_.nx; ++i) {
      auto ddx = [&](const CellField& f) { return (f(i, j) + f(i, j - 1) - f(i - 1, j) - f(i - 1, j - 1)) / (2 * grid_.dx); };
      auto ddy = [&](const CellField& f) { return (f(i, j) + f(i - 1, j) - f(i, j - 1) - f(i - 1, j - 1)) / (2 * grid_.dy); };
      double a11 = 1 - ddx(gx), a12 = -ddy(gx), a21 = -ddx(gy), a22 = 1 - ddy(gy);
      xn(i, j) = neo_hookean(a11, a12, a21, a22, mu).xy;
    }
  });
  const double band = eps_ + 2 * grid_.min_spacing();
  double inside = 1.0;
  for_each_cell(grid_, [&](int i, int j) {
    if (b.phi_s(i, j) < 0) inside = std::max(inside, principal_stretch(s, i, j, mu));
  });
  std::vector<std::pair<int, int>> wild;
  for_each_cell(grid_, [&](int i, int j) {
    double p = b.phi_s(i, j);
    if (p >= 0 && p < band && !(principal_stretch(s, i, j, mu) <= 2 * inside)) wild.emplace_back(i, j);
  });
  if (wild.empty()) return s;
  const int sweeps = 2 * static_cast<int>(std::ceil(band / grid_.min_spacing())) + 2;
  CellStress e = s;
  for (CellField* c : {&e.xx, &e.yy, &e.tt}) tools_.extend(b.phi_s, *c, band, sweeps);
  tools_.extend(b.phi_s, e.xy, band, sweeps, false, [this](CellField& f) { fill_odd_on_axis(f); });  // sigma_rz
  for (auto [i, j] : wild) {
    xx(i, j) = e.xx(i, j);
    yy(i, j) = e.yy(i, j);
    xy(i, j) = e.xy(i, j);
    tt(i, j) = e.tt(i, j);
  }
  // The nodes of a replaced cell take the average of their four cells' stress.
  CellField ex = xy;
  fill_odd_on_axis(ex);
  for (auto [i, j] : wild)
    for (int nj = j; nj <= j + 1; ++nj)
      for (int ni = i; ni <= i + 1; ++ni)
        xn(ni, nj) = cell_average_at_node(ex, ni, nj);
  return s;
}

void SlsSolid::set_displacement(size_t k, const std::function<std::array<double, 2>(double, double)>& xi) {
  Body& b = bodies_.at(k);
  for_each_cell(grid_, [&](int i, int j) {
    auto d = xi(grid_.x_cell(i), grid_.y_cell(j));
    b.xi_x(i, j) = d[0];
    b.xi_y(i, j) = d[1];
  });
  update_signed_distance(b);
  refresh_stress(k);
}

void SlsSolid::add_coupling_force(const FluidState& state, VelocityField& accel) const {
  for (size_t k = 0; k < bodies_.size(); ++k) {
    const Body& b = bodies_[k];
    add_coupling(grid_, bc_, b.sigma, b.phi_s, eps_, state.density, split_coupling_, accel);
  }
}

void SlsSolid::advance(const FluidState& state, double dt) {
  CellField uc(grid_), vc(grid_);
  cell_velocity(grid_, state.velocity, uc, vc);
  max_velocity_inside_ = 0.0;
  for (Body& b : bodies_) {
    max_velocity_inside_ = max_speed_inside(grid_, uc, vc, b.phi_s, max_velocity_inside_);
    const double band = b.own.band_cells * grid_.min_spacing();
    const int sweeps = 2 * b.own.band_cells;  // a cap: the extension stops when converged
    // The extensions start from the solid's core, phi_s < -depth (sls/README.md says why);
    // with extend_from = "interface", the velocity from phi_s < 0 and the map from
    // phi_s < tracked_outside.
    const double h = grid_.min_spacing();
    const bool from_core = b.own.extend_from == "core";
    const double depth = from_core ? core_depth(b) : 0.0;
    const double map_from = from_core ? -depth : b.own.tracked_outside * h;
    auto shifted = [&](double by) {
      CellField f = b.phi_s;
      for_each_cell(grid_, [&](int i, int j) { f(i, j) -= by; });
      return f;
    };
    const CellField velocity_source = shifted(-depth);
    // The velocity and the displacement share their ghosts: odd at a no-slip wall beside
    // the cells the extensions start from (an attached solid), continuing the extension
    // elsewhere, the radial component odd on the axis (fill_displacement_ghosts).
    const LevelSetTools::GhostFill radial = [&](CellField& f) { fill_displacement_ghosts(f, 0, velocity_source, false); };
    const LevelSetTools::GhostFill axial = [&](CellField& f) { fill_displacement_ghosts(f, 1, velocity_source, false); };
    const LevelSetTools::GhostFill radial_linear = [&](CellField& f) { fill_displacement_ghosts(f, 0, velocity_source, true); };
    const LevelSetTools::GhostFill axial_linear = [&](CellField& f) { fill_displacement_ghosts(f, 1, velocity_source, true); };
    const int core_sweeps = sweeps + 2 * static_cast<int>(std::ceil(depth / h));
    CellField ue = uc, ve = vc;  // the extended velocity
    {
      Stopwatch sw(timings_.velocity_extension);
      parallel_invoke([&] { tools_.extend(velocity_source, ue, band + depth, core_sweeps, true, radial); },
                      [&] { tools_.extend(velocity_source, ve, band + depth, core_sweeps, true, axial); });
    }
    if (b.own.divergence_free_outside > 0) {
      Stopwatch sw(timings_.divergence_free);
      b.fit.apply(grid_, bc_, state.velocity, velocity_source, b.own.divergence_free_outside + depth / h,
                  ue, ve);
    }
    auto velocity_at = [&](double, CellField& u, CellField& v) {
      u = ue;
      v = ve;
    };
    {
      Stopwatch sw(timings_.map_advection);
      // Beyond the band the map is reset below. The cells within it, and one beyond where
      // the extension reads, depend through the three stages' WENO stencils on cells up to
      // six more away: tracked that far, they get the values a whole-grid update gives.
      const CellRegion tracked =
          CellRegion::where(grid_, [&](int i, int j) { return b.phi_s(i, j) < band + 8 * h; });
      tools_.advect(b.xi_x, velocity_at, state.t, dt, &ue, radial_linear, &tracked);
      tools_.advect(b.xi_y, velocity_at, state.t, dt, &ve, axial_linear, &tracked);
    }
    {
      Stopwatch sw(timings_.map_extension);
      const CellField map_source = shifted(map_from);
      const double reach = band + std::max(0.0, -map_from);  // from the core: as far out as the velocity
      // Linear: the map's gradient is the strain.
      parallel_invoke([&] { tools_.extend(map_source, b.xi_x, reach, core_sweeps, true, radial); },
                      [&] { tools_.extend(map_source, b.xi_y, reach, core_sweeps, true, axial); });
      // Beyond the band the map is not used: reset it there (X = x), instead of letting the
      // fluid's circulation wind it up without bound (the elastic-wall cavity's vortex took
      // it to non-finite values by t = 16.7).
      for_each_cell(grid_, [&](int i, int j) {
        if (b.phi_s(i, j) >= band) b.xi_x(i, j) = b.xi_y(i, j) = 0.0;
      });
    }
    Stopwatch sw(timings_.signed_distance);
    double umax = 0;  // the solid's speed: a linear extension grows without bound far out in the band
    for_each_cell(grid_, [&](int i, int j) {
      if (b.phi_s(i, j) < grid_.min_spacing()) umax = std::max(umax, std::hypot(ue(i, j), ve(i, j)));
    });
    // A cell outside may come nearer by the solid's motion plus a quarter cell a step: the
    // slack for the re-initialization's error where a stretched map makes phi0_s(X) no
    // distance. A whole cell let soft tips grow into the band and tear the map; the
    // quarter is measured, not derived (sls/README.md, "Large deformation").
    update_signed_distance(b, true, umax * dt + 0.25 * grid_.min_spacing());
    if (b.own.volume_correction) restore_volume(b);
  }
  for (size_t k = 0; k < bodies_.size(); ++k) refresh_stress(k);
}

double SlsSolid::resting_volume(const Body& b, const CellField& gx, const CellField& gy) const {
  // dX dY (R / r) = det A^-1 dx dy: the resting volume of a cell's material, weighted by chi
  const double revolution = grid_.axisymmetric() ? 2 * M_PI : 1.0;
  double rest = 0;
  for_each_cell(grid_, [&](int i, int j) {
    const double chi = 1.0 - smoothed_heaviside(b.phi_s(i, j), eps_);
    if (chi == 0) return;
    const auto [a11, a12, a21, a22] = inverse_gradient(grid_, gx, gy, i, j);
    const double hoop = grid_.axisymmetric() ? (grid_.x_cell(i) - gx(i, j)) / grid_.x_cell(i) : 1.0;
    rest += chi * (a11 * a22 - a12 * a21) * hoop * grid_.cell_volume(i) * revolution;
  });
  return rest;
}

void SlsSolid::restore_volume(Body& b) const {
  // The enclosed volume is brought back to the body's volume at t = 0 (the solid is
  // incompressible) by moving the interface a distance delta along its normal: in the
  // map, X' = X - delta grad phi0 / |grad phi0|^2, so that phi0(X') = phi0(X) - delta to
  // first order. dV/d(delta) is read from the enclosed volume itself, so the planar and
  // axisymmetric cases are one. The material's own det A volume would be the other
  // target, but it reads the map's extrapolation in the outer half of the smeared band:
  // where that folded (the soft disk in shear at 128 x 64, t = 5.73) it fell from 0.1276
  // to 0.0175 in one step, and the correction moved the interface 2.4 dx inward.
  const double target = b.volume0;
  const double h = grid_.min_spacing(), probe = 1e-3 * h;
  const double v = tools_.enclosed_volume(b.phi_s, eps_);
  CellField grown = b.phi_s;
  for_each_cell(grid_, [&](int i, int j) { grown(i, j) -= probe; });
  const double rate = (tools_.enclosed_volume(grown, eps_) - v) / probe;
  if (!(rate > 0) || !(target > 0)) return;
  const double delta = (target - v) / rate;
  // Only the interface's neighbourhood moves: the smeared band and two cells beyond it
  // inside, tapered to zero over two more (moved everywhere, a disk's map was dilated by
  // delta / r near its centre).
  const double band = b.own.band_cells * h, deep = eps_ + 4 * h;
  for_each_cell(grid_, [&](int i, int j) {
    const double w = std::clamp((b.phi_s(i, j) + deep) / (2 * h), 0.0, 1.0);
    if (b.phi_s(i, j) >= band || w == 0) return;
    const double X = grid_.x_cell(i) - b.xi_x(i, j), Y = grid_.y_cell(j) - b.xi_y(i, j);
    const double px = (reference_distance(b, X + b.fine_dx, Y) - reference_distance(b, X - b.fine_dx, Y)) / (2 * b.fine_dx);
    const double py = (reference_distance(b, X, Y + b.fine_dy) - reference_distance(b, X, Y - b.fine_dy)) / (2 * b.fine_dy);
    const double g2 = px * px + py * py;
    if (g2 < 0.25) return;  // a ridge of phi0 (the reference shape's medial axis): no normal to move along
    b.xi_x(i, j) += w * delta * px / g2;
    b.xi_y(i, j) += w * delta * py / g2;
    b.phi_s(i, j) -= w * delta;
  });
}

SolidDiagnostics SlsSolid::diagnostics(bool with_interface) const {
  SolidDiagnostics d;
  d.max_velocity_inside = max_velocity_inside_;
  double v0 = 0, rest = 0;
  const double revolution = grid_.axisymmetric() ? 2 * M_PI : 1.0;
  for (size_t k = 0; k < bodies_.size(); ++k) {
    const Body& b = bodies_[k];
    d.volume += tools_.enclosed_volume(b.phi_s, eps_);
    v0 += b.volume0;
    const std::array<CellField, 2> g = displacement_with_ghosts(b);
    const CellField &gx = g[0], &gy = g[1];  // named references: lambdas capture them (C++17)
    const CellStress& s = b.sigma;
    rest += resting_volume(b, gx, gy);
    for_each_cell(grid_, [&](int i, int j) {
      // W = (mu_s / 2)(tr(A A^T) - d) = (sigma_xx + sigma_yy + sigma_tt) / 2, weighted by chi
      double chi = 1.0 - smoothed_heaviside(b.phi_s(i, j), eps_);
      d.elastic_energy += chi * 0.5 * (s.xx(i, j) + s.yy(i, j) + s.tt(i, j)) * grid_.cell_volume(i) * revolution;
      if (b.phi_s(i, j) >= 0) return;
      d.max_stress = std::max(d.max_stress, stress_norm(s, i, j));
      d.max_displacement = std::max(d.max_displacement, std::hypot(b.xi_x(i, j), b.xi_y(i, j)));
      d.max_stretch = std::max(d.max_stretch, principal_stretch(s, i, j, b.spec.shear_modulus));
    });
    if (!with_interface) continue;
    auto lines = zero_contours(grid_, b.phi_s);
    d.interface.insert(d.interface.end(), lines.begin(), lines.end());
  }
  d.volume_change = v0 > 0 ? (d.volume - v0) / v0 : 0.0;
  d.volume_change_det = rest > 0 ? (d.volume - rest) / rest : 0.0;
  return d;
}

void SlsSolid::write(Hdf5Group& snapshot) const {
  const std::vector<hsize_t> dims{static_cast<hsize_t>(grid_.ny), static_cast<hsize_t>(grid_.nx)};
  for (const Body& b : bodies_) {
    std::vector<double> X, Y;
    for_each_cell(grid_, [&](int i, int j) {
      X.push_back(grid_.x_cell(i) - b.xi_x(i, j));
      Y.push_back(grid_.y_cell(j) - b.xi_y(i, j));
    });
    snapshot.write("sls_" + b.spec.name + "_X", X, dims);
    snapshot.write("sls_" + b.spec.name + "_Y", Y, dims);
    snapshot.write("sls_" + b.spec.name + "_phi_s", b.phi_s.interior(), dims);
  }
}

void SlsSolid::write_state(Hdf5Group& state) const {
  state.set_attribute("max_velocity_inside", max_velocity_inside_);
  for (const Body& b : bodies_) {
    Hdf5Group g = state.create_group(b.spec.name);
    write_state_field(g, "xi_x", b.xi_x);
    write_state_field(g, "xi_y", b.xi_y);
    write_state_field(g, "phi_s", b.phi_s);
    g.set_attribute("volume0", b.volume0);
  }
}

void SlsSolid::read_state(const Hdf5Group& state) {
  max_velocity_inside_ = read_state_number(state, "max_velocity_inside");
  for (size_t k = 0; k < bodies_.size(); ++k) {
    Body& b = bodies_[k];
    if (!state.has(b.spec.name)) throw RestartError("the restart state has no SLS body " + b.spec.name);
    const Hdf5Group g = state.open_group(b.spec.name);
    read_state_field(g, "xi_x", b.xi_x);
    read_state_field(g, "xi_y", b.xi_y);
    read_state_field(g, "phi_s", b.phi_s);
    b.volume0 = read_state_number(g, "volume0");
    refresh_stress(k);
  }
}

}  // namespace fsiv
