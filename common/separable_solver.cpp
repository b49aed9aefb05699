#include "separable_solver.hpp"

#include <fftw3.h>

#include <cmath>
#include <mutex>
#include <optional>
#include <random>

#include "parallel.hpp"

namespace fsiv {

namespace {

/// FFTW's planner is not thread-safe; its plans' execution on other arrays is.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

/// The diagonal's change at an end, in units of the off-diagonal coefficient.
double end_shift(SeparableSolver::End e) {
  using End = SeparableSolver::End;
  return e == End::half_value ? 1.0 : e == End::half_flux ? -1.0 : 0.0;
}

/// One direction's transform pair and the eigenvalues of its unit stencil.
struct Direction {
  fftw_r2r_kind forward, backward;
  double norm;  ///< backward(forward(x)) = norm x
  std::vector<double> eigenvalues;
};

std::optional<Direction> direction(SeparableSolver::End e0, SeparableSolver::End e1, int n) {
  using End = SeparableSolver::End;
  const double pi = std::acos(-1.0);
  Direction d{};
  d.eigenvalues.resize(static_cast<size_t>(n));
  auto set = [&](fftw_r2r_kind forward, fftw_r2r_kind backward, double norm) {
    d.forward = forward;
    d.backward = backward;
    d.norm = norm;
  };
  auto fill = [&](auto theta) {
    for (int k = 0; k < n; ++k) d.eigenvalues[static_cast<size_t>(k)] = 2.0 - 2.0 * std::cos(theta(k));
  };
  if (e0 == End::periodic && e1 == End::periodic) {  // half-complex: index m holds frequency min(m, n - m)
    set(FFTW_R2HC, FFTW_HC2R, static_cast<double>(n));
    fill([&](int m) { return 2.0 * pi * (m <= n / 2 ? m : n - m) / n; });
  } else if (e0 == End::node_value && e1 == End::node_value) {
    set(FFTW_RODFT00, FFTW_RODFT00, 2.0 * (n + 1));
    fill([&](int k) { return pi * (k + 1) / (n + 1); });
  } else if (e0 == End::half_value && e1 == End::half_value) {
    set(FFTW_RODFT10, FFTW_RODFT01, 2.0 * n);
    fill([&](int k) { return pi * (k + 1) / n; });
  } else if (e0 == End::half_flux && e1 == End::half_flux) {
    set(FFTW_REDFT10, FFTW_REDFT01, 2.0 * n);
    fill([&](int k) { return pi * k / n; });
  } else if (e0 == End::half_value && e1 == End::half_flux) {
    set(FFTW_RODFT11, FFTW_RODFT11, 2.0 * n);
    fill([&](int k) { return pi * (k + 0.5) / n; });
  } else if (e0 == End::half_flux && e1 == End::half_value) {
    set(FFTW_REDFT11, FFTW_REDFT11, 2.0 * n);
    fill([&](int k) { return pi * (k + 0.5) / n; });
  } else {
    return std::nullopt;  // a node value beside a half-spacing end: no real transform diagonalizes it
  }
  return d;
}

/// The form's diagonal entry at (i, j), the pin included.
double diagonal_of(const SeparableSolver::Form& f, int i, int j) {
  const int mx = f.shape.mx, my = f.shape.my;
  const double ex = i == 0 ? end_shift(f.x0) : i == mx - 1 ? end_shift(f.x1) : 0.0;
  const double ey = j == 0 ? end_shift(f.y0) : j == my - 1 ? end_shift(f.y1) : 0.0;
  return f.c + f.ax * (2.0 + ex) + f.by * (2.0 + ey) + (i == 0 && j == 0 ? f.pin : 0.0);
}

/// The form's product with v, as the matrix would give it.
Vector apply(const SeparableSolver::Form& f, const Vector& v) {
  using End = SeparableSolver::End;
  const int mx = f.shape.mx, my = f.shape.my;
  const bool px = f.x0 == End::periodic, py = f.y0 == End::periodic;
  Vector y(v.size());
  for (int j = 0; j < my; ++j)
    for (int i = 0; i < mx; ++i) {
      const int k = j * mx + i;
      double s = diagonal_of(f, i, j) * v[k];
      if (i > 0 || px) s -= f.ax * v[i > 0 ? k - 1 : k + mx - 1];
      if (i < mx - 1 || px) s -= f.ax * v[i < mx - 1 ? k + 1 : k - mx + 1];
      if (j > 0 || py) s -= f.by * v[j > 0 ? k - mx : k + (my - 1) * mx];
      if (j < my - 1 || py) s -= f.by * v[j < my - 1 ? k + mx : k - (my - 1) * mx];
      y[k] = s;
    }
  return y;
}

int largest_prime_factor(int n) {
  int largest = 1;
  for (int p = 2; p * p <= n; ++p)
    while (n % p == 0) {
      largest = p;
      n /= p;
    }
  return n > 1 ? n : largest;
}

bool has_null_mode(SeparableSolver::End e0, SeparableSolver::End e1) {
  using End = SeparableSolver::End;
  return (e0 == End::half_flux && e1 == End::half_flux) || (e0 == End::periodic && e1 == End::periodic);
}

/// Which direction is transformed: both when both are periodic; else the periodic one, or
/// of those a transform fits, the one whose transform length has the smaller largest prime
/// factor (FFTW's cost per point grows with it: at 201^2 a length of 2 x 3 x 67); the other
/// is solved line by line. Null if no direction fits.
struct Plan {
  bool both = false, along_x = true;
};
std::optional<Plan> plan_for(const SeparableSolver::Form& f) {
  using End = SeparableSolver::End;
  const bool px = f.x0 == End::periodic, py = f.y0 == End::periodic;
  if (px && py) return Plan{true, true};
  if (px || py) return Plan{false, px};
  const auto dx = direction(f.x0, f.x1, f.shape.mx), dy = direction(f.y0, f.y1, f.shape.my);
  if (!dx && !dy) return std::nullopt;
  if (!dx || !dy) return Plan{false, static_cast<bool>(dx)};
  return Plan{false, largest_prime_factor(static_cast<int>(dx->norm)) <= largest_prime_factor(static_cast<int>(dy->norm))};
}

}  // namespace

std::unique_ptr<SeparableSolver> SeparableSolver::recognize(const SparseMatrix& a, BlockShape shape) {
  const int mx = shape.mx, my = shape.my;
  if (mx < 3 || my < 3 || a.rows() != static_cast<long>(mx) * my || a.cols() != a.rows()) return nullptr;
  auto k = [&](int i, int j) { return j * mx + i; };
  const int im = mx / 2, jm = my / 2;
  Form f;
  f.shape = shape;
  const double d = a.coeff(k(im, jm), k(im, jm));
  f.ax = -a.coeff(k(im, jm), k(im + 1, jm));
  f.by = -a.coeff(k(im, jm), k(im, jm + 1));
  if (!(f.ax > 0 && f.by > 0 && d > 0)) return nullptr;
  const double tol = 1e-12 * d;
  f.c = d - 2.0 * f.ax - 2.0 * f.by;
  if (std::abs(f.c) <= tol) f.c = 0.0;  // a round-off remainder, not a mass term
  if (f.c < 0) return nullptr;
  // Each end from its row in the middle of the other direction.
  auto end_at = [&](int row, int wrap_partner, double step) -> std::optional<End> {
    if (a.coeff(row, wrap_partner) != 0.0) return End::periodic;
    const double e = (a.coeff(row, row) - d) / step;
    if (std::abs(e) < 1e-9) return End::node_value;
    if (std::abs(e - 1.0) < 1e-9) return End::half_value;
    if (std::abs(e + 1.0) < 1e-9) return End::half_flux;
    return std::nullopt;
  };
  const auto x0 = end_at(k(0, jm), k(mx - 1, jm), f.ax), x1 = end_at(k(mx - 1, jm), k(0, jm), f.ax);
  const auto y0 = end_at(k(im, 0), k(im, my - 1), f.by), y1 = end_at(k(im, my - 1), k(im, 0), f.by);
  if (!x0 || !x1 || !y0 || !y1) return nullptr;
  f.x0 = *x0, f.x1 = *x1, f.y0 = *y0, f.y1 = *y1;
  if (!plan_for(f)) return nullptr;
  const bool singular = f.c == 0.0 && has_null_mode(f.x0, f.x1) && has_null_mode(f.y0, f.y1);
  f.pin = a.coeff(0, 0) - (d + end_shift(f.x0) * f.ax + end_shift(f.y0) * f.by);
  if (std::abs(f.pin) <= tol) f.pin = 0.0;
  if (singular != (f.pin > 0)) return nullptr;  // a singular matrix, or a first entry out of form
  // The matrix must be this form: the same entry count, the same products.
  const bool px = f.x0 == End::periodic, py = f.y0 == End::periodic;
  const long links = 2L * ((mx - (px ? 0 : 1)) * static_cast<long>(my) + (my - (py ? 0 : 1)) * static_cast<long>(mx));
  if (a.nonZeros() != static_cast<long>(mx) * my + links) return nullptr;
  // The diagonal first: a cheap refusal of the variable coefficients of a two-fluid
  // step, whose matrix changes every step.
  for (int j = 0; j < my; ++j)
    for (int i = 0; i < mx; ++i)
      if (std::abs(a.coeff(k(i, j), k(i, j)) - diagonal_of(f, i, j)) > 1e-11 * d) return nullptr;
  std::mt19937 random(20261221);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 2; ++trial) {
    Vector v(a.rows());
    for (auto& e : v) e = uniform(random);
    const Vector y = a * v;
    if ((y - apply(f, v)).lpNorm<Eigen::Infinity>() > 1e-11 * d) return nullptr;
  }
  return std::unique_ptr<SeparableSolver>(new SeparableSolver(f));
}

std::vector<void*> SeparableSolver::plan_halves(bool along_x, int kind_code) {
  // The lines' transforms in two halves, each its own plan: the halves run on two
  // threads, and one thread runs the same plans, so the bits do not depend on the count.
  const int mx = form_.shape.mx, my = form_.shape.my;
  int n[1] = {along_x ? mx : my};
  fftw_r2r_kind kind = static_cast<fftw_r2r_kind>(kind_code);
  const int lines = along_x ? my : mx, stride = along_x ? 1 : mx, dist = along_x ? mx : 1;
  std::vector<void*> plans;
  for (const auto& [first, count] : {std::pair{0, lines / 2}, std::pair{lines / 2, lines - lines / 2}}) {
    double* part = work_.data() + static_cast<std::ptrdiff_t>(first) * dist;
    plans.push_back(fftw_plan_many_r2r(1, n, count, part, nullptr, stride, dist, part, nullptr, stride, dist, &kind, FFTW_ESTIMATE));
    if (!plans.back()) throw std::runtime_error("SeparableSolver: FFTW could not plan the transforms");
  }
  return plans;
}

SeparableSolver::SeparableSolver(const Form& f) : form_(f) {
  const int mx = f.shape.mx, my = f.shape.my;
  const Plan plan = *plan_for(f);
  both_ = plan.both;
  along_x_ = plan.along_x;
  work_.assign(static_cast<size_t>(mx) * my, 0.0);
  std::lock_guard<std::mutex> lock(planner_mutex());
  if (both_) {
    const Direction dx = *direction(f.x0, f.x1, mx), dy = *direction(f.y0, f.y1, my);
    inverse_eigenvalues_.resize(static_cast<long>(mx) * my);
    const double norm = dx.norm * dy.norm;
    for (int j = 0; j < my; ++j)
      for (int i = 0; i < mx; ++i) {
        const double lambda = f.c + f.ax * dx.eigenvalues[static_cast<size_t>(i)] + f.by * dy.eigenvalues[static_cast<size_t>(j)];
        inverse_eigenvalues_[j * mx + i] = lambda > 0.0 ? 1.0 / (lambda * norm) : 0.0;  // the null mode of a pinned problem
      }
    forward_ = {plan_halves(true, dx.forward), plan_halves(false, dy.forward)};
    backward_ = {plan_halves(false, dy.backward), plan_halves(true, dx.backward)};
  } else {
    // Transformed along one direction (t), each mode k is a tridiagonal system along the
    // other (l): (c + a_t lambda_k + a_l (2 + end shifts)) on the diagonal, -a_l beside it,
    // factored once (Thomas). A null mode (k = 0 of a pinned problem) is solved with its
    // first value held at 0: any solution serves, the pin's shift follows in solve().
    const int nt = along_x_ ? mx : my, nl = along_x_ ? my : mx;
    const Direction dt = along_x_ ? *direction(f.x0, f.x1, mx) : *direction(f.y0, f.y1, my);
    const End l0 = along_x_ ? f.y0 : f.x0, l1 = along_x_ ? f.y1 : f.x1;
    const double at = along_x_ ? f.ax : f.by, al = along_x_ ? f.by : f.ax;
    line_off_ = -al;
    inverse_norm_ = 1.0 / dt.norm;
    line_factor_.resize(static_cast<size_t>(nt) * nl);
    line_inverse_pivot_.resize(static_cast<size_t>(nt) * nl);
    for (int k = 0; k < nt; ++k) {
      const double base = f.c + at * dt.eigenvalues[static_cast<size_t>(k)];
      const bool null_mode = f.pin > 0 && k == 0;
      double pivot = 0.0;
      for (int p = 0; p < nl; ++p) {
        const double shift = p == 0 ? end_shift(l0) : p == nl - 1 ? end_shift(l1) : 0.0;
        const double diagonal = base + al * (2.0 + shift);
        const size_t m = static_cast<size_t>(k) * nl + p;
        const bool held = null_mode && p == 0;
        const double l = p == 0 || (null_mode && p == 1) ? 0.0 : line_off_ / pivot;
        pivot = held ? 1.0 : diagonal - l * line_off_;
        line_factor_[m] = l;
        line_inverse_pivot_[m] = held ? 0.0 : 1.0 / pivot;
      }
    }
    forward_ = {plan_halves(along_x_, dt.forward)};
    backward_ = {plan_halves(along_x_, dt.backward)};
  }
}

SeparableSolver::~SeparableSolver() {
  std::lock_guard<std::mutex> lock(planner_mutex());
  for (const auto* stages : {&forward_, &backward_})
    for (const auto& stage : *stages)
      for (void* plan : stage) fftw_destroy_plan(static_cast<fftw_plan>(plan));
}

void SeparableSolver::solve_lines() const {
  const int mx = form_.shape.mx, my = form_.shape.my;
  const int nt = along_x_ ? mx : my, nl = along_x_ ? my : mx;
  const long mode_step = along_x_ ? 1 : mx, line_step = along_x_ ? mx : 1;
  parallel_for(nt, static_cast<std::ptrdiff_t>(nt) * nl, [&](std::ptrdiff_t k) {
    double* w = work_.data() + k * mode_step;
    const double* l = line_factor_.data() + static_cast<size_t>(k) * nl;
    const double* inverse_pivot = line_inverse_pivot_.data() + static_cast<size_t>(k) * nl;
    w[0] *= inverse_norm_;
    for (int p = 1; p < nl; ++p) w[p * line_step] = inverse_norm_ * w[p * line_step] - l[p] * w[(p - 1) * line_step];
    w[(nl - 1) * line_step] *= inverse_pivot[nl - 1];
    for (int p = nl - 2; p >= 0; --p)
      w[p * line_step] = (w[p * line_step] - line_off_ * w[(p + 1) * line_step]) * inverse_pivot[p];
  });
}

void SeparableSolver::solve(const Vector& b, Vector& x) const {
  const long n = static_cast<long>(work_.size());
  if (b.size() != n) throw std::logic_error("SeparableSolver::solve: right-hand side of the wrong size");
  std::copy(b.data(), b.data() + n, work_.begin());
  // Pinned: solve the consistent Neumann problem with b's sum taken off cell 0 (y), then
  // add the constant that makes the pinned row hold: x_0 = sum(b) / delta.
  const double sum = form_.pin > 0 ? b.sum() : 0.0;
  work_[0] -= sum;
  auto execute = [&](const std::vector<std::vector<void*>>& stages) {
    for (const auto& plans : stages)
      parallel_for(static_cast<std::ptrdiff_t>(plans.size()), n,
                   [&](std::ptrdiff_t k) { fftw_execute(static_cast<fftw_plan>(plans[static_cast<size_t>(k)])); });
  };
  execute(forward_);
  if (both_) {
    for (long m = 0; m < n; ++m) work_[static_cast<size_t>(m)] *= inverse_eigenvalues_[m];
  } else {
    solve_lines();
  }
  execute(backward_);
  x.resize(n);
  std::copy(work_.begin(), work_.end(), x.data());
  if (form_.pin > 0) x.array() += sum / form_.pin - x[0];
}

}  // namespace fsiv
