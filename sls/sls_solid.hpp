#pragma once
/// \file sls_solid.hpp
/// The solid level set method (SLS; seed/sls-method-paper.txt, METHOD.md "Solid level
/// sets"): a fully Eulerian solid behind the SolidModel seam.
///
/// Per body, on the fluid's cell centres:
///   xi = x - X     the displacement, carried instead of the reference map X itself:
///                  dX/dt + u.grad X = 0  <=>  dxi/dt + u.grad xi = u   (same equation;
///                  xi is smooth and periodic where the domain is, X would jump by the
///                  period at a periodic side, and zero-gradient ghosts suit xi)
///   phi0_s(X)      the resting shape's signed distance, sampled once on a grid
///                  `reference_refinement` times finer than the fluid's
///   phi_s(x)       = phi0_s(x - xi) by bilinear interpolation (eq. 16-18), then
///                  re-initialized near the interface (eq. 22)
/// The map moves with the extended velocity (METHOD.md "Advancing interfaces"): the
/// fluid velocity inside the solid, extrapolated along the normal into a band of
/// `band_cells` cells outside (PDE extension, level_set.hpp), and xi is extended after
/// each step the same way. Both extensions are linear (the normal derivative first,
/// Aslam 2004), since the gradient of xi is the strain: a constant extension of xi put
/// kinks into the WENO stencils that reach into the band, and the error flowed upwind
/// into the solid; a constant extension of the velocity shears the band against the
/// solid within each step, and the error reached the solid the same way (a disk in
/// rigid rotation, 64^2: max |sigma| / mu_s 0.066 with it, 0.028 without). So the fluid's
/// circulation outside does not distort the map near the interface. A cell whose phi_s
/// crosses 0 outward has its tracked map replaced by the extrapolation, a small jump
/// that kicks the fluid (the 101^2 cavity: max |du/dt| up to 0.11 at such steps against
/// 2e-4 between them). Extending from phi_s < eps + dx instead, so that every cell the
/// coupling weighs keeps its tracked map, removed the kicks but let that layer's map
/// drift (the soft disk in a decaying vortex kept 36 % of its peak elastic energy, 0.4 %
/// with this); blending the two kept kicks of 0.03. Beyond the band the
/// map is reset to the identity (xi = 0):
/// it is never used there, and tracked it winds up without bound in a vortex.
///
/// Stress (eq. 5, 6, 19): A^-1 = I - grad xi by central differences, A = (A^-1)^-1,
///   sigma = mu_s (A A^T - I);  axisymmetric, the hoop stretch A_tt = r / (r - xi_r)
///   gives sigma_tt = mu_s (A_tt^2 - 1). sigma_xy is computed a second time at the grid
///   nodes, where div sigma takes it, with grad xi differenced over the node's four
///   cells (solid_coupling.hpp: averaged from the cells, a shear alternating cell by
///   cell met no elastic force, and the cavity wall crept; at 101^2 its max |u| inside
///   at t = 69.6 fell from 7.9e-4 to 2.7e-5). Outside (phi_s >= 0), where the map is an
///   extrapolation, a cell stretched further than any inside takes the interior stress
///   extended along the normal (see stress()).
/// Coupling (eq. 4, 10, 20): chi B + F_sf = (1/rho) div(chi sigma), chi = 1 - H(phi_s),
///   in conservative form, or split term by term with solid.coupling = "split"; both in
///   common/solid_coupling.hpp, shared with ZFM.
/// Time step (eq. 29): (dx / 3) sqrt(rho_s / mu_s), rho_s the lightest density under the
///   coupling force (elastic_dt).
#include <array>
#include <functional>
#include <limits>
#include <vector>

#include "level_set.hpp"
#include "scene.hpp"
#include "solid_coupling.hpp"
#include "solid_model.hpp"

namespace fsiv {

class SlsSolid final : public SolidModel {
 public:
  explicit SlsSolid(const Scene& scene);
  std::string name() const override { return "sls"; }
  bool present() const override { return true; }
  double max_stable_dt() const override;
  void signed_distance(CellField& phi_s) const override;
  void add_coupling_force(const FluidState& state, VelocityField& accel) const override;
  void advance(const FluidState& state, double dt) override;
  SolidDiagnostics diagnostics(bool with_interface) const override;
  void write(Hdf5Group& snapshot) const override;

  /// Cauchy stress of body k at the cell centres: xx, yy, xy, and tt (hoop; 0 planar).
  CellStress stress(size_t k) const;
  /// Sets body k's displacement xi(x, y) (tests, restarts) and its signed distance.
  void set_displacement(size_t k, const std::function<std::array<double, 2>(double, double)>& xi);

 private:
  struct Body {
    SolidBodySpec spec;
    CellField xi_x, xi_y, phi_s;
    std::vector<double> phi0;  ///< reference signed distance on the fine grid
    int fine_nx = 0, fine_ny = 0;
    double fine_dx = 0, fine_dy = 0;
    double volume0 = 0;
    /// the smallest density under the coupling force at the last add_coupling_force
    /// (min_density_in_solid), for the elastic term of eq. (29) (elastic_dt)
    mutable double rho_seen = 1.0;
  };
  double reference_distance(const Body& b, double X, double Y) const;
  /// phi_s = phi0_s(X, Y), re-initialized; with keep_far (after an advance), cells beyond
  /// half the band keep theirs and a cell outside falls by at most max_move.
  void update_signed_distance(Body& b, bool keep_far = false,
                              double max_move = std::numeric_limits<double>::infinity()) const;
  /// Ghosts of the displacement component 0 (x or r) or 1 (y or z).
  void fill_displacement_ghosts(CellField& xi, int component) const;
  /// The boundary rule's ghosts, then odd across an axis: for a field that vanishes there
  /// (a radial component, sigma_rz).
  void fill_odd_on_axis(CellField& f) const;

  Grid grid_;
  BoundaryConditions bc_;
  LevelSetTools tools_;
  double eps_;
  double max_velocity_inside_ = 0.0;
  bool split_coupling_ = false;
  std::vector<Body> bodies_;
};

}  // namespace fsiv
