#include "line_sample.hpp"

#include <cmath>
#include <stdexcept>

namespace fsiv {

GridLine parse_grid_line(const std::string& text) {
  GridLine line;
  auto eq = text.find('=');
  if (eq != 1 || (text[0] != 'x' && text[0] != 'y' && text[0] != 'r' && text[0] != 'z'))
    throw std::invalid_argument("a line reads x=VALUE or y=VALUE (r=, z= when axisymmetric), not '" + text + "'");
  line.axis = (text[0] == 'x' || text[0] == 'r') ? 'x' : 'y';
  try {
    size_t used = 0;
    line.value = std::stod(text.substr(2), &used);
    if (used != text.size() - 2 || !std::isfinite(line.value)) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("the line '" + text + "' has no finite number after '='");
  }
  return line;
}

std::vector<SamplePoint> sample_line(const Grid& g, Location loc, int ni, int nj,
                                     const std::vector<double>& values, const GridLine& line) {
  bool x_nodes = loc == Location::xface || loc == Location::node;
  bool y_nodes = loc == Location::yface || loc == Location::node;
  auto xs = [&](int i) { return x_nodes ? g.x_node(i) : g.x_cell(i); };
  auto ys = [&](int j) { return y_nodes ? g.y_node(j) : g.y_cell(j); };
  auto at = [&](int i, int j) { return values[static_cast<size_t>(j) * ni + i]; };
  int n_across = line.axis == 'x' ? ni : nj;
  auto pos = [&](int k) { return line.axis == 'x' ? xs(k) : ys(k); };
  double lo = pos(0), hi = pos(n_across - 1);
  double tol = 1e-12 * (hi - lo);
  if (line.value < lo - tol || line.value > hi + tol)
    throw std::invalid_argument("the line " + std::string(1, line.axis) + "=" + std::to_string(line.value) +
                                " lies outside this field's points [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  double s = (line.value - lo) / (pos(1) - pos(0));
  int k = std::min(std::max(static_cast<int>(std::floor(s)), 0), n_across - 2);
  double w = std::min(std::max(s - k, 0.0), 1.0);
  std::vector<SamplePoint> out;
  if (line.axis == 'x') {
    for (int j = 0; j < nj; ++j)
      out.push_back({line.value, ys(j), (1 - w) * at(k, j) + w * at(k + 1, j)});
  } else {
    for (int i = 0; i < ni; ++i)
      out.push_back({xs(i), line.value, (1 - w) * at(i, k) + w * at(i, k + 1)});
  }
  return out;
}

}  // namespace fsiv
