#pragma once
/// \file zfm_solid.hpp
/// The Lagrangian finite-element baseline of Zhao, Freund & Moser (2008, J. Comput.
/// Phys. 227; the SLS paper's baseline) behind the SolidModel seam. The method, its
/// defaults and their measured reasons: zfm/README.md.
///
/// Per body, a CGAL triangle mesh of the resting shape (mesh_generation.hpp; element
/// size `mesh_size` fluid spacings, minimum angle `mesh_min_angle`) carrying the current
/// node positions x and the reference ones X. A step:
///   interpolation      node velocity bilinear from the solid side's cell-centred
///                      velocity, extended linearly (Aslam 2004) from phi_s < 0 over 3
///                      cells outside, and within `divergence_free_outside` cells
///                      replaced by its divergence-free fit (divergence_free_band.hpp);
///                      Adams-Bashforth 2, x += dt ((1 + r/2) U^n - (r/2) U^{n-1}),
///                      r = dt / dt_prev (the midpoint rule in u^n after a re-mesh)
///   volume correction  min ||det A - 1||_2 on the node patches (nodal-averaged det A:
///                      linear triangles lock per element; volume_correction.hpp), Gauss-
///                      Newton, at most 2 iterations a step, 0.02 h per node and iteration
///   quality            below `remesh_quality` (or an inverted element) the current shape
///                      is re-meshed (creases cut: cut_creases), X transferred linearly,
///                      smoothed where the old mesh folded (`fold_stretch`), and corrected
///                      so each node patch keeps its reference volume; a re-mesh that
///                      changes the volume by over 1 %, or leaves an element inverted or
///                      stretched 100-fold, stops the run, as does any with remesh = false
///   FE stress          per element A = dx/dX, sigma = mu_s (A A^T - I), hoop
///                      mu_s ((r/R)^2 - 1) when axisymmetric (eq. 5, 6)
///   transfer           "spread" (default): the elements' nodal forces spread with the
///                      interpolation's weights, its adjoint (force_spreading.hpp);
///                      "stress" (the paper's): ZZ nodal stress (patch_recovery.hpp), P1
///                      at the cell centres, extended constantly along the normal over
///                      the smeared band (sigma_xy at the grid nodes whose four cells are
///                      inside), then (1/rho) div(chi sigma) (common/solid_coupling.hpp)
/// phi_s is the distance to the mesh's interface edges (boundary edges not on a domain
/// side), exact within a band of 2 eps + 4 dx and clamped beyond it, negative at the cell
/// centres inside a triangle; periodic sides by images.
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
