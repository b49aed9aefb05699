#include "discretization_error.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace fsiv {

namespace {

const double nan = std::numeric_limits<double>::quiet_NaN();

/// Celik's fixed-point iteration for p given |e32/e21|, the ratios and s.
double solve_order(double r21, double r32, double ratio, double s, int& iterations) {
  const double log_ratio = std::log(ratio);
  double p = std::fabs(log_ratio) / std::log(r21);
  iterations = 0;
  if (std::fabs(r21 - r32) < 1e-14 * r21) return p;
  for (iterations = 1; iterations <= 200; ++iterations) {
    const double num = std::pow(r21, p) - s, den = std::pow(r32, p) - s;
    if (num <= 0 || den <= 0) return nan;  // no q(p) for this p: no order
    const double next = std::fabs(log_ratio + std::log(num / den)) / std::log(r21);
    if (std::fabs(next - p) <= 1e-12 * std::max(1.0, p)) return next;
    p = next;
  }
  return p;
}

void check_spacings_decrease(const std::vector<double>& h) {
  for (size_t k = 0; k < h.size(); ++k) {
    if (!(h[k] > 0) || !std::isfinite(h[k])) throw std::invalid_argument("ladder spacings must be positive and finite");
    if (k > 0 && !(h[k] < h[k - 1]))
      throw std::invalid_argument("ladder spacings must decrease from the coarsest level to the finest");
  }
}

/// f = f0 + a h^p for a fixed p, by weighted linear least squares; the fit's residual
/// sum of squares (weighted) in `rss`.
PowerFit linear_fit(const std::vector<double>& h, const std::vector<double>& f, const std::vector<double>& w,
                    const std::string& form, double p, double& rss) {
  const int n = static_cast<int>(h.size());
  const int cols = form == "h+h2" ? 3 : 2;
  Eigen::MatrixXd A(n, cols);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double sw = std::sqrt(w[static_cast<size_t>(i)]);
    A(i, 0) = sw;
    A(i, 1) = sw * (form == "h+h2" ? h[static_cast<size_t>(i)] : std::pow(h[static_cast<size_t>(i)], p));
    if (cols == 3) A(i, 2) = sw * h[static_cast<size_t>(i)] * h[static_cast<size_t>(i)];
    b(i) = sw * f[static_cast<size_t>(i)];
  }
  Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  rss = (A * c - b).squaredNorm();
  PowerFit fit;
  fit.form = form;
  fit.f0 = c(0);
  fit.a = c(1);
  fit.p = form == "h+h2" ? 1.0 : p;
  if (cols == 3) fit.a2 = c(2);
  return fit;
}

/// Standard deviation of a fit with `params` parameters: sqrt(n sum w r^2 / (n - params))
/// with weights summing to one (unweighted: w = 1/n, so sqrt(sum r^2 / (n - params))).
double fit_sigma(double rss_normalized_weights, int n, int params) {
  return std::sqrt(n * rss_normalized_weights / std::max(1, n - params));
}

/// The free-order fit: the linear fit's residual minimized over p (a scan, then golden
/// section around the best point of the scan).
PowerFit free_order_fit(const std::vector<double>& h, const std::vector<double>& f, const std::vector<double>& w) {
  auto rss_at = [&](double p) {
    double r = 0;
    linear_fit(h, f, w, "p", p, r);
    return r;
  };
  const double lo = 0.05, hi = 10.0;
  const int scan = 200;
  double best_p = lo, best = rss_at(lo);
  for (int k = 1; k <= scan; ++k) {
    const double p = lo + (hi - lo) * k / scan;
    const double r = rss_at(p);
    if (r < best) best = r, best_p = p;
  }
  double a = std::max(lo, best_p - (hi - lo) / scan), b = std::min(hi, best_p + (hi - lo) / scan);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a), fc = rss_at(c), fd = rss_at(d);
  for (int it = 0; it < 100 && b - a > 1e-10; ++it) {
    if (fc < fd) b = d, d = c, fd = fc, c = b - g * (b - a), fc = rss_at(c);
    else a = c, c = d, fc = fd, d = a + g * (b - a), fd = rss_at(d);
  }
  double rss = 0;
  PowerFit fit = linear_fit(h, f, w, "p", (a + b) / 2, rss);
  fit.sigma = fit_sigma(rss, static_cast<int>(h.size()), 3);
  return fit;
}

}  // namespace

const char* to_string(ConvergenceKind kind) {
  switch (kind) {
    case ConvergenceKind::monotone: return "monotone";
    case ConvergenceKind::oscillatory: return "oscillatory";
    case ConvergenceKind::divergent: return "divergent";
    case ConvergenceKind::stalled: return "stalled";
  }
  return "?";
}

bool ratio_too_small(double r) { return r < 1.3; }

double PowerFit::at(double h) const { return f0 + a * std::pow(h, p) + a2 * h * h; }

ThreeLevel three_level(double h1, double h2, double h3, double f1, double f2, double f3, const OrderRange& range) {
  if (!(h1 > 0 && h1 < h2 && h2 < h3)) throw std::invalid_argument("three levels need spacings h1 < h2 < h3");
  ThreeLevel t;
  const double r21 = h2 / h1, r32 = h3 / h2, e21 = f2 - f1, e32 = f3 - f2;
  if (e21 == 0 || e32 == 0) {
    t.kind = ConvergenceKind::stalled;
    t.order = nan;
    t.extrapolated = f1;
    t.band = 3 * std::fabs(e21);
    return t;
  }
  const double s = e32 / e21 > 0 ? 1.0 : -1.0;
  t.kind = s < 0 ? ConvergenceKind::oscillatory
                 : (std::fabs(e21) > std::fabs(e32) ? ConvergenceKind::divergent : ConvergenceKind::monotone);
  t.order = solve_order(r21, r32, std::fabs(e32 / e21), s, t.iterations);
  if (!std::isfinite(t.order) || t.order <= 0) {
    t.order = nan;
    t.extrapolated = f1;
    t.band = 3 * std::fabs(e21);
    return t;
  }
  const double rp21 = std::pow(r21, t.order), rp32 = std::pow(r32, t.order);
  t.extrapolated = (rp21 * f1 - f2) / (rp21 - 1);
  t.e_a = f1 != 0 ? std::fabs(e21 / f1) : nan;
  t.e_ext = t.extrapolated != 0 ? std::fabs((t.extrapolated - f1) / t.extrapolated) : nan;
  t.safety_factor = t.kind == ConvergenceKind::monotone && range.contains(t.order) ? 1.25 : 3.0;
  t.gci_fine = t.safety_factor * t.e_a / (rp21 - 1);
  t.gci_coarse = f2 != 0 ? t.safety_factor * std::fabs(e32 / f2) / (rp32 - 1) : nan;
  t.band = t.safety_factor * std::fabs(e21) / (rp21 - 1);
  return t;
}

LeastSquaresUncertainty eca_hoekstra(const std::vector<double>& h_in, const std::vector<double>& f_in,
                                     const OrderRange& range) {
  if (h_in.size() != f_in.size() || h_in.size() < 4)
    throw std::invalid_argument("the least-squares estimate needs four or more levels");
  std::vector<double> h = h_in, f = f_in;
  const size_t n = h.size();
  for (double x : h)
    if (!(x > 0) || !std::isfinite(x)) throw std::invalid_argument("ladder spacings must be positive and finite");
  const double h_min = *std::min_element(h.begin(), h.end());
  std::vector<double> unweighted(n, 1.0 / static_cast<double>(n)), weighted(n);
  double sum_inv = 0;
  for (double x : h) sum_inv += 1 / x;
  for (size_t i = 0; i < n; ++i) weighted[i] = (1 / h[i]) / sum_inv;
  LeastSquaresUncertainty u;
  PowerFit plain = free_order_fit(h, f, unweighted), heavy = free_order_fit(h, f, weighted);
  heavy.weighted = true;
  u.p_fit = heavy.sigma < plain.sigma ? heavy : plain;
  for (const char* form : {"h", "h2", "h+h2"}) {
    PowerFit best;
    for (int k = 0; k < 2; ++k) {
      double rss = 0;
      PowerFit fit = linear_fit(h, f, k ? weighted : unweighted, form, std::string(form) == "h2" ? 2.0 : 1.0, rss);
      fit.weighted = k == 1;
      fit.sigma = fit_sigma(rss, static_cast<int>(n), std::string(form) == "h+h2" ? 3 : 2);
      if (k == 0 || fit.sigma < best.sigma) best = fit;
    }
    u.fixed.push_back(best);
  }
  u.order = u.p_fit.p;
  const double fmax = *std::max_element(f.begin(), f.end()), fmin = *std::min_element(f.begin(), f.end());
  u.data_range = (fmax - fmin) / static_cast<double>(n - 1);
  auto eps_of = [&](const PowerFit& fit, double x) { return std::fabs(fit.at(x) - fit.f0); };
  if (u.order >= 0.5 && u.order < 2.0) {
    u.used = u.p_fit;
  } else if (u.order >= 2.0) {
    u.used = eps_of(u.p_fit, h_min) <= eps_of(u.fixed[1], h_min) ? u.p_fit : u.fixed[1];
  } else {
    u.used = *std::min_element(u.fixed.begin(), u.fixed.end(),
                               [](const PowerFit& a, const PowerFit& b) { return a.sigma < b.sigma; });
  }
  const double sigma = u.used.sigma;
  const bool good_data = sigma < u.data_range;
  u.safety_factor = range.contains(u.order) && good_data ? 1.25 : 3.0;
  for (size_t i = 0; i < n; ++i) {
    const double eps = eps_of(u.used, h[i]), resid = std::fabs(f[i] - u.used.at(h[i]));
    u.uncertainty.push_back(good_data ? u.safety_factor * eps + sigma + resid
                                      : 3 * (sigma / u.data_range) * (eps + sigma + resid));
  }
  return u;
}

namespace {

void fill_triplets(SequenceEstimate& s) {
  std::vector<double> finite;
  for (double p : s.triplet_orders)
    if (std::isfinite(p)) finite.push_back(p);
  s.order_spread = finite.size() > 1 ? *std::max_element(finite.begin(), finite.end()) -
                                           *std::min_element(finite.begin(), finite.end())
                                     : 0.0;
}

}  // namespace

SequenceEstimate estimate_sequence(const std::vector<double>& h, const std::vector<double>& f, const OrderRange& range,
                                   double floor) {
  if (h.size() != f.size() || h.size() < 3) throw std::invalid_argument("an estimate needs three or more levels");
  check_spacings_decrease(h);
  SequenceEstimate s;
  const size_t n = h.size();
  for (size_t k = 0; k + 1 < n; ++k) s.differences.push_back(f[k + 1] - f[k]);
  for (size_t k = 0; k + 2 < n; ++k) {
    ThreeLevel t = three_level(h[k + 2], h[k + 1], h[k], f[k + 2], f[k + 1], f[k], range);
    s.triplet_orders.push_back(t.order);
    s.triplet_kinds.push_back(t.kind);
    if (k + 3 == n) s.finest = t;
  }
  fill_triplets(s);
  s.kind = s.finest.kind;
  s.order = s.finest.order;
  s.reference = s.finest.extrapolated;
  s.band = s.finest.band;
  s.safety_factor = s.finest.safety_factor;
  if (n >= 4) {
    s.least_squares = eca_hoekstra(h, f, range);
    s.reference = s.least_squares->used.f0;
    s.band = s.least_squares->uncertainty.back();
    s.order = s.least_squares->order;
    s.safety_factor = s.least_squares->safety_factor;
  }
  s.at_floor = std::fabs(s.differences.back()) <= floor;
  return s;
}

SequenceEstimate estimate_from_differences(const std::vector<double>& h, const std::vector<double>& d,
                                           const OrderRange& range, double floor) {
  if (d.size() + 1 != h.size() || d.size() < 2)
    throw std::invalid_argument("an estimate from differences needs three or more levels");
  check_spacings_decrease(h);
  SequenceEstimate s;
  s.differences = d;
  for (size_t k = 0; k + 1 < d.size(); ++k) {
    const double r32 = h[k] / h[k + 1], r21 = h[k + 1] / h[k + 2];
    ConvergenceKind kind = ConvergenceKind::monotone;
    double p = nan;
    int iterations = 0;
    if (d[k] == 0 || d[k + 1] == 0) kind = ConvergenceKind::stalled;
    else if (d[k + 1] > d[k]) kind = ConvergenceKind::divergent;
    else p = solve_order(r21, r32, d[k] / d[k + 1], 1.0, iterations);
    s.triplet_orders.push_back(p);
    s.triplet_kinds.push_back(kind);
  }
  fill_triplets(s);
  const double r21 = h[h.size() - 2] / h.back();
  s.kind = s.triplet_kinds.back();
  s.order = s.triplet_orders.back();
  s.reference = nan;
  s.finest.kind = s.kind;
  s.finest.order = s.order;
  if (std::isfinite(s.order) && s.order > 0) {
    s.safety_factor = s.kind == ConvergenceKind::monotone && range.contains(s.order) ? 1.25 : 3.0;
    s.band = s.safety_factor * d.back() / (std::pow(r21, s.order) - 1);
  } else {
    s.safety_factor = 3;
    s.band = 3 * d.back();
  }
  s.finest.band = s.band;
  s.finest.safety_factor = s.safety_factor;
  s.at_floor = d.back() <= floor;
  return s;
}

}  // namespace fsiv
