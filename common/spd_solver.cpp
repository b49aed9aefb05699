#include "spd_solver.hpp"

#include <dlfcn.h>

#include <cmath>
#include <stdexcept>

#include "restart_state.hpp"

namespace fsiv {

/// CHOLMOD's supernodal solves call BLAS on small blocks: OpenBLAS's worker threads
/// then spin (sched_yield) and double the CPU time for no speed-up (measured at 256^2:
/// 1.9 CPUs busy, same wall time). Debian's CHOLMOD also runs parts of its work in
/// OpenMP regions (libgomp): on ZFM's volume correction its threads' waking and waiting
/// took over a third of the samples (perf), and 40 steps of the 101^2 cavity took 11.9 s
/// instead of 8.4 s beside another job. One thread per solver process; runs in parallel
/// come from processes (fsiv converge, ctest -j). Both are looked up at run time, so
/// that any BLAS works and OpenMP is not linked in by this code.
void use_one_library_thread() {
  static const bool done = [] {
    using SetThreads = void (*)(int);
    if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
    if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "omp_set_num_threads"))) f(1);
    return true;
  }();
  (void)done;
}

void use_smallest_factor_ordering(cholmod_common& common) {
  common.nmethods = 2;
  common.method[0].ordering = CHOLMOD_AMD;
  common.method[1].ordering = CHOLMOD_METIS;
}

SpdSolver::SpdSolver(std::string name, int refactor_after, double tolerance, int settle_solves)
    : name_(std::move(name)), refactor_after_(refactor_after), tolerance_(tolerance), settle_solves_(settle_solves) {
  use_one_library_thread();
}

void SpdSolver::set_matrix(SparseMatrix a) {
  if (analysed_) {
    if (a.nonZeros() != a_.nonZeros() || a.rows() != a_.rows())
      throw std::logic_error(name_ + ": the matrix pattern changed between steps");
    bool same = std::equal(a.valuePtr(), a.valuePtr() + a.nonZeros(), a_.valuePtr());
    if (same) return;
    factor_current_ = false;
    solves_since_change_ = 0;
  }
  a_ = std::move(a);
  transforms_checked_ = false;
}

void SpdSolver::set_block_shape(BlockShape shape) {
  shape_ = shape;
  transforms_checked_ = false;
}

void SpdSolver::factor() {
  if (!analysed_) {
    use_smallest_factor_ordering(llt_.cholmod());
    llt_.analyzePattern(a_);
    analysed_ = true;
  }
  llt_.factorize(a_);
  if (llt_.info() != Eigen::Success)
    throw std::runtime_error(name_ + ": CHOLMOD factorization failed (matrix not positive definite)");
  factored_diagonal_ = a_.diagonal();
  factored_values_.assign(a_.valuePtr(), a_.valuePtr() + a_.nonZeros());
  factor_current_ = true;
  ++factorizations_;
}

void SpdSolver::write_state(Hdf5Group& state, const std::string& prefix) const {
  // The matrix is state whether CHOLMOD or the transforms solve it: a caller that keeps
  // its matrix's dt (ViscousSolve) does not set it again after a restart.
  state.set_attribute(prefix + "_analysed", analysed_ ? 1.0 : 0.0);
  if (a_.rows() > 0) write_state_matrix(state, prefix, a_);
  if (!analysed_) return;
  state.set_attribute(prefix + "_factor_current", factor_current_ ? 1.0 : 0.0);
  state.set_attribute(prefix + "_solves_since_change", solves_since_change_);
  // A current factor is of these values: not stored twice.
  if (!factor_current_) state.write(prefix + "_factored_values", factored_values_);
}

void SpdSolver::read_state(const Hdf5Group& state, const std::string& prefix) {
  transforms_checked_ = false;
  if (state.has_attribute(prefix + "_rows")) a_ = read_state_matrix(state, prefix);
  if (read_state_number(state, prefix + "_analysed") == 0.0) return;  // as fresh: the first solve factors or plans
  const bool current = read_state_number(state, prefix + "_factor_current") != 0.0;
  const std::vector<double> values(a_.valuePtr(), a_.valuePtr() + a_.nonZeros());
  if (!current) {
    const std::vector<double> factored = read_state_values(state, prefix + "_factored_values");
    if (factored.size() != values.size())
      throw RestartError("the restart state's " + prefix + "_factored_values does not fit its matrix");
    std::copy(factored.begin(), factored.end(), a_.valuePtr());
  }
  analysed_ = false;
  factor();
  --factorizations_;  // made again, not a new one
  std::copy(values.begin(), values.end(), a_.valuePtr());
  factor_current_ = current;
  solves_since_change_ = static_cast<int>(read_state_number(state, prefix + "_solves_since_change"));
}

SolveReport SpdSolver::solve(const Vector& b, Vector& x) {
  SolveReport report;
  if (!transforms_checked_) {
    transforms_ = shape_.mx > 0 ? SeparableSolver::recognize(a_, shape_) : nullptr;
    transforms_checked_ = true;
  }
  if (transforms_) {
    transforms_->solve(b, x);
    if (!x.allFinite()) throw std::runtime_error(name_ + ": the solve produced non-finite values");
    return report;  // direct, as a solve with a current factor
  }
  if (!analysed_) {
    factor();
    report.refactored = true;
  }
  if (x.size() != b.size()) x = Vector::Zero(b.size());
  const double b_norm = b.norm();
  if (b_norm == 0.0) {
    x.setZero();
    return report;
  }
  if (!factor_current_ && ++solves_since_change_ >= settle_solves_) {
    factor();  // the matrix has settled: factor it once, solve directly from now on
    report.refactored = true;
  }
  if (!factor_current_) {
    // Preconditioned CG with the previous factor, rescaled by the change of the
    // diagonal: exact when the new matrix is a symmetric diagonal scaling of the old.
    const Vector scale = (factored_diagonal_.array() / a_.diagonal().array()).sqrt().matrix();
    auto precondition = [&](const Vector& r) -> Vector { return scale.cwiseProduct(llt_.solve(scale.cwiseProduct(r))); };
    Vector r = b - a_ * x;
    Vector z = precondition(r);
    Vector p = z;
    double rz = r.dot(z);
    int it = 0;
    double rel = r.norm() / b_norm;
    while (rel > tolerance_ && it <= refactor_after_) {
      Vector ap = a_ * p;
      double alpha = rz / p.dot(ap);
      x += alpha * p;
      r -= alpha * ap;
      rel = r.norm() / b_norm;
      ++it;
      if (rel <= tolerance_) break;
      z = precondition(r);
      double rz_new = r.dot(z);
      p = z + (rz_new / rz) * p;
      rz = rz_new;
    }
    report.iterations = it;
    report.relative_residual = rel;
    if (rel <= tolerance_) return report;
    factor();  // iterations grew: the old factor no longer pays
    report.refactored = true;
  }
  x = llt_.solve(b);
  if (llt_.info() != Eigen::Success) throw std::runtime_error(name_ + ": CHOLMOD solve failed");
  if (!x.allFinite()) throw std::runtime_error(name_ + ": the solve produced non-finite values");
  return report;  // a direct solve: residual at round-off, not recomputed (it costs a product)
}

}  // namespace fsiv
