// ZFM's spread transfer (zfm/force_spreading.hpp): the nodal forces are the elastic
// energy's gradient, and spreading them is the adjoint of the node velocity's
// interpolation, so the fluid's power on the faces equals the nodes' power.
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>

#include "catch.hpp"
#include "force_spreading.hpp"
#include "mesh_generation.hpp"
#include "shape.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

std::array<SideCondition, 4> sides(BoundaryKind l, BoundaryKind r, BoundaryKind b, BoundaryKind t) {
  std::array<SideCondition, 4> s{};
  s[static_cast<int>(Side::left)].kind = l;
  s[static_cast<int>(Side::right)].kind = r;
  s[static_cast<int>(Side::bottom)].kind = b;
  s[static_cast<int>(Side::top)].kind = t;
  return s;
}

/// W = sum_e |e0| (mu/2 tr(A^T A) - mu det A): its gradient is minus the nodal force
/// wherever every det A = 1 (force_spreading.cpp takes sigma = mu (A A^T - I)).
double energy(const TriangleMesh& m, double mu) {
  double w = 0;
  for (size_t e = 0; e < m.elements(); ++e) {
    ElementStrain s = element_strain(m, e, false);
    w += element_geometry(m, e, false).area0 * mu * (0.5 * (s.A.transpose() * s.A).trace() - s.A.determinant());
  }
  return w;
}

/// The cell velocity (mean of the two faces) at cell (i, j), ghosts by the wall rules
/// ZfmSolid applies before interpolating: odd at a no-slip wall, odd in the normal
/// component at a free-slip wall or the axis, even elsewhere; periodic sides wrap.
Point2 cell_velocity_with_ghosts(const Grid& g, const BoundaryConditions& bc, const VelocityField& vel, int i, int j) {
  double sx = 1, sy = 1;
  auto fold = [&](int& k, int n, Side lo, Side hi, bool vertical) {
    if (k >= 0 && k < n) return;
    BoundaryKind kind = bc.side(k < 0 ? lo : hi).kind;
    if (kind == BoundaryKind::periodic) {
      k = (k + n) % n;
      return;
    }
    k = k < 0 ? 0 : n - 1;
    if (kind == BoundaryKind::no_slip || kind == BoundaryKind::moving_wall) sx = -sx, sy = -sy;
    if (kind == BoundaryKind::free_slip || kind == BoundaryKind::axis) (vertical ? sx : sy) *= -1;
  };
  fold(i, g.nx, Side::left, Side::right, true);
  fold(j, g.ny, Side::bottom, Side::top, false);
  return {sx * 0.5 * (vel.u(i, j) + vel.u(i + 1, j)), sy * 0.5 * (vel.v(i, j) + vel.v(i, j + 1))};
}

/// The node velocity, read as ZfmSolid::velocity_at reads it.
Point2 interpolate(const Grid& g, const BoundaryConditions& bc, const VelocityField& vel, Point2 p) {
  double s = (p.x() - g.x0) / g.dx - 0.5, t = (p.y() - g.y0) / g.dy - 0.5;
  int i = std::clamp(static_cast<int>(std::floor(s)), -1, g.nx - 1), j = std::clamp(static_cast<int>(std::floor(t)), -1, g.ny - 1);
  double a = std::clamp(s - i, 0.0, 1.0), c = std::clamp(t - j, 0.0, 1.0);
  return (1 - a) * (1 - c) * cell_velocity_with_ghosts(g, bc, vel, i, j) +
         a * (1 - c) * cell_velocity_with_ghosts(g, bc, vel, i + 1, j) +
         (1 - a) * c * cell_velocity_with_ghosts(g, bc, vel, i, j + 1) +
         a * c * cell_velocity_with_ghosts(g, bc, vel, i + 1, j + 1);
}

}  // namespace

TEST_CASE("ZFM force spreading: the nodal forces are the elastic energy's gradient", "[zfm]") {
  Grid g(16, 16, 0.0, 1.0, 0.0, 1.0, Coordinates::planar);
  TriangleMesh m = mesh_region(*make_disk({0.5, 0.5}, 0.3), g, 0.05, 25.0);
  const double mu = 0.7, gamma = 0.4;
  for (size_t n = 0; n < m.nodes(); ++n) m.x[n] = m.X[n] + Point2(gamma * (m.X[n].y() - 0.5), 0.0);  // det A = 1
  std::vector<Point2> f = elastic_nodal_forces(m, mu, false);
  double worst = 0, scale = 0;
  const double h = 1e-6;
  for (size_t n = 0; n < m.nodes(); n += 7)
    for (int c = 0; c < 2; ++c) {
      TriangleMesh p = m, q = m;
      p.x[n][c] += h;
      q.x[n][c] -= h;
      double gradient = (energy(p, mu) - energy(q, mu)) / (2 * h);
      worst = std::max(worst, std::fabs(f[n][c] + gradient));
      scale = std::max(scale, std::fabs(f[n][c]));
    }
  std::printf("nodal forces of a sheared disk: max |F + dW/dx| = %.3e of max |F| = %.3e\n", worst, scale);
  CHECK(scale > 1e-3);
  CHECK(worst < 1e-7 * scale);
}

TEST_CASE("ZFM force spreading: the adjoint of the node velocity's interpolation, at walls, slip sides, the axis and "
          "periodic sides",
          "[zfm]") {
  struct Case {
    const char* name;
    Grid grid;
    std::array<SideCondition, 4> sides;
  };
  using K = BoundaryKind;
  for (const Case& k : {Case{"planar, periodic in x, no-slip bottom, free-slip top",
                             Grid(12, 10, 0.0, 1.2, 0.0, 1.0, Coordinates::planar),
                             sides(K::periodic, K::periodic, K::no_slip, K::free_slip)},
                        Case{"axisymmetric, axis, no-slip right, free-slip bottom, outflow top",
                             Grid(10, 14, 0.0, 1.0, -0.4, 1.0, Coordinates::axisymmetric),
                             sides(K::axis, K::no_slip, K::free_slip, K::outflow)}}) {
    const Grid& g = k.grid;
    BoundaryConditions bc(g, k.sides);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
    VelocityField vel(g), accel(g);
    CellField rho(g);
    for (int j = 0; j < vel.u.nj(); ++j)
      for (int i = 0; i < vel.u.ni(); ++i) vel.u(i, j) = sym(rng);
    for (int j = 0; j < vel.v.nj(); ++j)
      for (int i = 0; i < vel.v.ni(); ++i) vel.v(i, j) = sym(rng);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) rho(i, j) = 1 + unit(rng);
    bc.fill_ghosts(rho);
    // The fluid's boundary faces: zero normal velocity at walls, slip sides and the axis;
    // one face twice when periodic; an outflow face is free.
    for (int j = 0; j < g.ny; ++j) {
      if (bc.periodic_x()) vel.u(g.nx, j) = vel.u(0, j);
      else vel.u(0, j) = vel.u(g.nx, j) = 0.0;
    }
    for (int i = 0; i < g.nx; ++i) {
      vel.v(i, 0) = 0.0;
      if (bc.side(Side::top).kind != K::outflow) vel.v(i, g.ny) = 0.0;
    }
    std::vector<Point2> at, force;
    std::vector<std::array<bool, 2>> held;
    for (int n = 0; n < 300; ++n) {
      at.emplace_back(g.x0 + (g.x1() - g.x0) * unit(rng), g.y0 + (g.y1() - g.y0) * unit(rng));
      force.emplace_back(sym(rng), sym(rng));
      held.push_back({n % 11 == 0, n % 13 == 0});
    }
    accel.u.fill(0.0);
    accel.v.fill(0.0);
    spread_nodal_forces(g, bc, at, force, held, rho, accel);
    double nodes = 0, faces = 0, size = 0;
    for (size_t n = 0; n < at.size(); ++n) {
      Point2 u = interpolate(g, bc, vel, at[n]);
      for (int c = 0; c < 2; ++c)
        if (!held[n][c]) {
          nodes += force[n][c] * u[c];
          size += std::fabs(force[n][c] * u[c]);
        }
    }
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < accel.u.ni(); ++i) {
        if (bc.periodic_x() && i == g.nx) continue;  // face nx is face 0
        int il = bc.periodic_x() ? (i - 1 + g.nx) % g.nx : i - 1, ir = i % g.nx;
        faces += 0.5 * (rho(il, j) + rho(ir, j)) * g.radius(g.x_node(i)) * g.dx * g.dy * accel.u(i, j) * vel.u(i, j);
      }
    for (int j = 0; j <= g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        faces += 0.5 * (rho(i, j - 1) + rho(i, j)) * g.radius(g.x_cell(i)) * g.dx * g.dy * accel.v(i, j) * vel.v(i, j);
    std::printf("%s: power at the nodes %.15f, on the faces %.15f\n", k.name, nodes, faces);
    CHECK(size > 1.0);
    CHECK(std::fabs(nodes - faces) < 1e-12 * size);
  }
}
