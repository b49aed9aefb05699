#include "material_point.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <toml++/toml.h>
#include <vector>

namespace fsiv {

namespace {

/// The bilinear interpolant of a cell-centred field and its gradient, clamped to the cell
/// centres' box.
struct CellBilinear {
  const Grid& g;
  const std::vector<double>& f;

  double at(int i, int j) const { return f[static_cast<size_t>(j) * static_cast<size_t>(g.nx) + static_cast<size_t>(i)]; }

  /// Value and d/dx, d/dy at (x, y).
  std::array<double, 3> operator()(double x, double y) const {
    auto locate = [](double pos, double first, double step, int n, int& k) {
      const double s = std::min(std::max((pos - first) / step, 0.0), static_cast<double>(n - 1));
      k = std::min(static_cast<int>(std::floor(s)), n - 2);
      return s - k;
    };
    int i = 0, j = 0;
    const double a = locate(x, g.x_cell(0), g.dx, g.nx, i), b = locate(y, g.y_cell(0), g.dy, g.ny, j);
    const double f00 = at(i, j), f10 = at(i + 1, j), f01 = at(i, j + 1), f11 = at(i + 1, j + 1);
    return {(1 - a) * (1 - b) * f00 + a * (1 - b) * f10 + (1 - a) * b * f01 + a * b * f11,
            ((1 - b) * (f10 - f00) + b * (f11 - f01)) / g.dx, ((1 - a) * (f01 - f00) + a * (f11 - f10)) / g.dy};
  }
};

std::vector<std::string> body_names(const RunFile& run) {
  std::vector<std::string> names;
  toml::table scene;
  try {
    scene = toml::parse(run.scene());
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(run.path() + ": its scene does not parse: " + std::string(e.description()));
  }
  if (const toml::array* bodies = scene.at_path("solid.bodies").as_array())
    for (const toml::node& b : *bodies)
      if (const toml::table* t = b.as_table())
        if (std::optional<std::string> n = (*t)["name"].value<std::string>()) names.push_back(*n);
  return names;
}

/// SLS: the root of X(x) = X0 near the body, and the body's level set there.
std::optional<std::array<double, 3>> invert_map(const RunFile& run, int k, const std::string& body, double X0,
                                                double Y0) {
  const std::vector<double> mx = run.cell_dataset(k, "sls_" + body + "_X"), my = run.cell_dataset(k, "sls_" + body + "_Y"),
                            phi = run.cell_dataset(k, "sls_" + body + "_phi_s");
  if (mx.empty() || my.empty() || phi.empty()) return std::nullopt;
  const Grid& g = run.grid();
  const double h = std::max(g.dx, g.dy);
  size_t best = mx.size();
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < mx.size(); ++c) {
    const double d = std::hypot(mx[c] - X0, my[c] - Y0);
    if (phi[c] <= 2 * h && d < best_d) {
      best_d = d;
      best = c;
    }
  }
  if (best == mx.size()) return std::nullopt;
  const CellBilinear X{g, mx}, Y{g, my}, P{g, phi};
  double x = g.x_cell(static_cast<int>(best % static_cast<size_t>(g.nx)));
  double y = g.y_cell(static_cast<int>(best / static_cast<size_t>(g.nx)));
  for (int it = 0; it < 50; ++it) {
    const std::array<double, 3> fx = X(x, y), fy = Y(x, y);
    const double rx = fx[0] - X0, ry = fy[0] - Y0;
    if (std::hypot(rx, ry) < 1e-13 * (1 + std::hypot(X0, Y0))) break;
    const double det = fx[1] * fy[2] - fx[2] * fy[1];
    if (!(std::fabs(det) > 0)) return std::nullopt;
    double sx = (fy[2] * rx - fx[2] * ry) / det, sy = (-fy[1] * rx + fx[1] * ry) / det;
    const double step = std::hypot(sx, sy);
    if (step > h) sx *= h / step, sy *= h / step;  // at most a cell a step: the map is piecewise bilinear
    x -= sx;
    y -= sy;
  }
  const double rest = std::hypot(X(x, y)[0] - X0, Y(x, y)[0] - Y0);
  if (!(rest < 1e-9 * (1 + std::hypot(X0, Y0))) || P(x, y)[0] > h) return std::nullopt;
  return std::array<double, 3>{x, y, P(x, y)[0]};
}

/// ZFM: the triangle whose rest positions hold (X0, Y0), mapped to its present nodes.
std::optional<std::array<double, 2>> carry_by_mesh(const RunFile& run, int k, const std::string& body, double X0,
                                                   double Y0) {
  const std::string prefix = "zfm_" + body + "_";
  const std::vector<double> nodes = run.snapshot_dataset(k, prefix + "nodes"),
                            rx = run.snapshot_dataset(k, prefix + "reference_X"),
                            ry = run.snapshot_dataset(k, prefix + "reference_Y"),
                            tri = run.snapshot_dataset(k, prefix + "triangles");
  if (nodes.empty() || rx.empty() || tri.empty()) return std::nullopt;
  if (nodes.size() != 2 * rx.size() || ry.size() != rx.size() || tri.size() % 3 != 0)
    throw std::runtime_error(run.path() + ": the mesh of body '" + body + "' is inconsistent (the file is damaged)");
  const double tol = 1e-12;
  for (size_t t = 0; t < tri.size(); t += 3) {
    const size_t a = static_cast<size_t>(tri[t]), b = static_cast<size_t>(tri[t + 1]), c = static_cast<size_t>(tri[t + 2]);
    if (a >= rx.size() || b >= rx.size() || c >= rx.size())
      throw std::runtime_error(run.path() + ": a triangle of body '" + body + "' names a node it lacks (the file is damaged)");
    const double det = (rx[b] - rx[a]) * (ry[c] - ry[a]) - (rx[c] - rx[a]) * (ry[b] - ry[a]);
    if (det == 0) continue;
    const double lb = ((X0 - rx[a]) * (ry[c] - ry[a]) - (rx[c] - rx[a]) * (Y0 - ry[a])) / det;
    const double lc = ((rx[b] - rx[a]) * (Y0 - ry[a]) - (X0 - rx[a]) * (ry[b] - ry[a])) / det;
    const double la = 1 - lb - lc;
    if (la < -tol || lb < -tol || lc < -tol) continue;
    return std::array<double, 2>{la * nodes[2 * a] + lb * nodes[2 * b] + lc * nodes[2 * c],
                                 la * nodes[2 * a + 1] + lb * nodes[2 * b + 1] + lc * nodes[2 * c + 1]};
  }
  return std::nullopt;
}

}  // namespace

std::array<double, 2> material_point(const RunFile& run, int k, double X0, double Y0) {
  const std::vector<std::string> bodies = body_names(run);
  std::optional<std::array<double, 3>> sls;
  bool any_fields = false;
  for (const std::string& b : bodies) {
    if (std::optional<std::array<double, 2>> p = carry_by_mesh(run, k, b, X0, Y0)) return *p;
    any_fields = any_fields || !run.snapshot_dataset(k, "zfm_" + b + "_nodes").empty() ||
                 !run.cell_dataset(k, "sls_" + b + "_X").empty();
    if (std::optional<std::array<double, 3>> p = invert_map(run, k, b, X0, Y0))
      if (!sls || (*p)[2] < (*sls)[2]) sls = p;
  }
  if (sls) return {(*sls)[0], (*sls)[1]};
  const std::string where = "(" + std::to_string(X0) + ", " + std::to_string(Y0) + ")";
  if (!any_fields)
    throw std::runtime_error(run.path() + ": snapshot " + std::to_string(k) +
                             " has no solid body's map or mesh to track the material point " + where);
  throw std::runtime_error(run.path() + ": no body's rest shape holds the material point " + where + " at snapshot " +
                           std::to_string(k));
}

}  // namespace fsiv
