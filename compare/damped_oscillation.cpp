#include "damped_oscillation.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace fsiv {

DampedFit fit_damped_cosine(const std::vector<double>& t, const std::vector<double>& a, double decay0) {
  using Vec5 = Eigen::Matrix<double, 5, 1>;
  double mean = 0;
  for (double v : a) mean += v / static_cast<double>(a.size());
  std::vector<double> crossings;
  for (size_t k = 1; k < a.size(); ++k)
    if ((a[k - 1] - mean) * (a[k] - mean) < 0)
      crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * (a[k - 1] - mean) / (a[k - 1] - a[k]));
  if (crossings.size() < 3) throw std::runtime_error("fewer than 3 zero crossings: no oscillation to fit");
  const double omega0 = M_PI * static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
  auto residual = [&](const Vec5& p, Eigen::Matrix<double, Eigen::Dynamic, 5>* jac) {
    Eigen::VectorXd r(static_cast<Eigen::Index>(t.size()));
    for (size_t k = 0; k < t.size(); ++k) {
      double e = std::exp(-p(3) * t[k]), c = std::cos(p(4) * t[k]), s = std::sin(p(4) * t[k]);
      double osc = e * (p(1) * c + p(2) * s);
      r(static_cast<Eigen::Index>(k)) = a[k] - p(0) - osc;
      if (jac) jac->row(static_cast<Eigen::Index>(k)) << 1.0, e * c, e * s, -t[k] * osc, t[k] * e * (-p(1) * s + p(2) * c);
    }
    return r;
  };
  Eigen::Matrix<double, Eigen::Dynamic, 5> jac(static_cast<Eigen::Index>(t.size()), 5);
  Vec5 p;
  p << 0.0, 0.0, 0.0, decay0, omega0;
  residual(p, &jac);
  Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
  p.head<3>() = jac.leftCols<3>().colPivHouseholderQr().solve(y);
  double norm = residual(p, &jac).squaredNorm();
  for (int it = 0; it < 100; ++it) {
    Eigen::VectorXd r = residual(p, &jac);
    Vec5 dp = jac.colPivHouseholderQr().solve(r);
    double step = 1.0;
    Vec5 q = p + dp;
    double next = residual(q, nullptr).squaredNorm();
    while (next > norm && step > 1e-6) {
      step *= 0.5;
      q = p + step * dp;
      next = residual(q, nullptr).squaredNorm();
    }
    if (next > norm) break;
    p = q;
    bool done = norm - next <= 1e-14 * norm;
    norm = next;
    if (done) break;
  }
  return {p(4), p(3), p(0)};
}

}  // namespace fsiv
