#include "level_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fluid_model.hpp"
#include "level_set_kernels.hpp"
#include "parallel.hpp"

namespace fsiv {

namespace {

/// WENO5 one-sided derivatives of phi at (i, j) in x and y.
void weno_gradients(const CellField& phi, const Grid& g, int i, int j, double& xm, double& xp, double& ym,
                    double& yp) {
  double qx[7], qy[7], d[4];
  for (int k = 0; k < 7; ++k) {
    qx[k] = phi(i - 3 + k, j);
    qy[k] = phi(i, j - 3 + k);
  }
  kernels::weno5_gradient(qx, qy, g.dx, g.dy, d);
  xm = d[0];
  xp = d[1];
  ym = d[2];
  yp = d[3];
}

double sign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

/// A principal curvature k read at distance d from the zero contour, carried back to it:
/// the level sets of a distance have k(d) = k0 / (1 + k0 d), so k0 = k / (1 - k d). The
/// denominator is held in [1/2, 2], which covers d from -R/2 (inside) to R (outside) for
/// a circle of radius R; beyond, the band is wider than the interface is round.
double to_zero_contour(double k, double d) { return k / std::min(2.0, std::max(0.5, 1.0 - k * d)); }

}  // namespace

void cell_velocity(const Grid& grid, const VelocityField& vel, CellField& uc, CellField& vc) {
  parallel_for_each_cell(grid, [&](int i, int j) {
    uc(i, j) = 0.5 * (vel.u(i, j) + vel.u(i + 1, j));
    vc(i, j) = 0.5 * (vel.v(i, j) + vel.v(i, j + 1));
  });
}

void LevelSetTools::transport_rate(const CellField& phi, const CellField& uc, const CellField& vc, CellField& rate,
                                   const CellRegion* region) const {
  parallel_for_each_cell(grid_, region, [&](int i, int j) {
    double u = uc(i, j), v = vc(i, j), qx[7], qy[7];
    for (int k = 0; k < 7; ++k) {
      qx[k] = phi(i - 3 + k, j);
      qy[k] = phi(i, j - 3 + k);
    }
    rate(i, j) = -(u * kernels::weno5_upwind(qx, grid_.dx, u) + v * kernels::weno5_upwind(qy, grid_.dy, v));
  });
}

void LevelSetTools::advect(CellField& phi, const VelocityAt& velocity, double t, double dt, const CellField* source,
                           const GhostFill& fill, const CellRegion* region) const {
  const GhostFill ghosts = fill ? fill : GhostFill([this](CellField& f) { bc_.fill_ghosts(f); });
  CellField uc(grid_), vc(grid_), rate(grid_), phi0 = phi, stage = phi;
  auto rk_stage = [&](double time, CellField& in) {
    velocity(time, uc, vc);
    ghosts(in);
    transport_rate(in, uc, vc, rate, region);
    if (source) parallel_for_each_cell(grid_, region, [&](int i, int j) { rate(i, j) += (*source)(i, j); });
  };
  rk_stage(t, phi);  // phi1 = phi0 + dt L(phi0)
  parallel_for_each_cell(grid_, region, [&](int i, int j) { stage(i, j) = phi0(i, j) + dt * rate(i, j); });
  rk_stage(t + dt, stage);  // phi2 = 3/4 phi0 + 1/4 (phi1 + dt L(phi1))
  parallel_for_each_cell(grid_, region, [&](int i, int j) { stage(i, j) = 0.75 * phi0(i, j) + 0.25 * (stage(i, j) + dt * rate(i, j)); });
  rk_stage(t + 0.5 * dt, stage);  // phi = 1/3 phi0 + 2/3 (phi2 + dt L(phi2))
  parallel_for_each_cell(grid_, region, [&](int i, int j) { phi(i, j) = phi0(i, j) / 3.0 + 2.0 / 3.0 * (stage(i, j) + dt * rate(i, j)); });
  ghosts(phi);
}

void LevelSetTools::reinit_rate(const CellField& phi, const CellField& phi0, const CellField& distance0,
                                const CellField& speed, CellField& rate, const CellRegion* region) const {
  const double h = grid_.min_spacing();
  parallel_for_each_cell(grid_, region, [&](int i, int j) {
    if (!std::isnan(distance0(i, j))) {  // next to the interface: Russo-Smereka
      rate(i, j) = -(sign(phi0(i, j)) * std::fabs(phi(i, j)) - distance0(i, j)) / h;
      return;
    }
    double xm, xp, ym, yp;
    weno_gradients(phi, grid_, i, j, xm, xp, ym, yp);
    const double s = speed(i, j);
    rate(i, j) = -s * (kernels::godunov_gradient(s, xm, xp, ym, yp) - 1.0);
  });
}

void LevelSetTools::reinitialize(CellField& phi, int iterations, bool subcell_fix, const CellRegion* region) const {
  bc_.fill_ghosts(phi);
  const CellField phi0 = phi;
  // Estimated distance to the interface of the cells beside it (Russo & Smereka 2000):
  // phi0 over the largest of the central and one-sided slopes.
  CellField distance0(grid_, std::numeric_limits<double>::quiet_NaN());
  if (subcell_fix) parallel_for_each_cell(grid_, region, [&](int i, int j) {
    double p = phi0(i, j);
    bool beside = p * phi0(i + 1, j) < 0 || p * phi0(i - 1, j) < 0 || p * phi0(i, j + 1) < 0 || p * phi0(i, j - 1) < 0;
    if (!beside) return;
    double cx = 0.5 * (phi0(i + 1, j) - phi0(i - 1, j)) / grid_.dx, cy = 0.5 * (phi0(i, j + 1) - phi0(i, j - 1)) / grid_.dy;
    double slope = std::max({std::hypot(cx, cy), std::fabs(phi0(i + 1, j) - p) / grid_.dx,
                             std::fabs(p - phi0(i - 1, j)) / grid_.dx, std::fabs(phi0(i, j + 1) - p) / grid_.dy,
                             std::fabs(p - phi0(i, j - 1)) / grid_.dy, 1e-12});
    distance0(i, j) = p / slope;
  });
  // The smoothed sign phi0 / sqrt(phi0^2 + |grad phi0|^2 h^2) (Peng et al. 1999).
  const double h = grid_.min_spacing();
  CellField speed(grid_);
  parallel_for_each_cell(grid_, region, [&](int i, int j) {
    double gx = (phi0(i + 1, j) - phi0(i - 1, j)) / (2 * grid_.dx), gy = (phi0(i, j + 1) - phi0(i, j - 1)) / (2 * grid_.dy);
    double denominator = std::sqrt(phi0(i, j) * phi0(i, j) + (gx * gx + gy * gy) * h * h);
    speed(i, j) = denominator > 0 ? phi0(i, j) / denominator : 0.0;  // flat zero: nothing to move
  });
  // Heun's method (RK2, TVD) in pseudo-time steps of h / 2. The stage equals phi outside
  // the region, which the iterations do not change: it is copied once.
  const double dtau = 0.5 * h;
  CellField rate(grid_), stage = phi;
  for (int it = 0; it < iterations; ++it) {
    reinit_rate(phi, phi0, distance0, speed, rate, region);
    parallel_for_each_cell(grid_, region, [&](int i, int j) { stage(i, j) = phi(i, j) + dtau * rate(i, j); });
    bc_.fill_ghosts(stage);
    reinit_rate(stage, phi0, distance0, speed, rate, region);
    parallel_for_each_cell(grid_, region, [&](int i, int j) { phi(i, j) = 0.5 * (phi(i, j) + stage(i, j) + dtau * rate(i, j)); });
    bc_.fill_ghosts(phi);
  }
}

void LevelSetTools::curvature(const CellField& phi, CellField& kappa, bool at_interface) const {
  const double dx = grid_.dx, dy = grid_.dy, cap = 1.0 / grid_.min_spacing();
  for_each_cell(grid_, [&](int i, int j) {
    double px = (phi(i + 1, j) - phi(i - 1, j)) / (2 * dx);
    double py = (phi(i, j + 1) - phi(i, j - 1)) / (2 * dy);
    double pxx = (phi(i + 1, j) - 2 * phi(i, j) + phi(i - 1, j)) / (dx * dx);
    double pyy = (phi(i, j + 1) - 2 * phi(i, j) + phi(i, j - 1)) / (dy * dy);
    double pxy = (phi(i + 1, j + 1) - phi(i + 1, j - 1) - phi(i - 1, j + 1) + phi(i - 1, j - 1)) / (4 * dx * dy);
    double g2 = px * px + py * py;
    double k = 0.0;
    if (g2 > 1e-24) {
      double g = std::sqrt(g2);
      double k_plane = (pxx * py * py - 2 * px * py * pxy + pyy * px * px) / (g2 * g);
      double k_hoop = grid_.axisymmetric() ? px / (g * grid_.x_cell(i)) : 0.0;
      if (at_interface) {
        double d = phi(i, j) / g;
        k_plane = to_zero_contour(k_plane, d);
        k_hoop = to_zero_contour(k_hoop, d);
      }
      k = k_plane + k_hoop;
    }
    kappa(i, j) = std::max(-cap, std::min(cap, k));
  });
  bc_.fill_ghosts(kappa);
}

void LevelSetTools::extend(const CellField& phi, CellField& q, double band, int iterations, bool linear,
                           const GhostFill& fill) const {
  const GhostFill ghosts = fill ? fill : GhostFill([this](CellField& f) { bc_.fill_ghosts(f); });
  // The normals at the boundary cells read phi's ghosts, filled here from its interior:
  // a caller's shifted copy kept the unshifted ghosts, and a wall row's normal then
  // pointed at the wall or away from it by the shift alone.
  CellField level = phi;
  bc_.fill_ghosts(level);
  auto normal = [&](int i, int j, double& nx, double& ny) {
    nx = (level(i + 1, j) - level(i - 1, j)) / (2 * grid_.dx);
    ny = (level(i, j + 1) - level(i, j - 1)) / (2 * grid_.dy);
    double len = std::hypot(nx, ny);
    if (len == 0) return false;
    nx /= len;
    ny /= len;
    return true;
  };
  // The band cells and their normals, once: phi does not change across the sweeps.
  struct BandCell {
    int i, j;
    double nx, ny;
  };
  std::vector<BandCell> cells;
  for_each_cell(grid_, [&](int i, int j) {
    double nx, ny;
    if (level(i, j) >= 0 && level(i, j) < band && normal(i, j, nx, ny)) cells.push_back({i, j, nx, ny});
  });
  // Rows of the band (cells is row-major), for the sweeps that run a row backwards.
  std::vector<size_t> row_start{0};
  for (size_t k = 1; k < cells.size(); ++k)
    if (cells[k].j != cells[k - 1].j) row_start.push_back(k);
  row_start.push_back(cells.size());
  // The steady upwind equation n . grad q = rhs at a band cell, solved for the cell,
  //   q = (|nx| / dx q_upwind-x + |ny| / dy q_upwind-y + rhs) / (|nx| / dx + |ny| / dy),
  // by Gauss-Seidel sweeps in the four orders of i and j (fast sweeping, Zhao 2005): each
  // order carries the values along the normals of one quadrant, so a round of four
  // reaches the whole band where pseudo-time steps of dx / 2 needed two per cell of
  // width. Rounds repeat until a round changes no value by more than 1e-10 of the
  // band's largest (two to four rounds on the elastic-wall cavity).
  auto relax = [&](CellField& f, const CellField* rhs, size_t k) {
    const auto [i, j, nx, ny] = cells[k];
    const double ax = std::fabs(nx) / grid_.dx, ay = std::fabs(ny) / grid_.dy;
    const double up_x = nx > 0 ? f(i - 1, j) : f(i + 1, j), up_y = ny > 0 ? f(i, j - 1) : f(i, j + 1);
    const double value = (ax * up_x + ay * up_y + (rhs ? (*rhs)(i, j) : 0.0)) / (ax + ay);
    const double change = std::fabs(value - f(i, j));
    f(i, j) = value;
    return change;
  };
  auto solve = [&](CellField& f, const CellField* rhs) {
    const size_t rows = row_start.size() - 1;
    for (int round = 0; round < std::max(1, iterations / 4); ++round) {
      double change = 0, largest = 0;
      for (int order = 0; order < 4; ++order) {
        ghosts(f);
        const bool rows_up = order % 2 == 0, cells_right = order < 2;
        for (size_t r = 0; r < rows; ++r) {
          const size_t row = rows_up ? r : rows - 1 - r, begin = row_start[row], end = row_start[row + 1];
          for (size_t c = 0; c < end - begin; ++c)
            change = std::max(change, relax(f, rhs, cells_right ? begin + c : end - 1 - c));
        }
      }
      for (const BandCell& c : cells) largest = std::max(largest, std::fabs(f(c.i, c.j)));
      if (!(change > 1e-10 * largest)) break;
    }
  };
  CellField qn(grid_);
  if (linear) {  // the normal derivative inside, then extended constant
    ghosts(q);
    // From inside values only: a neighbour outside holds what the caller left there (for
    // SLS's map, an advected extrapolation about to be replaced), and a slope read
    // through it fed that error back into the solid. Beside the interface the difference
    // is one-sided into the region, second order where two cells are inside, first order
    // otherwise; a linear field is reproduced either way.
    auto slope = [&](int i, int j, int di, int dj, double h) {
      const bool minus = level(i - di, j - dj) < 0, plus = level(i + di, j + dj) < 0;
      if (plus == minus) return (q(i + di, j + dj) - q(i - di, j - dj)) / (2 * h);
      const int s = plus ? 1 : -1, i1 = i + s * di, j1 = j + s * dj, i2 = i1 + s * di, j2 = j1 + s * dj;
      if (level(i2, j2) < 0) return s * (4 * q(i1, j1) - 3 * q(i, j) - q(i2, j2)) / (2 * h);
      return s * (q(i1, j1) - q(i, j)) / h;
    };
    // Only the cells within a few spacings inside are read: a band cell's upwind
    // neighbours and the wall ghosts beside it.
    const double deepest = -3 * grid_.min_spacing();
    parallel_for_each_cell(grid_, [&](int i, int j) {
      double nx, ny;
      if (level(i, j) < 0 && level(i, j) > deepest && normal(i, j, nx, ny)) qn(i, j) = nx * slope(i, j, 1, 0, grid_.dx) + ny * slope(i, j, 0, 1, grid_.dy);
    });
    solve(qn, nullptr);
    ghosts(qn);
  }
  solve(q, linear ? &qn : nullptr);
  ghosts(q);
}

double LevelSetTools::distance_defect(const CellField& phi, double width) const {
  double worst = 0;
  for_each_cell(grid_, [&](int i, int j) {
    if (!(std::fabs(phi(i, j)) < width)) return;
    double gx = (phi(i + 1, j) - phi(i - 1, j)) / (2 * grid_.dx), gy = (phi(i, j + 1) - phi(i, j - 1)) / (2 * grid_.dy);
    worst = std::max(worst, std::fabs(std::hypot(gx, gy) - 1));
  });
  return worst;
}

double LevelSetTools::enclosed_volume(const CellField& phi, double eps) const {
  double v = 0;
  for_each_cell(grid_, [&](int i, int j) { v += (1.0 - smoothed_heaviside(phi(i, j), eps)) * grid_.cell_volume(i); });
  return grid_.axisymmetric() ? 2.0 * M_PI * v : v;
}

}  // namespace fsiv
