#include "run_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "phase_timer.hpp"
#include "run_file.hpp"
#include "solid_model.hpp"

namespace fsiv {
namespace {

double max_or_zero(const RunFile& r, const std::string& name) {
  double m = 0;
  if (r.has_series(name))
    for (double v : r.series(name)) m = std::max(m, v);
  return m;
}

double last_or_zero(const RunFile& r, const std::string& name) {
  if (!r.has_series(name)) return 0.0;
  auto s = r.series(name);
  return s.empty() ? 0.0 : s.back();
}

}  // namespace

RunFacts read_run_facts(const std::string& path) {
  RunFile r(path);
  if (!r.finished())
    throw std::runtime_error(path + ": the run has not finished (status \"running\"): a .partial file belongs to a run "
                             "that is still going or was killed; compare the RUN.h5 of a run that ended, or "
                             "run it again");
  RunFacts f;
  f.path = path;
  f.backend = r.attribute("solid_backend");
  f.status = r.attribute("status");
  f.reason = r.attribute("stop_reason");
  Hdf5File file(path, Hdf5File::Mode::read);
  f.steps = file.root().double_attribute("steps");
  f.wall_s = file.root().double_attribute("wall_s");
  f.t_final = file.root().double_attribute("t_final");
  const std::string volume_change = solid_series(SolidColumn::volume_change);
  if (r.has_series(volume_change)) {
    for (double v : r.series(volume_change)) f.volume_change_max = std::max(f.volume_change_max, std::fabs(v));
    f.volume_change_final = last_or_zero(r, volume_change);
    f.volume_change_det_final = last_or_zero(r, solid_series(SolidColumn::volume_change_det));
    f.max_velocity_inside_final = last_or_zero(r, solid_series(SolidColumn::max_velocity_inside));
    f.elastic_energy_final = last_or_zero(r, solid_series(SolidColumn::elastic_energy));
  }
  f.kinetic_energy_final = last_or_zero(r, "kinetic_energy");
  f.max_velocity = max_or_zero(r, "max_velocity");
  f.max_stress = max_or_zero(r, solid_series(SolidColumn::max_stress));
  f.max_displacement = max_or_zero(r, solid_series(SolidColumn::max_displacement));
  f.displacement_final = last_or_zero(r, solid_series(SolidColumn::max_displacement));
  f.remeshes = last_or_zero(r, "solid_remeshes");
  f.max_stretch = max_or_zero(r, solid_series(SolidColumn::max_stretch));
  if (r.has_series("dt_stable")) {
    auto dt = r.series("dt"), bound = r.series("dt_stable");
    for (size_t k = 0; k < dt.size() && k < bound.size(); ++k)
      if (std::isfinite(bound[k]) && bound[k] > 0) f.dt_over_stable = std::max(f.dt_over_stable, dt[k] / bound[k]);
  }
  for (const char* p : phase_names) {
    double total = 0;
    std::string name = std::string("phase_") + p + "_s";
    if (r.has_series(name))
      for (double v : r.series(name)) total += v;
    f.phase_s.emplace_back(p, total);
  }
  return f;
}

RunComparison compare_runs(const std::string& pa, const std::string& pb, const std::vector<double>& times,
                           const std::string& line_text) {
  RunFile a(pa), b(pb);
  const Grid& g = a.grid();
  const Grid& gb = b.grid();
  if (g.nx != gb.nx || g.ny != gb.ny || std::fabs(g.x0 - gb.x0) > 1e-12 || std::fabs(g.dx - gb.dx) > 1e-12 ||
      std::fabs(g.y0 - gb.y0) > 1e-12 || std::fabs(g.dy - gb.dy) > 1e-12)
    throw std::runtime_error(pa + " and " + pb + " are on different grids (" + std::to_string(g.nx) + " x " +
                             std::to_string(g.ny) + " and " + std::to_string(gb.nx) + " x " + std::to_string(gb.ny) + ")");
  RunComparison out{read_run_facts(pa), read_run_facts(pb), g.min_spacing(), line_text, {}};
  std::optional<GridLine> line;
  if (!line_text.empty()) line = parse_grid_line(line_text);

  std::vector<std::pair<int, int>> pairs;
  if (times.empty()) {
    auto ta = a.snapshot_times();
    for (size_t k = 0; k < ta.size(); ++k) {
      int kb = b.snapshot_at(ta[k]);
      if (std::fabs(b.snapshot_time(kb) - ta[k]) <= 1e-9 * std::max(1.0, std::fabs(ta[k])))
        pairs.emplace_back(static_cast<int>(k), kb);
    }
  } else {
    for (double t : times) pairs.emplace_back(a.snapshot_at(t), b.snapshot_at(t));
  }
  for (auto [ka, kb] : pairs) {
    ComparedTime c;
    c.t = a.snapshot_time(ka);
    auto phi_a = a.cell_dataset(ka, "solid_phi_s"), phi_b = b.cell_dataset(kb, "solid_phi_s");
    auto vel_a = a.cell_dataset(ka, "velocity_cell", 3), vel_b = b.cell_dataset(kb, "velocity_cell", 3);
    for (const RunFile* r : {&a, &b})
      if ((r == &a ? vel_a : vel_b).empty())
        throw std::runtime_error(r->path() + ": a snapshot has no velocity_cell: the file is damaged");
    const size_t cells = static_cast<size_t>(g.nx) * g.ny;
    std::vector<double> diff(cells), zero(cells, 0.0), w(cells), w_solid(cells, 0.0);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        size_t k = static_cast<size_t>(j) * g.nx + i;
        diff[k] = std::hypot(vel_a.at(3 * k) - vel_b.at(3 * k), vel_a.at(3 * k + 1) - vel_b.at(3 * k + 1));
        w[k] = g.cell_volume(i);
        if (!phi_a.empty() && !phi_b.empty() && phi_a[k] < 0 && phi_b[k] < 0) w_solid[k] = w[k];
      }
    c.velocity_domain = difference_norms(diff, zero, w);
    c.velocity_solid = difference_norms(diff, zero, w_solid);
    if (!phi_a.empty() && !phi_b.empty()) {
      auto ca = zero_contours(g, phi_a), cb = zero_contours(g, phi_b);
      if (!ca.empty() && !cb.empty()) c.interface = interface_distance(ca, cb, g.min_spacing() / 8);
    }
    if (line) {
      StoredField fa = a.field(ka, "u"), fb = b.field(kb, "u");
      auto sa = sample_line(g, fa.location, fa.ni, fa.nj, fa.values, *line);
      auto sb = sample_line(g, fb.location, fb.ni, fb.nj, fb.values, *line);
      std::vector<double> va, vb, wl;
      for (size_t k = 0; k < sa.size(); ++k) {
        va.push_back(sa[k].value);
        vb.push_back(sb.at(k).value);
        wl.push_back(line->axis == 'x' ? g.dy : g.dx);
      }
      c.velocity_line = difference_norms(va, vb, wl);
    }
    out.times.push_back(c);
  }
  return out;
}

}  // namespace fsiv
