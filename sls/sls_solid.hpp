#pragma once
/// \file sls_solid.hpp
/// The solid level set method (SLS): a fully Eulerian solid behind the SolidModel seam.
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
/// The map moves with the extended velocity (the SLS paper, advancing the interfaces): the
/// fluid velocity inside the solid, extrapolated along the normal into a band of
/// `band_cells` cells outside (level_set.hpp's extension), and xi is extended after
/// each step the same way. Both extensions are linear (the normal derivative first,
/// Aslam 2004), since the gradient of xi is the strain: a constant extension of xi put
/// kinks into the WENO stencils that reach into the band, and the error flowed upwind
/// into the solid; a constant extension of the velocity shears the band against the
/// solid within each step, and the error reached the solid the same way (a disk in
/// rigid rotation, 64^2: max |sigma| / mu_s 0.066 with it, 0.028 without). So the fluid's
/// circulation outside does not distort the map near the interface.
///
/// The velocity is extended from phi_s < 0, the map from phi_s < tracked_outside
/// (a body key, default 0.7 dx): the first cells outside keep their advected map, moved
/// with the extended velocity, so the zero contour of phi0_s(X) lies between tracked
/// values. Extended from phi_s < 0 (the paper's rule, tracked_outside = 0), a cell that
/// the interface passes has its map swapped between tracked and extrapolated: a jump
/// that kicks the fluid and ratchets the interface where it crosses a row of cell
/// centres. Measured before the divergence-free fit below (SLS, this rule against the
/// paper's):
///   101^2 cavity: volume change +0.089 % (+0.124 %); max |u| inside 3.3e-6 at t = 69.6
///     (2.7e-5) and at most 3.0e-5 after t = 40 (4.9e-4 in kicks);
///   rigid rotation, one turn, 128^2: max |sigma| / mu_s 3.6e-3 (6.1e-3), area drift
///     1.2e-4 (2.4e-4);
///   soft disk in shear, 64 x 32: completes, stretched past 3 (blew up at t = 2.02);
///   steady shear layer: relaxes with a slower tail (max |u| inside 2.2e-9 at t = 8,
///     1.6e-12);
///   the droplet's sphere (coarse): drifts further (-0.18 % by t = 40 us, -0.08 %) and
///     blows up at the pinch-off (t = 59.8 us; 0.6 and 1 dx as well), so that scene
///     keeps the paper's rule.
/// 0.5 dx did as well on the cavity, but a face-aligned interface puts cells exactly
/// there (the steady shear layer flickered at 5e-5); 0.25 dx kept the kicks; 1 and
/// 1.5 dx gave the same as 0.7 at 51^2. Extending from eps + dx, every cell the coupling
/// weighs, let that layer's map drift (the soft disk in a decaying vortex kept 36 % of
/// its peak elastic energy). Extending the velocity from the same 0.7 dx let the fluid
/// shear the tracked cells (51^2 cavity: max |u| inside 1.7e-3). Resetting a tracked
/// cell to the extrapolation once it strays more than 0.1 or 0.2 dx from it brought the
/// droplet through but blew the soft disk up (t = 1.85, 2.63). Blending the map's
/// velocity from the fluid's at phi_s = 0 to the extension's at 0.7 or 1.5 dx halved the
/// 51^2 cavity's volume change but brought kicks back (max |u| inside 5.1e-4 and 2.1e-4
/// after t = 40). Re-initializing phi_s with the subcell fix took the 101^2 volume change
/// to +0.085 % but raised the rotating disk's stress by a fifth. What was left then was the
/// map dilating in the interface band (diagnostics' volume_change_det reads the same change
/// from det A), in the columns where a cell centre lingers within about 0.2 dx of the
/// interface; a constant velocity extension (51^2: +0.258 % against +0.164 %) or no
/// re-initialization of phi_s (+0.238 %) made it larger. The advection step made it: det
/// A^-1 there follows the divergence of the velocity the map moves with, which is zero
/// (at the nodes) for the fluid's face averages but not where they meet the linear
/// extension along a sheared, converging surface flow (sls/README.md).
///
/// With extend_from = "core" (a body key; default "interface", the rule above) both
/// extensions start from the solid's core instead, phi_s < -eps, where chi = 1: the map in
/// the smeared band then continues the core's, and so does the stress that chi weighs
/// there. Tracked through the band, the map's strain follows the blended velocity of the
/// smeared kink, an O(1) error over a width eps, which puts an O(eps) error into the whole
/// flow: on the cavity's study (u on y = 1.25 at t = 20, 51/101/201) the L2 order rises
/// from 1.0 to 2.5. But the band's material then has no restoring force of its own: a
/// steady shear layer does not come to rest (max |u| inside 3.1e-3 at t = 8), a soft
/// disk's energy rises in a decaying vortex, and soft disks tear in shear and against a
/// moving lid (sls/README.md has the figures).
///
/// So in the cells with 0 <= phi_s < divergence_free_outside (a body key, default 5 dx)
/// the map moves with the divergence-free fit of the extended velocity: a stream function
/// at the nodes fitted to the fluid's faces inside and the extension's outside
/// (divergence_free_band.hpp). It is exact for rigid motion. Measured, with it (without):
///   cavity, volume change: 51^2 +0.011 % (+0.164 %), 101^2 +0.0064 % (+0.089 %);
///     max |u| inside at t = 69.6 2.2e-6 (2.8e-5), 1.0e-6 (3.3e-6);
///   rigid rotation, max |sigma| / mu_s: 0.110 (0.082) at 32^2, 0.016 (0.019) at 64^2;
///   the soft disk in shear, 64 x 32: a stretch of 3 at t = 2.48 (2.14; simple shear
///     predicts 2.7) with the volume -0.09 % (+0.50 %), but the run stopped at t = 3.3 (it
///     completed, +4.3 %): the disk is a ribbon two to five cells thick by then and its
///     tips tore the map. At 128 x 64: 3 at t = 2.59, -0.09 %; torn at t = 3.8 (3.1).
///     Both complete since a cell outside may come nearer by at most the solid's motion
///     plus a quarter cell a step, not a whole one (advance() says why): 64 x 32 +3.2 %
///     at most, 128 x 64 0.39 %.
/// It costs a CHOLMOD factorization of the band's nodes per step (101^2 cavity: the solid
/// phase 35.0 against 31.9 ms a step).
///
/// After each step the interface is moved along its normal, in the map, until the body
/// encloses its initial volume again (volume_correction, a body key, default on; the paper
/// has no such step, and ZFM has its own). sls/README.md compares the two settings.
///
/// Beyond the band the map is reset to the identity (xi = 0): it is never used there,
/// and tracked it winds up without bound in a vortex.
///
/// Cost: the work follows the band, not the domain. The map is advected only where
/// phi_s < band + 8 dx (CellRegion), which gives the whole grid's values wherever the
/// map survives the reset; phi_s is re-initialized where |phi_s| < band + 4 dx, and a
/// cell outside beyond that keeps its value, lowered to a neighbour's plus the spacing
/// as the solid approaches (so beyond the margin phi_s is a bound, not a distance); the
/// divergence-free fit keeps its factor while the band's cells stay the same; the stress
/// is computed once a state. The elastic-wall cavity, a step at 101^2 / 201^2 / 401^2
/// on one thread, fluid alone 1.9 / 12.0 / 60.5 ms: SLS 13.6 / 32.3 / 111 ms (the release
/// before, the same day: 20.5 / 73.8 ms at 101^2 / 201^2; sls/README.md has the table).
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

#include "divergence_free_band.hpp"
#include "level_set.hpp"
#include "scene.hpp"
#include "sls_settings.hpp"
#include "solid_coupling.hpp"
#include "solid_model.hpp"

namespace fsiv {

/// SLS's own split of its phases, seconds summed over the run (the benchmark reads it):
/// the solid phase's velocity extension, divergence-free fit, map advection, map
/// extension and new phi_s, and the stress (computed once per state, after the advance).
struct SlsTimings {
  double velocity_extension = 0, divergence_free = 0, map_advection = 0, map_extension = 0, signed_distance = 0,
         stress = 0;
};

class SlsSolid final : public SolidModel {
 public:
  explicit SlsSolid(const Scene& scene);
  std::string name() const override { return "sls"; }
  bool present() const override { return true; }
  double max_stable_dt(const CellField& density) const override;
  void signed_distance(CellField& phi_s) const override;
  void add_coupling_force(const FluidState& state, VelocityField& accel) const override;
  void advance(const FluidState& state, double dt) override;
  SolidDiagnostics diagnostics(bool with_interface) const override;
  void write(Hdf5Group& snapshot) const override;
  /// Per body its map xi, phi_s and resting volume; the stress is recomputed from them.
  void write_state(Hdf5Group& state) const override;
  void read_state(const Hdf5Group& state) override;

  /// Cauchy stress of body k at the cell centres: xx, yy, xy, and tt (hoop; 0 planar).
  const CellStress& stress(size_t k) const { return bodies_.at(k).sigma; }
  /// Sets body k's displacement xi(x, y) (tests, restarts) and its signed distance.
  void set_displacement(size_t k, const std::function<std::array<double, 2>(double, double)>& xi);
  const SlsTimings& timings() const { return timings_; }

 private:
  struct Body {
    SolidBodySpec spec;
    SlsBodySettings own;  ///< the body's sls = {...} keys
    CellField xi_x, xi_y, phi_s;
    std::vector<double> phi0;  ///< reference signed distance on the fine grid
    int fine_nx = 0, fine_ny = 0;
    double fine_dx = 0, fine_dy = 0;
    double volume0 = 0;
    DivergenceFreeBand fit;  ///< the map's divergence-free velocity outside, its factor kept
    /// The stress of the current map, computed once a state (refresh_stress): the
    /// diagnostics of a step and the coupling of the next one read the same state.
    CellStress sigma;
  };
  /// Recomputes body k's stress from its map (after any change of xi or phi_s).
  void refresh_stress(size_t k);
  double reference_distance(const Body& b, double X, double Y) const;
  /// How far inside the extensions start with extend_from = "core": eps, or half the
  /// body's depth if it is thinner than 2 eps.
  double core_depth(const Body& b) const;
  /// The resting volume of b's material, sum chi det A^-1 dV (the ghosts of xi filled).
  double resting_volume(const Body& b, const CellField& gx, const CellField& gy) const;
  /// With volume_correction: moves b's interface along its normal, in the map, until the
  /// enclosed volume equals its volume at t = 0.
  void restore_volume(Body& b) const;
  /// Body k's stress from its displacement with the ghosts filled (gx, gy), which the
  /// diagnostics reuse for det A.
  CellStress stress(size_t k, const CellField& gx, const CellField& gy) const;
  /// A copy of b's displacement components with their ghosts filled (fill_displacement_ghosts).
  std::array<CellField, 2> displacement_with_ghosts(const Body& b) const;
  /// phi_s = phi0_s(X, Y), re-initialized; with keep_far (after an advance), cells beyond
  /// half the band keep theirs and a cell outside falls by at most max_move.
  void update_signed_distance(Body& b, bool keep_far = false,
                              double max_move = std::numeric_limits<double>::infinity()) const;
  /// Ghosts of the displacement component 0 (x or r) or 1 (y or z).
  /// phi_s tells which cells beside a no-slip wall are inside (attached: odd ghosts);
  /// beside the others the ghosts continue xi linearly, or with `linear` false constant.
  void fill_displacement_ghosts(CellField& xi, int component, const CellField& phi_s, bool linear) const;
  /// The boundary rule's ghosts, then odd across an axis: for a field that vanishes there
  /// (a radial component, sigma_rz).
  void fill_odd_on_axis(CellField& f) const;

  Grid grid_;
  BoundaryConditions bc_;
  LevelSetTools tools_;
  mutable SlsTimings timings_;
  double eps_;
  double max_velocity_inside_ = 0.0;
  bool split_coupling_ = false;
  std::vector<Body> bodies_;
};

}  // namespace fsiv
