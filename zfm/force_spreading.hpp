#pragma once
/// \file force_spreading.hpp
/// ZFM's coupling force as the adjoint of its node velocity (solid.zfm.transfer = "spread").
///
/// The mesh's nodes move with the fluid velocity read by bilinear interpolation of the
/// cell-centred velocity, itself the mean of the two MAC faces of each cell:
///   U_a = sum_c w_ac u_c,   u_c = (u_{c-1/2} + u_{c+1/2}) / 2      (I, per component).
/// Its adjoint carries the elements' internal forces back, as immersed-boundary
/// finite-element methods do (Boffi, Gastaldi et al. 2008; Griffith & Luo 2017):
///   F_a = -sum_e |e| rbar_e sigma_e grad N_a  [- |e| sigma_tt,e / 3 e_r  axisymmetric]
///   G_f = (F_{c-} + F_{c+}) / 2,   F_c = sum_a w_ac F_a,   accel_f = G_f / (rho_f V_f)
/// (per radian when axisymmetric; V_f = r_f dx dy, the face's control volume), with the
/// element's neo-Hookean sigma = mu_s (A A^T - I) at its centroid. Then the fluid's
/// power on the solid, sum_f rho_f V_f accel_f u_f, equals sum_a F_a . U_a = -dE/dt of
/// the mesh's elastic energy: the coupling cannot feed energy in, and a displacement the
/// interpolation does not see (finer than the grid) exerts no force.
///
/// Why: with the paper's transfer (the recovered nodal stress sampled at the cells and
/// differenced, div(chi sigma)) the stress the grid sees is not the adjoint of the node
/// velocity, and the elastic-wall cavity's wall kept creeping (max |u| in the wall 9.0e-5
/// at 101^2, t = 69.6; zfm/README.md has the figures of both transfers).
///
/// The adjoint is taken of the interpolation from the cells and of the wall ghosts
/// (odd at a no-slip wall, odd in the normal component at a free-slip wall or the axis,
/// even elsewhere, wrapped when periodic), not of the linear extension of the velocity
/// across the interface that the node velocity also reads: a force at a node just
/// outside the interface lands on the cells around it, as in immersed-boundary methods.
/// A node held by a wall gets no force in the held component (its velocity is zero).
#include <array>
#include <vector>

#include "boundary.hpp"
#include "fields.hpp"
#include "triangle_mesh.hpp"

namespace fsiv {

/// The node velocity's interpolation at p: bilinear in the four cell centres around p
/// (positions wrapped at periodic sides); a cell beyond a side stands for its interior
/// image, times the wall ghost rule's sign per component. ZfmSolid reads its node
/// velocity with it and spread_nodal_forces is its adjoint, so the two cannot drift apart.
struct CellStencil {
  std::array<int, 4> i, j;
  std::array<double, 4> weight, sign_x, sign_y;
};
CellStencil cell_stencil(const Grid& grid, const BoundaryConditions& bc, Point2 p);

/// The cell-centred velocity (uc, vc) read through the stencil.
Point2 interpolate_cell_velocity(const CellStencil& stencil, const CellField& uc, const CellField& vc);

/// The internal elastic force at each node (see the file comment), per radian when
/// axisymmetric.
std::vector<Point2> elastic_nodal_forces(const TriangleMesh& m, double shear_modulus, bool axisymmetric);

/// Adds accel_f = G_f / (rho_f V_f) of the forces `force` at the points `at` to `accel`;
/// held[a] zeroes the held components of node a. Only faces whose velocity is an unknown
/// (BoundaryConditions::u_is_unknown) get a force: not the walls' or the axis'.
void spread_nodal_forces(const Grid& grid, const BoundaryConditions& bc, const std::vector<Point2>& at,
                         const std::vector<Point2>& force, const std::vector<std::array<bool, 2>>& held,
                         const CellField& rho, VelocityField& accel);

}  // namespace fsiv
