#include "triangle_mesh.hpp"

#include <Eigen/LU>
#include <cmath>
#include <algorithm>

#include "solid_coupling.hpp"

namespace fsiv {

ElementGeometry element_geometry(const TriangleMesh& m, size_t e, bool axisymmetric) {
  const auto& t = m.tri[e];
  ElementGeometry g{0.5 * twice_area(m.x[t[0]], m.x[t[1]], m.x[t[2]]),
                    0.5 * twice_area(m.X[t[0]], m.X[t[1]], m.X[t[2]]), 1.0, 1.0};
  if (axisymmetric) {
    g.rbar = (m.x[t[0]].x() + m.x[t[1]].x() + m.x[t[2]].x()) / 3.0;
    g.rbar0 = (m.X[t[0]].x() + m.X[t[1]].x() + m.X[t[2]].x()) / 3.0;
  }
  return g;
}

ElementStrain element_strain(const TriangleMesh& m, size_t e, bool axisymmetric) {
  const auto& t = m.tri[e];
  Eigen::Matrix2d dx, dX;
  dx.col(0) = m.x[t[1]] - m.x[t[0]];
  dx.col(1) = m.x[t[2]] - m.x[t[0]];
  dX.col(0) = m.X[t[1]] - m.X[t[0]];
  dX.col(1) = m.X[t[2]] - m.X[t[0]];
  ElementStrain s{dx * dX.inverse(), 1.0};
  if (axisymmetric) {
    ElementGeometry g = element_geometry(m, e, true);
    s.hoop = g.rbar / g.rbar0;
  }
  return s;
}

double largest_stretch(const ElementStrain& s) {
  const Eigen::Matrix2d B = s.A * s.A.transpose();
  return principal_stretch(B(0, 0), B(0, 1), B(1, 1), s.hoop * s.hoop);
}

double element_quality(const TriangleMesh& m, size_t e) {
  const auto& t = m.tri[e];
  const Point2 &a = m.x[t[0]], &b = m.x[t[1]], &c = m.x[t[2]];
  double l2 = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return l2 > 0 ? 2.0 * std::sqrt(3.0) * twice_area(a, b, c) / l2 : 0.0;
}

std::vector<std::array<int, 2>> boundary_edges(const TriangleMesh& m) {
  // An edge is on the boundary when only one element has it; its orientation in that
  // (counter-clockwise) element leaves the solid on the left.
  struct Half {
    int lo, hi, a, b;
  };
  std::vector<Half> half;
  half.reserve(3 * m.elements());
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k) {
      int a = t[k], b = t[(k + 1) % 3];
      half.push_back({std::min(a, b), std::max(a, b), a, b});
    }
  std::sort(half.begin(), half.end(), [](const Half& p, const Half& q) { return p.lo != q.lo ? p.lo < q.lo : p.hi < q.hi; });
  std::vector<std::array<int, 2>> edges;
  for (size_t k = 0; k < half.size();) {
    size_t e = k;
    while (e < half.size() && half[e].lo == half[k].lo && half[e].hi == half[k].hi) ++e;
    if (e - k == 1) edges.push_back({half[k].a, half[k].b});
    k = e;
  }
  return edges;
}

std::vector<std::vector<int>> node_elements(const TriangleMesh& m) {
  std::vector<std::vector<int>> around(m.nodes());
  for (size_t e = 0; e < m.elements(); ++e)
    for (int n : m.tri[e]) around[n].push_back(static_cast<int>(e));
  return around;
}

std::array<double, 3> barycentric(const TriangleMesh& m, size_t e, const Point2& p) {
  const auto& t = m.tri[e];
  const Point2 &a = m.x[t[0]], &b = m.x[t[1]], &c = m.x[t[2]];
  double w = twice_area(a, b, c);
  double l1 = twice_area(p, b, c) / w, l2 = twice_area(a, p, c) / w;
  return {l1, l2, 1.0 - l1 - l2};
}

}  // namespace fsiv
