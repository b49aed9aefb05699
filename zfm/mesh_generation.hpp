#pragma once
/// \file mesh_generation.hpp
/// Meshing a solid's resting shape for ZFM with CGAL's 2D constrained Delaunay
/// triangulation and Delaunay refinement (`refine_Delaunay_mesh_2`, Shewchuk's
/// algorithm): every triangle has its smallest angle above the bound (<= ~30 degrees
/// is guaranteed to terminate) and its longest edge below the size h.
///
/// The boundary comes from the shape's signed distance, clipped to the domain box: its
/// zero contour on a sampling grid 8 times finer than h (marching squares, contour.hpp),
/// points within a quarter sample of a domain side snapped onto it, then resampled at
/// about h between locked points (corners, where the boundary leaves a domain side).
/// Shapes with holes and several pieces come out as several loops; triangles are kept
/// when their centroid is inside the shape, so holes stay empty.
#include <array>
#include <functional>
#include <vector>

#include "grid.hpp"
#include "shape.hpp"
#include "triangle_mesh.hpp"

namespace fsiv {

/// A closed boundary loop (the first point is not repeated).
using Loop = std::vector<Point2>;

/// The loops of `region` clipped to the grid's domain, resampled at spacing about h.
std::vector<Loop> shape_boundary(const Shape& region, const Grid& grid, double h);

/// A deformed boundary made fit to re-mesh: nodes closer than `min_edge` to the last kept
/// one are dropped (unless `locked`, e.g. on a domain side, when the other one goes),
/// and where two edges cross, the shorter arc between them is cut out, until the loop is
/// simple. A soft solid's boundary can fold (the droplet's sphere, its pole dented by a
/// jet, had boundary edges of 0.01 h): CGAL refuses crossing constraints and refines a
/// tiny edge into a cluster of slivers. `locked` has one flag per point.
Loop clean_loop(const Loop& loop, const std::vector<bool>& locked, double min_edge);

/// Cuts off the creases of a deformed boundary: a convex corner whose turn is sharper than
/// at the same nodes of the resting shape (`reference`, one point per point of `loop`) by
/// more than `max_sharpening` radians, with both its edges shorter than `h`. Re-meshing
/// such a corner gives a triangle of three boundary nodes whose reference positions lie
/// on one chord of the resting boundary: an element with no reference area (the
/// droplet's sphere, its pole dented by the jet). The corner is finer than the fluid grid
/// can resolve; the volume correction restores the little volume cut off. Locked points
/// (on a domain side) stay. The three vectors keep one entry per point.
void cut_creases(Loop& loop, Loop& reference, std::vector<bool>& locked, double max_sharpening, double h);

/// After a re-mesh: where the old mesh had folded (the droplet's sphere, its pole pressed
/// by the jet), the reference positions transferred to the new nodes come from parts of
/// the resting shape that were far apart, and a new element of good shape can be
/// inverted, or stretched a hundredfold, against them. Each free coordinate of the nodes
/// of an element inverted or stretched more than `limit` against its reference
/// (principal stretch of A, the hoop one included) takes the mean of the reference
/// positions of the other nodes of the node's elements; passes repeat, at most
/// `max_passes`, until no element is inverted or exceeds `limit`. The material there
/// forgets the part of its deformation the fold made unresolvable, as a plastic flow
/// would. `fixed` holds coordinates (walls). Returns the number of node moves (0: nothing
/// was folded).
int smooth_folded_reference(TriangleMesh& m, const std::vector<std::array<bool, 2>>& fixed, bool axisymmetric,
                            double limit, int max_passes);

/// Triangulates the loops; keeps the triangles whose centroid satisfies `inside`.
/// x = X = the node positions; `side` is left empty (mark_sides fills it).
TriangleMesh mesh_loops(const std::vector<Loop>& loops, const std::function<bool(const Point2&)>& inside, double h,
                        double min_angle_degrees);

/// shape_boundary + mesh_loops + mark_sides. Throws std::runtime_error if the shape does
/// not intersect the domain or gives no triangle.
TriangleMesh mesh_region(const Shape& region, const Grid& grid, double h, double min_angle_degrees);

/// Sets m.side from the reference positions: bit k when the node lies on Side k.
void mark_sides(TriangleMesh& m, const Grid& grid);

}  // namespace fsiv
