#include "advection.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "advection_kernels.hpp"
#include "restart_state.hpp"

namespace fsiv {

void MusclAdvection::subtract_extrapolated(const VelocityField& vel, VelocityField& accel) {
  advective_term(vel, now_);
  for (int j = 0; j < vel.u.nj(); ++j)
    for (int i = 0; i < vel.u.ni(); ++i) accel.u(i, j) -= have_prev_ ? 1.5 * now_.u(i, j) - 0.5 * prev_.u(i, j) : now_.u(i, j);
  for (int j = 0; j < vel.v.nj(); ++j)
    for (int i = 0; i < vel.v.ni(); ++i) accel.v(i, j) -= have_prev_ ? 1.5 * now_.v(i, j) - 0.5 * prev_.v(i, j) : now_.v(i, j);
  std::swap(now_, prev_);
  have_prev_ = true;
}

void MusclAdvection::write_state(Hdf5Group& state) const {
  state.set_attribute("advection_have_previous", have_prev_ ? 1.0 : 0.0);
  if (have_prev_) write_state_field(state, "advection_previous", prev_);
}

void MusclAdvection::read_state(const Hdf5Group& state) {
  have_prev_ = read_state_number(state, "advection_have_previous") != 0.0;
  if (have_prev_) read_state_field(state, "advection_previous", prev_);
}

void MusclAdvection::advective_term(const VelocityField& vel, VelocityField& n) const {
  const Grid& g = grid_;
  const XFaceField& u = vel.u;
  const YFaceField& v = vel.v;
  const bool lim = limiter_ == SlopeLimiter::monotonized_central;
  using kernels::muscl_face;

  // x-momentum on x-faces.
  for (int j = 0; j < u.nj(); ++j)
    for (int i = 0; i < u.ni(); ++i) {
      auto flux_x = [&](int c) {  // through the cell centre between faces c and c+1
        double a = 0.5 * (u(c, j) + u(c + 1, j));
        return g.radius(g.x_cell(c)) * a * muscl_face(u(c - 1, j), u(c, j), u(c + 1, j), u(c + 2, j), a, lim);
      };
      auto flux_y = [&](int k) {  // through the node (i, k), between u(i, k-1) and u(i, k)
        double a = 0.5 * (v(i - 1, k) + v(i, k));
        return a * muscl_face(u(i, k - 2), u(i, k - 1), u(i, k), u(i, k + 1), a, lim);
      };
      double r = g.radius(g.x_node(i));
      n.u(i, j) = r > 0.0 ? (flux_x(i) - flux_x(i - 1)) / (r * g.dx) + (flux_y(j + 1) - flux_y(j)) / g.dy
                          : 0.0;
    }
  // y-momentum on y-faces.
  for (int j = 0; j < v.nj(); ++j)
    for (int i = 0; i < v.ni(); ++i) {
      auto flux_x = [&](int k) {  // through the node (k, j), between v(k-1, j) and v(k, j)
        double a = 0.5 * (u(k, j - 1) + u(k, j));
        return g.radius(g.x_node(k)) * a * muscl_face(v(k - 2, j), v(k - 1, j), v(k, j), v(k + 1, j), a, lim);
      };
      auto flux_y = [&](int c) {  // through the cell centre between faces c and c+1
        double a = 0.5 * (v(i, c) + v(i, c + 1));
        return a * muscl_face(v(i, c - 1), v(i, c), v(i, c + 1), v(i, c + 2), a, lim);
      };
      double r = g.radius(g.x_cell(i));
      n.v(i, j) = (flux_x(i + 1) - flux_x(i)) / (r * g.dx) + (flux_y(j) - flux_y(j - 1)) / g.dy;
    }
}

double MusclAdvection::max_stable_dt(const VelocityField& vel, double wall_speed) const {
  double umax = std::max({vel.u.max_abs(), vel.v.max_abs(), wall_speed});
  if (!(umax > 0.0)) return std::isnan(umax) ? 0.0 : std::numeric_limits<double>::infinity();
  return grid_.min_spacing() / (2.0 * umax);
}

}  // namespace fsiv
