#pragma once
/// \file advection.hpp
/// Momentum advection N(u) = div(u u) (= u . grad u where div u = 0), the SLS paper's eq. 24.
///
/// Flux form on the MAC grid: the x-momentum flux through the cell centre (i+1/2, j) is
/// ubar * u_up with ubar = (u_i + u_{i+1}) / 2 and u_up the upwind MUSCL reconstruction
/// of u with a monotonized-central limiter (van Leer 1977); through nodes the advecting
/// velocity is the average of the two v faces beside it. Axisymmetric fluxes carry r:
/// N_u = (r F|_{i+1/2} - r F|_{i-1/2}) / (r_i dr) + dG/dz. Second order where smooth; the
/// limiter drops to first order only at extrema. The stepper extrapolates N to n+1/2
/// (Adams-Bashforth 2), which keeps the scheme second order in time.
///
/// `NoAdvection` is the Stokes null object: it adds nothing, limits no time step and
/// keeps no history.
#include <limits>
#include <memory>
#include <string>

#include "boundary.hpp"
#include "hdf5_file.hpp"

namespace fsiv {

/// The momentum equation's advective term, extrapolated to n+1/2 (Adams-Bashforth 2) and
/// subtracted from the step's acceleration: accel -= 3/2 N(u^n) - 1/2 N(u^{n-1}). The
/// first step, with no N(u^{n-1}) yet, takes N(u^n). Each implementation owns its history.
class MomentumAdvection {
 public:
  virtual ~MomentumAdvection() = default;
  /// True when the scene advects momentum (the advection phase is timed).
  virtual bool present() const = 0;
  /// accel -= 3/2 N(u^n) - 1/2 N(u^{n-1}) on every face (ghosts of `vel` must be filled).
  virtual void subtract_extrapolated(const VelocityField& vel, VelocityField& accel) = 0;
  /// Eq. (29), first term: dx / (2 |u|max), with the wall speeds counted in |u|max.
  virtual double max_stable_dt(const VelocityField& vel, double wall_speed) const = 0;
  /// The last step's N(u^n), which the next step extrapolates from (a restart).
  virtual void write_state(Hdf5Group& state) const = 0;
  virtual void read_state(const Hdf5Group& state) = 0;
};

class NoAdvection final : public MomentumAdvection {
 public:
  bool present() const override { return false; }
  void subtract_extrapolated(const VelocityField&, VelocityField&) override {}
  double max_stable_dt(const VelocityField&, double) const override {
    return std::numeric_limits<double>::infinity();
  }
  void write_state(Hdf5Group&) const override {}
  void read_state(const Hdf5Group&) override {}
};

enum class SlopeLimiter { monotonized_central, none };

class MusclAdvection final : public MomentumAdvection {
 public:
  MusclAdvection(const Grid& grid, SlopeLimiter limiter) : grid_(grid), limiter_(limiter), now_(grid), prev_(grid) {}
  bool present() const override { return true; }
  void subtract_extrapolated(const VelocityField& vel, VelocityField& accel) override;
  double max_stable_dt(const VelocityField& vel, double wall_speed) const override;
  void write_state(Hdf5Group& state) const override;
  void read_state(const Hdf5Group& state) override;
  /// n = div(u u) on every face (ghosts of `vel` must be filled).
  void advective_term(const VelocityField& vel, VelocityField& n) const;

 private:
  Grid grid_;
  SlopeLimiter limiter_;
  VelocityField now_, prev_;  ///< N(u^n) and N(u^{n-1}), swapped each step
  bool have_prev_ = false;
};

}  // namespace fsiv
