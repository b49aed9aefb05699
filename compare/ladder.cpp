#include "ladder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "run_file.hpp"

namespace fsiv {

std::vector<LadderLevel> ladder_levels(const Scene& base, const std::vector<int>& cells) {
  if (cells.size() < 3) throw std::invalid_argument("a ladder needs three or more levels (two runs and a reference)");
  std::vector<LadderLevel> levels;
  for (size_t k = 0; k < cells.size(); ++k) {
    if (cells[k] < 2 || (k > 0 && cells[k] <= cells[k - 1]))
      throw std::invalid_argument("ladder levels must be increasing cell counts >= 2");
    int ny = cells[k];
    int nx = std::max(4, static_cast<int>(std::lround(static_cast<double>(ny) * base.grid.nx / base.grid.ny)));
    double dy = (base.grid.y1() - base.grid.y0) / ny;
    levels.push_back({ny, dy, {"grid.nx=" + std::to_string(nx), "grid.ny=" + std::to_string(ny)}});
  }
  return levels;
}

double LineError::get(const std::string& norm) const {
  if (norm == "l1") return l1;
  if (norm == "l2") return l2;
  if (norm == "linf") return linf;
  throw std::invalid_argument("unknown norm '" + norm + "'; valid: l1, l2, linf");
}

LineError line_error(const std::string& run, const std::string& reference, const std::string& line_text) {
  GridLine line = parse_grid_line(line_text);
  auto profile = [&](const std::string& path) {
    RunFile r(path);
    int k = r.snapshot_at(-1);
    StoredField f = r.field(k, "u");
    return sample_line(r.grid(), f.location, f.ni, f.nj, f.values, line);
  };
  auto coarse = profile(run), fine = profile(reference);
  auto along = [&](const SamplePoint& p) { return line.axis == 'x' ? p.y : p.x; };
  auto fine_at = [&](double s) {
    auto it = std::lower_bound(fine.begin(), fine.end(), s, [&](const SamplePoint& p, double v) { return along(p) < v; });
    if (it == fine.begin()) return fine.front().value;
    if (it == fine.end()) return fine.back().value;
    const SamplePoint &b = *it, &a = *(it - 1);
    double w = (s - along(a)) / (along(b) - along(a));
    return (1 - w) * a.value + w * b.value;
  };
  LineError e;
  for (size_t k = 0; k < coarse.size(); ++k) {
    double ds = coarse.size() > 1 ? std::fabs(along(coarse[std::min(k + 1, coarse.size() - 1)]) -
                                              along(coarse[k == 0 ? 0 : k - 1])) /
                                        (k == 0 || k + 1 == coarse.size() ? 1.0 : 2.0)
                                  : 1.0;
    double d = std::fabs(coarse[k].value - fine_at(along(coarse[k])));
    e.l1 += d * ds;
    e.l2 += d * d * ds;
    e.linf = std::max(e.linf, d);
  }
  e.l2 = std::sqrt(e.l2);
  return e;
}

}  // namespace fsiv
