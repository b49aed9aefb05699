#pragma once
/// \file material_point.hpp
/// Where a material point is now: the point whose rest (reference) position is (X0, Y0),
/// found in a snapshot of either back-end, for `fsiv converge --quantity material_x@(X0,Y0)`.
///
///   SLS   the reference map X(x, y), Y(x, y) of the body (cell datasets sls_BODY_X,
///         sls_BODY_Y) is inverted: x with X(x) = (X0, Y0), by Newton's method on the
///         bilinear interpolant of the cell-centred map, started from the cell whose
///         map value is nearest (X0, Y0). The map is extended beyond the body, so a root
///         is taken only where the body's level set sls_BODY_phi_s is at most one cell
///         outside; the map's own O(h^2) interpolation error is that of the field.
///   ZFM   the mesh is linear: the triangle whose rest positions (zfm_BODY_reference_X,
///         _Y) hold (X0, Y0) carries it, at the same barycentric weights over its
///         present nodes (zfm_BODY_nodes). Exact for the mesh's own motion.
///
/// With several bodies the point belongs to the one whose rest shape holds it.
#include <array>
#include <string>

#include "run_file.hpp"

namespace fsiv {

/// The present position (x, y) of the material point at rest position (X0, Y0) in
/// snapshot k of `run`. Throws std::runtime_error naming the file if no body's rest shape
/// holds the point or the file has no solid fields.
std::array<double, 2> material_point(const RunFile& run, int k, double X0, double Y0);

}  // namespace fsiv
