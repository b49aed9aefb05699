#pragma once
/// \file level_set.hpp
/// Level-set toolkit on cell-centred fields (the SLS paper's eq. 13-15, 21-23), shared by the
/// fluid interfaces and the SLS back-end.
///
/// - transport  dphi/dt + u . grad phi = 0: WENO5 upwind derivatives (Jiang & Peng
///   2000) and the three-stage SSP Runge-Kutta scheme (Shu & Osher 1988), with the
///   cell-centred velocity averaged from the MAC faces;
/// - re-initialization  dphi/dtau + S(phi0)(|grad phi| - 1) = 0 (Peng et al. 1999),
///   S(phi) = phi / sqrt(phi^2 + |grad phi|^2 dx^2), Godunov's Hamiltonian on WENO5
///   derivatives, dtau = dx / 2; cells next to the interface use the subcell fix of
///   Russo & Smereka (2000), which keeps the zero contour in place;
/// - normal n = grad phi / |grad phi| and curvature kappa = div n (eq. 15), central
///   differences; axisymmetric, kappa gains the azimuthal term n_r / r. Optionally each
///   principal curvature is carried to the zero contour, k0 = k / (1 - k d) with
///   d = phi / |grad phi|: the level sets of a distance to a circle have k = 1 / (R + d),
///   so the cells across the band, read at their own level set, see curvatures that
///   differ by O(eps / R^2); carried back they all see 1 / R, and the balanced-force
///   CSF force of a circle is then an exact discrete gradient up to the O(dx^2) error
///   of the differences;
/// - extension of a field from {phi < 0} into a band {0 <= phi < band} along n: the
///   steady form n . grad q = 0 of Aslam's (2004) PDE, upwind, solved by fast sweeping
///   (Gauss-Seidel in the four orders of i and j, Zhao 2005) until converged;
/// - the enclosed volume of {phi < 0}: sum (1 - H_eps(phi)) V_cell (planar: an area;
///   axisymmetric: 2 pi times the per-radian volume, a volume of revolution).
///
/// Ghost values come from the boundary rule for cells (zero normal gradient, or
/// periodic wrap): callers pass fields whose interior is valid.
#include <functional>

#include "boundary.hpp"

namespace fsiv {

/// Cell-centred velocity (face averages); the axis face counts as u_r = 0.
void cell_velocity(const Grid& grid, const VelocityField& vel, CellField& uc, CellField& vc);

class LevelSetTools {
 public:
  LevelSetTools(const Grid& grid, const BoundaryConditions& bc) : grid_(grid), bc_(bc) {}

  /// The velocity at a time: for the flow solve it is u^n throughout the step; for a
  /// prescribed-velocity scene it is evaluated at each Runge-Kutta stage.
  using VelocityAt = std::function<void(double t, CellField& uc, CellField& vc)>;
  /// Fills a field's ghost cells; by default the boundary rule for cell fields. A field
  /// with its own parity (a radial component, odd on the axis; a displacement that is
  /// zero on a no-slip wall) passes its own, so that the WENO stencils and the upwind
  /// differences of the extension see the right values across the boundary.
  using GhostFill = std::function<void(CellField& f)>;
  /// One SSP-RK3 step of the transport equation from t to t + dt; with `source`, of
  /// dphi/dt + u . grad phi = source (held over the step).
  /// With `region`, only its cells are updated; the others keep their values and serve
  /// the stencils as they are.
  void advect(CellField& phi, const VelocityAt& velocity, double t, double dt, const CellField* source = nullptr,
              const GhostFill& fill = {}, const CellRegion* region = nullptr) const;
  /// `iterations` pseudo-time steps of the re-initialization equation; with
  /// `subcell_fix` the cells beside the interface relax to their distance from it; with
  /// `region`, only its cells move.
  void reinitialize(CellField& phi, int iterations, bool subcell_fix, const CellRegion* region = nullptr) const;
  /// kappa of eq. (15) at each cell; with `at_interface`, that of the zero contour at
  /// the foot of the cell's normal (capped at 1/dx either way).
  void curvature(const CellField& phi, CellField& kappa, bool at_interface = false) const;
  /// Extends q from {phi < 0} into {0 <= phi < band}: constant along the normal, or,
  /// with `linear`, with its normal derivative extended first (Aslam 2004), which
  /// reproduces a linear field exactly. At most `iterations` / 4 rounds of four sweeps
  /// (two to four converge to 1e-10 of the band's largest value).
  /// The normal derivative of q has q's parity across an axis or wall, so `fill` serves both.
  /// phi's own ghosts are not read: the normals come from a copy with the boundary rule's ghosts.
  void extend(const CellField& phi, CellField& q, double band, int iterations, bool linear = false,
              const GhostFill& fill = {}) const;
  double enclosed_volume(const CellField& phi, double eps) const;
  /// The largest | |grad phi| - 1 | (central differences) over the cells with |phi| < width:
  /// how far phi is from a signed distance where the interface forces read it. phi's
  /// ghosts must be filled.
  double distance_defect(const CellField& phi, double width) const;

 private:
  void transport_rate(const CellField& phi, const CellField& uc, const CellField& vc, CellField& rate,
                      const CellRegion* region) const;
  /// The re-initialization's rate: the Russo-Smereka fix where distance0 is a number,
  /// -speed (|grad phi| - 1) elsewhere, speed the smoothed sign of phi0 (fixed over the
  /// iterations, so computed once).
  void reinit_rate(const CellField& phi, const CellField& phi0, const CellField& distance0, const CellField& speed,
                   CellField& rate, const CellRegion* region) const;
  Grid grid_;
  BoundaryConditions bc_;
};

}  // namespace fsiv
