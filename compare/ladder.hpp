#pragma once
/// \file ladder.hpp
/// A grid ladder of one scene (fsiv converge, fsiv gate): the levels' overrides, and the
/// error of each level's run against the finest one.
///
/// A level is named by its cell count across y (the scene's aspect ratio is kept:
/// nx = max(4, round(N nx0 / ny0)), 4 being the grid's minimum), so a ladder reads
/// `16,32,64`. The error of a level is that
/// of u along a grid line in the last snapshot (all runs end at the same time), against
/// the finest level's u interpolated linearly along the line to the level's points:
///   L1 = sum |e| ds,  L2 = sqrt(sum e^2 ds),  Linf = max |e|,
/// with ds the spacing along the line. The finest level is the reference, so the table
/// has one row fewer than the ladder.
#include <string>
#include <vector>

#include "metrics.hpp"
#include "scene.hpp"

namespace fsiv {

struct LadderLevel {
  int cells = 0;                  ///< across y
  double h = 0;                   ///< the level's spacing in y (the laddered direction)
  std::vector<std::string> sets;  ///< grid.nx=..., grid.ny=...
};
/// Throws std::invalid_argument for fewer than three levels or levels not increasing.
std::vector<LadderLevel> ladder_levels(const Scene& base, const std::vector<int>& cells);

struct LineError {
  double l1 = 0, l2 = 0, linf = 0;
  double get(const std::string& norm) const;  ///< "l1", "l2" or "linf"
};
/// u along `line` in the last snapshot of `run` against that of `reference`.
LineError line_error(const std::string& run, const std::string& reference, const std::string& line);

}  // namespace fsiv
