#include "shape.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fsiv {

namespace {

std::string pt(std::array<double, 2> p) {
  std::ostringstream os;
  os << p[0] << " " << p[1];
  return os.str();
}

class Box final : public Shape {
 public:
  Box(std::array<double, 2> lo, std::array<double, 2> hi) : lo_(lo), hi_(hi) {
    if (!(hi[0] > lo[0] && hi[1] > lo[1])) throw std::invalid_argument("a box needs max > min in x and y");
  }
  double distance(double x, double y) const override {
    double cx = 0.5 * (lo_[0] + hi_[0]), cy = 0.5 * (lo_[1] + hi_[1]);
    double qx = std::fabs(x - cx) - 0.5 * (hi_[0] - lo_[0]), qy = std::fabs(y - cy) - 0.5 * (hi_[1] - lo_[1]);
    double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
    return outside + std::min(std::max(qx, qy), 0.0);
  }
  std::string describe() const override { return "box(min " + pt(lo_) + ", max " + pt(hi_) + ")"; }

 private:
  std::array<double, 2> lo_, hi_;
};

class Disk final : public Shape {
 public:
  Disk(std::array<double, 2> c, double r) : c_(c), r_(r) {
    if (!(r > 0)) throw std::invalid_argument("a disk needs radius > 0");
  }
  double distance(double x, double y) const override { return std::hypot(x - c_[0], y - c_[1]) - r_; }
  std::string describe() const override {
    std::ostringstream os;
    os << "disk(centre " << pt(c_) << ", radius " << r_ << ")";
    return os.str();
  }

 private:
  std::array<double, 2> c_;
  double r_;
};

class Ellipse final : public Shape {
 public:
  Ellipse(std::array<double, 2> c, std::array<double, 2> a) : c_(c), a_(a) {
    if (!(a[0] > 0 && a[1] > 0)) throw std::invalid_argument("an ellipse needs semi-axes > 0");
  }
  double distance(double x, double y) const override {
    double X = (x - c_[0]) / a_[0], Y = (y - c_[1]) / a_[1];
    double f = std::sqrt(X * X + Y * Y);  // 1 on the ellipse
    if (f == 0.0) return -std::min(a_[0], a_[1]);
    double gx = X / (f * a_[0]), gy = Y / (f * a_[1]);  // grad f
    return (f - 1.0) / std::hypot(gx, gy);
  }
  std::string describe() const override { return "ellipse(centre " + pt(c_) + ", semi-axes " + pt(a_) + ")"; }

 private:
  std::array<double, 2> c_, a_;
};

class HalfPlane final : public Shape {
 public:
  HalfPlane(std::array<double, 2> p, std::array<double, 2> n) : p_(p) {
    double len = std::hypot(n[0], n[1]);
    if (!(len > 0)) throw std::invalid_argument("a half plane needs a non-zero normal");
    n_ = {n[0] / len, n[1] / len};
  }
  double distance(double x, double y) const override { return (x - p_[0]) * n_[0] + (y - p_[1]) * n_[1]; }
  std::string describe() const override { return "half_plane(point " + pt(p_) + ", normal " + pt(n_) + ")"; }

 private:
  std::array<double, 2> p_, n_;
};

class Polygon final : public Shape {
 public:
  explicit Polygon(std::vector<std::array<double, 2>> v) : v_(std::move(v)) {
    if (v_.size() < 3) throw std::invalid_argument("a polygon needs at least 3 vertices");
    check_simple();
  }
  double distance(double x, double y) const override {
    double d2 = 1e300;
    bool inside = false;
    for (size_t i = 0, j = v_.size() - 1; i < v_.size(); j = i++) {
      const auto &a = v_[j], &b = v_[i];
      double ex = b[0] - a[0], ey = b[1] - a[1];
      double t = std::clamp(((x - a[0]) * ex + (y - a[1]) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
      double dx = x - (a[0] + t * ex), dy = y - (a[1] + t * ey);
      d2 = std::min(d2, dx * dx + dy * dy);
      if ((a[1] > y) != (b[1] > y) && x < a[0] + (y - a[1]) * ex / ey) inside = !inside;  // crossing rule
    }
    return inside ? -std::sqrt(d2) : std::sqrt(d2);
  }
  std::string describe() const override { return "polygon(" + std::to_string(v_.size()) + " vertices)"; }

 private:
  /// The crossing rule and the distance need a simple polygon: no repeated vertex in a
  /// row, no two edges that cross or touch other than neighbours at their shared vertex.
  void check_simple() const {
    const size_t n = v_.size();
    auto edge = [&](size_t k) { return std::pair{v_[k], v_[(k + 1) % n]}; };
    auto cross = [](const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
      return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
    auto on_segment = [](const std::array<double, 2>& p, const std::array<double, 2>& a, const std::array<double, 2>& b) {
      return std::min(a[0], b[0]) <= p[0] && p[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= p[1] &&
             p[1] <= std::max(a[1], b[1]);
    };
    for (size_t k = 0; k < n; ++k) {
      const auto [a, b] = edge(k);
      if (a == b) throw std::invalid_argument("vertices " + std::to_string(k) + " and " + std::to_string((k + 1) % n) + " coincide");
    }
    for (size_t k = 0; k < n; ++k)
      for (size_t m = k + 1; m < n; ++m) {
        if (m == k + 1 || (k == 0 && m == n - 1)) continue;  // neighbours share a vertex
        const auto [a, b] = edge(k);
        const auto [c, d] = edge(m);
        const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
        const bool proper = ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
        const bool touching = (d1 == 0 && on_segment(a, c, d)) || (d2 == 0 && on_segment(b, c, d)) ||
                              (d3 == 0 && on_segment(c, a, b)) || (d4 == 0 && on_segment(d, a, b));
        if (proper || touching)
          throw std::invalid_argument("edges " + std::to_string(k) + " and " + std::to_string(m) +
                                      " of the polygon cross: it must be simple (no self-intersection)");
      }
  }

  std::vector<std::array<double, 2>> v_;
};

class Combination final : public Shape {
 public:
  Combination(ShapeSet op, std::vector<ShapePtr> parts) : op_(op), parts_(std::move(parts)) {
    if (parts_.size() < 2) throw std::invalid_argument("a union, intersection or difference needs at least two shapes");
  }
  double distance(double x, double y) const override {
    double d = parts_[0]->distance(x, y);
    for (size_t k = 1; k < parts_.size(); ++k) {
      double e = parts_[k]->distance(x, y);
      d = op_ == ShapeSet::union_of ? std::min(d, e) : op_ == ShapeSet::intersection_of ? std::max(d, e) : std::max(d, -e);
    }
    return d;
  }
  std::string describe() const override {
    std::string s = op_ == ShapeSet::union_of ? "union(" : op_ == ShapeSet::intersection_of ? "intersection(" : "difference(";
    for (size_t k = 0; k < parts_.size(); ++k) s += (k ? ", " : "") + parts_[k]->describe();
    return s + ")";
  }

 private:
  ShapeSet op_;
  std::vector<ShapePtr> parts_;
};

class ExpressionShape final : public Shape {
 public:
  explicit ExpressionShape(Expression f) : f_(std::move(f)) {}
  double distance(double x, double y) const override { return f_(x, y, 0.0); }
  std::string describe() const override { return "expression(" + f_.text() + ")"; }

 private:
  Expression f_;
};

}  // namespace

ShapePtr make_box(std::array<double, 2> lo, std::array<double, 2> hi) { return std::make_shared<Box>(lo, hi); }
ShapePtr make_disk(std::array<double, 2> c, double r) { return std::make_shared<Disk>(c, r); }
ShapePtr make_ellipse(std::array<double, 2> c, std::array<double, 2> a) { return std::make_shared<Ellipse>(c, a); }
ShapePtr make_half_plane(std::array<double, 2> p, std::array<double, 2> n) { return std::make_shared<HalfPlane>(p, n); }
ShapePtr make_polygon(std::vector<std::array<double, 2>> v) { return std::make_shared<Polygon>(std::move(v)); }
ShapePtr make_combination(ShapeSet op, std::vector<ShapePtr> parts) {
  return std::make_shared<Combination>(op, std::move(parts));
}
ShapePtr make_expression_shape(Expression f) { return std::make_shared<ExpressionShape>(std::move(f)); }

}  // namespace fsiv
