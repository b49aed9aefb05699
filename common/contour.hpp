#pragma once
/// \file contour.hpp
/// Zero contours of a cell-centred field as polylines (marching squares on the cell
/// centres, crossings by linear interpolation, saddles split by the square's mean).
/// Contours that reach the outermost cell centres are open; the others closed.
#include <vector>

#include "fields.hpp"

namespace fsiv {

/// A polyline in grid coordinates.
struct Polyline {
  std::vector<double> x, y;
  bool closed = false;
};

std::vector<Polyline> zero_contours(const Grid& grid, const CellField& phi);
/// The same from interior values, row by row (as a run file stores a cell field).
std::vector<Polyline> zero_contours(const Grid& grid, const std::vector<double>& interior);

/// Length (planar) of the polylines; a check for tests and diagnostics.
double total_length(const std::vector<Polyline>& lines);

}  // namespace fsiv
