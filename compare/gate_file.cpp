#include "gate_file.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "scene.hpp"
#include "scene_table.hpp"
#include "solid_factory.hpp"

namespace fsiv {

const std::vector<std::string>& run_metrics() {
  static const std::vector<std::string> m{"completed",        "blew_up",         "volume_change",  "max_volume_change",
                                          "max_velocity_inside", "max_velocity", "max_stress",     "max_displacement", "displacement",
                                          "max_stretch",      "dt_over_stable",  "remeshes",       "wall_s"};
  return m;
}
const std::vector<std::string>& pair_metrics() {
  static const std::vector<std::string> m{"interface_hausdorff_dx", "interface_mean_dx", "velocity_linf"};
  return m;
}
const std::vector<std::string>& ladder_metrics() {
  static const std::vector<std::string> m{"order", "observed_order", "error", "band", "band_relative", "order_spread"};
  return m;
}
const std::vector<std::string>& pair_ladder_metrics() {
  static const std::vector<std::string> m{"agree", "verdict_band", "verdict_difference"};
  return m;
}

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string resolve_scene(const std::string& scene, const std::string& gate_file) {
  namespace fs = std::filesystem;
  if (fs::path(scene).is_absolute() || fs::exists(scene)) return scene;
  for (fs::path dir = fs::absolute(gate_file).parent_path(); !dir.empty(); dir = dir.parent_path()) {
    if (fs::exists(dir / scene)) return (dir / scene).string();
    if (dir == dir.root_path()) break;
  }
  return scene;
}

}  // namespace

GateLauncher read_gate_launcher(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw SceneError(path, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
  GateLauncher l;
  SceneTable top(root, "", path);
  SceneTable t = top.table("launcher", false);
  if (t.has("launcher")) l.launcher = t.choice("launcher", {"local", "slurm"});
  l.partition = t.string("partition", "");
  l.time = t.string("time", "");
  l.mem = t.string("mem", "");
  l.cpus_per_task = static_cast<int>(t.integer("cpus_per_task", 0));
  if (l.cpus_per_task < 0 || l.cpus_per_task > 256) t.fail("cpus_per_task", "must be in [1, 256]");
  t.finish();
  return l;
}

std::vector<Gate> read_gate_file(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw SceneError(path, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
  for (const auto& [k, v] : root)
    if (k.str() != "gate" && k.str() != "launcher")
      throw SceneError(path, static_cast<long>(v.source().begin.line), std::string(k.str()),
                       "unknown key; a gate file holds [[gate]] tables and an optional [launcher]");
  const toml::array* gates = root["gate"].as_array();
  if (!gates || gates->empty())
    throw SceneError(path, "the file holds no [[gate]] table (each gate is a [[gate]] table: data/gates/ci.toml has examples)");
  std::vector<Gate> out;
  std::set<std::string> names;
  for (const toml::node& node : *gates) {
    const toml::table* t = node.as_table();
    long line = static_cast<long>(node.source().begin.line);
    if (!t) throw SceneError(path, line, "gate", "must be a table ([[gate]])");
    Gate g;
    g.line_number = line;
    auto fail = [&](const std::string& key, const std::string& what) {
      const toml::node* n = t->get(key);
      throw SceneError(path, n ? static_cast<long>(n->source().begin.line) : line, "gate." + key, what);
    };
    auto string = [&](const std::string& key, bool required) -> std::string {
      const toml::node* n = t->get(key);
      if (!n) {
        if (required) fail(key, "is required");
        return "";
      }
      if (!n->is_string()) fail(key, "must be a string");
      return std::string(*n->value<std::string>());
    };
    auto number = [&](const std::string& key) -> std::optional<double> {
      const toml::node* n = t->get(key);
      if (!n) return std::nullopt;
      if (!n->is_number()) fail(key, "must be a number");
      return *n->value<double>();
    };
    static const std::set<std::string> known{"name",  "scene", "backend", "set",  "metric",    "max",
                                             "min",   "ladder", "line",   "norm", "time",      "divide_by",
                                             "refine", "dt",    "quantity", "reference", "order_range", "floor",
                                             "measured", "why"};
    for (const auto& [k, v] : *t)
      if (!known.count(std::string(k.str()))) fail(std::string(k.str()), "unknown key");
    g.name = string("name", true);
    if (!names.insert(g.name).second) fail("name", "'" + g.name + "' names two gates");
    g.scene = string("scene", true);
    g.backend = string("backend", true);
    g.metric = string("metric", true);
    if (const toml::node* s = t->get("set")) {
      const toml::array* a = s->as_array();
      if (!a) fail("set", "must be an array of \"key=value\" strings");
      for (const toml::node& e : *a) {
        if (!e.is_string()) fail("set", "must be an array of \"key=value\" strings");
        g.sets.push_back(std::string(*e.value<std::string>()));
      }
    }
    g.max = number("max");
    g.min = number("min");
    if (!g.max && !g.min) fail("max", "give a bound: max, min or both");
    if (g.max && g.min && *g.min > *g.max) fail("min", "is above max");
    g.measured = number("measured");
    g.why = string("why", false);
    g.divide_by = string("divide_by", false);
    if (!g.divide_by.empty() && !names.count(g.divide_by))
      fail("divide_by", "'" + g.divide_by + "' is not the name of an earlier gate");
    if (!g.divide_by.empty() && g.divide_by == g.name) fail("divide_by", "a gate cannot divide by itself");
    if (const toml::node* l = t->get("ladder")) {
      const toml::array* a = l->as_array();
      if (!a) fail("ladder", "must be an array of levels (cell counts, time steps or values)");
      for (const toml::node& e : *a) {
        if (!e.is_number()) fail("ladder", "must be an array of levels (cell counts, time steps or values)");
        g.ladder.push_back(*e.value<double>());
      }
      if (t->get("refine")) g.refine = string("refine", false);
      g.dt = number("dt").value_or(0.0);
      g.line = string("line", false);
      g.quantity = string("quantity", false);
      if (g.line.empty() == g.quantity.empty()) fail("quantity", "a ladder gate gives one quantity, or a line (u on it)");
      if (t->get("reference")) g.reference = string("reference", false);
      g.norm = t->get("norm") ? string("norm", false) : "l2";
      if (g.norm != "l1" && g.norm != "l2" && g.norm != "linf") fail("norm", "must be l1, l2 or linf");
      g.time = number("time").value_or(0.0);
      g.floor = number("floor").value_or(0.0);
      if (const toml::node* r = t->get("order_range")) {
        const toml::array* ra = r->as_array();
        if (!ra || ra->size() != 2 || !(*ra)[0].is_number() || !(*ra)[1].is_number() ||
            !(*(*ra)[0].value<double>() < *(*ra)[1].value<double>()))
          fail("order_range", "must be [MIN, MAX] with MIN < MAX");
        g.order_range = {*(*ra)[0].value<double>(), *(*ra)[1].value<double>()};
      }
    }
    std::vector<std::string> backends;
    for (const SolidBackend& b : solid_backends()) backends.push_back(b.name());
    backends.insert(backends.end(), {"none", "pair"});
    if (std::find(backends.begin(), backends.end(), g.backend) == backends.end())
      fail("backend", "'" + g.backend + "' is not one of " + joined(backends));
    const auto& valid = !g.ladder.empty() ? (g.backend == "pair" ? pair_ladder_metrics() : ladder_metrics())
                        : g.backend == "pair" ? pair_metrics() : run_metrics();
    if (std::find(valid.begin(), valid.end(), g.metric) == valid.end())
      fail("metric", "'" + g.metric + "' is not one of " + joined(valid) + " for this gate");
    g.scene = resolve_scene(g.scene, path);
    if (!std::filesystem::exists(g.scene)) fail("scene", "no such file: " + g.scene);
    // The scene with the gate's overrides must load, or every run of the gate would stop
    // at once and the gate fail for a reason that is the file's.
    try {
      load_scene(g.scene, g.sets);
    } catch (const SceneError& e) {
      fail(g.sets.empty() ? "scene" : "set", e.what());
    }
    out.push_back(g);
  }
  return out;
}

std::vector<std::string> bound_problems(const Gate& g) {
  std::vector<std::string> out;
  static const std::set<std::string> exact{"completed", "blew_up", "agree"};
  if (exact.count(g.metric)) return out;
  if (!g.measured) {
    out.push_back("no measured value beside its bound");
    return out;
  }
  const double m = *g.measured;
  if ((g.max && m > *g.max) || (g.min && m < *g.min))
    out.push_back(fmt::format("its measured value {:.4g} is outside its own bound", m));
  if (!g.why.empty()) return out;
  if (g.max && !g.min && m >= 0 && *g.max > 10 * m)
    out.push_back(m > 0 ? fmt::format("max {:.3g} is {:.3g} times its measured {:.3g}: tighten it, or say why", *g.max,
                                      *g.max / m, m)
                        : fmt::format("max {:.3g} against a measured 0: say why, or bound it two-sided", *g.max));
  if (g.min && !g.max && *g.min > 0 && *g.min < 0.1 * m)
    out.push_back(fmt::format("min {:.3g} is {:.3g} times below its measured {:.3g}: tighten it, or say why", *g.min,
                              m / std::max(*g.min, 1e-300), m));
  if (g.min && !g.max && *g.min <= 0 && m >= 0)
    out.push_back(fmt::format("min {:.3g} cannot fail for a value that is never negative: bound it above", *g.min));
  return out;
}

}  // namespace fsiv
