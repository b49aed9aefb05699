#include "mesh_generation.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "boundary.hpp"
#include "contour.hpp"

namespace fsiv {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Delaunay_mesh_vertex_base_2<Kernel>;
using FaceBase = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;

/// Resamples the open chain p[0..n-1] into segments of equal arc length about h.
void resample_chain(const std::vector<Point2>& p, double h, std::vector<Point2>& out) {
  std::vector<double> s(p.size(), 0.0);
  for (size_t k = 1; k < p.size(); ++k) s[k] = s[k - 1] + (p[k] - p[k - 1]).norm();
  const double length = s.back();
  const int n = std::max(1, static_cast<int>(std::lround(length / h)));
  size_t seg = 1;
  for (int q = 0; q < n; ++q) {  // the chain's end is the next chain's start
    double target = length * q / n;
    while (seg + 1 < p.size() && s[seg] < target) ++seg;
    double w = s[seg] > s[seg - 1] ? (target - s[seg - 1]) / (s[seg] - s[seg - 1]) : 0.0;
    out.push_back(p[seg - 1] + std::clamp(w, 0.0, 1.0) * (p[seg] - p[seg - 1]));
  }
}

}  // namespace

std::vector<Loop> shape_boundary(const Shape& region, const Grid& grid, double h) {
  const double x0 = grid.x0, x1 = grid.x1(), y0 = grid.y0, y1 = grid.y1();
  const int nx = static_cast<int>(std::ceil(8 * (x1 - x0) / h)), ny = static_cast<int>(std::ceil(8 * (y1 - y0) / h));
  const double fx = (x1 - x0) / nx, fy = (y1 - y0) / ny;
  // Two samples of margin, offset by half a sample so that no sample sits on a side.
  Grid fine(nx + 4, ny + 4, x0 - 2 * fx, x1 + 2 * fx, y0 - 2 * fy, y1 + 2 * fy, Coordinates::planar);
  CellField phi(fine);
  for (int j = 0; j < fine.ny; ++j)
    for (int i = 0; i < fine.nx; ++i) {
      double x = fine.x_cell(i), y = fine.y_cell(j);
      double box = std::max({x0 - x, x - x1, y0 - y, y - y1});
      phi(i, j) = std::max(region.distance(x, y), box);
    }
  std::vector<Loop> loops;
  for (const Polyline& line : zero_contours(fine, phi)) {
    std::vector<Point2> p;
    for (size_t k = 0; k < line.x.size(); ++k) {
      Point2 q(line.x[k], line.y[k]);
      if (std::abs(q.x() - x0) < 0.25 * fx) q.x() = x0;
      if (std::abs(q.x() - x1) < 0.25 * fx) q.x() = x1;
      if (std::abs(q.y() - y0) < 0.25 * fy) q.y() = y0;
      if (std::abs(q.y() - y1) < 0.25 * fy) q.y() = y1;
      // Marching squares cuts a domain corner: within 1.5 samples of two sides is the corner.
      bool near_x = std::min(std::abs(q.x() - x0), std::abs(q.x() - x1)) < 1.5 * fx;
      bool near_y = std::min(std::abs(q.y() - y0), std::abs(q.y() - y1)) < 1.5 * fy;
      if (near_x && near_y && region.distance(std::abs(q.x() - x0) < std::abs(q.x() - x1) ? x0 : x1,
                                              std::abs(q.y() - y0) < std::abs(q.y() - y1) ? y0 : y1) < 0) {
        q.x() = std::abs(q.x() - x0) < std::abs(q.x() - x1) ? x0 : x1;
        q.y() = std::abs(q.y() - y0) < std::abs(q.y() - y1) ? y0 : y1;
      }
      if (p.empty() || (q - p.back()).norm() > 1e-9 * h) p.push_back(q);
    }
    while (p.size() > 1 && (p.front() - p.back()).norm() <= 1e-9 * h) p.pop_back();
    if (p.size() < 3) continue;
    const size_t n = p.size();
    auto sides = [&](const Point2& q) {
      return (q.x() == x0 ? 1u : 0u) | (q.x() == x1 ? 2u : 0u) | (q.y() == y0 ? 4u : 0u) | (q.y() == y1 ? 8u : 0u);
    };
    std::vector<size_t> locked;
    for (size_t k = 0; k < n; ++k) {
      const Point2 &a = p[(k + n - 1) % n], &b = p[k], &c = p[(k + 1) % n];
      Point2 d1 = (b - a).normalized(), d2 = (c - b).normalized();
      double turn = std::acos(std::clamp(d1.dot(d2), -1.0, 1.0));
      unsigned s = sides(b);
      bool leaves_side = s != 0 && (s != sides(a) || s != sides(c));
      if (turn > 0.5 || leaves_side) locked.push_back(k);
    }
    // A corner cut by marching squares turns in two or three short steps, and a side
    // meets the interface a sample away from its snapped point: merge locked points
    // closer than h / 2 along the loop (keeping one on a side), or they would leave a
    // sliver segment and a cluster of tiny elements behind.
    std::vector<double> arc(n + 1, 0.0);
    for (size_t k = 0; k < n; ++k) arc[k + 1] = arc[k] + (p[(k + 1) % n] - p[k]).norm();
    std::vector<size_t> kept;
    for (size_t k : locked) {
      if (!kept.empty() && arc[k] - arc[kept.back()] < 0.5 * h) {
        if (sides(p[k]) != 0 && sides(p[kept.back()]) == 0) kept.back() = k;
        continue;
      }
      kept.push_back(k);
    }
    if (kept.size() > 1 && arc[n] - arc[kept.back()] + arc[kept.front()] < 0.5 * h) {
      if (sides(p[kept.back()]) != 0 && sides(p[kept.front()]) == 0) kept.front() = kept.back();
      kept.pop_back();
    }
    locked = kept;
    Loop loop;
    if (locked.empty()) {
      std::vector<Point2> chain(p);
      chain.push_back(p.front());
      const double length = total_length({line});
      resample_chain(chain, std::min(h, length / 12), loop);
    } else {
      for (size_t q = 0; q < locked.size(); ++q) {
        size_t a = locked[q], b = locked[(q + 1) % locked.size()];
        std::vector<Point2> chain{p[a]};
        for (size_t k = (a + 1) % n; k != b; k = (k + 1) % n) chain.push_back(p[k]);
        chain.push_back(p[b]);
        resample_chain(chain, h, loop);
      }
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

namespace {

/// True when segments ab and cd cross at a point inside both.
bool segments_cross(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  auto orient = [](const Point2& p, const Point2& q, const Point2& r) {
    return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
  };
  return orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0;
}

}  // namespace

Loop clean_loop(const Loop& loop, const std::vector<bool>& locked, double min_edge) {
  std::vector<size_t> kept;
  for (size_t k = 0; k < loop.size(); ++k) {
    if (!kept.empty() && (loop[k] - loop[kept.back()]).norm() < min_edge) {
      if (locked[k] && !locked[kept.back()]) kept.back() = k;
      continue;
    }
    kept.push_back(k);
  }
  while (kept.size() > 3 && (loop[kept.front()] - loop[kept.back()]).norm() < min_edge) {
    if (locked[kept.back()] && !locked[kept.front()]) kept.front() = kept.back();
    kept.pop_back();
  }
  Loop out;
  for (size_t k : kept) out.push_back(loop[k]);
  for (bool crossed = true; crossed && out.size() > 3;) {
    crossed = false;
    const size_t n = out.size();
    for (size_t i = 0; i < n && !crossed; ++i)
      for (size_t j = i + 2; j < n && !crossed; ++j) {
        if ((j + 1) % n == i) continue;  // neighbours share a point
        if (!segments_cross(out[i], out[i + 1], out[j], out[(j + 1) % n])) continue;
        // the arc i+1..j, or the rest j+1..i, whichever is shorter, goes
        crossed = true;
        if (j - i <= n - (j - i)) out.erase(out.begin() + static_cast<long>(i) + 1, out.begin() + static_cast<long>(j) + 1);
        else {
          out.erase(out.begin() + static_cast<long>(j) + 1, out.end());
          out.erase(out.begin(), out.begin() + static_cast<long>(i) + 1);
        }
      }
  }
  return out;
}

void cut_creases(Loop& loop, Loop& reference, std::vector<bool>& locked, double max_sharpening, double h) {
  auto turn = [](const Point2& p, const Point2& k, const Point2& q) {
    const Point2 a = k - p, b = q - k;
    return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  };
  for (bool cut = true; cut && loop.size() > 3;) {
    cut = false;
    for (size_t k = 0; k < loop.size() && loop.size() > 3; ++k) {
      const size_t n = loop.size(), p = (k + n - 1) % n, q = (k + 1) % n;
      if (locked[k] || (loop[k] - loop[p]).norm() >= h || (loop[q] - loop[k]).norm() >= h) continue;
      const double now = turn(loop[p], loop[k], loop[q]);
      if (now <= 0 || now - turn(reference[p], reference[k], reference[q]) <= max_sharpening) continue;
      loop.erase(loop.begin() + static_cast<long>(k));
      reference.erase(reference.begin() + static_cast<long>(k));
      locked.erase(locked.begin() + static_cast<long>(k));
      cut = true;
    }
  }
}

TriangleMesh mesh_loops(const std::vector<Loop>& loops, const std::function<bool(const Point2&)>& inside, double h,
                        double min_angle_degrees) {
  Cdt cdt;
  for (const Loop& loop : loops) {
    std::vector<Cdt::Vertex_handle> v;
    for (const Point2& p : loop) v.push_back(cdt.insert(Cdt::Point(p.x(), p.y())));
    for (size_t k = 0; k < v.size(); ++k)
      if (v[k] != v[(k + 1) % v.size()]) cdt.insert_constraint(v[k], v[(k + 1) % v.size()]);
  }
  // CGAL's size bound is on the longest edge; 1.5 h leaves boundary segments of length h
  // unsplit and gives a mean edge of about h (a bound of h halved them, with clusters
  // where the splits cascaded).
  const double s = std::sin(min_angle_degrees * M_PI / 180.0);
  CGAL::refine_Delaunay_mesh_2(cdt, Criteria(s * s, 1.5 * h));
  TriangleMesh m;
  std::map<Cdt::Vertex_handle, int> index;
  auto node = [&](Cdt::Vertex_handle v) {
    auto [it, fresh] = index.try_emplace(v, static_cast<int>(m.x.size()));
    if (fresh) m.x.emplace_back(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y()));
    return it->second;
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    Point2 c = Point2::Zero();
    for (int k = 0; k < 3; ++k) c += Point2(CGAL::to_double(f->vertex(k)->point().x()), CGAL::to_double(f->vertex(k)->point().y()));
    if (!inside(c / 3.0)) continue;
    m.tri.push_back({node(f->vertex(0)), node(f->vertex(1)), node(f->vertex(2))});
  }
  m.X = m.x;
  return m;
}

void mark_sides(TriangleMesh& m, const Grid& grid) {
  const double tol = 1e-9 * std::max(grid.x1() - grid.x0, grid.y1() - grid.y0);
  m.side.assign(m.nodes(), 0u);
  for (size_t n = 0; n < m.nodes(); ++n) {
    const Point2& p = m.X[n];
    if (std::abs(p.x() - grid.x0) < tol) m.side[n] |= 1u << static_cast<int>(Side::left);
    if (std::abs(p.x() - grid.x1()) < tol) m.side[n] |= 1u << static_cast<int>(Side::right);
    if (std::abs(p.y() - grid.y0) < tol) m.side[n] |= 1u << static_cast<int>(Side::bottom);
    if (std::abs(p.y() - grid.y1()) < tol) m.side[n] |= 1u << static_cast<int>(Side::top);
  }
}

TriangleMesh mesh_region(const Shape& region, const Grid& grid, double h, double min_angle_degrees) {
  std::vector<Loop> loops = shape_boundary(region, grid, h);
  if (loops.empty())
    throw std::runtime_error("ZFM: the solid shape " + region.describe() + " does not intersect the domain");
  auto inside = [&](const Point2& c) { return region.distance(c.x(), c.y()) < 0; };
  TriangleMesh m = mesh_loops(loops, inside, h, min_angle_degrees);
  if (m.elements() == 0) throw std::runtime_error("ZFM: meshing " + region.describe() + " gave no triangle");
  mark_sides(m, grid);
  return m;
}

int smooth_folded_reference(TriangleMesh& m, const std::vector<std::array<bool, 2>>& fixed, bool axisymmetric,
                            double limit, int max_passes) {
  const std::vector<std::vector<int>> around = node_elements(m);
  auto folded = [&](size_t e) {
    ElementStrain st = element_strain(m, e, axisymmetric);
    return !(st.A.determinant() > 0) || !(largest_stretch(st) <= limit);
  };
  int moves = 0;
  for (int pass = 0; pass < max_passes; ++pass) {
    std::vector<char> marked(m.nodes(), 0);
    bool any = false;
    for (size_t e = 0; e < m.elements(); ++e)
      if (folded(e)) {
        any = true;
        for (int k : m.tri[e]) marked[static_cast<size_t>(k)] = 1;
      }
    if (!any) break;
    std::vector<Point2> X = m.X;
    for (size_t n = 0; n < m.nodes(); ++n) {
      if (!marked[n]) continue;
      Point2 sum(0, 0);
      int count = 0;
      for (int e : around[n])
        for (int k : m.tri[static_cast<size_t>(e)])
          if (static_cast<size_t>(k) != n) {
            sum += m.X[static_cast<size_t>(k)];
            ++count;
          }
      if (count == 0) continue;
      for (int c = 0; c < 2; ++c)
        if (!fixed[n][c]) X[n][c] = sum[c] / count;
      ++moves;
    }
    m.X = std::move(X);
  }
  return moves;
}

}  // namespace fsiv
