#include "contour.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace fsiv {

namespace {

/// Edge keys: horizontal edge (i, j)-(i+1, j) is 2 * (j * nx + i); vertical (i, j)-(i, j+1) is that + 1.
struct Edges {
  const Grid& g;
  const CellField& phi;
  long key_h(int i, int j) const { return 2L * (static_cast<long>(j) * g.nx + i); }
  long key_v(int i, int j) const { return 2L * (static_cast<long>(j) * g.nx + i) + 1; }
  void point(long key, double& x, double& y) const {
    long cell = key / 2;
    int i = static_cast<int>(cell % g.nx), j = static_cast<int>(cell / g.nx);
    int i2 = (key % 2 == 0) ? i + 1 : i, j2 = (key % 2 == 0) ? j : j + 1;
    double a = phi(i, j), b = phi(i2, j2);
    double t = a == b ? 0.5 : a / (a - b);
    x = g.x_cell(i) + t * (g.x_cell(i2) - g.x_cell(i));
    y = g.y_cell(j) + t * (g.y_cell(j2) - g.y_cell(j));
  }
};

}  // namespace

std::vector<Polyline> zero_contours(const Grid& g, const std::vector<double>& interior) {
  if (interior.size() != static_cast<size_t>(g.nx) * static_cast<size_t>(g.ny))
    throw std::invalid_argument("zero_contours: the values do not fill the grid's cells");
  CellField f(g);
  size_t k = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) f(i, j) = interior[k++];
  return zero_contours(g, f);
}

std::vector<Polyline> zero_contours(const Grid& g, const CellField& phi) {
  Edges e{g, phi};
  std::vector<std::pair<long, long>> segments;
  for (int j = 0; j + 1 < g.ny; ++j)
    for (int i = 0; i + 1 < g.nx; ++i) {
      double a = phi(i, j), b = phi(i + 1, j), c = phi(i + 1, j + 1), d = phi(i, j + 1);
      int code = (a < 0) | (b < 0) << 1 | (c < 0) << 2 | (d < 0) << 3;
      if (code == 0 || code == 15) continue;
      long bottom = e.key_h(i, j), right = e.key_v(i + 1, j), top = e.key_h(i, j + 1), left = e.key_v(i, j);
      auto add = [&](long p, long q) { segments.emplace_back(p, q); };
      switch (code) {
        case 1: case 14: add(left, bottom); break;
        case 2: case 13: add(bottom, right); break;
        case 3: case 12: add(left, right); break;
        case 4: case 11: add(right, top); break;
        case 6: case 9: add(bottom, top); break;
        case 7: case 8: add(left, top); break;
        case 5: case 10: {  // saddle: the mean decides which corners connect
          bool centre_in = 0.25 * (a + b + c + d) < 0;
          bool a_in = code == 5;
          if (centre_in == a_in) { add(left, top); add(bottom, right); }
          else { add(left, bottom); add(right, top); }
          break;
        }
      }
    }
  std::unordered_map<long, std::vector<size_t>> at;
  for (size_t s = 0; s < segments.size(); ++s) {
    at[segments[s].first].push_back(s);
    at[segments[s].second].push_back(s);
  }
  std::vector<bool> used(segments.size(), false);
  std::vector<Polyline> lines;
  auto trace = [&](size_t s0, long start) {
    Polyline line;
    long here = start;
    size_t s = s0;
    double x, y;
    e.point(here, x, y);
    line.x.push_back(x);
    line.y.push_back(y);
    while (true) {
      used[s] = true;
      long next = segments[s].first == here ? segments[s].second : segments[s].first;
      e.point(next, x, y);
      if (next == start) {
        line.closed = true;
        break;
      }
      line.x.push_back(x);
      line.y.push_back(y);
      here = next;
      size_t following = segments.size();
      for (size_t t : at[here])
        if (!used[t]) following = t;
      if (following == segments.size()) break;
      s = following;
    }
    lines.push_back(std::move(line));
  };
  for (auto& [key, list] : at)  // open contours start at an end
    if (list.size() == 1 && !used[list[0]]) trace(list[0], key);
  for (size_t s = 0; s < segments.size(); ++s)
    if (!used[s]) trace(s, segments[s].first);
  return lines;
}

double total_length(const std::vector<Polyline>& lines) {
  double len = 0;
  for (const auto& l : lines) {
    size_t n = l.x.size();
    for (size_t k = 1; k < n; ++k) len += std::hypot(l.x[k] - l.x[k - 1], l.y[k] - l.y[k - 1]);
    if (l.closed && n > 1) len += std::hypot(l.x[0] - l.x[n - 1], l.y[0] - l.y[n - 1]);
  }
  return len;
}

}  // namespace fsiv
