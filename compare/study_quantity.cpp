#include "study_quantity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "damped_oscillation.hpp"
#include "ladder.hpp"
#include "material_point.hpp"

namespace fsiv {

namespace {

const char* grammar =
    "a quantity reads FIELD@x=C, FIELD@y=C (a profile along a line), FIELD:l1|l2|linf[:domain|fluid|solid] (over the "
    "domain), FIELD@(X,Y) (a point), series:NAME[:mean|max|min|amplitude|period|decay][@T0,T1], interface@x=C, "
    "interface@y=C, interface:hausdorff, interface:mean, centroid_x, centroid_y, material_x@(X0,Y0) or "
    "material_y@(X0,Y0)";

double number(const std::string& text, const std::string& whole) {
  const std::optional<double> v = parse_finite(text);
  if (!v) throw std::invalid_argument("'" + whole + "': '" + text + "' is not a number; " + grammar);
  return *v;
}

std::vector<std::string> split_on(const std::string& text, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t k = 0; k <= text.size(); ++k)
    if (k == text.size() || text[k] == sep) {
      parts.push_back(text.substr(start, k - start));
      start = k + 1;
    }
  return parts;
}

bool is_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

/// A field of snapshot k: u, v, p as stored, or a cell dataset.
StoredField field_of(const RunFile& run, int k, const std::string& name) {
  if (name == "u" || name == "v" || name == "p") return run.field(k, name);
  std::vector<double> values = run.cell_dataset(k, name);
  if (values.empty())
    throw std::runtime_error(run.path() + ": snapshot " + std::to_string(k) + " has no field '" + name +
                             "' (u, v, p or a cell dataset such as solid_phi_s)");
  return {Location::cell, run.grid().nx, run.grid().ny, std::move(values)};
}

double point_x(const Grid& g, Location loc, int i) {
  return (loc == Location::xface || loc == Location::node) ? g.x_node(i) : g.x_cell(i);
}
double point_y(const Grid& g, Location loc, int j) {
  return (loc == Location::yface || loc == Location::node) ? g.y_node(j) : g.y_cell(j);
}

double bilinear(const Grid& g, const StoredField& f, double x, double y) {
  auto frac = [](double pos, double first, double step, int n, int& k) {
    if (n < 2) {
      k = 0;
      return 0.0;
    }
    double s = (pos - first) / step;
    k = std::min(std::max(static_cast<int>(std::floor(s)), 0), n - 2);
    return std::min(std::max(s - k, 0.0), 1.0);
  };
  int i = 0, j = 0;
  const double wx = frac(x, point_x(g, f.location, 0), g.dx, f.ni, i);
  const double wy = frac(y, point_y(g, f.location, 0), g.dy, f.nj, j);
  auto at = [&](int a, int b) {
    a = std::min(a, f.ni - 1);
    b = std::min(b, f.nj - 1);
    return f.values[static_cast<size_t>(b) * static_cast<size_t>(f.ni) + static_cast<size_t>(a)];
  };
  return (1 - wy) * ((1 - wx) * at(i, j) + wx * at(i + 1, j)) + wy * ((1 - wx) * at(i, j + 1) + wx * at(i + 1, j + 1));
}

/// The series `name` of a run, with its times, restricted to [t0, t1].
void series_window(const RunFile& run, const QuantitySpec& q, std::vector<double>& t, std::vector<double>& v) {
  if (!run.has_series(q.field))
    throw std::runtime_error(run.path() + " has no series '" + q.field + "' (run_writer.hpp lists them)");
  const std::vector<double> all_t = run.series("t"), all_v = run.series(q.field);
  for (size_t k = 0; k < all_t.size() && k < all_v.size(); ++k) {
    if (q.t0 && all_t[k] < *q.t0 - 1e-12) continue;
    if (q.t1 && all_t[k] > *q.t1 + 1e-12) continue;
    t.push_back(all_t[k]);
    v.push_back(all_v[k]);
  }
  if (t.empty()) throw std::runtime_error(run.path() + ": the series '" + q.field + "' has no point in the window");
}

double series_value(const RunFile& run, const QuantitySpec& q, double time, double& t_read) {
  std::vector<double> t, v;
  series_window(run, q, t, v);
  if (q.reduction.empty()) {
    if (time < 0 || time >= t.back()) {
      t_read = t.back();
      return v.back();
    }
    auto it = std::lower_bound(t.begin(), t.end(), time);
    if (it == t.begin()) {
      t_read = t.front();
      return v.front();
    }
    const size_t k = static_cast<size_t>(it - t.begin());
    const double w = (time - t[k - 1]) / (t[k] - t[k - 1]);
    t_read = time;
    return (1 - w) * v[k - 1] + w * v[k];
  }
  t_read = t.back();
  if (q.reduction == "max") return *std::max_element(v.begin(), v.end());
  if (q.reduction == "min") return *std::min_element(v.begin(), v.end());
  if (q.reduction == "amplitude")
    return 0.5 * (*std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end()));
  if (q.reduction == "mean") {
    if (t.size() < 2) return v.front();
    double sum = 0;
    for (size_t k = 1; k < t.size(); ++k) sum += 0.5 * (v[k] + v[k - 1]) * (t[k] - t[k - 1]);
    return sum / (t.back() - t.front());
  }
  DampedFit fit;
  try {
    fit = fit_damped_cosine(t, v);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(run.path() + ": the series '" + q.field + "': " + e.what());
  }
  return q.reduction == "period" ? 2 * M_PI / fit.omega : fit.decay;
}

}  // namespace

QuantitySpec parse_quantity(const std::string& text) {
  QuantitySpec q;
  q.text = text;
  if (text == "centroid_x" || text == "centroid_y") {
    q.kind = QuantitySpec::Kind::centroid;
    q.field = text.substr(9);
    return q;
  }
  if (text.rfind("interface:", 0) == 0) {
    q.kind = QuantitySpec::Kind::contour;
    q.field = "solid_phi_s";
    q.norm = text.substr(10);
    if (q.norm != "hausdorff" && q.norm != "mean")
      throw std::invalid_argument("'" + text + "': the interface's distance is hausdorff or mean");
    return q;
  }
  if (text.rfind("series:", 0) == 0) {
    q.kind = QuantitySpec::Kind::series;
    std::string rest = text.substr(7), window;
    if (size_t at = rest.find('@'); at != std::string::npos) {
      window = rest.substr(at + 1);
      rest = rest.substr(0, at);
    }
    std::vector<std::string> parts = split_on(rest, ':');
    if (parts.size() > 2 || !is_name(parts[0])) throw std::invalid_argument("'" + text + "': " + grammar);
    q.field = parts[0];
    if (parts.size() == 2) {
      static const std::vector<std::string> reductions{"mean", "max", "min", "amplitude", "period", "decay"};
      if (std::find(reductions.begin(), reductions.end(), parts[1]) == reductions.end())
        throw std::invalid_argument("'" + text + "': unknown reduction '" + parts[1] +
                                    "'; valid: mean, max, min, amplitude, period, decay");
      q.reduction = parts[1];
    }
    if (!window.empty()) {
      std::vector<std::string> ends = split_on(window, ',');
      if (ends.size() != 2) throw std::invalid_argument("'" + text + "': a window reads @T0,T1");
      q.t0 = number(ends[0], text);
      q.t1 = number(ends[1], text);
      if (!(*q.t1 > *q.t0)) throw std::invalid_argument("'" + text + "': the window's end must follow its start");
    }
    return q;
  }
  if (size_t at = text.find('@'); at != std::string::npos) {
    const std::string name = text.substr(0, at), where = text.substr(at + 1);
    if (!is_name(name)) throw std::invalid_argument("'" + text + "': " + grammar);
    q.field = name;
    if (!where.empty() && where.front() == '(') {
      if (where.back() != ')' || name == "interface") throw std::invalid_argument("'" + text + "': " + grammar);
      std::vector<std::string> xy = split_on(where.substr(1, where.size() - 2), ',');
      if (xy.size() != 2) throw std::invalid_argument("'" + text + "': a point reads FIELD@(X,Y)");
      q.kind = QuantitySpec::Kind::point;
      if (name == "material_x" || name == "material_y") {
        q.kind = QuantitySpec::Kind::material;
        q.field = name.substr(9);
      }
      q.x = number(xy[0], text);
      q.y = number(xy[1], text);
      return q;
    }
    q.line = parse_grid_line(where);
    q.kind = name == "interface" ? QuantitySpec::Kind::crossing : QuantitySpec::Kind::line;
    if (q.kind == QuantitySpec::Kind::crossing) q.field = "solid_phi_s";
    return q;
  }
  std::vector<std::string> parts = split_on(text, ':');
  if (parts.size() < 2 || parts.size() > 3 || !is_name(parts[0])) throw std::invalid_argument("'" + text + "': " + grammar);
  q.kind = QuantitySpec::Kind::field_norm;
  q.field = parts[0];
  q.norm = parts[1];
  if (q.norm != "l1" && q.norm != "l2" && q.norm != "linf")
    throw std::invalid_argument("'" + text + "': unknown norm '" + q.norm + "'; valid: l1, l2, linf");
  if (parts.size() == 3) {
    q.region = parts[2];
    if (q.region != "domain" && q.region != "fluid" && q.region != "solid")
      throw std::invalid_argument("'" + text + "': unknown region '" + q.region + "'; valid: domain, fluid, solid");
  }
  return q;
}

Measure measure(const QuantitySpec& q, const RunFile& run, double time) {
  Measure m;
  m.grid = run.grid();
  const Grid& g = m.grid;
  if (q.kind == QuantitySpec::Kind::series) {
    m.value = series_value(run, q, time, m.t);
    return m;
  }
  if (run.snapshot_times().empty()) throw std::runtime_error(run.path() + " has no snapshot");
  const int k = time < 0 ? run.snapshot_at(-1) : run.snapshot_nearest(time);
  m.t = run.snapshot_time(k);
  if (q.kind == QuantitySpec::Kind::material) {
    const std::array<double, 2> at = material_point(run, k, q.x, q.y);
    m.value = q.field == "x" ? at[0] : at[1];
    return m;
  }
  m.field = field_of(run, k, q.field == "x" || q.field == "y" ? "solid_phi_s" : q.field);
  const StoredField& f = m.field;
  switch (q.kind) {
    case QuantitySpec::Kind::point:
      m.value = bilinear(g, f, q.x, q.y);
      return m;
    case QuantitySpec::Kind::centroid: {
      double sum = 0, moment = 0;
      for (int j = 0; j < f.nj; ++j)
        for (int i = 0; i < f.ni; ++i)
          if (f.values[static_cast<size_t>(j) * static_cast<size_t>(f.ni) + static_cast<size_t>(i)] <= 0) {
            const double w = g.cell_volume(i);
            sum += w;
            moment += w * (q.field == "x" ? g.x_cell(i) : g.y_cell(j));
          }
      if (sum == 0) throw std::runtime_error(run.path() + ": no cell inside the solid at t = " + std::to_string(m.t));
      m.value = moment / sum;
      return m;
    }
    case QuantitySpec::Kind::crossing: {
      std::vector<SamplePoint> pts = sample_line(g, f.location, f.ni, f.nj, f.values, q.line);
      auto along = [&](const SamplePoint& p) { return q.line.axis == 'x' ? p.y : p.x; };
      for (size_t n = 1; n < pts.size(); ++n)
        if ((pts[n - 1].value <= 0) != (pts[n].value <= 0)) {
          const double a = pts[n - 1].value, b = pts[n].value;
          m.value = along(pts[n - 1]) + (along(pts[n]) - along(pts[n - 1])) * a / (a - b);
          return m;
        }
      throw std::runtime_error(run.path() + ": the solid's zero level set does not cross " + q.text.substr(10) +
                               " at t = " + std::to_string(m.t));
    }
    case QuantitySpec::Kind::line: {
      std::vector<SamplePoint> pts = sample_line(g, f.location, f.ni, f.nj, f.values, q.line);
      auto along = [&](size_t n) { return q.line.axis == 'x' ? pts[n].y : pts[n].x; };
      for (size_t n = 0; n < pts.size(); ++n) {
        const size_t lo = n == 0 ? 0 : n - 1, hi = std::min(n + 1, pts.size() - 1);
        m.px.push_back(pts[n].x);
        m.py.push_back(pts[n].y);
        m.values.push_back(pts[n].value);
        m.w.push_back(pts.size() > 1 ? std::fabs(along(hi) - along(lo)) / (n == 0 || n + 1 == pts.size() ? 1.0 : 2.0) : 1.0);
      }
      return m;
    }
    case QuantitySpec::Kind::field_norm: {
      StoredField phi;
      if (q.region != "domain") phi = field_of(run, k, "solid_phi_s");
      for (int j = 0; j < f.nj; ++j)
        for (int i = 0; i < f.ni; ++i) {
          const double x = point_x(g, f.location, i), y = point_y(g, f.location, j);
          if (q.region != "domain") {
            const bool inside = bilinear(g, phi, x, y) <= 0;
            if (inside != (q.region == "solid")) continue;
          }
          m.px.push_back(x);
          m.py.push_back(y);
          m.values.push_back(f.values[static_cast<size_t>(j) * static_cast<size_t>(f.ni) + static_cast<size_t>(i)]);
          m.w.push_back(g.dx * g.dy);
        }
      if (m.px.empty()) throw std::runtime_error(run.path() + ": no point of '" + q.field + "' in the " + q.region);
      return m;
    }
    case QuantitySpec::Kind::contour:
      m.contours = zero_contours(g, f.values);
      if (m.contours.empty())
        throw std::runtime_error(run.path() + ": the solid has no zero contour at t = " + std::to_string(m.t));
      return m;
    case QuantitySpec::Kind::series:
    case QuantitySpec::Kind::material:
      break;  // measured above
  }
  return m;
}

double interpolate(const Measure& m, double x, double y) { return bilinear(m.grid, m.field, x, y); }

namespace {

Norms norms_of(const std::vector<double>& e, const std::vector<double>& w) {
  Norms n;
  for (size_t k = 0; k < e.size(); ++k) {
    const double d = std::fabs(e[k]);
    n.l1 += w[k] * d;
    n.l2 += w[k] * d * d;
    n.linf = std::max(n.linf, d);
  }
  n.l2 = std::sqrt(n.l2);
  return n;
}

}  // namespace

Norms profile_difference(const Measure& a, const Measure& b) {
  std::vector<double> e;
  for (size_t k = 0; k < a.px.size(); ++k) e.push_back(a.values[k] - interpolate(b, a.px[k], a.py[k]));
  return norms_of(e, a.w);
}

Norms profile_error(const Measure& a, const ExactField& exact) {
  std::vector<double> e;
  for (size_t k = 0; k < a.px.size(); ++k) e.push_back(a.values[k] - exact(a.px[k], a.py[k], a.t));
  return norms_of(e, a.w);
}

Norms profile_error(const Measure& a, const QuantitySpec& q, const std::vector<std::pair<double, double>>& rows) {
  if (q.kind != QuantitySpec::Kind::line) throw std::invalid_argument("a reference file is for a profile along a line");
  std::vector<double> e;
  const double lo = q.line.axis == 'x' ? a.grid.y0 : a.grid.x0, hi = q.line.axis == 'x' ? a.grid.y1() : a.grid.x1();
  for (const auto& [s, value] : rows) {
    if (s <= lo + 1e-12 * (hi - lo) || s >= hi - 1e-12 * (hi - lo)) continue;  // boundary values are the condition
    const double x = q.line.axis == 'x' ? q.line.value : s, y = q.line.axis == 'x' ? s : q.line.value;
    e.push_back(interpolate(a, x, y) - value);
  }
  if (e.empty()) throw std::invalid_argument("the reference file has no point inside the domain along " + q.text);
  return norms_of(e, std::vector<double>(e.size(), 1.0 / static_cast<double>(e.size())));
}

double measure_distance(const QuantitySpec& q, const Measure& a, const Measure& b, const std::string& norm) {
  if (q.kind != QuantitySpec::Kind::contour) return norm_of(profile_difference(a, b), norm);
  const InterfaceDistance d = interface_distance(a.contours, b.contours, std::min(a.grid.dx, a.grid.dy) / 8);
  return q.norm == "hausdorff" ? d.hausdorff : d.mean;
}

double measure_error(const QuantitySpec& q, const Measure& a, const ExactField& exact, const std::string& norm) {
  if (q.kind != QuantitySpec::Kind::contour) return norm_of(profile_error(a, exact), norm);
  const Grid& g = a.grid;
  const Grid fine(4 * g.nx, 4 * g.ny, g.x0, g.x1(), g.y0, g.y1(), g.coordinates);
  std::vector<double> phi;
  phi.reserve(static_cast<size_t>(fine.nx) * static_cast<size_t>(fine.ny));
  for (int j = 0; j < fine.ny; ++j)
    for (int i = 0; i < fine.nx; ++i) phi.push_back(exact(fine.x_cell(i), fine.y_cell(j), a.t));
  Measure e;  // only its contours are compared
  e.t = a.t;
  e.grid = fine;
  e.contours = zero_contours(fine, phi);
  if (e.contours.empty()) throw std::invalid_argument("the exact level set has no zero contour in the domain");
  return measure_distance(q, a, e, norm);
}

double norm_of(const Norms& n, const std::string& name) {
  if (name == "l1") return n.l1;
  if (name == "l2") return n.l2;
  if (name == "linf") return n.linf;
  throw std::invalid_argument("unknown norm '" + name + "'; valid: l1, l2, linf");
}

}  // namespace fsiv
