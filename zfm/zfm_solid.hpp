#pragma once
/// \file zfm_solid.hpp
/// The Lagrangian finite-element baseline of Zhao, Freund & Moser (2008, J. Comput.
/// Phys. 227; the SLS paper, ZFM as its baseline) behind the SolidModel seam.
///
/// Per body, a CGAL triangle mesh of the resting shape (mesh_generation.hpp; element
/// size solid.zfm.mesh_size fluid spacings, minimum angle solid.zfm.mesh_min_angle) carrying the
/// current node positions x and the reference ones X. A step:
///   interpolation      node velocity by bilinear interpolation of the cell-centred
///                      velocity (face averages) of the solid side, extended linearly
///                      (Aslam 2004) from phi_s < 0 over 3 cells outside (measured
///                      below): the velocity gradient jumps at the interface, and
///                      interpolating across the kink would shear the outermost
///                      element layer by O(1) (the Couette sandwich's
///                      error at 64 cells fell from 0.31 % to 0.19 % of V). In the
///                      cells up to divergence_free_outside (a body key, default 2
///                      with the spread transfer) outside, the extension is replaced by
///                      its divergence-free fit (divergence_free_band.hpp; measured
///                      below). Bilinear is
///                      exact for linear fields and reads odd wall ghosts, so nodes on
///                      a no-slip wall stay; a smoothed delta kernel would blur both
///                      the kink and the wall. Second-order Adams-Bashforth in time,
///                      x += dt ((1 + r/2) U^n - (r/2) U^{n-1}), r = dt / dt_prev, since
///                      the seam provides one velocity field per step (the first step
///                      and the first after a re-mesh: the midpoint rule in u^n).
///   volume correction  min ||det A - 1||_2 on the node patches (nodal-averaged det A:
///                      per element, linear triangles lock; volume_correction.hpp) by
///                      Gauss-Newton, at most 2 iterations a step, each node moving at
///                      most 0.02 h per iteration;
///   quality            min element quality; below solid.zfm.remesh_quality (or an inverted
///                      element) the current shape is re-meshed (its boundary's creases,
///                      corners turned over 45 degrees sharper than at rest, cut off:
///                      cut_creases) and X transferred by linear interpolation, smoothed
///                      where the old mesh had folded (solid.zfm.fold_stretch,
///                      smooth_folded_reference), then corrected so that each node
///                      patch's reference volume equals its current one (the volume
///                      correction with x and X swapped: the re-mesh moves no node); a
///                      re-mesh that changes the volume by over 1 %, or leaves an element
///                      inverted or stretched 100-fold against its reference, stops the
///                      run; with solid.zfm.remesh = false, the run stops naming the element,
///                      the time and the quality;
///   FE stress          per element A = dx/dX, sigma = mu_s (A A^T - I), hoop
///                      mu_s ((r/R)^2 - 1) when axisymmetric (eq. 5, 6);
///   ZZ recovery        continuous nodal stress (patch_recovery.hpp);
///   transfer           nodal stress to the cell centres by P1 interpolation inside
///                      the mesh, extended constantly along the normal over the
///                      smeared band, and sigma_xy likewise to the grid nodes whose
///                      four cells are inside, where the divergence takes it
///                      (solid_coupling.hpp says why); the other nodes average their
///                      four cells. Sampling the nodes on the interface too (the
///                      recovered boundary values) left the steady Couette layer
///                      fluctuating at 1e-4 inside instead of settling; then the coupling acceleration (1/rho) div(chi
///                      sigma) of common/solid_coupling.hpp, the same kernel as SLS,
///                      with chi = 1 - H(phi_s) from the mesh's signed distance: the
///                      paper's transfer, solid.zfm.transfer = "stress". By default
///                      ("spread") the elements' nodal forces are spread instead, with
///                      the interpolation's weights, its adjoint (force_spreading.hpp).
/// The defaults, and why (the elastic-wall cavity, max |u| in the wall at t = 69.6; the
/// paper's steady state asks < 3e-5 at 101^2):
///   transfer, fit          51^2      101^2     largest displacement, t = 60 -> 69.6
///   stress, none (paper)   1.01e-4   9.0e-5    +3.8e-4 (51^2)
///   spread, none           4.2e-5    4.6e-5    +1.7e-4 (51^2)
///   stress, 2 cells        4.0e-5              +8.1e-5 (51^2)
///   spread, 2 cells        4.5e-6    1.0e-5    -7e-6 (51^2), +2.8e-5 (101^2)
///   spread, 1 cell         4.7e-6              -9e-6 (51^2)
///   spread, 3 or 5 cells   1.4e-4, 4.8e-4      +1.9e-3, +4.8e-3 (51^2): the fit reaches
///                                              past the 3-cell extension into the shear
/// Without the fit, the nodes near the surface read the extension's divergence: each step
/// it compressed or dilated the elements there, the volume correction moved the nodes
/// back (by the equivalent of 5.4e-5 in velocity at 51^2 after t = 40, more than max |u|
/// in the wall), and the fluid flowed through the surface unresisted. With the fit that
/// correction is 5.6e-6. The paper's stress transfer with the fit lost the coarse droplet
/// at its pinch-off (a re-mesh at 62.66 us), so it keeps no fit by default.
/// phi_s is the distance to the mesh's interface edges (boundary edges not on a domain
/// side), exact within a band of 2 eps + 4 dx and clamped beyond it; it is negative at
/// the cell centres that lie in a triangle. Periodic sides are handled by images.
///
/// Where the extension starts, measured with mesh_size 1 (33^2 cavity wall stepped at 0.9
/// of eq. (29), t = 3; rigid rotation of a disk, one turn, max |sigma| / mu_s). The linear
/// extension takes its normal slope from the solid side only (level_set.hpp); before, the
/// slope read the fluid beyond the kink, the wall crept (ratio 6.2), and an extension from
/// phi_s < -eps, past the smeared zone ("core"), was offered:
///                      from phi_s < 0             from phi_s < -eps ("core")
///   wall mu_s = 2, 20  1.63e-2, 1.64e-3:          1.54e-2, 1.67e-3: ratio 9.26
///                      ratio 9.96                 (SLS: 1.47e-2, 1.47e-3)
///   wall mu_s = 200    grows from t = 2           blows up at t = 2.31 (a re-mesh
///                      (1.6e-4 to 5.1e-4 by t = 5) finds crushed elements)
///   rotation 32/64/128 2.7e-2, 4.5e-3, 1.4e-3     1.1e-1, 2.6e-2, 6.0e-3
/// "core" is gone: with the spread transfer and the divergence-free fit (the defaults) the
/// wall with mu_s = 200 at 51^2 vibrated from t = 1, its max |u| inside growing about
/// 2-fold every 0.33 time units (1.3e-2 at t = 1, 0.26 at 2.66, 4.1 at 4), until a
/// re-mesh stopped it at t = 7.04. With the earlier defaults it stopped the 51^2
/// elastic-wall cavity (t = 24.2 with the stress transfer, 38.7 with the spread one and no
/// fit). Not tested, a likely cause: the nodes read velocities extrapolated from deeper in
/// than the cells their forces are spread to, so the pair is further from adjoint.
/// A constant extension (as SLS extended its velocity before) was tried: it lags the boundary
/// nodes of a rotating disk by O(dx) (max |sigma| / mu_s = 11.6 at 64^2).
///
/// Stiff walls, and why elements are half the fluid spacing by default (solid.zfm.mesh_size
/// 0.5): with elements about the fluid spacing (mesh_size 0.75 to 1.5) the wall with
/// mu_s = 200 grows node-scale noise exponentially (x2 every 0.27 time units from t = 1
/// at 51^2) at a rate that does not depend on dt (cfl 1, 0.45, 0.2 give the same
/// history), so it is the semi-discrete coupling, not the time step: the stress the grid
/// sees (ZZ nodal values sampled at the cell centres, then differenced) is not the
/// adjoint of the node velocity (bilinear from the cells), and the mismatch can feed
/// energy in. With mesh_size 0.5 the same wall is steady (max |u| inside 2e-8 at t = 10)
/// and the displacements at mu_s = 2, 20, 200 are 1.7178e-2, 1.7214e-3, 1.7213e-4; the
/// price is about 4 times the step of mesh_size 1 on the cavity. mesh_size 2 blew up at
/// t = 0.56 (a re-mesh found crushed elements). Area-averaged nodal stress instead of
/// ZZ slowed the growth without stopping it; the element stress sampled directly (P0)
/// was worse. The adjoint transfer (solid.zfm.transfer = "spread", force_spreading.hpp) keeps
/// x1000 at mesh_size 1 running to t = 10, though with max |u| inside 2.8e-4 there
/// (2.0e-8 at mesh_size 0.5).
#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "divergence_free_band.hpp"
#include "level_set.hpp"
#include "patch_recovery.hpp"
#include "scene.hpp"
#include "zfm_settings.hpp"
#include "solid_coupling.hpp"
#include "solid_model.hpp"
#include "triangle_mesh.hpp"
#include "volume_correction.hpp"

namespace fsiv {

/// Seconds spent in each ZFM phase since construction (benchmarks, reports).
struct ZfmTimings {
  double interpolation = 0, volume_correction = 0, quality = 0, fe_stress = 0, recovery = 0, transfer = 0;
};

class ZfmSolid final : public SolidModel {
 public:
  explicit ZfmSolid(const Scene& scene);
  std::string name() const override { return "zfm"; }
  bool present() const override { return true; }
  double max_stable_dt(const CellField& density) const override;
  void signed_distance(CellField& phi_s) const override;
  void add_coupling_force(const FluidState& state, VelocityField& accel) const override;
  void advance(const FluidState& state, double dt) override;
  SolidDiagnostics diagnostics(bool with_interface) const override;
  std::vector<std::string> extra_diagnostic_names() const override { return extra_series(); }
  /// The names of its extra figures (series "solid_<name>"): mesh quality, the volume
  /// correction and its residual, re-meshes, smoothed references.
  static std::vector<std::string> extra_series();
  void write(Hdf5Group& snapshot) const override;
  /// Per body its mesh (x, X, triangles, sides), the last step's node velocity and dt
  /// (AB2), its counters and the volume correction's kept matrix and first guess.
  void write_state(Hdf5Group& state) const override;
  void read_state(const Hdf5Group& state) override;
  std::vector<SnapshotMesh> snapshot_meshes() const override;

  size_t bodies() const { return bodies_.size(); }
  const TriangleMesh& mesh(size_t k) const { return bodies_.at(k).mesh; }
  /// Moves body k's nodes to X + d(X) (tests, restarts) and refreshes its fields.
  void set_displacement(size_t k, const std::function<std::array<double, 2>(double, double)>& d);
  const ZfmTimings& timings() const { return timings_; }

 private:
  struct Body {
    SolidBodySpec spec;
    ZfmBodySettings own;  ///< the body's zfm = {...} keys
    TriangleMesh mesh;
    std::vector<std::array<int, 2>> edges;  ///< boundary_edges(mesh), kept until a re-mesh
    std::vector<std::vector<int>> around;   ///< node_elements(mesh)
    VolumeCorrector corrector;
    std::vector<Point2> velocity_prev;  ///< U^{n-1} at the nodes (empty: no history)
    double dt_prev = 0;
    double volume0 = 0;
    CellField phi_s;
    CellStress cell_stress;  ///< the recovered stress at the cells: the "stress" transfer's only
    std::vector<std::array<double, 4>> nodal_stress;  ///< xx, yy, xy, tt (ZZ recovered)
    /// Per cell (row by row), the element holding its centre and the barycentric
    /// coordinates there; element -1 outside the mesh.
    std::vector<std::pair<int, std::array<double, 3>>> covering;
    /// The same per grid node ((nx + 1) (ny + 1), row by row), where sigma_xy is sampled.
    std::vector<std::pair<int, std::array<double, 3>>> node_covering;
    double last_correction = 0, last_volume_error = 0;
    int remeshes = 0;
    int reference_smoothed = 0;  ///< node moves of smooth_folded_reference, summed
    DivergenceFreeBand fit;  ///< the nodes' divergence-free velocity outside, its factor kept
    std::optional<PatchRecovery> zz;  ///< the ZZ weights, their storage kept between steps
  };
  void set_topology(Body& b) const;
  void refresh(Body& b);
  void update_signed_distance(Body& b);
  void update_stress(Body& b);
  /// A re-meshed element stretched further than this from its transferred reference
  /// shape stops the run (a continuum is not stretched a hundredfold).
  static constexpr double max_remesh_stretch = 100.0;
  /// The largest relative volume change a re-mesh may make (the cleaned boundary).
  static constexpr double max_remesh_volume_change = 0.01;
  /// smooth_folded_reference's passes at most, per round
  static constexpr int max_fold_passes = 50;
  /// A boundary corner that turns this much (radians, 45 degrees) sharper than at rest is
  /// cut off before re-meshing (cut_creases).
  static constexpr double max_crease_sharpening = M_PI / 4;
  void maintain_quality(Body& b, double t);
  void remesh(Body& b) const;
  Point2 velocity_at(const CellField& uc, const CellField& vc, const Point2& p) const;
  std::array<bool, 2> held(unsigned side_bits) const;
  /// held() for every node of `m`: the volume correction's fixed coordinates.
  std::vector<std::array<bool, 2>> held_coordinates(const TriangleMesh& m) const;
  double body_volume(const Body& b) const;
  std::vector<Point2> image_shifts(const TriangleMesh& m) const;

  Grid grid_;
  BoundaryConditions bc_;
  LevelSetTools tools_;
  double eps_;
  ZfmSettings settings_;  ///< the [solid.zfm] keys
  double h_;
  bool split_coupling_;
  double max_velocity_inside_ = 0.0;
  std::vector<Body> bodies_;
  ZfmTimings timings_;
};

}  // namespace fsiv
