#include "volume_correction.hpp"

#include "restart_state.hpp"
#include "spd_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fsiv {
namespace {

using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// V_e and its gradient with respect to the six coordinates of the element's nodes.
double element_volume(const TriangleMesh& m, size_t e, bool axisymmetric, std::array<double, 6>* grad) {
  const auto& t = m.tri[e];
  const Point2 &a = m.x[t[0]], &b = m.x[t[1]], &c = m.x[t[2]];
  double area = 0.5 * twice_area(a, b, c);
  // d area / d(x_k, y_k) = 0.5 (y_{k+1} - y_{k+2}, x_{k+2} - x_{k+1})
  std::array<Point2, 3> p{a, b, c};
  double rbar = axisymmetric ? (a.x() + b.x() + c.x()) / 3.0 : 1.0;
  if (grad)
    for (int k = 0; k < 3; ++k) {
      const Point2 &p1 = p[(k + 1) % 3], &p2 = p[(k + 2) % 3];
      (*grad)[2 * k] = 0.5 * (p1.y() - p2.y()) * rbar + (axisymmetric ? area / 3.0 : 0.0);
      (*grad)[2 * k + 1] = 0.5 * (p2.x() - p1.x()) * rbar;
    }
  return area * rbar;
}

double reference_volume(const TriangleMesh& m, size_t e, bool axisymmetric) {
  const auto& t = m.tri[e];
  double area = 0.5 * twice_area(m.X[t[0]], m.X[t[1]], m.X[t[2]]);
  return axisymmetric ? area * (m.X[t[0]].x() + m.X[t[1]].x() + m.X[t[2]].x()) / 3.0 : area;
}

/// The residuals r_k = (V_k - V0_k) / sqrt(V0_k) of a mesh, k over elements or node
/// patches. The reference volumes V0_k depend on X alone, so they are computed once (by
/// `plan`) and kept with the buffers for V_k and the elements' gradients, and the
/// gradient entries go straight into G's values: recomputing, allocating and the
/// triplets were a sixth of the correction's instructions (callgrind, the cavity at
/// 101^2; its time is the factor's solves). Each sum is taken in the same order as a
/// fresh evaluation, so the figures are the same to the bit.
struct ResidualRows {
  VolumeMeasure measure = VolumeMeasure::nodal;
  bool axisymmetric = false;
  std::vector<double> v0, sqrt_v0, v;
  std::vector<double> row_scale;  // a residual row's gradient factor: 1 / (3 sqrt(V0_n)), or 1 / sqrt(V0_e)
  std::vector<std::array<double, 6>> grads;
  double total = 0;

  void plan(const TriangleMesh& m, bool axi, VolumeMeasure how) {
    measure = how;
    axisymmetric = axi;
    const bool nodal = measure == VolumeMeasure::nodal;
    v0.assign(nodal ? m.nodes() : m.elements(), 0.0);
    for (size_t e = 0; e < m.elements(); ++e) {
      const double v0e = reference_volume(m, e, axisymmetric);
      if (nodal)
        for (int n : m.tri[e]) v0[n] += v0e / 3;
      else
        v0[e] = v0e;
    }
    sqrt_v0.resize(v0.size());
    row_scale.resize(v0.size());
    total = 0;
    for (size_t k = 0; k < v0.size(); ++k) {
      sqrt_v0[k] = v0[k] > 0 ? std::sqrt(v0[k]) : 0.0;
      row_scale[k] = v0[k] > 0 ? 1.0 / ((nodal ? 3.0 : 1.0) * sqrt_v0[k]) : 0.0;
      total += v0[k];
    }
    v.resize(v0.size());
    grads.resize(m.elements());
  }

  /// r, and the elements' volume gradients when `with_gradients`.
  void evaluate(const TriangleMesh& m, Eigen::VectorXd& r, bool with_gradients) {
    const bool nodal = measure == VolumeMeasure::nodal;
    std::fill(v.begin(), v.end(), 0.0);
    for (size_t e = 0; e < m.elements(); ++e) {
      const double ve = element_volume(m, e, axisymmetric, with_gradients ? &grads[e] : nullptr);
      if (nodal)
        for (int n : m.tri[e]) v[n] += ve / 3;
      else
        v[e] = ve;
    }
    r.resize(static_cast<Eigen::Index>(v.size()));
    for (size_t k = 0; k < v.size(); ++k) r(static_cast<Eigen::Index>(k)) = v0[k] > 0 ? (v[k] - v0[k]) / sqrt_v0[k] : 0.0;
  }

  double error(const Eigen::VectorXd& r) const { return total > 0 ? std::sqrt(r.squaredNorm() / total) : 0.0; }

  /// Visits the gradient entries (row, free coordinate, value) of the last evaluation
  /// with gradients, always in the same order.
  template <class Visit>
  void for_each_gradient_entry(const TriangleMesh& m, const std::vector<int>& dof, Visit&& visit) const {
    const bool nodal = measure == VolumeMeasure::nodal;
    for (size_t e = 0; e < m.elements(); ++e)
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 2; ++c) {
          const int d = dof[2 * m.tri[e][k] + c];
          if (d < 0) continue;
          const double g = grads[e][2 * k + c];
          if (nodal) {
            for (int n : m.tri[e])
              if (v0[n] > 0) visit(n, d, g * row_scale[n]);
          } else {
            visit(static_cast<int>(e), d, g * row_scale[e]);
          }
        }
  }
};

}  // namespace

double volume_error(const TriangleMesh& m, bool axisymmetric, VolumeMeasure measure) {
  ResidualRows rows;
  rows.plan(m, axisymmetric, measure);
  Eigen::VectorXd r;
  rows.evaluate(m, r, false);
  return rows.error(r);
}

struct VolumeCorrector::Factor {
  Eigen::CholmodSupernodalLLT<Sparse> llt;
  bool analysed = false, factored = false;
  // M's pattern, and where each product G_ac G_bc of a column c of G lands in M's
  // values (in the order of G's nonzeros): M is refilled in place, without a sparse
  // product or an allocation (a product and its allocations took 150 ms a step at 201^2).
  Sparse M;
  std::vector<int> landing, diagonal;
  // G the same way: where each gradient entry lands in G's values, planned for the
  // free coordinates `g_dof`.
  Sparse G;
  std::vector<int> g_landing, g_dof;
  // The residuals with the reference volumes of the mesh since the last reset: the
  // reference positions X stay as they are until a re-mesh, which resets.
  ResidualRows rows;
  bool rows_planned = false;
  // The last step's first solution: the next step's first guess.
  Eigen::VectorXd last_y;
  Eigen::Index g_nonzeros = -1;
  size_t elements = 0;
  int dofs = 0;
};

VolumeCorrector::VolumeCorrector(double max_step, VolumeMeasure measure)
    : factor_(std::make_unique<Factor>()), max_step_(max_step), measure_(measure) {
  use_one_library_thread();
}
VolumeCorrector::~VolumeCorrector() = default;
VolumeCorrector::VolumeCorrector(VolumeCorrector&&) noexcept = default;
VolumeCorrector& VolumeCorrector::operator=(VolumeCorrector&&) noexcept = default;
void VolumeCorrector::reset() { factor_ = std::make_unique<Factor>(); }

void VolumeCorrector::write_state(Hdf5Group& state) const {
  const Factor& f = *factor_;
  state.set_attribute("corrector_factored", f.factored ? 1.0 : 0.0);
  state.set_attribute("corrector_elements", static_cast<double>(f.elements));
  state.set_attribute("corrector_dofs", f.dofs);
  state.write("corrector_last_y", std::vector<double>(f.last_y.data(), f.last_y.data() + f.last_y.size()));
  if (f.factored) write_state_matrix(state, "corrector", f.M);
}

void VolumeCorrector::read_state(const Hdf5Group& state) {
  reset();
  Factor& f = *factor_;
  f.elements = static_cast<size_t>(read_state_number(state, "corrector_elements"));
  f.dofs = static_cast<int>(read_state_number(state, "corrector_dofs"));
  const std::vector<double> y = read_state_values(state, "corrector_last_y");
  f.last_y = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
  if (read_state_number(state, "corrector_factored") == 0.0) return;
  f.M = read_state_matrix(state, "corrector");
  use_smallest_factor_ordering(f.llt.cholmod());
  f.llt.analyzePattern(f.M);
  f.llt.factorize(f.M);
  if (f.llt.info() != Eigen::Success) throw RestartError("the restart state's volume-correction matrix does not factor");
  f.analysed = f.factored = true;
}

VolumeCorrectionReport correct_volume(TriangleMesh& m, const std::vector<std::array<bool, 2>>& fixed,
                                      bool axisymmetric, VolumeMeasure measure, double tolerance, int max_iterations) {
  return VolumeCorrector(std::numeric_limits<double>::infinity(), measure)
      .correct(m, fixed, axisymmetric, tolerance, max_iterations);
}

VolumeCorrectionReport VolumeCorrector::correct(TriangleMesh& m, const std::vector<std::array<bool, 2>>& fixed,
                                                bool axisymmetric, double tolerance, int max_iterations) {
  VolumeCorrectionReport rep;
  // Free coordinates, numbered.
  std::vector<int> dof(2 * m.nodes(), -1);
  int ndof = 0;
  for (size_t n = 0; n < m.nodes(); ++n)
    for (int c = 0; c < 2; ++c)
      if (!fixed[n][c]) dof[2 * n + c] = ndof++;
  if (ndof == 0) {
    rep.initial_error = rep.final_error = volume_error(m, axisymmetric, measure_);
    return rep;
  }
  const std::vector<Point2> start = m.x;

  if (factor_->elements != m.elements() || factor_->dofs != ndof) reset();
  ResidualRows& rows = factor_->rows;
  if (!factor_->rows_planned) {
    rows.plan(m, axisymmetric, measure_);
    factor_->rows_planned = true;
  }
  Eigen::VectorXd r;
  rows.evaluate(m, r, false);
  rep.initial_error = rep.final_error = rows.error(r);
  factor_->elements = m.elements();
  factor_->dofs = ndof;
  auto& llt = factor_->llt;
  constexpr double lambda = 1e-6;
  // The step (G^T G + lambda D) dx = -G^T r is computed in its dual form: by the
  // push-through identity (G^T G + lambda D)^-1 G^T = D^-1 G^T (G D^-1 G^T + lambda I)^-1,
  //   M y = r,  M = G D^-1 G^T + lambda I,   dx = -D^-1 G^T y,
  // the same step from a system of one row per residual (a node patch) instead of one per
  // free coordinate: half the size, and a factorization several times cheaper.
  // M changes little from one iteration or step to the next (the nodes move by 1e-5 of a
  // spacing a step on the cavity), so the Cholesky factor of an earlier M is kept and
  // preconditions conjugate gradients on the current one, to a linear residual of a
  // tenth of the tolerance: the step is an exact one's to well below the tolerance, at a
  // few solves with the kept factor instead of a new
  // factorization (two thirds of an iteration's cost, and growing faster than the
  // mesh). When CG needs more than max_cg_iterations, M is factored afresh. (Using the
  // kept factor as if it were exact, a chord method, left the error at 1e-11 instead of
  // 1e-15 and let it run away on the elastic-wall cavity at t = 8.8.)
  auto position_in = [](const Sparse& A, Eigen::Index row, Eigen::Index col) {
    const int* first = A.innerIndexPtr() + A.outerIndexPtr()[col];
    const int* last = A.innerIndexPtr() + A.outerIndexPtr()[col + 1];
    const int* at = std::lower_bound(first, last, static_cast<int>(row));
    if (at == last || *at != row) throw std::logic_error("ZFM volume correction: an entry outside the planned pattern");
    return static_cast<int>(at - A.innerIndexPtr());
  };
  auto plan_gradient = [&](const std::vector<Eigen::Triplet<double, int>>& entries, Eigen::Index row_count) {
    Factor& f = *factor_;
    f.G = Sparse(static_cast<int>(row_count), ndof);
    f.G.setFromTriplets(entries.begin(), entries.end());
    f.G.makeCompressed();
    f.g_landing.resize(entries.size());
    for (size_t k = 0; k < entries.size(); ++k) f.g_landing[k] = position_in(f.G, entries[k].row(), entries[k].col());
    f.g_nonzeros = -1;  // M's plan follows G's pattern
  };
  auto plan_product = [&](const Sparse& G) {
    Factor& f = *factor_;
    std::vector<Eigen::Triplet<double, int>> pattern;
    for (int c = 0; c < G.outerSize(); ++c) {
      const Eigen::Index begin = G.outerIndexPtr()[c], end = G.outerIndexPtr()[c + 1];
      for (Eigen::Index a = begin; a < end; ++a)
        for (Eigen::Index b = begin; b < end; ++b) pattern.emplace_back(G.innerIndexPtr()[a], G.innerIndexPtr()[b], 0.0);
    }
    for (Eigen::Index k = 0; k < G.rows(); ++k) pattern.emplace_back(static_cast<int>(k), static_cast<int>(k), 0.0);
    f.M = Sparse(G.rows(), G.rows());
    f.M.setFromTriplets(pattern.begin(), pattern.end());
    f.M.makeCompressed();
    f.analysed = f.factored = false;
    f.landing.clear();
    for (int c = 0; c < G.outerSize(); ++c) {
      const Eigen::Index begin = G.outerIndexPtr()[c], end = G.outerIndexPtr()[c + 1];
      for (Eigen::Index a = begin; a < end; ++a)
        for (Eigen::Index b = begin; b < end; ++b) f.landing.push_back(position_in(f.M, G.innerIndexPtr()[a], G.innerIndexPtr()[b]));
    }
    f.diagonal.resize(static_cast<size_t>(f.M.rows()));
    for (Eigen::Index k = 0; k < f.M.rows(); ++k) f.diagonal[static_cast<size_t>(k)] = position_in(f.M, k, k);
    f.g_nonzeros = G.nonZeros();
  };
  auto factor = [&](const Sparse& M) {
    if (!factor_->analysed) {
      use_smallest_factor_ordering(llt.cholmod());
      llt.analyzePattern(M);
      factor_->analysed = true;
    }
    llt.factorize(M);
    if (llt.info() != Eigen::Success)
      throw std::runtime_error("ZFM volume correction: CHOLMOD could not factor G D^-1 G^T");
    factor_->factored = true;
  };
  // M is needed as a matrix only to be factored; conjugate gradients apply it as
  // G (D^-1 (G^T p)) + lambda p, two products with G, so M is assembled only when it is
  // factored afresh (assembling it every iteration took 25 ms of 65 at 201^2).
  Sparse& G = factor_->G;
  Eigen::VectorXd d_inv;
  auto assemble = [&]() -> const Sparse& {
    Sparse& M = factor_->M;
    if (factor_->g_nonzeros != G.nonZeros()) plan_product(G);
    std::fill(M.valuePtr(), M.valuePtr() + M.nonZeros(), 0.0);
    const double* g = G.valuePtr();
    const int* landing = factor_->landing.data();
    for (int c = 0; c < G.outerSize(); ++c) {
      const Eigen::Index begin = G.outerIndexPtr()[c], end = G.outerIndexPtr()[c + 1];
      for (Eigen::Index a = begin; a < end; ++a)
        for (Eigen::Index b = begin; b < end; ++b) M.valuePtr()[*landing++] += g[a] * g[b] * d_inv(c);
    }
    for (int k : factor_->diagonal) M.valuePtr()[k] += lambda;
    return M;
  };
  auto apply = [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
    Eigen::VectorXd q = d_inv.cwiseProduct(G.transpose() * p);
    return G * q + lambda * p;
  };
  // M y = r to an absolute residual `target`.
  auto solve = [&](const Eigen::VectorXd& r, double target, const Eigen::VectorXd& guess) -> Eigen::VectorXd {
    if (factor_->factored) {
      Eigen::VectorXd y = Eigen::VectorXd::Zero(r.size()), res = r;
      if (guess.size() == r.size()) {
        Eigen::VectorXd res_guess = r - apply(guess);
        if (res_guess.squaredNorm() < r.squaredNorm()) {
          y = guess;
          res = std::move(res_guess);
          if (res.norm() <= target) return y;
        }
      }
      Eigen::VectorXd z = llt.solve(res), p = z;
      double rz = res.dot(z);
      for (int k = 0; k < max_cg_iterations && std::isfinite(rz); ++k) {
        const Eigen::VectorXd Mp = apply(p);
        const double alpha = rz / p.dot(Mp);
        y += alpha * p;
        res -= alpha * Mp;
        if (res.norm() <= target) return y;
        z = llt.solve(res);
        const double rz_next = res.dot(z);
        p = z + (rz_next / rz) * p;
        rz = rz_next;
      }
    }
    factor(assemble());
    return llt.solve(r);
  };
  // The first iteration linearizes at the start; the later ones keep its G (a chord
  // iteration: the nodes have moved by about 1e-3 of a spacing, so each later iteration
  // gains about three digits) and solve to the same absolute residual. G's refill took
  // 16 ms of an iteration at 201^2. The first solve starts from the last step's solution.
  double target = 0;
  bool linearized = false;
  while (rep.final_error > tolerance && rep.iterations < max_iterations) {
    if (!linearized) {
      rows.evaluate(m, r, true);
      if (factor_->g_dof != dof || G.rows() != r.size()) {
        std::vector<Eigen::Triplet<double, int>> entries;
        rows.for_each_gradient_entry(m, dof, [&](int row, int col, double v) { entries.emplace_back(row, col, v); });
        plan_gradient(entries, r.size());
        factor_->g_dof = dof;
      }
      std::fill(G.valuePtr(), G.valuePtr() + G.nonZeros(), 0.0);
      double* g = G.valuePtr();
      const int* landing = factor_->g_landing.data();
      rows.for_each_gradient_entry(m, dof, [&](int, int, double v) { g[*landing++] += v; });
      Eigen::VectorXd diag = Eigen::VectorXd::Zero(ndof);
      for (int c = 0; c < G.outerSize(); ++c)
        for (Sparse::InnerIterator it(G, c); it; ++it) diag(c) += it.value() * it.value();
      d_inv = diag.unaryExpr([](double v) { return v > 0 ? 1.0 / v : 0.0; });
      // An inexact Newton step (Eisenstat & Walker 1996): the linear residual need not
      // fall below a tenth of the tolerance, the nonlinear remainder is larger.
      target = std::max(1e-12 * r.norm(), 0.1 * tolerance * std::sqrt(rows.total));
      linearized = true;
    }
    const std::vector<Point2> before = m.x;
    Eigen::VectorXd y = solve(r, target, rep.iterations == 0 ? factor_->last_y : Eigen::VectorXd());
    if (rep.iterations == 0) factor_->last_y = y;
    Eigen::VectorXd dx = -(d_inv.asDiagonal() * (G.transpose() * y));
    // Trust region: no node moves more than max_step in one iteration. Directions that
    // G barely sees (where it is close to rank deficient) would otherwise take large
    // moves for a tiny gain, and the grid's velocity never brings such element-scale
    // distortions back.
    double largest = 0;
    for (size_t n = 0; n < m.nodes(); ++n) {
      double d2 = 0;
      for (int c = 0; c < 2; ++c)
        if (int d = dof[2 * n + c]; d >= 0) d2 += dx(d) * dx(d);
      largest = std::max(largest, std::sqrt(d2));
    }
    if (largest > max_step_) dx *= max_step_ / largest;
    for (size_t n = 0; n < m.nodes(); ++n)
      for (int c = 0; c < 2; ++c)
        if (int d = dof[2 * n + c]; d >= 0) m.x[n][c] += dx(d);
    Eigen::VectorXd r_after;
    rows.evaluate(m, r_after, false);
    const double err = rows.error(r_after);
    ++rep.iterations;
    if (!(err < rep.final_error)) {  // no progress (at the least-squares minimum): undo
      m.x = before;
      break;
    }
    bool stalled = err > 0.9 * rep.final_error;  // at the least-squares floor
    rep.final_error = err;
    r = std::move(r_after);
    if (stalled) break;
  }
  for (size_t n = 0; n < m.nodes(); ++n) rep.max_displacement = std::max(rep.max_displacement, (m.x[n] - start[n]).norm());
  return rep;
}

}  // namespace fsiv
