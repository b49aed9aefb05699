#pragma once
/// \file fluid_model.hpp
/// Fluid properties rho, mu on the cell centres and the fluid-fluid interfaces
/// (the SLS paper's eq. 9, 12-15, 21-23, 26).
///
/// `SingleFluid` is a constant: a one-fluid scene builds no level set at all.
/// `FluidLayers` holds one level set per fluid after the first (negative inside that
/// fluid), moved by WENO5-RK3 with u^n and re-initialized every `reinit_every` steps.
/// Properties smear with the Heaviside of half width eps (eq. 12-14), at n+1/2:
///   phi^{n+1/2} = (phi^n + phi^{n+1}) / 2                                  (eq. 26)
///   w_k = 1 - H(phi_k) (k >= 1),  w_0 = prod_k H(phi_k),  rho = sum w rho_k / sum w.
/// Surface tension is the CSF force of eq. (9) in balanced-force form (Francois et al.
/// 2006), a force per unit volume on the faces: on an x-face
///   f = -sigma kappa_f (H(phi_i) - H(phi_{i-1})) / dx,
/// the same difference as the pressure gradient. The stepper divides it by the same face
/// densities as the pressure gradient (those at n+1/2), so that a constant curvature is
/// balanced exactly by a pressure jump, and reads it at the moved interface phi^{n+1}
/// (simulation.hpp). kappa_f averages the two cells' curvature, each carried to the zero
/// contour along its normal (scene key interface.curvature, LevelSetTools::curvature).
/// Read at the cells' own level sets instead, a drop's curvature varies across the band
/// by O(eps / R^2) and the force is not a gradient: a viscous drop at rest (32^2) kept
/// currents of 3.6e-4; carried, they fall to 3.8e-5 (8.1e-7 at 64^2) with
/// re-initialization every two steps, and decay further without it.
/// With phi < 0 inside, kappa = 1/R for a disk and p_in - p_out = sigma / R.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "contour.hpp"
#include "hdf5_file.hpp"
#include "level_set.hpp"
#include "scene.hpp"

namespace fsiv {

/// Smoothed Heaviside and delta of eq. (13-14).
double smoothed_heaviside(double phi, double eps);
double smoothed_delta(double phi, double eps);

class FluidModel {
 public:
  virtual ~FluidModel() = default;
  virtual bool has_interfaces() const = 0;
  /// Writes rho and mu on the interior cells (at n+1/2 once the interfaces moved).
  virtual void properties(CellField& rho, CellField& mu) const = 0;
  /// False when the properties are the same at every step (one factorization per run).
  virtual bool properties_change() const = 0;
  /// True when mu is the same everywhere (the viscous solve then splits into u and v).
  virtual bool uniform_viscosity() const = 0;
  /// Moves the interfaces from t to t + dt.
  virtual void advance(const LevelSetTools::VelocityAt& velocity, double t, double dt) = 0;
  /// Writes the surface-tension force per unit volume of the current interfaces on the
  /// faces; false, the field untouched, when there is none.
  virtual bool surface_force(VelocityField& force) const = 0;
  /// Capillary term of eq. (29), sqrt((rho_1 + rho_2) dx^3 / (8 pi sigma)); +inf if none.
  virtual double max_stable_dt() const = 0;
  /// Names of the regions (fluids after the first) and their current volumes.
  virtual std::vector<std::string> region_names() const = 0;
  virtual std::vector<double> region_volumes() const = 0;
  virtual void write(Hdf5Group& snapshot) const = 0;
  /// The interfaces' state for a restart (restart_state.hpp); none for one fluid.
  virtual void write_state(Hdf5Group&) const {}
  virtual void read_state(const Hdf5Group&) {}
};

class SingleFluid final : public FluidModel {
 public:
  explicit SingleFluid(const FluidSpec& f) : rho_(f.density), mu_(f.viscosity) {}
  bool has_interfaces() const override { return false; }
  void properties(CellField& rho, CellField& mu) const override;
  bool properties_change() const override { return false; }
  bool uniform_viscosity() const override { return true; }
  void advance(const LevelSetTools::VelocityAt&, double, double) override {}
  bool surface_force(VelocityField&) const override { return false; }
  double max_stable_dt() const override { return std::numeric_limits<double>::infinity(); }
  std::vector<std::string> region_names() const override { return {}; }
  std::vector<double> region_volumes() const override { return {}; }
  void write(Hdf5Group&) const override {}

 private:
  double rho_, mu_;
};

struct InterfaceSettings {
  double half_width;   ///< eps
  int reinit_every;    ///< steps between re-initializations (0: never)
  int reinit_iterations;
  bool subcell_fix;
  /// With a tolerance > 0, a scheduled re-initialization runs only where phi has stopped
  /// being a distance: | |grad phi| - 1 | above it somewhere within eps of the interface.
  /// Each re-initialization puts back the small imbalance of a re-distanced circle, which
  /// holds a viscous drop at rest at a plateau (max |u| 3.8e-5, 32^2); with 0.05 it
  /// relaxes on to its discrete equilibrium (1.7e-6 at t = 8). It is off by default (0:
  /// always) because the same re-initialization damps a heavy drop in a light gas: at
  /// density ratio 1e4, skipping gave 2.4e-4 at t = 10 against 4.4e-6.
  double reinit_tolerance;
  /// The CSF force's curvature carried to the zero contour (LevelSetTools::curvature).
  bool curvature_at_interface;
};

class FluidLayers final : public FluidModel {
 public:
  FluidLayers(const Grid& grid, const BoundaryConditions& bc, const std::vector<FluidSpec>& fluids,
              InterfaceSettings settings);
  bool has_interfaces() const override { return true; }
  void properties(CellField& rho, CellField& mu) const override;
  bool properties_change() const override { return true; }
  bool uniform_viscosity() const override;
  void advance(const LevelSetTools::VelocityAt& velocity, double t, double dt) override;
  bool surface_force(VelocityField& force) const override;
  double max_stable_dt() const override;
  std::vector<std::string> region_names() const override;
  std::vector<double> region_volumes() const override;
  void write(Hdf5Group& snapshot) const override;
  void write_state(Hdf5Group& state) const override;
  void read_state(const Hdf5Group& state) override;

  const CellField& level_set(size_t region) const { return phi_[region]; }
  const LevelSetTools& tools() const { return tools_; }
  /// Re-initializations run so far, over all level sets (scheduled ones skipped within
  /// the tolerance do not count).
  long reinitializations() const { return reinitializations_; }

 private:
  Grid grid_;
  LevelSetTools tools_;
  std::vector<FluidSpec> fluids_;
  std::vector<CellField> phi_, phi_old_;  ///< one per fluid after the first
  InterfaceSettings settings_;
  long steps_ = 0;
  long reinitializations_ = 0;
};

std::unique_ptr<FluidModel> make_fluid_model(const Scene& scene, const BoundaryConditions& bc);

}  // namespace fsiv
