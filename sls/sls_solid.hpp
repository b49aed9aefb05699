#pragma once
/// \file sls_solid.hpp
/// The solid level set method (SLS): a fully Eulerian solid behind the SolidModel seam.
/// The method, its choices and their measured reasons: sls/README.md.
///
/// Per body, on the fluid's cell centres:
///   xi = x - X     the displacement, carried instead of the reference map X:
///                  dxi/dt + u.grad xi = u, the same equation as dX/dt + u.grad X = 0,
///                  but smooth across a periodic side, where X jumps by the period
///   phi0_s(X)      the resting shape's signed distance, sampled once on a grid
///                  `reference_refinement` times finer than the fluid's
///   phi_s(x)       = phi0_s(x - xi), bilinear (eq. 16-18), re-initialized (eq. 22)
/// A step (advance): the fluid velocity inside is extended linearly (Aslam 2004) into a
/// band of `band_cells` cells outside; within `divergence_free_outside` cells of the
/// interface the map moves with the divergence-free fit of that velocity
/// (divergence_free_band.hpp); xi is advected (WENO5, in the band only), extended
/// linearly from phi_s < `tracked_outside` dx (or from the core, phi_s < -eps, with
/// extend_from = "core"), reset to 0 beyond the band, and phi_s is rebuilt; with
/// `volume_correction` the interface is then moved along its normal, in the map, until
/// the body encloses its initial volume.
/// Stress (eq. 5, 6, 19): A^-1 = I - grad xi by central differences, A = (A^-1)^-1,
///   sigma = mu_s (A A^T - I); axisymmetric, the hoop stretch A_tt = r / (r - xi_r)
///   gives sigma_tt = mu_s (A_tt^2 - 1). sigma_xy is computed a second time at the
///   grid nodes from the node's four cells, where div sigma takes it.
/// Coupling (eq. 4, 10, 20): chi B + F_sf = (1/rho) div(chi sigma), chi = 1 - H(phi_s),
///   conservative or split (solid.coupling), both in common/solid_coupling.hpp.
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
