#include "boundary.hpp"

#include <cmath>
#include <stdexcept>

namespace fsiv {

const std::array<Side, 4>& all_sides() {
  static const std::array<Side, 4> sides{Side::left, Side::right, Side::bottom, Side::top};
  return sides;
}

std::string to_string(Side s) {
  static const char* names[] = {"left", "right", "bottom", "top"};
  return names[static_cast<int>(s)];
}

const std::vector<std::string>& boundary_kind_names() {
  static const std::vector<std::string> names{"no_slip", "moving_wall", "free_slip",
                                              "axis",    "outflow",     "periodic"};
  return names;
}

std::string to_string(BoundaryKind k) { return boundary_kind_names()[static_cast<int>(k)]; }

namespace {

/// Calls f(i, j) for each ghost of an ni x nj interior padded by G, row by row: the frame
/// only (the interior is ni nj of the (ni + 2G)(nj + 2G) slots, and the extensions fill
/// ghosts once a sweep).
template <class F>
void for_each_ghost(int ni, int nj, int G, F&& f) {
  for (int j = -G; j < nj + G; ++j) {
    if (j < 0 || j >= nj) {
      for (int i = -G; i < ni + G; ++i) f(i, j);
      continue;
    }
    for (int i = -G; i < 0; ++i) f(i, j);
    for (int i = ni; i < ni + G; ++i) f(i, j);
  }
}

GhostImage compose(const GhostImage& outer, const GhostImage& inner) {
  // outer maps the ghost onto the point `inner` was asked for; inner maps that further.
  return {inner.i, inner.j, outer.sign * inner.sign, outer.sign * inner.offset + outer.offset};
}

/// Normal component along its own direction: index k in [0, n] is the face range.
/// Returns the image of index k for the low side `lo` and the high side `hi`.
GhostImage normal_rule(int k, int n, BoundaryKind lo, BoundaryKind hi, bool periodic) {
  GhostImage g;
  if (periodic) {
    g.i = ((k % n) + n) % n;  // face n is the alias of face 0
    return g;
  }
  if (k < 0) {
    if (lo == BoundaryKind::outflow) g.i = 0;
    else { g.i = -k; g.sign = -1.0; }
  } else if (k > n) {
    if (hi == BoundaryKind::outflow) g.i = n;
    else { g.i = 2 * n - k; g.sign = -1.0; }
  } else {
    g.i = k;
  }
  return g;
}

}  // namespace

BoundaryConditions::BoundaryConditions(const Grid& grid, std::array<SideCondition, 4> sides)
    : grid_(grid), sides_(std::move(sides)) {
  auto kind = [&](Side s) { return side(s).kind; };
  if ((kind(Side::left) == BoundaryKind::periodic) != (kind(Side::right) == BoundaryKind::periodic))
    throw std::invalid_argument("periodic boundaries come in pairs: left and right must both be periodic");
  if ((kind(Side::bottom) == BoundaryKind::periodic) != (kind(Side::top) == BoundaryKind::periodic))
    throw std::invalid_argument("periodic boundaries come in pairs: bottom and top must both be periodic");
  for (Side s : all_sides()) {
    if (kind(s) != BoundaryKind::axis) continue;
    if (s != Side::left || !grid.axisymmetric() || grid.x0 != 0.0)
      throw std::invalid_argument("an axis boundary is only valid on the left side (r = 0) of an axisymmetric domain starting at r = 0");
  }
  if (grid.axisymmetric() && grid.x0 == 0.0 && kind(Side::left) != BoundaryKind::axis)
    throw std::invalid_argument("an axisymmetric domain starting at r = 0 needs boundary.left.type = \"axis\"");
  if (grid.axisymmetric() && periodic_x())
    throw std::invalid_argument("an axisymmetric domain cannot be periodic in r");
}

double BoundaryConditions::wall_speed(Side s, double x, double y, double t) const {
  const SideCondition& c = side(s);
  return c.kind == BoundaryKind::moving_wall ? c.tangential_velocity(x, y, t) : 0.0;
}

bool BoundaryConditions::u_is_unknown(int i, int /*j*/) const {
  if (i == 0) return side(Side::left).kind == BoundaryKind::outflow || periodic_x();
  if (i == grid_.nx) return side(Side::right).kind == BoundaryKind::outflow;
  return true;
}

bool BoundaryConditions::v_is_unknown(int /*i*/, int j) const {
  if (j == 0) return side(Side::bottom).kind == BoundaryKind::outflow || periodic_y();
  if (j == grid_.ny) return side(Side::top).kind == BoundaryKind::outflow;
  return true;
}

GhostImage BoundaryConditions::resolve_u(int i, int j, double t) const {
  const Grid& g = grid_;
  GhostImage img = normal_rule(i, g.nx, side(Side::left).kind, side(Side::right).kind, periodic_x());
  img.j = j;
  if (j >= 0 && j < g.ny) return img;
  // Tangential direction: u is tangential on the bottom and top sides.
  GhostImage tan;
  tan.i = img.i;
  if (periodic_y()) {
    tan.j = ((j % g.ny) + g.ny) % g.ny;
    return compose(img, tan);
  }
  Side s = j < 0 ? Side::bottom : Side::top;
  tan.j = j < 0 ? -1 - j : 2 * g.ny - 1 - j;
  BoundaryKind k = side(s).kind;
  if (k == BoundaryKind::no_slip || k == BoundaryKind::moving_wall) {
    tan.sign = -1.0;
    tan.offset = 2.0 * wall_speed(s, g.x_node(img.i), j < 0 ? g.y0 : g.y1(), t);
  }
  return compose(img, tan);
}

GhostImage BoundaryConditions::resolve_v(int i, int j, double t) const {
  const Grid& g = grid_;
  GhostImage n = normal_rule(j, g.ny, side(Side::bottom).kind, side(Side::top).kind, periodic_y());
  GhostImage img{i, n.i, n.sign, n.offset};
  if (i >= 0 && i < g.nx) return img;
  GhostImage tan;
  tan.j = img.j;
  if (periodic_x()) {
    tan.i = ((i % g.nx) + g.nx) % g.nx;
    return compose(img, tan);
  }
  Side s = i < 0 ? Side::left : Side::right;
  tan.i = i < 0 ? -1 - i : 2 * g.nx - 1 - i;
  BoundaryKind k = side(s).kind;
  if (k == BoundaryKind::no_slip || k == BoundaryKind::moving_wall) {
    tan.sign = -1.0;
    tan.offset = 2.0 * wall_speed(s, i < 0 ? g.x0 : g.x1(), g.y_node(img.j), t);
  }
  return compose(img, tan);
}

GhostImage BoundaryConditions::resolve_cell(int i, int j) const {
  auto wrap = [](int k, int n, bool periodic) {
    if (periodic) return ((k % n) + n) % n;
    if (k < 0) return -1 - k;
    if (k >= n) return 2 * n - 1 - k;
    return k;
  };
  return {wrap(i, grid_.nx, periodic_x()), wrap(j, grid_.ny, periodic_y()), 1.0, 0.0};
}

void BoundaryConditions::fill_ghosts(VelocityField& vel, double t) const {
  XFaceField& u = vel.u;
  YFaceField& v = vel.v;
  const int G = XFaceField::ghost;
  for (int j = 0; j < u.nj(); ++j) {
    if (!u_is_unknown(0, j) && !periodic_x()) u(0, j) = 0.0;
    if (!u_is_unknown(grid_.nx, j)) u(grid_.nx, j) = periodic_x() ? u(0, j) : 0.0;
  }
  for (int i = 0; i < v.ni(); ++i) {
    if (!v_is_unknown(i, 0) && !periodic_y()) v(i, 0) = 0.0;
    if (!v_is_unknown(i, grid_.ny)) v(i, grid_.ny) = periodic_y() ? v(i, 0) : 0.0;
  }
  for_each_ghost(u.ni(), u.nj(), G, [&](int i, int j) {
    GhostImage g = resolve_u(i, j, t);
    u(i, j) = g.sign * u(g.i, g.j) + g.offset;
  });
  for_each_ghost(v.ni(), v.nj(), G, [&](int i, int j) {
    GhostImage g = resolve_v(i, j, t);
    v(i, j) = g.sign * v(g.i, g.j) + g.offset;
  });
}

void BoundaryConditions::fill_ghosts(CellField& c) const {
  for_each_ghost(c.ni(), c.nj(), CellField::ghost, [&](int i, int j) {
    GhostImage g = resolve_cell(i, j);
    c(i, j) = c(g.i, g.j);
  });
}

bool BoundaryConditions::time_dependent() const {
  for (Side s : all_sides())
    if (side(s).kind == BoundaryKind::moving_wall && side(s).tangential_velocity.uses_time()) return true;
  return false;
}

double BoundaryConditions::max_wall_speed(double t) const {
  double m = 0;
  for (Side s : all_sides()) {
    if (side(s).kind != BoundaryKind::moving_wall) continue;
    bool horizontal = s == Side::bottom || s == Side::top;
    int n = horizontal ? grid_.nx : grid_.ny;
    for (int k = 0; k <= n; ++k) {
      double x = horizontal ? grid_.x_node(k) : (s == Side::left ? grid_.x0 : grid_.x1());
      double y = horizontal ? (s == Side::bottom ? grid_.y0 : grid_.y1()) : grid_.y_node(k);
      m = std::max(m, std::fabs(wall_speed(s, x, y, t)));
    }
  }
  return m;
}

}  // namespace fsiv
