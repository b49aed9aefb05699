#pragma once
/// \file viscous_solve.hpp
/// The viscous phase's implicit solve (simulation.hpp, eq. 24):
///   (rho M / dt + theta K) u* = rhs,
/// K the viscous operator on the MAC faces (operators.hpp), rho M the faces' masses, theta
/// 1 for backward Euler and 1/2 for Crank-Nicolson. With a uniform viscosity K has no
/// u-v coupling (ViscousForm::vector_laplacian) and the two blocks are solved apart, each
/// a smaller factor. The factors are kept while dt and theta stay the same and no new K
/// is set (the stepper's dt hysteresis makes that most steps); the masses rho M change
/// only with the properties, which set a new K too (Simulation::update_properties).
#include "operators.hpp"
#include "spd_solver.hpp"

namespace fsiv {

class ViscousSolve {
 public:
  /// `u_count`: how many of the unknowns are u faces (they come first); in the split form
  /// each block's shape lets a uniform-coefficient block be solved by transforms.
  ViscousSolve(ViscousForm form, int u_count, BlockShape u_shape = {}, BlockShape v_shape = {});

  ViscousForm form() const { return form_; }
  /// K, after the viscosity changed; the factors are rebuilt at the next solve.
  void set_operator(SparseMatrix k);
  const SparseMatrix& viscous_operator() const { return k_; }
  /// Solves (diag(rho_m) / dt + theta K) U = rhs from the initial guess U; returns the
  /// iterations of the solves (0 for direct ones).
  int solve(const Vector& rho_m, double dt, double theta, const Vector& rhs, Vector& U);
  int factorizations() const { return coupled_.factorizations() + v_block_.factorizations(); }
  bool uses_transforms() const { return coupled_.uses_transforms() && v_block_.uses_transforms(); }
  /// The solvers' state and the dt and theta their matrices are of (a restart).
  void write_state(Hdf5Group& state) const;
  void read_state(const Hdf5Group& state);

 private:
  ViscousForm form_;
  int u_count_;
  SparseMatrix k_;
  /// Coupled form: coupled_ solves all of U. Split form: coupled_ the u block, v_block_ the v block.
  SpdSolver coupled_{"viscous solve"}, v_block_{"viscous solve (v)"};
  double matrix_dt_ = -1.0, matrix_theta_ = -1.0;
};

}  // namespace fsiv
