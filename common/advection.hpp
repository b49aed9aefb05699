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
/// `NoAdvection` is the Stokes null object: it adds nothing and limits no time step.
#include <limits>
#include <memory>
#include <string>

#include "boundary.hpp"
#include "hdf5_file.hpp"

namespace fsiv {

class MomentumAdvection {
 public:
  virtual ~MomentumAdvection() = default;
  virtual bool present() const = 0;
  /// n = div(u u) on every face (ghosts of `vel` must be filled).
  virtual void advective_term(const VelocityField& vel, VelocityField& n) const = 0;
  /// Eq. (29), first term: dx / (2 |u|max), with the wall speeds counted in |u|max.
  virtual double max_stable_dt(const VelocityField& vel, double wall_speed) const = 0;
};

class NoAdvection final : public MomentumAdvection {
 public:
  bool present() const override { return false; }
  void advective_term(const VelocityField&, VelocityField&) const override {}
  double max_stable_dt(const VelocityField&, double) const override {
    return std::numeric_limits<double>::infinity();
  }
};

/// The advective term extrapolated to n+1/2 (Adams-Bashforth 2), subtracted from the
/// step's acceleration: accel -= 3/2 N(u^n) - 1/2 N(u^{n-1}); the first step, with no
/// N(u^{n-1}) yet, takes N(u^n). It holds the last step's N. With NoAdvection it
/// subtracts zeros.
class ExtrapolatedAdvection {
 public:
  ExtrapolatedAdvection(const Grid& grid, const MomentumAdvection& advection)
      : advection_(advection), now_(grid), prev_(grid) {}
  void subtract(const VelocityField& vel, VelocityField& accel);
  /// The last step's term N(u^n), which the next step extrapolates from (a restart).
  void write_state(Hdf5Group& state) const;
  void read_state(const Hdf5Group& state);

 private:
  const MomentumAdvection& advection_;
  VelocityField now_, prev_;
  bool have_prev_ = false;
};

enum class SlopeLimiter { monotonized_central, none };

class MusclAdvection final : public MomentumAdvection {
 public:
  MusclAdvection(const Grid& grid, SlopeLimiter limiter) : grid_(grid), limiter_(limiter) {}
  bool present() const override { return true; }
  void advective_term(const VelocityField& vel, VelocityField& n) const override;
  double max_stable_dt(const VelocityField& vel, double wall_speed) const override;

 private:
  Grid grid_;
  SlopeLimiter limiter_;
};

}  // namespace fsiv
