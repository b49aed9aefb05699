#include "scene.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <toml++/toml.h>
#include <unistd.h>

namespace fsiv {

SceneError::SceneError(const std::string& file, long line, const std::string& key, const std::string& what)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string(" (--set)")) + ": " +
                         (key.empty() ? "" : key + ": ") + what),
      key_(key), line_(line) {}

SceneError::SceneError(const std::string& file, const std::string& what)
    : std::runtime_error(file + ": " + what), line_(0) {}

const std::vector<std::string>& solid_backend_names() {
  static const std::vector<std::string> names{"none", "sls", "zfm"};
  return names;
}

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + v[k];
  return s;
}

long line_of(const toml::node* n) { return n ? static_cast<long>(n->source().begin.line) : 0; }

/// One TOML table being read: remembers which keys were asked for, so that anything
/// left over is reported as unknown.
class Section {
 public:
  Section(const toml::table& table, std::string path, const std::string& file)
      : table_(table), path_(std::move(path)), file_(file) {}

  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  [[noreturn]] void fail(const std::string& k, const std::string& what) const {
    const toml::node* n = table_.get(k);
    throw SceneError(file_, n ? line_of(n) : line_of(&table_), key(k), what);
  }

  const toml::node* get(const std::string& k) {
    seen_.insert(k);
    return table_.get(k);
  }
  bool has(const std::string& k) const { return table_.contains(k); }

  const toml::node& require(const std::string& k) {
    const toml::node* n = get(k);
    if (!n) {
      long line = line_of(&table_);
      throw SceneError(file_, line > 0 ? line : 1, key(k), "required key is missing");
    }
    return *n;
  }

  double number(const toml::node& n, const std::string& k) const {
    if (auto d = n.value_exact<double>()) {
      if (!std::isfinite(*d)) fail(k, "must be a finite number, got " + std::to_string(*d));
      return *d;
    }
    if (auto i = n.value_exact<int64_t>()) return static_cast<double>(*i);
    fail(k, std::string("expected a number, got ") + type_name(n));
  }
  double number(const std::string& k) { return number(require(k), k); }
  double number(const std::string& k, double fallback) {
    const toml::node* n = get(k);
    return n ? number(*n, k) : fallback;
  }
  std::optional<double> optional_number(const std::string& k) {
    const toml::node* n = get(k);
    if (!n) return std::nullopt;
    return number(*n, k);
  }
  long integer(const std::string& k, std::optional<long> fallback = std::nullopt) {
    const toml::node* n = fallback ? get(k) : &require(k);
    if (!n) return *fallback;
    if (auto i = n->value_exact<int64_t>()) return static_cast<long>(*i);
    fail(k, std::string("expected an integer, got ") + type_name(*n));
  }
  bool boolean(const std::string& k, bool fallback) {
    const toml::node* n = get(k);
    if (!n) return fallback;
    if (auto b = n->value_exact<bool>()) return *b;
    fail(k, std::string("expected true or false, got ") + type_name(*n));
  }
  std::string string(const std::string& k, std::optional<std::string> fallback = std::nullopt) {
    const toml::node* n = fallback ? get(k) : &require(k);
    if (!n) return *fallback;
    if (auto s = n->value_exact<std::string>()) return *s;
    fail(k, std::string("expected a string, got ") + type_name(*n));
  }
  std::string choice(const std::string& k, const std::vector<std::string>& allowed,
                     std::optional<std::string> fallback = std::nullopt) {
    std::string s = string(k, fallback);
    for (const auto& a : allowed)
      if (a == s) return s;
    fail(k, "unknown value '" + s + "'; valid: " + join(allowed));
  }
  Expression expression(const std::string& k, std::optional<std::string> fallback = std::nullopt) {
    std::string text = string(k, fallback);
    try {
      return Expression(text);
    } catch (const std::invalid_argument& e) {
      fail(k, e.what());
    }
  }
  std::array<double, 2> pair(const std::string& k) {
    const toml::node& n = require(k);
    const toml::array* a = n.as_array();
    if (!a || a->size() != 2) fail(k, "expected an array of two numbers");
    return {number((*a)[0], k), number((*a)[1], k)};
  }
  std::array<Expression, 2> expression_pair(const std::string& k) {
    const toml::node& n = require(k);
    const toml::array* a = n.as_array();
    if (!a || a->size() != 2 || !(*a)[0].is_string() || !(*a)[1].is_string())
      fail(k, "expected an array of two expression strings");
    try {
      return {Expression(*(*a)[0].value<std::string>()), Expression(*(*a)[1].value<std::string>())};
    } catch (const std::invalid_argument& e) {
      fail(k, e.what());
    }
  }
  std::vector<std::array<double, 2>> pair_list(const std::string& k) {
    const toml::node& n = require(k);
    const toml::array* a = n.as_array();
    if (!a) fail(k, "expected an array of [x, y] pairs");
    std::vector<std::array<double, 2>> out;
    for (const auto& item : *a) {
      const toml::array* p = item.as_array();
      if (!p || p->size() != 2) fail(k, "expected an array of [x, y] pairs");
      out.push_back({number((*p)[0], k), number((*p)[1], k)});
    }
    return out;
  }
  Section table(const std::string& k, bool required) {
    const toml::node* n = required ? &require(k) : get(k);
    static const toml::table empty;
    if (!n) return Section(empty, key(k), file_);
    if (!n->is_table()) fail(k, std::string("expected a table, got ") + type_name(*n));
    return Section(*n->as_table(), key(k), file_);
  }
  std::vector<Section> table_array(const std::string& k, bool required) {
    const toml::node* n = required ? &require(k) : get(k);
    std::vector<Section> out;
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(k, "expected an array of tables ([[" + key(k) + "]])");
    for (size_t i = 0; i < a->size(); ++i) {
      if (!(*a)[i].is_table()) fail(k, "expected an array of tables ([[" + key(k) + "]])");
      out.emplace_back(*(*a)[i].as_table(), key(k) + "." + std::to_string(i), file_);
    }
    return out;
  }
  /// Throws for the first key that no reader asked for.
  void finish() const {
    for (auto&& [k, v] : table_) {
      std::string name(k.str());
      if (!seen_.count(name)) {
        long line = static_cast<long>(k.source().begin.line);
        throw SceneError(file_, line > 0 ? line : line_of(&v), key(name), "unknown key");
      }
    }
  }

  static const char* type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date or time";
    }
  }

 private:
  const toml::table& table_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> seen_;
};

void apply_override(toml::table& root, const std::string& assignment, const std::string& file) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError(file, 0, assignment, "an override reads key=value (e.g. grid.nx=201)");
  std::string path = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", value);  // a bare word is taken as a string
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  toml::node* here = &root;
  for (size_t k = 0; k + 1 < parts.size(); ++k) {
    const std::string& p = parts[k];
    if (auto* t = here->as_table()) {
      if (!t->contains(p)) t->insert_or_assign(p, toml::table{});
      here = t->get(p);
    } else if (auto* a = here->as_array()) {
      size_t idx = 0;
      try {
        idx = std::stoul(p);
      } catch (...) {
        throw SceneError(file, 0, path, "'" + p + "' must be an index into an array");
      }
      if (idx >= a->size()) throw SceneError(file, 0, path, "index " + p + " is past the end of the array");
      here = a->get(idx);
    } else {
      throw SceneError(file, 0, path, "'" + p + "' is not a table");
    }
  }
  const std::string& leaf = parts.back();
  toml::node* v = parsed.get("v");
  if (auto* t = here->as_table()) {
    v->visit([&](auto&& x) { t->insert_or_assign(leaf, x); });
  } else if (auto* a = here->as_array()) {
    size_t idx = std::stoul(leaf);
    if (idx >= a->size()) throw SceneError(file, 0, path, "index past the end of the array");
    v->visit([&](auto&& x) { a->replace(a->cbegin() + static_cast<long>(idx), x); });
  } else {
    throw SceneError(file, 0, path, "cannot set a key inside a value");
  }
}

ShapePtr read_shape(Section s, int depth = 0) {
  static const std::vector<std::string> kinds{"box",     "disk",  "ellipse",      "half_plane", "polygon",
                                              "union",   "intersection", "difference", "expression"};
  std::string type = s.choice("type", kinds);
  ShapePtr shape;
  try {
    if (type == "box") {
      shape = make_box(s.pair("min"), s.pair("max"));
    } else if (type == "disk") {
      shape = make_disk(s.pair("center"), s.number("radius"));
    } else if (type == "ellipse") {
      shape = make_ellipse(s.pair("center"), s.pair("semi_axes"));
    } else if (type == "half_plane") {
      shape = make_half_plane(s.pair("point"), s.pair("normal"));
    } else if (type == "polygon") {
      std::vector<std::array<double, 2>> v;
      v = s.pair_list("vertices");
      shape = make_polygon(v);
    } else if (type == "expression") {
      shape = make_expression_shape(s.expression("value"));
    } else {
      if (depth > 16) s.fail("shapes", "shapes nest too deeply");
      std::vector<ShapePtr> parts;
      for (Section& part : s.table_array("shapes", true)) parts.push_back(read_shape(part, depth + 1));
      ShapeSet op = type == "union" ? ShapeSet::union_of : type == "intersection" ? ShapeSet::intersection_of
                                                                                  : ShapeSet::difference_of;
      shape = make_combination(op, std::move(parts));
    }
  } catch (const std::invalid_argument& e) {
    s.fail("type", e.what());
  }
  s.finish();
  return shape;
}

SideCondition read_side(Section s) {
  SideCondition c;
  std::string type = s.choice("type", boundary_kind_names());
  c.kind = static_cast<BoundaryKind>(
      std::find(boundary_kind_names().begin(), boundary_kind_names().end(), type) - boundary_kind_names().begin());
  if (c.kind == BoundaryKind::moving_wall)
    c.tangential_velocity = s.expression("velocity");
  else if (s.has("velocity"))
    s.fail("velocity", "only a moving_wall takes a velocity");
  s.finish();
  return c;
}

/// The density of the fluid at the deepest grid point of `region` at t = 0: the last fluid
/// whose region holds it, else the background.
/// The cell centres a region holds (negative distance), row by row, and the deepest.
struct CellsInside {
  std::vector<size_t> cells;
  double deepest = std::numeric_limits<double>::infinity(), x = 0, y = 0;
};

CellsInside cells_inside(const Grid& g, const Shape& region) {
  CellsInside in;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double d = region.distance(g.x_cell(i), g.y_cell(j));
      if (d < 0) in.cells.push_back(static_cast<size_t>(j) * g.nx + i);
      if (d < in.deepest) {
        in.deepest = d;
        in.x = g.x_cell(i);
        in.y = g.y_cell(j);
      }
    }
  return in;
}

/// The density of the fluid at a point at the scene's start.
double fluid_density_at(const Scene& sc, double x, double y) {
  double rho = sc.fluids.front().density;
  for (size_t k = 1; k < sc.fluids.size(); ++k)
    if (sc.fluids[k].region && sc.fluids[k].region->distance(x, y) < 0) rho = sc.fluids[k].density;
  return rho;
}

Scene read(const toml::table& root, const std::string& file) {
  Scene sc;
  sc.file = file;
  Section top(root, "", file);

  Section domain = top.table("domain", true);
  std::string coords = domain.choice("coordinates", {"planar", "axisymmetric"}, "planar");
  auto xr = domain.pair("x");
  auto yr = domain.pair("y");
  if (!(xr[1] > xr[0])) domain.fail("x", "needs x[1] > x[0]");
  if (!(yr[1] > yr[0])) domain.fail("y", "needs y[1] > y[0]");
  if (coords == "axisymmetric" && xr[0] < 0) domain.fail("x", "the radius cannot be negative");
  domain.finish();

  Section grid = top.table("grid", true);
  long nx = grid.integer("nx"), ny = grid.integer("ny");
  if (nx < 4) grid.fail("nx", "needs at least 4 cells (got " + std::to_string(nx) + ")");
  if (ny < 4) grid.fail("ny", "needs at least 4 cells (got " + std::to_string(ny) + ")");
  // The fluid alone holds about 3.3 KB a cell (the elastic-wall cavity at 401^2: 531 MB
  // resident; ZFM 2.4 times that): refuse a grid that cannot fit before allocating it.
  {
    const double cells = static_cast<double>(nx) * static_cast<double>(ny), need = 4096.0 * cells;
    const double memory = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
    if (cells > 1e9 || (memory > 0 && need > memory))
      grid.fail(nx >= ny ? "nx" : "ny",
                fmt::format("{} x {} cells would need about {:.3g} GB (some 4 KB a cell); this machine has {:.3g} GB: "
                            "use fewer cells",
                            nx, ny, need / 1e9, memory / 1e9));
  }
  grid.finish();
  sc.grid = Grid(static_cast<int>(nx), static_cast<int>(ny), xr[0], xr[1], yr[0], yr[1],
                 coords == "planar" ? Coordinates::planar : Coordinates::axisymmetric);

  Section boundary = top.table("boundary", true);
  for (Side side : all_sides()) sc.boundary[static_cast<int>(side)] = read_side(boundary.table(to_string(side), true));
  boundary.finish();
  try {
    BoundaryConditions check(sc.grid, sc.boundary);
  } catch (const std::invalid_argument& e) {
    top.fail("boundary", e.what());
  }

  Section physics = top.table("physics", false);
  sc.advection = physics.boolean("advection", true);
  sc.limiter = physics.choice("limiter", {"mc", "none"}, "mc");
  if (physics.has("gravity")) sc.gravity = physics.pair("gravity");
  if (physics.has("forcing")) sc.forcing = physics.expression_pair("forcing");
  physics.finish();

  auto fluids = top.table_array("fluids", true);
  if (fluids.empty()) top.fail("fluids", "at least one [[fluids]] entry is required");
  for (size_t k = 0; k < fluids.size(); ++k) {
    Section& f = fluids[k];
    FluidSpec spec;
    spec.name = f.string("name", "fluid" + std::to_string(k));
    spec.density = f.number("density");
    spec.viscosity = f.number("viscosity");
    if (!(spec.density > 0)) f.fail("density", "must be > 0");
    if (!(spec.viscosity > 0)) f.fail("viscosity", "must be > 0");
    if (k == 0 && f.has("region")) f.fail("region", "the first fluid is the background and has no region");
    if (k > 0) {
      const toml::node& r = f.require("region");
      if (r.is_string()) spec.region = make_expression_shape(f.expression("region"));
      else spec.region = read_shape(f.table("region", true));
    }
    spec.surface_tension = f.number("surface_tension", 0.0);
    if (spec.surface_tension < 0) f.fail("surface_tension", "must be >= 0");
    if (k == 0 && spec.surface_tension > 0)
      f.fail("surface_tension", "belongs to the interface of a later fluid with this background");
    f.finish();
    sc.fluids.push_back(std::move(spec));
  }
  Section interface = top.table("interface", false);
  sc.interface_half_width = interface.number("half_width", 1.5 * sc.grid.min_spacing());
  if (!(sc.interface_half_width > 0)) interface.fail("half_width", "must be > 0");
  sc.reinit_every = static_cast<int>(interface.integer("reinit_every", 2));
  if (sc.reinit_every < 0) interface.fail("reinit_every", "must be >= 0 (0: never)");
  sc.reinit_iterations = static_cast<int>(interface.integer("reinit_iterations", 4));
  if (sc.reinit_iterations < 1) interface.fail("reinit_iterations", "must be >= 1");
  sc.subcell_fix = interface.boolean("subcell_fix", false);
  sc.reinit_tolerance = interface.number("reinit_tolerance", 0.0);
  if (!(sc.reinit_tolerance >= 0)) interface.fail("reinit_tolerance", "must be >= 0 (0: on every scheduled step)");
  sc.curvature = interface.choice("curvature", {"zero_contour", "cell"}, "zero_contour");
  interface.finish();

  Section prescribed = top.table("prescribed", false);
  if (prescribed.has("u") || prescribed.has("v"))
    sc.prescribed_velocity = std::array<Expression, 2>{prescribed.expression("u"), prescribed.expression("v")};
  prescribed.finish();
  if (sc.prescribed_velocity && sc.fluids.size() < 2 && !top.has("solid"))
    top.fail("prescribed", "a prescribed velocity moves interfaces: the scene needs a second fluid or a solid");

  Section initial = top.table("initial", false);
  sc.initial_u = initial.expression("u", "0");
  sc.initial_v = initial.expression("v", "0");
  initial.finish();

  Section time = top.table("time", true);
  sc.t_start = time.number("start", 0.0);
  sc.t_end = time.number("end");
  if (sc.t_end < 0) time.fail("end", "the end time cannot be negative");
  if (!(sc.t_end > sc.t_start)) time.fail("end", "must be after time.start");
  sc.dt_fixed = time.optional_number("dt");
  if (sc.dt_fixed && !(*sc.dt_fixed > 0)) time.fail("dt", "must be > 0");
  sc.cfl = time.number("cfl", 1.0);
  if (!(sc.cfl > 0 && sc.cfl <= 1.0)) time.fail("cfl", "must be in (0, 1]: it multiplies the eq. (29) bound");
  sc.viscous_scheme = time.choice("viscous_scheme", {"crank_nicolson", "backward_euler"}, "crank_nicolson");
  sc.dt_max = time.number("dt_max", 0.0);
  if (sc.dt_max < 0) time.fail("dt_max", "must be >= 0");
  sc.steady_tol = time.number("steady_tol", 0.0);
  if (sc.steady_tol < 0) time.fail("steady_tol", "must be >= 0");
  sc.max_steps = time.integer("max_steps", 0);
  if (sc.max_steps < 0) time.fail("max_steps", "must be >= 0");
  bool bounded = sc.advection || sc.gravity || sc.forcing || sc.fluids.size() > 1 || sc.prescribed_velocity;
  Section solid = top.table("solid", false);
  sc.solid_backend = solid.choice("backend", solid_backend_names(), "none");
  sc.solid_coupling = solid.choice("coupling", {"conservative", "split"}, "conservative");
  sc.zfm.mesh_size = solid.number("mesh_size", 0.5);
  if (!(sc.zfm.mesh_size >= 0.25 && sc.zfm.mesh_size <= 8)) solid.fail("mesh_size", "must be in [0.25, 8] fluid spacings");
  sc.zfm.min_angle = solid.number("mesh_min_angle", 20.0);
  if (!(sc.zfm.min_angle > 0 && sc.zfm.min_angle <= 30))
    solid.fail("mesh_min_angle", "must be in (0, 30] degrees (the mesher's guaranteed range)");
  sc.zfm.volume_correction = solid.boolean("volume_correction", true);
  sc.zfm.remesh = solid.boolean("remesh", true);
  sc.zfm.remesh_quality = solid.number("remesh_quality", 0.3);
  if (!(sc.zfm.remesh_quality > 0 && sc.zfm.remesh_quality < 1)) solid.fail("remesh_quality", "must be in (0, 1)");
  sc.zfm.fold_stretch = solid.number("fold_stretch", 20.0);
  if (!(sc.zfm.fold_stretch == 0 || (sc.zfm.fold_stretch > 1 && sc.zfm.fold_stretch < 100)))
    solid.fail("fold_stretch", "must be 0 (off) or in (1, 100): 100 stops the run (a torn solid)");
  if (solid.has("velocity_extension"))
    solid.fail("velocity_extension", "is gone: ZFM's boundary nodes read the velocity extended from phi_s < 0, as "
                                     "\"interface\" did; \"core\" let the stiff wall's vibration grow (zfm_solid.hpp)");
  sc.zfm.transfer = solid.choice("transfer", {"stress", "spread"}, "spread");
  // Which body holds each cell centre: bodies may touch, but not overlap (the coupling
  // takes each cell's stress from one body).
  std::vector<int> owner(static_cast<size_t>(sc.grid.nx) * sc.grid.ny, -1);
  for (Section& b : solid.table_array("bodies", sc.solid_backend != "none")) {
    SolidBodySpec body;
    body.name = b.string("name", "solid" + std::to_string(sc.solid_bodies.size()));
    const toml::node& r = b.require("region");
    body.region = r.is_string() ? make_expression_shape(b.expression("region")) : read_shape(b.table("region", true));
    body.shear_modulus = b.number("shear_modulus");
    if (!(body.shear_modulus > 0)) b.fail("shear_modulus", "must be > 0");
    body.reference_refinement = static_cast<int>(b.integer("reference_refinement", 4));
    if (body.reference_refinement < 1) b.fail("reference_refinement", "must be >= 1");
    body.band_cells = static_cast<int>(b.integer("band_cells", 20));
    if (body.band_cells < 2) b.fail("band_cells", "must be >= 2");
    body.extend_from = b.choice("extend_from", {"interface", "core"}, "interface");
    body.tracked_outside = b.number("tracked_outside", 0.7);
    if (!(body.tracked_outside >= 0 && body.tracked_outside <= 0.5 * body.band_cells))
      b.fail("tracked_outside", "must be in [0, band_cells / 2] (cells outside the interface)");
    // The fit must stay inside the band the velocity is extended over: SLS's band_cells,
    // ZFM's 3 cells (fitted 3 or 5 cells out, ZFM's nodes read the fluid's shear beyond the
    // extension and the cavity wall crept). ZFM fits by default with the spread transfer;
    // with the stress transfer, the paper's ZFM, it does not (zfm_solid.hpp).
    const bool zfm = sc.solid_backend == "zfm";
    const double fit_default = !zfm ? 5.0 : sc.zfm.transfer == "spread" ? 2.0 : 0.0;
    const double fit_max = zfm ? 2.0 : body.band_cells;
    body.divergence_free_outside = b.number("divergence_free_outside", fit_default);
    if (!(body.divergence_free_outside == 0 ||
          (body.divergence_free_outside >= 1 && body.divergence_free_outside <= fit_max)))
      b.fail("divergence_free_outside", std::string("must be 0 (off) or in ") + (zfm ? "[1, 2] with zfm" : "[1, band_cells]") +
                                            " (cells outside the interface)");
    body.volume_correction = b.boolean("volume_correction", true);
    const CellsInside in = cells_inside(sc.grid, *body.region);
    if (in.cells.empty())
      b.fail("region", "the body holds no cell centre: it lies outside the domain or is thinner than a cell");
    for (size_t c : in.cells) {
      int& o = owner[c];
      if (o >= 0)
        b.fail("region", fmt::format("overlaps body '{}' (at x = {:.6g}, y = {:.6g}): bodies may touch but not overlap",
                                     sc.solid_bodies[static_cast<size_t>(o)].name, sc.grid.x_cell(static_cast<int>(c % sc.grid.nx)),
                                     sc.grid.y_cell(static_cast<int>(c / sc.grid.nx))));
      o = static_cast<int>(sc.solid_bodies.size());
    }
    body.density = fluid_density_at(sc, in.x, in.y);
    b.finish();
    sc.solid_bodies.push_back(std::move(body));
  }
  if (sc.solid_backend != "none" && sc.solid_bodies.empty())
    solid.fail("bodies", "a solid back-end needs at least one [[solid.bodies]] entry");
  solid.finish();
  bounded = bounded || sc.solid_backend != "none";
  if (!bounded && !sc.dt_fixed && sc.dt_max == 0)
    time.fail("dt", "no term of eq. (29) bounds the step of this scene (Stokes, no force, no solid): set time.dt or time.dt_max");
  time.finish();

  Section output = top.table("output", false);
  sc.output_interval = output.number("interval", 0.0);
  if (sc.output_interval < 0) output.fail("interval", "must be >= 0");
  sc.output_restart = output.boolean("restart", true);
  output.finish();

  Section watchdog = top.table("watchdog", false);
  sc.max_velocity = watchdog.number("max_velocity", 1e6);
  if (!(sc.max_velocity > 0)) watchdog.fail("max_velocity", "must be > 0");
  watchdog.finish();

  for (Section& r : top.table_array("reference", false)) {
    ReferenceProfile ref;
    ref.field = r.choice("field", {"u", "v"});
    ref.line = r.string("line");
    if (ref.line.size() < 3 || (ref.line[0] != 'x' && ref.line[0] != 'y') || ref.line[1] != '=')
      r.fail("line", "expected x=VALUE or y=VALUE");
    ref.file = r.string("file");
    ref.scale = r.number("scale", 1.0);
    ref.rms_max = r.optional_number("rms_max");
    r.finish();
    sc.references.push_back(ref);
  }
  top.finish();

  std::ostringstream os;
  os << root;
  sc.resolved = os.str();
  return sc;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw SceneError(name, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(root, o, name);
  Scene sc = read(root, name);
  return sc;
}

Scene load_scene_text(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  Scene sc = parse_scene(text, path, overrides);
  // Reference files are named relative to the repository data/ folder or the scene.
  for (auto& ref : sc.references) {
    if (!ref.file.empty() && ref.file[0] == '/') continue;
    std::string dir = path.substr(0, path.find_last_of('/') + 1);
    for (std::string candidate : {dir + ref.file, dir + "../" + ref.file, dir + "../../" + ref.file, ref.file}) {
      if (std::ifstream(candidate)) {
        ref.file = std::filesystem::path(candidate).lexically_normal().string();
        break;
      }
    }
  }
  return sc;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw SceneError(path, "cannot read the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_scene_text(ss.str(), path, overrides);
}

}  // namespace fsiv
