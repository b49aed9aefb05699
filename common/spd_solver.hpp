#pragma once
/// \file spd_solver.hpp
/// Symmetric positive definite solves on CHOLMOD (SuiteSparse) for systems whose matrix
/// keeps its sparsity pattern but may change its values from step to step.
///
/// Strategy (measured here: refactoring every step costs 50x a solve at 256^2):
/// - the pattern is analysed once (fill-reducing ordering, symbolic factor);
/// - the first matrix is factored; while the matrix is unchanged, solves are direct;
/// - when the values change, the old factor, rescaled symmetrically by the change of the
///   diagonal (which is where moving density interfaces act), becomes the preconditioner
///   of a conjugate gradient solve started from the caller's guess; the new matrix is factored (and
///   used directly after) only if that takes more than `refactor_after` iterations, or
///   once the matrix has stayed the same for `settle_solves` solves (then a factor pays
///   for itself within a few steps).
/// With constant coefficients this is one factorization per run. Given the block's shape,
/// a matrix of the constant-coefficient form of separable_solver.hpp is solved by fast
/// transforms instead, and CHOLMOD is not used while it keeps that form.
#include <Eigen/CholmodSupport>
#include <memory>
#include <string>
#include <vector>

#include "hdf5_file.hpp"
#include "operators.hpp"
#include "separable_solver.hpp"

namespace fsiv {

/// Pins OpenBLAS (if it is the BLAS) and OpenMP (if a library brought it in) to one
/// thread, once per process: CHOLMOD's supernodal factorizations call BLAS on small
/// blocks and run OpenMP regions, and the worker threads spin.
void use_one_library_thread();

/// Lets CHOLMOD's analysis try both AMD and METIS nested dissection and keep the ordering
/// with the smaller factor. By default it tries METIS only when AMD's factor looks
/// expensive, and on these 2D meshes and grids it stayed with AMD: METIS's factor of
/// ZFM's volume-correction system at 201^2 holds 4.39 M entries against 4.93 M, and
/// each solve reads the factor once forward and once back.
void use_smallest_factor_ordering(cholmod_common& common);

struct SolveReport {
  int iterations = 0;     ///< PCG iterations; 0 for a direct solve
  bool refactored = false;
  double relative_residual = 0.0;  ///< PCG only; a direct solve reports 0
};

class SpdSolver {
 public:
  /// `name` appears in error messages; tolerance is the PCG relative residual.
  explicit SpdSolver(std::string name, int refactor_after = 8, double tolerance = 1e-13, int settle_solves = 3);

  /// Sets the matrix; the pattern must match the first call's.
  void set_matrix(SparseMatrix a);
  /// How the unknowns lie on the grid: lets a matrix of the separable form be solved by
  /// transforms (separable_solver.hpp). Without it every solve goes through CHOLMOD.
  void set_block_shape(BlockShape shape);
  /// Whether the current matrix is solved by transforms (known after the first solve).
  bool uses_transforms() const { return transforms_ != nullptr; }
  /// Solves A x = b; x holds the initial guess on entry. Throws std::runtime_error if
  /// CHOLMOD fails (matrix not positive definite) or PCG does not converge.
  SolveReport solve(const Vector& b, Vector& x);

  int factorizations() const { return factorizations_; }
  const SparseMatrix& matrix() const { return a_; }
  /// Its state for a restart (restart_state.hpp), as datasets PREFIX_*: the matrix, the
  /// values its factor was made from (read_state factors them again, to the same bits:
  /// the next solves are preconditioned as they would have been) and the counters.
  void write_state(Hdf5Group& state, const std::string& prefix) const;
  void read_state(const Hdf5Group& state, const std::string& prefix);

 private:
  void factor();
  std::string name_;
  int refactor_after_;
  double tolerance_;
  int settle_solves_;
  int solves_since_change_ = 0;
  SparseMatrix a_;
  Vector factored_diagonal_;  ///< diagonal of the matrix the factor belongs to
  std::vector<double> factored_values_;  ///< all its values (a restart makes the factor again)
  Eigen::CholmodSupernodalLLT<SparseMatrix> llt_;
  bool analysed_ = false, factor_current_ = false;
  int factorizations_ = 0;
  BlockShape shape_;
  std::unique_ptr<SeparableSolver> transforms_;
  bool transforms_checked_ = false;  ///< recognize() has seen the current matrix
};

}  // namespace fsiv
