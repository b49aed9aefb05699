#include "force_spreading.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace fsiv {

std::vector<Point2> elastic_nodal_forces(const TriangleMesh& m, double mu, bool axisymmetric) {
  std::vector<Point2> force(m.nodes(), Point2(0, 0));
  for (size_t e = 0; e < m.elements(); ++e) {
    const auto& t = m.tri[e];
    const Point2 p[3] = {m.x[t[0]], m.x[t[1]], m.x[t[2]]};
    const double twice_area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    const ElementStrain s = element_strain(m, e, axisymmetric);
    const Eigen::Matrix2d sigma = mu * (s.A * s.A.transpose() - Eigen::Matrix2d::Identity());
    const double rbar = axisymmetric ? (p[0].x() + p[1].x() + p[2].x()) / 3 : 1.0;
    const double weight = 0.5 * std::fabs(twice_area) * rbar;
    const double hoop = axisymmetric ? mu * (s.hoop * s.hoop - 1) * 0.5 * std::fabs(twice_area) / 3 : 0.0;
    for (int a = 0; a < 3; ++a) {
      const Point2& b = p[(a + 1) % 3];
      const Point2& c = p[(a + 2) % 3];
      const Eigen::Vector2d grad_n((b.y() - c.y()) / twice_area, (c.x() - b.x()) / twice_area);
      const Eigen::Vector2d f = -weight * (sigma * grad_n);
      force[t[a]] += Point2(f(0) - hoop, f(1));
    }
  }
  return force;
}

namespace {

/// Where the interpolation's cell (i, j) takes its value: an interior cell and, per
/// component, the sign of the wall ghost rule.
struct CellImage {
  int i, j;
  double sign_x = 1, sign_y = 1;
};

CellImage image_of(const Grid& g, const BoundaryConditions& bc, int i, int j) {
  CellImage c{i, j};
  auto fold = [&](int& k, int n, Side lo, Side hi, bool vertical) {
    if (k >= 0 && k < n) return;
    const Side s = k < 0 ? lo : hi;
    const BoundaryKind kind = bc.side(s).kind;
    if (kind == BoundaryKind::periodic) {
      k = (k % n + n) % n;
      return;
    }
    k = k < 0 ? 0 : n - 1;
    if (kind == BoundaryKind::no_slip || kind == BoundaryKind::moving_wall) {
      c.sign_x = -c.sign_x;
      c.sign_y = -c.sign_y;
    } else if (kind == BoundaryKind::free_slip || kind == BoundaryKind::axis) {
      (vertical ? c.sign_x : c.sign_y) *= -1;
    }
  };
  fold(c.i, g.nx, Side::left, Side::right, true);
  fold(c.j, g.ny, Side::bottom, Side::top, false);
  return c;
}

double wrap(double v, double lo, double hi) {
  const double len = hi - lo;
  return lo + std::fmod(std::fmod(v - lo, len) + len, len);
}

}  // namespace

CellStencil cell_stencil(const Grid& g, const BoundaryConditions& bc, Point2 p) {
  if (bc.periodic_x()) p.x() = wrap(p.x(), g.x0, g.x1());
  if (bc.periodic_y()) p.y() = wrap(p.y(), g.y0, g.y1());
  const double s = (p.x() - g.x0) / g.dx - 0.5, t = (p.y() - g.y0) / g.dy - 0.5;
  const int i = std::clamp(static_cast<int>(std::floor(s)), -1, g.nx - 1);
  const int j = std::clamp(static_cast<int>(std::floor(t)), -1, g.ny - 1);
  const double a = std::clamp(s - i, 0.0, 1.0), c = std::clamp(t - j, 0.0, 1.0);
  const std::array<double, 4> w{(1 - a) * (1 - c), a * (1 - c), (1 - a) * c, a * c};
  const std::array<int, 4> di{0, 1, 0, 1}, dj{0, 0, 1, 1};
  CellStencil st;
  for (int k = 0; k < 4; ++k) {
    const CellImage im = image_of(g, bc, i + di[k], j + dj[k]);
    st.i[k] = im.i;
    st.j[k] = im.j;
    st.weight[k] = w[k];
    st.sign_x[k] = im.sign_x;
    st.sign_y[k] = im.sign_y;
  }
  return st;
}

Point2 interpolate_cell_velocity(const CellStencil& st, const CellField& uc, const CellField& vc) {
  Point2 u(0, 0);
  for (int k = 0; k < 4; ++k) {
    u.x() += st.weight[k] * (st.sign_x[k] * uc(st.i[k], st.j[k]));
    u.y() += st.weight[k] * (st.sign_y[k] * vc(st.i[k], st.j[k]));
  }
  return u;
}

void spread_nodal_forces(const Grid& g, const BoundaryConditions& bc, const std::vector<Point2>& at,
                         const std::vector<Point2>& force, const std::vector<std::array<bool, 2>>& held,
                         const CellField& rho, VelocityField& accel) {
  CellField fx(g), fy(g);
  fx.fill(0.0);
  fy.fill(0.0);
  for (size_t a = 0; a < at.size(); ++a) {
    const CellStencil st = cell_stencil(g, bc, at[a]);
    const double fa_x = held[a][0] ? 0.0 : force[a].x(), fa_y = held[a][1] ? 0.0 : force[a].y();
    for (int k = 0; k < 4; ++k) {
      fx(st.i[k], st.j[k]) += st.sign_x[k] * st.weight[k] * fa_x;
      fy(st.i[k], st.j[k]) += st.sign_y[k] * st.weight[k] * fa_y;
    }
  }
  for (int j = 0; j < accel.u.nj(); ++j)
    for (int i = 0; i < accel.u.ni(); ++i) {
      const double r = g.radius(g.x_node(i));
      if (r == 0.0 || !bc.u_is_unknown(i, j)) continue;
      const bool periodic = bc.periodic_x();
      const int il = periodic ? (i - 1 + g.nx) % g.nx : i - 1, ir = periodic ? i % g.nx : i;
      const double rho_f = 0.5 * (rho(il, j) + rho(ir, j));
      // A ghost cell's share was folded into the interior one (image_of).
      const double left = il >= 0 ? fx(il, j) : 0.0, right = ir < g.nx ? fx(ir, j) : 0.0;
      accel.u(i, j) += 0.5 * (left + right) / (rho_f * r * g.dx * g.dy);
    }
  for (int j = 0; j < accel.v.nj(); ++j)
    for (int i = 0; i < accel.v.ni(); ++i) {
      if (!bc.v_is_unknown(i, j)) continue;
      const bool periodic = bc.periodic_y();
      const int jl = periodic ? (j - 1 + g.ny) % g.ny : j - 1, jr = periodic ? j % g.ny : j;
      const double rho_f = 0.5 * (rho(i, jl) + rho(i, jr));
      const double below = jl >= 0 ? fy(i, jl) : 0.0, above = jr < g.ny ? fy(i, jr) : 0.0;
      accel.v(i, j) += 0.5 * (below + above) / (rho_f * g.radius(g.x_cell(i)) * g.dx * g.dy);
    }
}

}  // namespace fsiv
