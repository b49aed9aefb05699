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
#include "solid_settings.hpp"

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

/// A solid body: the keys every back-end reads, and the running back-end's own.
struct SolidBodySpec {
  std::string name;
  ShapePtr region;              ///< resting shape, signed distance (negative inside)
  double shear_modulus = 0.0;   ///< mu_s of the neo-Hookean law sigma = mu_s (A A^T - I)
  /// rho_s, for the elastic term of eq. (29): the solid is density-matched (the paper's
  /// model: the momentum equation sees the fluids' rho), so by default the density of the
  /// fluid at the body's deepest point at t = 0
  double density = 1.0;
  /// The running back-end's keys of this body (its NAME = {...} table; solid_settings.hpp)
  SolidSettingsPtr settings;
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
  /// The running back-end's keys of [solid.NAME] (solid_settings.hpp); none for "none".
  SolidSettingsPtr solid_settings;
  std::vector<ReferenceProfile> references;
};

/// Reads `path`, applies `overrides` ("a.b=value"), validates; each solid back-end's keys
/// are read by its reader in `solids` (compare/solid_factory.hpp wraps these with this
/// build's back-ends). Throws SceneError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides, const SolidSettingsReaders& solids);
/// load_scene of TOML text that was read from `path` (a run file's stored scene):
/// reference files are found relative to it.
Scene load_scene_text(const std::string& text, const std::string& path, const std::vector<std::string>& overrides,
                      const SolidSettingsReaders& solids);
/// Parses and validates TOML text (reference files as written); `name` stands for the
/// file in messages.
Scene parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
                  const SolidSettingsReaders& solids);

}  // namespace fsiv
