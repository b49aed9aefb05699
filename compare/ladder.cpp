#include "ladder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fsiv {

std::string LadderSpec::parameter_name() const {
  if (refine == "grid") return "cells across y";
  if (refine == "time") return "time step";
  if (refine == "both") return "cells across y, dt with dy";
  return refine;
}

std::vector<double> parse_ladder_values(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string c; std::getline(in, c, ',');) {
    if (c.empty()) continue;
    const std::optional<double> v = parse_finite(c);
    if (!v)
      throw std::invalid_argument(option + ": '" + c + "' is not a number; give the levels comma-separated, coarse "
                                  "to fine, e.g. 51,101,201");
    values.push_back(*v);
  }
  return values;
}

std::optional<double> parse_finite(const std::string& text) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<LadderLevel> ladder_levels(const Scene& base, const LadderSpec& spec) {
  const std::vector<double>& v = spec.values;
  if (v.size() < 3) throw std::invalid_argument("a ladder needs three or more levels");
  const bool cells = spec.refine == "grid" || spec.refine == "both";
  if (spec.refine == "both" && !(spec.dt > 0))
    throw std::invalid_argument("a ladder refining both needs the coarsest level's time step (--dt, a gate's dt), > 0");
  std::vector<LadderLevel> levels;
  for (size_t k = 0; k < v.size(); ++k) {
    LadderLevel l;
    l.value = v[k];
    if (cells) {
      if (v[k] != std::floor(v[k]) || v[k] < 2 || (k > 0 && v[k] <= v[k - 1]))
        throw std::invalid_argument("ladder levels must be increasing cell counts >= 2");
      const int ny = static_cast<int>(v[k]);
      const int nx = std::max(4, static_cast<int>(std::lround(static_cast<double>(ny) * base.grid.nx / base.grid.ny)));
      l.cells = ny;
      l.h = (base.grid.y1() - base.grid.y0) / ny;
      l.label = std::to_string(ny);
      l.sets = {"grid.nx=" + std::to_string(nx), "grid.ny=" + std::to_string(ny)};
      if (spec.refine == "both") l.sets.push_back(fmt::format("time.dt={:.17g}", spec.dt * v.front() / v[k]));
    } else {
      if (!(v[k] > 0) || (k > 0 && v[k] >= v[k - 1]))
        throw std::invalid_argument("ladder values of " + spec.refine + " must be positive and decrease from coarse to fine");
      l.h = v[k];
      const std::string key = spec.refine == "time" ? "time.dt" : spec.refine;
      l.label = spec.refine == "time" ? fmt::format("dt{:g}", v[k]) : fmt::format("{}={:g}", key, v[k]);
      l.sets = {fmt::format("{}={:.17g}", key, v[k])};
    }
    levels.push_back(std::move(l));
  }
  return levels;
}

std::vector<LadderLevel> ladder_levels(const Scene& base, const std::vector<int>& cells) {
  LadderSpec spec;
  for (int c : cells) spec.values.push_back(c);
  return ladder_levels(base, spec);
}

}  // namespace fsiv
