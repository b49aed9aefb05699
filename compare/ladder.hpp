#pragma once
/// \file ladder.hpp
/// The levels of a convergence study (fsiv converge, a gate's ladder): which scene key a
/// level changes, and the spacing h its order is read against.
///
///   grid   the values are cell counts across y; the scene's aspect ratio is kept,
///          nx = max(4, round(N nx0 / ny0)) (4 is the grid's minimum); h = dy.
///          The time step follows the scene's own rule (time.cfl; a fixed time.dt or
///          time.dt_max stays the same on every level).
///   time   the values are time steps: time.dt = value on every level (fixed steps);
///          h = dt.
///   both   the values are cell counts; the grid as for `grid`, and time.dt scaled with
///          dy from `dt` on the coarsest level (dt_k = dt (N_0 / N_k)); h = dy. Its order
///          is the smaller of the space and time orders.
///   KEY    any numeric scene key (e.g. interface.half_width): KEY = value; h = value.
/// Values are given coarse to fine: cell counts increasing, the other values decreasing.
#include <optional>
#include <string>
#include <vector>

#include "scene.hpp"

namespace fsiv {

struct LadderSpec {
  std::string refine = "grid";  ///< grid | time | both | a scene key
  std::vector<double> values;   ///< coarse to fine
  double dt = 0;                ///< both: the coarsest level's time step
  /// "cells across y", "time step", ... : what h is, for tables.
  std::string parameter_name() const;
};

struct LadderLevel {
  std::string label;              ///< names the level's run files: "64", "dt0.0125", "interface.half_width=1.5"
  int cells = 0;                  ///< across y (grid and both; 0 otherwise)
  double value = 0;               ///< the ladder's value for this level
  double h = 0;                   ///< the spacing the order is read against
  std::vector<std::string> sets;  ///< the overrides that make the level
};
/// Throws std::invalid_argument for fewer than three levels, values not refining, a
/// missing or non-positive `dt` for `both`, or a cell count below 2.
std::vector<LadderLevel> ladder_levels(const Scene& base, const LadderSpec& spec);
/// A grid ladder from cell counts (the older form of a gate's `ladder`).
std::vector<LadderLevel> ladder_levels(const Scene& base, const std::vector<int>& cells);

/// Parses "16,32,64" (cells) or "0.02,0.01,0.005"; throws std::invalid_argument naming
/// the entry that is not a number.
std::vector<double> parse_ladder_values(const std::string& text, const std::string& option);

/// `text` as a finite number if the whole of it is one (study inputs: levels, quantities).
std::optional<double> parse_finite(const std::string& text);

}  // namespace fsiv
