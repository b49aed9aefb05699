#pragma once
/// \file solid_coupling.hpp
/// The solid's coupling acceleration on the MAC faces, shared by both back-ends so that
/// SLS and ZFM differ only in how they obtain the stress and the shape (the SLS paper's eq. 4,
/// 10, 20): each back-end gives the Cauchy stress at the cell centres and its signed
/// distance phi_s (negative inside); this file turns them into
///
///   chi B + F_sf = (1/rho) div(chi sigma),   chi = 1 - H(phi_s)        (conservative)
///
/// with sigma_xx, sigma_yy at the cells, sigma_xy at the nodes (where the divergence
/// takes it), the r weights and the hoop term -sigma_tt / r when axisymmetric; or, term
/// by term,
///
///   (1/rho) (chi div sigma - delta(phi_s) sigma . grad phi_s)          (split, planar)
///
/// which is eq. 4 + eq. 20. The two agree to the discretization order (tests/test_sls.cpp).
/// The stress must be defined wherever chi > 0: inside, and extended over the smeared
/// band outside.
#include <optional>

#include "boundary.hpp"
#include "fields.hpp"

namespace fsiv {

/// Cauchy stress at the cell centres: xx, yy, xy, and tt (hoop; 0 when planar), and
/// sigma_xy at the grid nodes, xy_node, when the back-end computes it there.
///
/// Why the nodes: div sigma takes sigma_xy at the nodes. Averaged there from four cells
/// whose stress comes from central differences (SLS) or from the mesh sampled at the
/// cell centres (ZFM), the shear force on a velocity that alternates cell by cell is
/// nearly zero: the force's stencil spans four cells and skips the neighbours. Such a
/// shear was resisted by the viscosity alone and relaxed like 1/t instead of
/// exponentially: a Couette layer under a steady wall (32 cells across the layer) still
/// had max |u| inside 7e-6 at t = 20, with its displacement creeping. Computed at the
/// nodes from the back-end's own field (SLS: compact differences of the map over the
/// four cells; ZFM: the recovered stress sampled at the node), the stencil is compact.
/// Without xy_node the coupling averages the cells (tests build stresses that way).
struct CellStress {
  explicit CellStress(const Grid& g) : xx(g), yy(g), xy(g), tt(g) {}
  CellField xx, yy, xy, tt;
  std::optional<NodeField> xy_node;
};

/// The mean of the four cells around grid node (i, j) (ghosts read at the sides).
double cell_average_at_node(const CellField& f, int i, int j);

/// Adds (1/rho) div(chi sigma) to `accel`; `rho` is the cell density.
void add_conservative_coupling(const Grid& grid, const BoundaryConditions& bc, CellStress stress, const CellField& phi_s,
                               double eps, const CellField& rho, VelocityField& accel);

/// Adds (1/rho)(chi div sigma - delta sigma . grad phi_s) to `accel` (planar only).
void add_split_coupling(const Grid& grid, const BoundaryConditions& bc, CellStress stress, CellField phi_s, double eps,
                        const CellField& rho, VelocityField& accel);

/// The conservative or (with `split`) the split form, as solid.coupling chooses.
void add_coupling(const Grid& grid, const BoundaryConditions& bc, const CellStress& stress, const CellField& phi_s,
                  double eps, const CellField& rho, bool split, VelocityField& accel);

/// Max |u| of the cell-centred velocity over the cells inside (phi_s < 0), at least `floor`.
double max_speed_inside(const Grid& grid, const CellField& uc, const CellField& vc, const CellField& phi_s,
                        double floor);

/// The smallest density where the coupling force acts (phi_s < eps, chi > 0), or `floor`
/// if smaller: the elastic term of eq. (29), (dx / 3) sqrt(rho / mu_s), takes this rho, since
/// a solid that reaches into a light fluid accelerates it by (1/rho) div(chi sigma).
double min_density_in_solid(const Grid& grid, const CellField& phi_s, double eps, const CellField& rho, double floor);

/// Eq. (29)'s elastic term, (dx / 3) sqrt(rho / mu_s), for both back-ends. Its modulus
/// is the resting one: stiffening it by the largest stretch under the coupling force
/// (waves in a neo-Hookean solid stretched by lambda travel about lambda times faster)
/// halved the cavity wall's step at 51^2 (stretch 1.9 at its corners), where the
/// unstiffened step is stable, and the droplet case got through its pinch-off without it.
double elastic_dt(double dx, double rho, double mu_s);

/// Frobenius norm of the stress at one cell, the hoop component included.
double stress_norm(const CellStress& s, int i, int j);

/// Largest principal stretch from the left Cauchy-Green tensor B = A A^T: the square root
/// of the larger eigenvalue of the in-plane part (b11, b12, b22) or of the hoop part btt
/// (1 when planar), whichever is larger.
double principal_stretch(double b11, double b12, double b22, double btt = 1.0);

/// The same at one cell of a neo-Hookean solid's stress, B = I + sigma / mu_s.
double principal_stretch(const CellStress& s, int i, int j, double mu_s);

}  // namespace fsiv
