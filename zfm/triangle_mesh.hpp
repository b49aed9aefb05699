#pragma once
/// \file triangle_mesh.hpp
/// The ZFM solid's Lagrangian mesh: linear (P1) triangles carrying both the current node
/// positions x and the reference positions X, and the per-element kinematics of
/// the SLS paper's eq. (5), (6).
///
/// On a P1 triangle the deformation gradient is constant:
///   A = dx/dX = [x1 - x0, x2 - x0] [X1 - X0, X2 - X0]^-1,
/// axisymmetric (x = r, y = z) with the hoop stretch A_tt = r / R at the centroid, and
/// det A = (area / area_0)(r / R). Element quality is 4 sqrt(3) area / (sum of squared
/// edge lengths): 1 for an equilateral triangle, 0 for a degenerate one, negative for an
/// inverted one.
#include <Eigen/Core>
#include <array>
#include <vector>

namespace fsiv {

using Point2 = Eigen::Vector2d;

struct TriangleMesh {
  std::vector<Point2> x;                ///< current node positions
  std::vector<Point2> X;                ///< reference node positions
  std::vector<std::array<int, 3>> tri;  ///< counter-clockwise in the reference configuration
  /// Per node, a bit per domain side it lies on (bit k for Side k, boundary.hpp), taken
  /// from the reference configuration; such nodes are held by the wall.
  std::vector<unsigned> side;

  size_t nodes() const { return x.size(); }
  size_t elements() const { return tri.size(); }
};

/// Twice the signed area of (a, b, c); positive when counter-clockwise.
inline double twice_area(const Point2& a, const Point2& b, const Point2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// The element's current and reference (a = area, rbar = centroid radius or 1).
struct ElementGeometry {
  double area, area0, rbar, rbar0;
};
ElementGeometry element_geometry(const TriangleMesh& m, size_t e, bool axisymmetric);

/// Deformation gradient A of element e (row-major 2x2) and the hoop stretch (1 planar).
struct ElementStrain {
  Eigen::Matrix2d A;
  double hoop;
};
ElementStrain element_strain(const TriangleMesh& m, size_t e, bool axisymmetric);
/// The largest principal stretch of A, the hoop stretch among them (sqrt of the largest
/// eigenvalue of A A^T).
double largest_stretch(const ElementStrain& s);

/// Quality of element e in the current configuration (see the file comment).
double element_quality(const TriangleMesh& m, size_t e);

/// Boundary edges (a, b), oriented with the solid on the left, in the reference topology.
std::vector<std::array<int, 2>> boundary_edges(const TriangleMesh& m);

/// The elements around each node.
std::vector<std::vector<int>> node_elements(const TriangleMesh& m);

/// Barycentric coordinates of p in element e (current positions).
std::array<double, 3> barycentric(const TriangleMesh& m, size_t e, const Point2& p);

}  // namespace fsiv
