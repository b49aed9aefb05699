#pragma once
/// \file simulation.hpp
/// The shared fluid stepper: one time step of the two-step fractional method of
/// the SLS paper's eq. (24)-(28), as named phases (phase_timer.hpp):
///
///   forces       F^n = g + forcing(t^{n+1/2}) + solid coupling                  eq. 10,20,25
///   interfaces   advance the solid (and fluid interfaces) with u^n               eq. 21-23
///   properties   rho, mu at n+1/2 (rebuild matrices only if they changed)        eq. 12, 26
///   (forces)     + surface tension of the moved interfaces phi^{n+1}, per unit   eq. 9
///                mass of the n+1/2 face densities (timed with the forces)
///   advection    N^{n+1/2} = 3/2 N(u^n) - 1/2 N(u^{n-1})  (absent when Stokes)   eq. 24
///   viscous      Crank-Nicolson: (rho M/dt + K/2) u* = rho M/dt u^n - K/2 u^n
///                (K split into u and v blocks when mu is uniform, operators.hpp);
///                the first `startup_steps` steps are backward Euler (Rannacher 1984):
///                CN is not L-stable, and with nu dt / dx^2 >> 1 (Stokes scenes) the
///                impulsive start otherwise rings for hundreds of steps
///                    - S^T W (b^n + b^{n+1})/2 + rho M (F - N) - M G p^{n-1/2}   eq. 24
///   projection   D~ (rho M)^-1 D~^T phi = -D~ u*/dt,  u^{n+1} = u* - dt/rho G phi,
///                p^{n+1/2} = p^{n-1/2} + phi - theta mu div u*                    eq. 27-28
///   diagnostics  max |u|, kinetic energy, steady residual
///
/// The projection is incremental in rotational form (the predictor carries the previous
/// pressure; Timmermans et al. 1996, Guermond, Minev & Shen 2006) rather than the
/// paper's pressure-free predictor: with walls it keeps the velocity second order in
/// time, and the rotational term -theta mu div u* removes the slowly relaxing splitting
/// mode of the plain incremental form (measured on the Stokes cavity: the steady
/// residual fell at e^{-3.4 t} without it, below 1e-12 by t = 0.8 with it).
/// The surface tension is read after the interfaces moved, divided by the face densities
/// the pressure gradient is divided by. Read before, at phi^n and over the n-1/2 densities,
/// its ratio to the n+1/2 face masses is not 1 where the band's density changes in the
/// step, and the interface is moved and the velocity kicked from the same old state (an
/// explicit Euler step of the capillary oscillator): a nearly inviscid drop's mode-2
/// oscillation (nu = 1e-4, 25 cells across) then damped at 0.14 against Lamb's 0.002,
/// halving with dt. With the force of phi^{n+1} the pair is a symplectic Euler step,
/// which keeps the oscillator's amplitude: 0.0067 (test_capillary_oscillation.cpp).
/// eq. (27)-(28) are unchanged with phi in place of p. The pressure starts as the one that balances the initial forces
/// (P p0 = -D~ F(t0)), so that a fluid at rest under gravity stays at rest from step 1.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "advection.hpp"
#include "body_force.hpp"
#include "fluid_model.hpp"
#include "phase_timer.hpp"
#include "solid_model.hpp"
#include "spd_solver.hpp"
#include "viscous_solve.hpp"

namespace fsiv {

/// The series names of solid_figures(), in order ("solid_volume", ...).
const std::vector<std::string>& solid_column_names();

struct StepRecord {
  double t = 0, dt = 0;
  double dt_stable = 0;  ///< the eq. (29) bound (without the cfl factor) at the step's start; +inf if none applies
  double max_velocity = 0, kinetic_energy = 0, steady_residual = 0;
  int viscous_iterations = 0, projection_iterations = 0;
  PhaseTimes phase_s{};
  std::vector<double> region_volumes;  ///< one per fluid after the first
  /// The SolidColumn figures, then the back-end's extra figures
  /// (SolidModel::extra_diagnostic_names), when a solid is present
  std::vector<double> solid;
  double solid_at(SolidColumn c) const { return solid.at(static_cast<size_t>(c)); }
};

/// The eq. (29) terms of a scene; +inf for a term whose module is absent.
struct StableDtTerms {
  double advection;   ///< dx / (2 |u|max), when momentum is advected
  double interfaces;  ///< the same bound for the level-set transport, when interfaces exist
  double capillary;   ///< sqrt((rho_1 + rho_2) dx^3 / (8 pi sigma))
  double body_force;  ///< sqrt(2 dx / |F|max)
  double solid;       ///< the back-end's elastic term
  double min() const;
  /// The name of the smallest term ("advection", ..., "solid"); "none" when all are +inf.
  std::string limiting() const;
};

class Simulation {
 public:
  /// Backward-Euler steps before Crank-Nicolson (damps an impulsive start). A scene may
  /// ask for backward Euler throughout (time.viscous_scheme), L-stable but first order:
  /// for steady Stokes runs at nu dt / dx^2 >> 1, where CN's grid-scale modes decay by
  /// only (1 - a)/(1 + a), a = 4 nu dt / dx^2, per step.
  static constexpr long startup_steps = 2;

  /// Takes the solid back-end (NoSolid for fluid-only scenes).
  Simulation(const Scene& scene, std::unique_ptr<SolidModel> solid);

  StableDtTerms stable_dt_terms() const;
  /// The step to take next: fixed, or cfl * eq. (29) with hysteresis (held while it
  /// stays within [0.5, 1] of the bound, reset to 0.9 of it otherwise, so that the
  /// viscous matrix is rarely rebuilt), capped by time.dt_max, clipped to the end time.
  double next_dt();
  StepRecord step(double dt);
  /// True for a prescribed-velocity scene: the flow is not solved.
  bool prescribed() const { return scene_.prescribed_velocity.has_value(); }

  const Scene& scene() const { return scene_; }
  const Grid& grid() const { return grid_; }
  const BoundaryConditions& boundary() const { return bc_; }
  const VelocityField& velocity() const { return vel_; }
  const CellField& pressure() const { return p_; }
  const CellField& density() const { return rho_; }
  const FluidModel& fluid() const { return *fluid_; }
  const SolidModel& solid() const { return *solid_; }
  double time() const { return t_; }
  long steps() const { return steps_; }
  double kinetic_energy() const;
  int factorizations() const { return viscous_.factorizations() + poisson_.factorizations(); }
  ViscousForm viscous_form() const { return viscous_.form(); }
  /// The state a run continues from (restart_state.hpp): the flow, its history, the
  /// interfaces and the solid, into the group `state`.
  void write_state(Hdf5Group& state) const;
  /// Replaces this simulation's state by one write_state wrote for the same scene (its
  /// time, end and outputs may differ). Throws RestartError if a part is missing or misfit.
  void read_state(const Hdf5Group& state);


 private:
  void update_properties();
  void update_face_masses();
  StepRecord step_flow(double dt);
  StepRecord step_prescribed(double dt);
  /// The prescribed velocity at the cell centres at time t (a steady one is evaluated once).
  void prescribed_cell_velocity(double t, CellField& uc, CellField& vc);
  void set_prescribed_faces(double t);
  /// F at time t: body forces and the solid's coupling force (the forces phase).
  /// Zeroes `accel` and adds each present force, timing it into `times` when given.
  void compute_forces(double t, VelocityField& accel, PhaseTimes* times = nullptr) const;
  /// Adds the fluid model's surface-tension force divided by the faces' densities rho_m_.
  void add_surface_tension(VelocityField& accel);
  void project(Vector& U, double dt, bool update_pressure, double rotational);
  /// The viscous phase: the predictor u* from u^n, the forces F and p^{n-1/2} (eq. 24).
  Vector predict_velocity(const Vector& U_old, double dt, double theta, int& iterations);
  const Vector& wall_term(double dt, double theta);

  Scene scene_;
  Grid grid_;
  BoundaryConditions bc_;
  MacOperators ops_;
  std::unique_ptr<FluidModel> fluid_;
  std::unique_ptr<SolidModel> solid_;
  std::unique_ptr<MomentumAdvection> advection_;
  BodyForces forces_;
  PhaseSet declared_{};  ///< the phases this scene's modules make it pay for (timed)

  VelocityField vel_, accel_, surface_force_;
  CellField p_, rho_, mu_;
  std::vector<CellField> prescribed_cells_;  ///< a steady prescribed velocity at the cells
  Vector rho_m_, inv_rho_m_, weights_, strain_offset_now_, wall_term_;
  ViscousSolve viscous_;
  SpdSolver poisson_{"pressure Poisson"};
  double wall_theta_ = -1.0, dt_current_ = -1.0;
  double t_ = 0.0;
  long steps_ = 0;
  mutable std::optional<std::pair<long, StableDtTerms>> dt_terms_;  ///< (steps_, terms) of the current step
};

}  // namespace fsiv
