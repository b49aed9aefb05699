// compare/discretization_error: Celik's three-level order, extrapolation and GCI; Eca and
// Hoekstra's least-squares uncertainty; the diagnostics of a sequence. On synthetic
// sequences with known answers and on a published worked example.
#include <cmath>
#include <vector>

#include "catch.hpp"
#include "discretization_error.hpp"

using namespace fsiv;

namespace {

/// f = f0 + C h^p on spacings h (coarse to fine).
std::vector<double> power_sequence(const std::vector<double>& h, double f0, double C, double p) {
  std::vector<double> f;
  for (double x : h) f.push_back(f0 + C * std::pow(x, p));
  return f;
}

}  // namespace

TEST_CASE("Three levels: f0 + C h^p gives back p and f0 for p = 1, 1.5, 2, equal and unequal ratios", "[verification]") {
  for (double p : {1.0, 1.5, 2.0}) {
    for (const std::vector<double>& h : {std::vector<double>{0.4, 0.2, 0.1}, std::vector<double>{0.3, 0.2, 0.12}}) {
      const std::vector<double> f = power_sequence(h, 2.5, -0.7, p);
      ThreeLevel t = three_level(h[2], h[1], h[0], f[2], f[1], f[0]);
      INFO("p = " << p << ", ratios " << h[0] / h[1] << ", " << h[1] / h[2]);
      CHECK(t.kind == ConvergenceKind::monotone);
      CHECK(t.order == Approx(p).epsilon(1e-10));
      CHECK(t.extrapolated == Approx(2.5).epsilon(1e-12));
      // The band of the finest value covers its true error, with the factor 1.25.
      CHECK(t.safety_factor == 1.25);
      CHECK(t.band == Approx(1.25 * std::fabs(f[2] - 2.5)).epsilon(1e-9));
    }
  }
}

TEST_CASE("Three levels: the worked example of pyGCS (Celik et al. 2008's procedure)", "[verification]") {
  // phi = 6.063, 5.972, 5.863 on 18000, 8000, 4500 cells in 2D: h = (1/N)^(1/2).
  const double h1 = std::sqrt(1 / 18000.0), h2 = std::sqrt(1 / 8000.0), h3 = std::sqrt(1 / 4500.0);
  ThreeLevel t = three_level(h1, h2, h3, 6.063, 5.972, 5.863);
  CHECK(t.kind == ConvergenceKind::monotone);
  CHECK(t.iterations > 1);  // unequal ratios (1.5 and 1.33): the fixed point is iterated
  CHECK(t.order == Approx(1.53).margin(0.005));
  CHECK(t.extrapolated == Approx(6.1685).margin(5e-4));
  CHECK(100 * t.gci_fine == Approx(2.17).margin(0.005));
  CHECK(100 * t.gci_coarse == Approx(4.11).margin(0.005));
}

TEST_CASE("Three levels: oscillatory and divergent sequences are classified, with Fs = 3", "[verification]") {
  const std::vector<double> h{0.4, 0.2, 0.1};
  // Errors of alternating sign that shrink: oscillatory convergence.
  ThreeLevel osc = three_level(h[2], h[1], h[0], 1.0 + 0.01, 1.0 - 0.04, 1.0 + 0.16);
  CHECK(osc.kind == ConvergenceKind::oscillatory);
  CHECK(osc.safety_factor == 3.0);
  // Changes that grow on refinement: divergent.
  ThreeLevel div = three_level(h[2], h[1], h[0], 1.5, 1.2, 1.1);
  CHECK(div.kind == ConvergenceKind::divergent);
  CHECK(div.safety_factor == 3.0);
  // No change: stalled, no order.
  ThreeLevel stall = three_level(h[2], h[1], h[0], 1.0, 1.0, 1.1);
  CHECK(stall.kind == ConvergenceKind::stalled);
  CHECK(std::isnan(stall.order));
  // An order outside [0.5, 2.1): the factor of doubtful data.
  const std::vector<double> f = power_sequence(h, 1.0, 1.0, 3.0);
  ThreeLevel high = three_level(h[2], h[1], h[0], f[2], f[1], f[0]);
  CHECK(high.order == Approx(3.0).epsilon(1e-10));
  CHECK(high.safety_factor == 3.0);
  CHECK(three_level(h[2], h[1], h[0], f[2], f[1], f[0], OrderRange{0.5, 4.0}).safety_factor == 1.25);
  CHECK_THROWS_AS(three_level(0.1, 0.1, 0.2, 1, 2, 3), std::invalid_argument);
}

TEST_CASE("Four or more levels: Eca-Hoekstra gives back p and f0 exactly, and Fs = 3 for noisy data", "[verification]") {
  const std::vector<double> h{0.4, 0.28, 0.2, 0.14, 0.1};
  for (double p : {1.0, 1.5}) {
    const std::vector<double> f = power_sequence(h, 3.0, 0.4, p);
    LeastSquaresUncertainty u = eca_hoekstra(h, f);
    INFO("p = " << p);
    CHECK(u.order == Approx(p).epsilon(1e-6));
    CHECK(u.used.f0 == Approx(3.0).epsilon(1e-9));
    CHECK(u.used.sigma < 1e-9);
    CHECK(u.safety_factor == 1.25);
    // With an exact fit the uncertainty is Fs times the error estimate.
    CHECK(u.uncertainty.back() == Approx(1.25 * 0.4 * std::pow(0.1, p)).epsilon(1e-5));
  }
  // Second order: the p >= 2 branch takes the smaller of the p fit's and the h^2 fit's.
  LeastSquaresUncertainty two = eca_hoekstra(h, power_sequence(h, 3.0, 0.4, 2.0));
  CHECK(two.used.f0 == Approx(3.0).epsilon(1e-9));
  CHECK(two.safety_factor == 1.25);
  // Noise as large as the convergence: the standard deviation exceeds the data range's
  // share and the factor is 3.
  std::vector<double> noisy = power_sequence(h, 3.0, 0.02, 1.0);
  const double noise[] = {0.004, -0.006, 0.005, -0.004, 0.006};
  for (size_t k = 0; k < noisy.size(); ++k) noisy[k] += noise[k];
  LeastSquaresUncertainty n = eca_hoekstra(h, noisy);
  CHECK(n.safety_factor == 3.0);
  CHECK(n.uncertainty.back() > 3 * n.used.sigma);
  CHECK_THROWS_AS(eca_hoekstra({0.4, 0.2, 0.1}, {1, 2, 3}), std::invalid_argument);
}

TEST_CASE("A sequence: triplet orders, their spread, the floor, and differences of profiles", "[verification]") {
  const std::vector<double> h{0.8, 0.4, 0.2, 0.1};
  // First order with a second-order part: the triplet orders move towards 1.
  std::vector<double> f;
  for (double x : h) f.push_back(1.0 + 0.5 * x + 2.0 * x * x);
  SequenceEstimate s = estimate_sequence(h, f);
  REQUIRE(s.triplet_orders.size() == 2);
  CHECK(s.triplet_orders[0] > s.triplet_orders[1]);
  CHECK(s.triplet_orders[1] > 1.0);
  CHECK(s.order_spread == Approx(s.triplet_orders[0] - s.triplet_orders[1]));
  REQUIRE(s.least_squares);
  CHECK(std::fabs(s.reference - 1.0) < std::fabs(f.back() - 1.0));
  // Data of mixed order: the free fit's order between the two.
  CHECK(s.least_squares->p_fit.p > 1.0);
  CHECK(s.least_squares->p_fit.p < 2.0);
  CHECK_FALSE(s.at_floor);
  CHECK(estimate_sequence(h, f, {}, 1.0).at_floor);
  // Norms of successive differences of a first-order profile: d_k = C h_{k+1} (r - 1).
  std::vector<double> d{0.4 * 0.4, 0.4 * 0.2, 0.4 * 0.1};
  SequenceEstimate p = estimate_from_differences(h, d);
  CHECK(p.triplet_orders[0] == Approx(1.0).epsilon(1e-12));
  CHECK(p.order == Approx(1.0).epsilon(1e-12));
  CHECK(p.band == Approx(1.25 * 0.04).epsilon(1e-12));  // Fs d / (2 - 1), the error of the finest
  CHECK(estimate_from_differences(h, {0.1, 0.2, 0.05}).triplet_kinds[0] == ConvergenceKind::divergent);
  CHECK_THROWS_AS(estimate_sequence({0.1, 0.2, 0.4}, {1, 2, 3}), std::invalid_argument);
}
