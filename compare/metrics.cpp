#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace fsiv {
namespace {

struct Segment {
  double ax, ay, bx, by;
};

std::vector<Segment> segments(const std::vector<Polyline>& lines) {
  std::vector<Segment> s;
  for (const Polyline& l : lines) {
    size_t n = l.x.size();
    for (size_t k = 0; k + 1 < n; ++k) s.push_back({l.x[k], l.y[k], l.x[k + 1], l.y[k + 1]});
    if (l.closed && n > 2) s.push_back({l.x[n - 1], l.y[n - 1], l.x[0], l.y[0]});
  }
  return s;
}

/// Nearest distance from (x, y) to the segments, through a uniform bucket grid.
class SegmentIndex {
 public:
  SegmentIndex(std::vector<Segment> s, double cell) : seg_(std::move(s)), cell_(cell) {
    x0_ = y0_ = std::numeric_limits<double>::infinity();
    double x1 = -x0_, y1 = -y0_;
    for (const Segment& g : seg_) {
      x0_ = std::min({x0_, g.ax, g.bx});
      y0_ = std::min({y0_, g.ay, g.by});
      x1 = std::max({x1, g.ax, g.bx});
      y1 = std::max({y1, g.ay, g.by});
    }
    ni_ = std::max(1, static_cast<int>((x1 - x0_) / cell_) + 1);
    nj_ = std::max(1, static_cast<int>((y1 - y0_) / cell_) + 1);
    bucket_.resize(static_cast<size_t>(ni_) * nj_);
    for (size_t k = 0; k < seg_.size(); ++k) {
      const Segment& g = seg_[k];
      for (int j = index(std::min(g.ay, g.by), y0_, nj_); j <= index(std::max(g.ay, g.by), y0_, nj_); ++j)
        for (int i = index(std::min(g.ax, g.bx), x0_, ni_); i <= index(std::max(g.ax, g.bx), x0_, ni_); ++i)
          bucket_[static_cast<size_t>(j) * ni_ + i].push_back(static_cast<int>(k));
    }
  }
  double distance(double x, double y) const {
    // Search rings of buckets until the nearest hit is closer than the next ring.
    int ci = index(x, x0_, ni_), cj = index(y, y0_, nj_);
    double best = std::numeric_limits<double>::infinity();
    for (int ring = 0; ring <= std::max(ni_, nj_); ++ring) {
      for (int j = cj - ring; j <= cj + ring; ++j)
        for (int i = ci - ring; i <= ci + ring; ++i) {
          if (i < 0 || j < 0 || i >= ni_ || j >= nj_) continue;
          if (std::max(std::abs(i - ci), std::abs(j - cj)) != ring) continue;
          for (int k : bucket_[static_cast<size_t>(j) * ni_ + i]) best = std::min(best, to_segment(seg_[k], x, y));
        }
      // The nearest point is inside the searched square when best <= ring * cell plus
      // the distance from the point to its own bucket's edge (at least 0).
      if (best <= ring * cell_) break;
    }
    return best;
  }

 private:
  int index(double v, double v0, int n) const { return std::clamp(static_cast<int>((v - v0) / cell_), 0, n - 1); }
  static double to_segment(const Segment& g, double x, double y) {
    double dx = g.bx - g.ax, dy = g.by - g.ay, l2 = dx * dx + dy * dy;
    double s = l2 > 0 ? std::clamp(((x - g.ax) * dx + (y - g.ay) * dy) / l2, 0.0, 1.0) : 0.0;
    return std::hypot(x - g.ax - s * dx, y - g.ay - s * dy);
  }
  std::vector<Segment> seg_;
  double cell_, x0_, y0_;
  int ni_ = 1, nj_ = 1;
  std::vector<std::vector<int>> bucket_;
};

/// Max and integral of d(., other) over the segments of `from`, and their length.
void one_way(const std::vector<Segment>& from, const SegmentIndex& other, double resolution, double& max, double& integral,
             double& length) {
  for (const Segment& g : from) {
    double len = std::hypot(g.bx - g.ax, g.by - g.ay);
    int n = std::max(1, static_cast<int>(std::ceil(len / resolution)));
    for (int q = 0; q <= n; ++q) {
      double s = static_cast<double>(q) / n;
      max = std::max(max, other.distance(g.ax + s * (g.bx - g.ax), g.ay + s * (g.by - g.ay)));
    }
    for (int q = 0; q < n; ++q) {
      double s = (q + 0.5) / n;
      integral += other.distance(g.ax + s * (g.bx - g.ax), g.ay + s * (g.by - g.ay)) * len / n;
    }
    length += len;
  }
}

}  // namespace

InterfaceDistance interface_distance(const std::vector<Polyline>& a, const std::vector<Polyline>& b, double resolution) {
  std::vector<Segment> sa = segments(a), sb = segments(b);
  if (sa.empty() || sb.empty()) throw std::invalid_argument("interface distance: an interface has no segment");
  if (!(resolution > 0)) throw std::invalid_argument("interface distance: the resolution must be > 0");
  SegmentIndex ia(sa, 4 * resolution), ib(sb, 4 * resolution);
  double max_ab = 0, max_ba = 0, int_ab = 0, int_ba = 0, len_a = 0, len_b = 0;
  one_way(sa, ib, resolution, max_ab, int_ab, len_a);
  one_way(sb, ia, resolution, max_ba, int_ba, len_b);
  return {std::max(max_ab, max_ba), (int_ab + int_ba) / (len_a + len_b)};
}

Norms difference_norms(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& w) {
  if (a.size() != b.size() || a.size() != w.size()) throw std::invalid_argument("difference norms: sizes differ");
  Norms n;
  for (size_t k = 0; k < a.size(); ++k) {
    if (w[k] <= 0) continue;
    double d = std::fabs(a[k] - b[k]);
    n.l1 += w[k] * d;
    n.l2 += w[k] * d * d;
    if (std::isnan(d) || d > n.linf) n.linf = d;  // a NaN difference stays NaN (std::max would drop it)
  }
  n.l2 = std::sqrt(n.l2);
  return n;
}

OrderTable observed_orders(const std::vector<double>& h, const std::vector<double>& error) {
  if (h.size() != error.size() || h.size() < 2) throw std::invalid_argument("orders: need two or more (h, error) pairs");
  for (size_t k = 0; k < h.size(); ++k)
    if (!(h[k] > 0) || !(error[k] > 0)) throw std::invalid_argument("orders: spacings and errors must be > 0");
  OrderTable t{h, error, {}, 0.0};
  for (size_t k = 0; k + 1 < h.size(); ++k) t.pairwise.push_back(std::log(error[k] / error[k + 1]) / std::log(h[k] / h[k + 1]));
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = static_cast<double>(h.size());
  for (size_t k = 0; k < h.size(); ++k) {
    double x = std::log(h[k]), y = std::log(error[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  t.least_squares = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return t;
}

Richardson richardson(double f1, double f2, double f3, double r) {
  double d12 = f1 - f2, d23 = f2 - f3;
  if (d23 == 0 || d12 / d23 <= 1 || !(r > 1))
    throw std::invalid_argument("Richardson: the differences between grids do not shrink (not in the asymptotic range)");
  Richardson out;
  out.order = std::log(d12 / d23) / std::log(r);
  out.extrapolated = f3 + (f3 - f2) / (std::pow(r, out.order) - 1);
  return out;
}

std::string format_orders(const OrderTable& t, const std::string& label) {
  std::ostringstream out;
  out << fmt::format("{:<28} {:>12} {:>12} {:>8}\n", label, "h", "error", "order");
  for (size_t k = 0; k < t.h.size(); ++k)
    out << fmt::format("{:<28} {:>12.5g} {:>12.4e} {:>8}\n", "", t.h[k], t.error[k],
                       k == 0 ? std::string("") : fmt::format("{:.3f}", t.pairwise[k - 1]));
  out << fmt::format("{:<28} {:>12} {:>12} {:>8.3f}\n", "", "least squares", "", t.least_squares);
  return out.str();
}

}  // namespace fsiv
