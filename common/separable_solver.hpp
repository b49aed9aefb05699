#pragma once
/// \file separable_solver.hpp
/// A direct solve by fast transforms (FFTW) for the constant-coefficient systems of a
/// uniform planar grid: on an mx x my block of unknowns numbered i fastest,
///   A = c I + ax (Lx (x) I) + by (I (x) Ly) [+ delta e0 e0^T],
/// Lx, Ly the 1D stencils (-1, 2, -1) whose end rows carry the boundary: a Dirichlet
/// value one spacing out (diagonal 2), half a spacing out (3: a reflected ghost), a
/// zero-flux end half a spacing out (1), or a periodic wrap. Most such L are diagonal in
/// one of FFTW's real transforms (DST-I, DST-II, DCT-II, DST-IV, DCT-IV, or the
/// half-complex DFT): one direction is transformed and each of its modes is then a
/// tridiagonal system along the other, O(n log n) in all; both directions are
/// transformed when both are periodic. At 256^2 a pressure solve costs about a third of
/// a CHOLMOD solve with a kept factor (common/README.md). delta is the pinned first cell
/// of a pure-Neumann pressure (MacOperators): that solve is the consistent one shifted to
/// the pinned system's own solution.
///
/// `recognize` checks the matrix itself, not the boundary conditions that made it: its
/// entry count and its product with two random vectors must equal the stencil's, so a
/// matrix of another form (variable density or viscosity, an axisymmetric grid) is never
/// taken for one. The plans use FFTW_ESTIMATE: the same transforms every run, so runs and
/// restarts repeat to the bit.
#include <memory>
#include <vector>

#include "operators.hpp"

namespace fsiv {

class SeparableSolver {
 public:
  /// A solver for `a` if it has the form above on `shape`, else null.
  static std::unique_ptr<SeparableSolver> recognize(const SparseMatrix& a, BlockShape shape);
  ~SeparableSolver();
  SeparableSolver(const SeparableSolver&) = delete;
  SeparableSolver& operator=(const SeparableSolver&) = delete;

  /// x = A^-1 b (x is resized). Not thread-safe on one object (it owns the work array).
  void solve(const Vector& b, Vector& x) const;

  /// Each end of a direction.
  enum class End { node_value, half_value, half_flux, periodic };
  struct Form {
    BlockShape shape;
    double c = 0, ax = 0, by = 0;
    End x0 = End::node_value, x1 = End::node_value, y0 = End::node_value, y1 = End::node_value;
    double pin = 0;  ///< delta: added to the first diagonal entry
  };
  const Form& form() const { return form_; }
  /// The direction transformed (the other is solved line by line), or both.
  bool transforms_both() const { return both_; }
  bool transforms_along_x() const { return along_x_; }

 private:
  explicit SeparableSolver(const Form& f);
  void solve_lines() const;
  std::vector<void*> plan_halves(bool along_x, int kind_code);  ///< kind_code: an fftw_r2r_kind
  Form form_;
  bool both_ = false;    ///< both directions transformed (both periodic)
  bool along_x_ = true;  ///< otherwise: the transformed direction
  /// Both: 1 / (c + ax lambda_x + by lambda_y), scaled by the transforms' norm; 0 for a null mode.
  Vector inverse_eigenvalues_;
  /// One: each mode's tridiagonal factor along the other direction (sub-diagonal
  /// multipliers, inverse pivots), the off-diagonal, and 1 / the transform's norm.
  std::vector<double> line_factor_, line_inverse_pivot_;
  double line_off_ = 0.0, inverse_norm_ = 1.0;
  mutable std::vector<double> work_;
  /// fftw_plan, in stages run one after the other; a stage's plans (each half of the
  /// lines of one direction) run side by side.
  std::vector<std::vector<void*>> forward_, backward_;
};

}  // namespace fsiv
