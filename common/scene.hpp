#pragma once
/// \file scene.hpp
/// A scene: everything a run needs, read from a TOML file (data/scenes/*.toml) with
/// command-line overrides `key=value`. Reading is strict: an unknown key, a wrong type,
/// a missing required key or an unphysical value throws SceneError naming the file,
/// the line and the dotted key. Keys and their units are listed in README "Scenes";
/// units are those of the scene (SI or scaled), used consistently.
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "boundary.hpp"
#include "shape.hpp"

namespace fsiv {

class SceneError : public std::runtime_error {
 public:
  /// "FILE:LINE: KEY: WHAT"; line 0 is a --set override ("FILE (--set): KEY: WHAT").
  SceneError(const std::string& file, long line, const std::string& key, const std::string& what);
  /// "FILE: WHAT": the file as a whole (unreadable, or empty of what it must hold).
  SceneError(const std::string& file, const std::string& what);
  const std::string& key() const { return key_; }
  long line() const { return line_; }

 private:
  std::string key_;
  long line_;
};

struct FluidSpec {
  std::string name;
  double density = 1.0;    ///< rho
  double viscosity = 1.0;  ///< dynamic viscosity mu
  /// The region this fluid fills at t = 0, as a signed distance (negative inside): a
  /// shape (shape.hpp) or an expression. The first fluid is the background and has none.
  ShapePtr region;
  /// Surface tension of this fluid's interface with the background (0: none).
  double surface_tension = 0.0;
};

/// A solid body, in terms both back-ends read (SLS and ZFM).
struct SolidBodySpec {
  std::string name;
  ShapePtr region;              ///< resting shape, signed distance (negative inside)
  double shear_modulus = 0.0;   ///< mu_s of the neo-Hookean law sigma = mu_s (A A^T - I)
  /// rho_s, for the elastic term of eq. (29): the solid is density-matched (the paper's
  /// model: the momentum equation sees the fluids' rho), so by default the density of the
  /// fluid at the body's deepest point at t = 0
  double density = 1.0;
  int reference_refinement = 4; ///< SLS: phi0_s spacing = fluid spacing / this
  int band_cells = 20;          ///< SLS: extension band outside the solid, in cells
  /// SLS: where the velocity and the map are extended from (sls_solid.hpp): "core", the
  /// cells where the solid's fraction chi is 1 (phi_s < -eps); "interface", the velocity
  /// from phi_s < 0 and the map from phi_s < tracked_outside
  std::string extend_from = "interface";
  /// SLS, with extend_from = "interface": the map is extended from the cells with
  /// phi_s < this * dx, so the first cells outside keep their advected map (0: from the
  /// interface, the paper's rule)
  double tracked_outside = 0.7;
  /// In the cells with 0 <= phi_s < this * dx the solid moves with the divergence-free fit
  /// of its extended velocity (divergence_free_band.hpp; 0: the extension itself): SLS's
  /// map (default 5), ZFM's nodes (at most 2: ZFM extends its velocity 3 cells; default 2
  /// with solid.transfer = "spread", 0 with "stress")
  double divergence_free_outside = 5.0;
  /// SLS: after each step, move the interface along its normal (in the map) so that the
  /// enclosed volume equals the body's volume at t = 0 (off: the paper's method)
  bool volume_correction = true;
};

/// A centreline profile from published data to compare against at the end of a run.
struct ReferenceProfile {
  std::string field;  ///< "u" or "v"
  std::string line;   ///< "x=0.5" or "y=0.5"
  std::string file;   ///< CSV: coordinate along the line, value (path as resolved)
  double scale = 1.0; ///< reference values are multiplied by this
  std::optional<double> rms_max;  ///< bound reported (and checked by tests)
};

struct Scene {
  std::string file;      ///< where it was read from ("" for a string)
  std::string resolved;  ///< the TOML after overrides, as the run used it

  Grid grid;
  std::array<SideCondition, 4> boundary{};

  bool advection = true;
  std::string limiter = "mc";
  std::optional<std::array<double, 2>> gravity;
  std::optional<std::array<Expression, 2>> forcing;

  std::vector<FluidSpec> fluids;
  double interface_half_width = 0.0;  ///< eps of eq. (13-14), in length units
  int reinit_every = 2;               ///< steps between re-initializations (0: never)
  int reinit_iterations = 4;          ///< pseudo-time steps of dtau = dx/2 each time
  bool subcell_fix = false;           ///< Russo-Smereka fix in the re-initialization
  /// a scheduled re-initialization is skipped while | |grad phi| - 1 | <= this within eps
  double reinit_tolerance = 0.0;
  /// where the CSF force's curvature is read: "zero_contour" (each cell's curvature
  /// carried along the normal to the interface) or "cell" (eq. 15 at the cell itself)
  std::string curvature = "zero_contour";

  /// A prescribed velocity (expressions of x, y, t): the flow is not solved, the
  /// interfaces are only transported (interface tests).
  std::optional<std::array<Expression, 2>> prescribed_velocity;

  Expression initial_u, initial_v;

  double t_start = 0.0, t_end = 0.0;
  std::optional<double> dt_fixed;
  double cfl = 1.0;
  std::string viscous_scheme = "crank_nicolson";  ///< or "backward_euler" (L-stable)
  double dt_max = 0.0;      ///< 0: no cap
  double steady_tol = 0.0;  ///< stop when max|u^{n+1} - u^n| / dt < steady_tol (0: off)
  long max_steps = 0;       ///< 0: no limit

  double output_interval = 0.0;  ///< time between snapshots (0: initial and final only)
  bool output_restart = true;    ///< write /restart at the end (fsiv run --restart)
  double max_velocity = 1e6;     ///< watchdog: |u| above this is a blow-up

  std::string solid_backend = "none";
  std::vector<SolidBodySpec> solid_bodies;
  /// chi B + F_sf as div(chi sigma) ("conservative") or chi div sigma - sigma . grad phi_s
  /// delta ("split", eq. 4 + eq. 20); the two agree to the discretization order.
  std::string solid_coupling = "conservative";
  /// ZFM's mesh and its upkeep (zfm/zfm_solid.hpp); SLS ignores them.
  struct ZfmSettings {
    double mesh_size = 0.5;         ///< target element size, in fluid spacings
    double min_angle = 20.0;        ///< degrees, the mesher's minimum-angle bound (<= 30)
    bool volume_correction = true;  ///< minimize ||det A - 1||_2 after each advance
    bool remesh = true;             ///< re-mesh when quality falls below remesh_quality
    double remesh_quality = 0.3;    ///< 4 sqrt(3) area / sum of squared edges (1: equilateral)
    /// After a re-mesh, the reference positions of the nodes of an element inverted or
    /// stretched more than this against its transferred reference (the old mesh folded) are
    /// smoothed (smooth_folded_reference, mesh_generation.hpp); 0: never
    double fold_stretch = 20.0;
    /// How the solid's stress reaches the fluid: "spread" (default), the elements' nodal
    /// forces spread with the weights of the node velocity's interpolation, its adjoint
    /// (force_spreading.hpp), or "stress", the paper's: the recovered nodal stress sampled
    /// at the cells and taken through div(chi sigma) (solid_coupling.hpp)
    std::string transfer = "spread";
  } zfm;
  std::vector<ReferenceProfile> references;
};

/// Reads `path`, applies `overrides` ("a.b=value"), validates. Throws SceneError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
/// load_scene of TOML text that was read from `path` (a run file's stored scene):
/// reference files are found relative to it.
Scene load_scene_text(const std::string& text, const std::string& path,
                      const std::vector<std::string>& overrides = {});
/// Parses and validates TOML text (reference files as written); `name` stands for the
/// file in messages.
Scene parse_scene(const std::string& text, const std::string& name,
                  const std::vector<std::string>& overrides = {});

/// Names accepted for solid.backend.
const std::vector<std::string>& solid_backend_names();

}  // namespace fsiv
