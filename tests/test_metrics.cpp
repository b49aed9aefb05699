// compare/metrics: interface distance, difference norms, observed orders, Richardson;
// the shipped gate files.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "catch.hpp"
#include "gate_file.hpp"
#include "metrics.hpp"

using namespace fsiv;

namespace {

Polyline circle(double r, int n, double cx = 0.5, double cy = 0.5) {
  Polyline l;
  for (int k = 0; k < n; ++k) {
    l.x.push_back(cx + r * std::cos(2 * M_PI * k / n));
    l.y.push_back(cy + r * std::sin(2 * M_PI * k / n));
  }
  l.closed = true;
  return l;
}

}  // namespace

TEST_CASE("Interface distance: circles r and r + d give d, and a contour against itself gives 0", "[metrics]") {
  const double r = 0.3, d = 0.02;
  InterfaceDistance id = interface_distance({circle(r, 400)}, {circle(r + d, 500)}, 1e-3);
  CHECK(id.hausdorff == Approx(d).epsilon(0.01));
  CHECK(id.mean == Approx(d).epsilon(0.01));
  InterfaceDistance self = interface_distance({circle(r, 300)}, {circle(r, 300)}, 1e-3);
  CHECK(self.hausdorff < 1e-12);
  CHECK(self.mean < 1e-12);
  // Open contours: two parallel segments 0.1 apart, one longer by 0.05 at one end.
  Polyline a{{0.0, 1.0}, {0.0, 0.0}, false}, b{{0.0, 1.05}, {0.1, 0.1}, false};
  InterfaceDistance open = interface_distance({a}, {b}, 1e-3);
  CHECK(open.hausdorff == Approx(std::hypot(0.05, 0.1)).epsilon(1e-6));
  CHECK(open.mean > 0.1);
  CHECK(open.mean < 0.1 + 0.01);
  CHECK_THROWS_AS(interface_distance({}, {b}, 1e-3), std::invalid_argument);
}

TEST_CASE("Difference norms are weighted and skip zero weights", "[metrics]") {
  Norms n = difference_norms({1, 2, 3, 10}, {1, 1, 1, 0}, {0.5, 0.5, 0.5, 0.0});
  CHECK(n.l1 == Approx(1.5));
  CHECK(n.l2 == Approx(std::sqrt(2.5)));
  CHECK(n.linf == Approx(2.0));
  // A field holding NaN reads NaN in every norm, wherever the NaN lies (L-inf read 0).
  const double nan = std::nan("");
  for (const std::vector<double>& a : {std::vector<double>{nan, 1, 1}, std::vector<double>{1, 1, nan}}) {
    Norms m = difference_norms(a, {0, 0, 0}, {1, 1, 1});
    CHECK(std::isnan(m.l1));
    CHECK(std::isnan(m.l2));
    CHECK(std::isnan(m.linf));
  }
}

TEST_CASE("Orders: e = C h^p returns p, and Richardson recovers a known sequence's order", "[metrics]") {
  std::vector<double> h{0.1, 0.05, 0.025, 0.0125}, e;
  for (double x : h) e.push_back(3.7 * std::pow(x, 1.63));
  OrderTable t = observed_orders(h, e);
  CHECK(t.least_squares == Approx(1.63).margin(1e-6));
  for (double p : t.pairwise) CHECK(p == Approx(1.63).margin(1e-6));
  // f(h) = 2 + 0.4 h^1.5 + 0.1 h^3: the leading order shows through from fine grids.
  auto f = [](double x) { return 2.0 + 0.4 * std::pow(x, 1.5) + 0.1 * std::pow(x, 3); };
  Richardson rich = richardson(f(0.02), f(0.01), f(0.005), 2.0);
  CHECK(rich.order == Approx(1.5).margin(0.01));
  CHECK(rich.extrapolated == Approx(2.0).margin(1e-5));
  CHECK_THROWS_AS(richardson(1.0, 1.0, 1.0, 2.0), std::invalid_argument);
  CHECK_THROWS_AS(observed_orders({0.1}, {0.2}), std::invalid_argument);
}

TEST_CASE("The shipped gate files parse, with their scenes found from the gate file's folder", "[metrics]") {
  for (const char* name : {"ci", "paper", "paper_51", "stability", "verification"}) {
    std::vector<Gate> gates = read_gate_file(std::string(FSIV_SOURCE_DIR) + "/data/gates/" + name + ".toml");
    CHECK(gates.size() >= 6);
    for (const Gate& g : gates) CHECK(std::filesystem::exists(g.scene));
  }
}

TEST_CASE("Gate bounds: a bound without its measured value, or ten times looser, is reported unless it says why",
          "[metrics]") {
  Gate g;
  g.metric = "max_volume_change";
  g.max = 1e-3;
  CHECK(bound_problems(g).size() == 1);  // no measured value
  g.measured = 2.5e-14;
  REQUIRE(bound_problems(g).size() == 1);
  CHECK(bound_problems(g)[0].find("times its measured") != std::string::npos);
  g.max = 2e-13;
  CHECK(bound_problems(g).empty());
  g.measured = 3e-13;  // the measured value no longer holds its own bound
  CHECK(bound_problems(g).size() == 1);
  g.max = 1e-11;
  g.why = "round-off";
  CHECK(bound_problems(g).empty());
  Gate order;
  order.metric = "order";
  order.measured = 2.145;
  order.min = 0.1;
  CHECK(bound_problems(order).size() == 1);  // a min far below what is measured
  order.min = 1.8;
  order.max = 2.4;
  CHECK(bound_problems(order).empty());
  Gate count;
  count.metric = "remeshes";
  count.measured = 0;
  count.min = 0;
  CHECK(bound_problems(count).size() == 1);  // min = 0 of a count cannot fail
  Gate done;
  done.metric = "completed";
  done.min = 1;
  CHECK(bound_problems(done).empty());  // pass/fail metrics are exact
  for (const Gate& c : read_gate_file(std::string(FSIV_SOURCE_DIR) + "/data/gates/ci.toml")) {
    INFO(c.name);
    CHECK(bound_problems(c).empty());
  }
}
