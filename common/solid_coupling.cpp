#include "solid_coupling.hpp"

#include <algorithm>
#include <cmath>

#include "fluid_model.hpp"

namespace fsiv {

double cell_average_at_node(const CellField& f, int i, int j) {
  return 0.25 * (f(i - 1, j - 1) + f(i, j - 1) + f(i - 1, j) + f(i, j));
}

void add_conservative_coupling(const Grid& g, const BoundaryConditions& bc, CellStress s, const CellField& phi,
                               double eps, const CellField& rho, VelocityField& accel) {
  CellField chi(g);
  for_each_cell(g, [&](int i, int j) {  // chi sigma
    chi(i, j) = 1.0 - smoothed_heaviside(phi(i, j), eps);
    s.xx(i, j) *= chi(i, j);
    s.yy(i, j) *= chi(i, j);
    s.xy(i, j) *= chi(i, j);
    s.tt(i, j) *= chi(i, j);
  });
  for (CellField* f : {&s.xx, &s.yy, &s.xy, &s.tt, &chi}) bc.fill_ghosts(*f);
  auto node_xy = [&](int i, int j) {
    return s.xy_node ? cell_average_at_node(chi, i, j) * (*s.xy_node)(i, j) : cell_average_at_node(s.xy, i, j);
  };
  for (int j = 0; j < accel.u.nj(); ++j)
    for (int i = 0; i < accel.u.ni(); ++i) {
      double r = g.radius(g.x_node(i));
      if (r == 0.0) continue;  // the axis face carries no force
      double f = (g.radius(g.x_cell(i)) * s.xx(i, j) - g.radius(g.x_cell(i - 1)) * s.xx(i - 1, j)) / (r * g.dx) +
                 (node_xy(i, j + 1) - node_xy(i, j)) / g.dy;
      if (g.axisymmetric()) f -= 0.5 * (s.tt(i - 1, j) + s.tt(i, j)) / r;
      accel.u(i, j) += f / (0.5 * (rho(i - 1, j) + rho(i, j)));
    }
  for (int j = 0; j < accel.v.nj(); ++j)
    for (int i = 0; i < accel.v.ni(); ++i) {
      double f = (g.radius(g.x_node(i + 1)) * node_xy(i + 1, j) - g.radius(g.x_node(i)) * node_xy(i, j)) /
                     (g.radius(g.x_cell(i)) * g.dx) +
                 (s.yy(i, j) - s.yy(i, j - 1)) / g.dy;
      accel.v(i, j) += f / (0.5 * (rho(i, j - 1) + rho(i, j)));
    }
}

void add_split_coupling(const Grid& g, const BoundaryConditions& bc, CellStress s, CellField phi, double eps,
                        const CellField& rho, VelocityField& accel) {
  for (CellField* f : {&s.xx, &s.yy, &s.xy, &phi}) bc.fill_ghosts(*f);
  auto node_xy = [&](int i, int j) { return s.xy_node ? (*s.xy_node)(i, j) : cell_average_at_node(s.xy, i, j); };
  for (int j = 0; j < accel.u.nj(); ++j)
    for (int i = 0; i < accel.u.ni(); ++i) {
      double div = (s.xx(i, j) - s.xx(i - 1, j)) / g.dx + (node_xy(i, j + 1) - node_xy(i, j)) / g.dy;
      double p = 0.5 * (phi(i - 1, j) + phi(i, j));
      double px = (phi(i, j) - phi(i - 1, j)) / g.dx;
      double py = 0.25 * (phi(i, j + 1) - phi(i, j - 1) + phi(i - 1, j + 1) - phi(i - 1, j - 1)) / g.dy;
      double sxx = 0.5 * (s.xx(i - 1, j) + s.xx(i, j)), sxy = 0.5 * (s.xy(i - 1, j) + s.xy(i, j));
      double f = (1.0 - smoothed_heaviside(p, eps)) * div - smoothed_delta(p, eps) * (sxx * px + sxy * py);
      accel.u(i, j) += f / (0.5 * (rho(i - 1, j) + rho(i, j)));
    }
  for (int j = 0; j < accel.v.nj(); ++j)
    for (int i = 0; i < accel.v.ni(); ++i) {
      double div = (node_xy(i + 1, j) - node_xy(i, j)) / g.dx + (s.yy(i, j) - s.yy(i, j - 1)) / g.dy;
      double p = 0.5 * (phi(i, j - 1) + phi(i, j));
      double py = (phi(i, j) - phi(i, j - 1)) / g.dy;
      double px = 0.25 * (phi(i + 1, j) - phi(i - 1, j) + phi(i + 1, j - 1) - phi(i - 1, j - 1)) / g.dx;
      double syy = 0.5 * (s.yy(i, j - 1) + s.yy(i, j)), sxy = 0.5 * (s.xy(i, j - 1) + s.xy(i, j));
      double f = (1.0 - smoothed_heaviside(p, eps)) * div - smoothed_delta(p, eps) * (sxy * px + syy * py);
      accel.v(i, j) += f / (0.5 * (rho(i, j - 1) + rho(i, j)));
    }
}

void add_coupling(const Grid& grid, const BoundaryConditions& bc, const CellStress& stress, const CellField& phi_s,
                  double eps, const CellField& rho, bool split, VelocityField& accel) {
  if (split)
    add_split_coupling(grid, bc, stress, phi_s, eps, rho, accel);
  else
    add_conservative_coupling(grid, bc, stress, phi_s, eps, rho, accel);
}

double max_speed_inside(const Grid& grid, const CellField& uc, const CellField& vc, const CellField& phi_s,
                        double floor) {
  for_each_cell(grid, [&](int i, int j) {
    if (phi_s(i, j) < 0) floor = std::max(floor, std::hypot(uc(i, j), vc(i, j)));
  });
  return floor;
}

double min_density_in_solid(const Grid& grid, const CellField& phi_s, double eps, const CellField& rho, double floor) {
  for_each_cell(grid, [&](int i, int j) {
    if (phi_s(i, j) < eps) floor = std::min(floor, rho(i, j));
  });
  return floor;
}

double elastic_dt(double dx, double rho, double mu_s) { return dx / 3.0 * std::sqrt(rho / mu_s); }

double stress_norm(const CellStress& s, int i, int j) {
  return std::sqrt(s.xx(i, j) * s.xx(i, j) + s.yy(i, j) * s.yy(i, j) + 2 * s.xy(i, j) * s.xy(i, j) +
                   s.tt(i, j) * s.tt(i, j));
}

double principal_stretch(double b11, double b12, double b22, double btt) {
  double mean = 0.5 * (b11 + b22), half = 0.5 * (b11 - b22);
  double lambda = mean + std::sqrt(half * half + b12 * b12);
  return std::sqrt(std::max(lambda, btt));
}

double principal_stretch(const CellStress& s, int i, int j, double mu_s) {
  return principal_stretch(1 + s.xx(i, j) / mu_s, s.xy(i, j) / mu_s, 1 + s.yy(i, j) / mu_s, 1 + s.tt(i, j) / mu_s);
}

}  // namespace fsiv
