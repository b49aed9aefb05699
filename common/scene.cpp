#include "scene.hpp"

#include "scene_table.hpp"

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


namespace {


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

ShapePtr read_shape(SceneTable s, int depth = 0) {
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
      for (SceneTable& part : s.table_array("shapes", true)) parts.push_back(read_shape(part, depth + 1));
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

SideCondition read_side(SceneTable s) {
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

/// A key left over in a table of the solid: another back-end's, or unknown. `where` is the
/// table's path, `own` the back-end whose table it is ("" for [solid] or a body itself),
/// `keys` each reader's keys at that level.
std::function<std::string(const std::string&)> explain_solid_key(const std::string& where, const std::string& own,
                                                                  const std::vector<std::set<std::string>>& keys,
                                                                  const SolidSettingsReaders& solids) {
  return [=, &keys, &solids](const std::string& key) -> std::string {
    std::vector<std::string> owners, paths;
    for (size_t r = 0; r < solids.size(); ++r)
      if (keys[r].count(key)) {
        owners.push_back(solids[r].backend);
        paths.push_back(where + "." + solids[r].backend + "." + key);
      }
    if (owners.empty()) return "";
    auto list = [](const std::vector<std::string>& v, const char* last) {
      std::string out;
      for (size_t k = 0; k < v.size(); ++k) out += (k == 0 ? "" : k + 1 == v.size() ? last : ", ") + v[k];
      return out;
    };
    return "a key of the " + list(owners, " and ") + (owners.size() > 1 ? " back-ends" : " back-end") +
           (own.empty() ? "" : ", not of " + own) + ": write it as " + list(paths, " or ");
  };
}

/// [solid]: the shared keys, every back-end's own tables (each read and checked), and the
/// bodies. The scene keeps the settings of solid.backend's back-end.
void read_solid(SceneTable& solid, const SolidSettingsReaders& solids, Scene& sc) {
  std::vector<std::string> names{"none"};
  for (const auto& r : solids) names.push_back(r.backend);
  sc.solid_backend = solid.choice("backend", names, "none");
  sc.solid_coupling = solid.choice("coupling", {"conservative", "split"}, "conservative");
  const toml::table nothing;
  std::vector<SolidSettingsPtr> own(solids.size());
  std::vector<std::set<std::string>> solid_keys(solids.size()), body_keys(solids.size());
  std::vector<SceneTable> tables;
  for (size_t r = 0; r < solids.size(); ++r) {
    tables.push_back(solid.table(solids[r].backend, false));
    own[r] = solids[r].read_solid(tables[r], sc);
    if (solids[r].backend == sc.solid_backend) sc.solid_settings = own[r];
    // The keys a reader reads: those it asks of an empty table.
    SceneTable none(nothing, "", sc.file), body_none(nothing, "", sc.file);
    solids[r].read_solid(none, sc);
    solids[r].read_body(body_none, sc, *own[r]);
    solid_keys[r] = none.asked();
    body_keys[r] = body_none.asked();
  }
  for (size_t r = 0; r < solids.size(); ++r)
    tables[r].finish(explain_solid_key("solid", solids[r].backend, solid_keys, solids));
  // Which body holds each cell centre: bodies may touch, but not overlap (the coupling
  // takes each cell's stress from one body).
  std::vector<int> owner(static_cast<size_t>(sc.grid.nx) * sc.grid.ny, -1);
  for (SceneTable& b : solid.table_array("bodies", sc.solid_backend != "none")) {
    SolidBodySpec body;
    body.name = b.string("name", "solid" + std::to_string(sc.solid_bodies.size()));
    const toml::node& r = b.require("region");
    body.region = r.is_string() ? make_expression_shape(b.expression("region")) : read_shape(b.table("region", true));
    body.shear_modulus = b.number("shear_modulus");
    if (!(body.shear_modulus > 0)) b.fail("shear_modulus", "must be > 0");
    for (size_t k = 0; k < solids.size(); ++k) {
      SceneTable t = b.table(solids[k].backend, false);
      SolidSettingsPtr s = solids[k].read_body(t, sc, *own[k]);
      t.finish(explain_solid_key(b.path(), solids[k].backend, body_keys, solids));
      if (solids[k].backend == sc.solid_backend) body.settings = s;
    }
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
    b.finish(explain_solid_key(b.path(), "", body_keys, solids));
    sc.solid_bodies.push_back(std::move(body));
  }
  if (sc.solid_backend != "none" && sc.solid_bodies.empty())
    solid.fail("bodies", "a solid back-end needs at least one [[solid.bodies]] entry");
  solid.finish(explain_solid_key("solid", "", solid_keys, solids));
}

Scene read(const toml::table& root, const std::string& file, const SolidSettingsReaders& solids) {
  Scene sc;
  sc.file = file;
  SceneTable top(root, "", file);

  SceneTable domain = top.table("domain", true);
  std::string coords = domain.choice("coordinates", {"planar", "axisymmetric"}, "planar");
  auto xr = domain.pair("x");
  auto yr = domain.pair("y");
  if (!(xr[1] > xr[0])) domain.fail("x", "needs x[1] > x[0]");
  if (!(yr[1] > yr[0])) domain.fail("y", "needs y[1] > y[0]");
  if (coords == "axisymmetric" && xr[0] < 0) domain.fail("x", "the radius cannot be negative");
  domain.finish();

  SceneTable grid = top.table("grid", true);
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

  SceneTable boundary = top.table("boundary", true);
  for (Side side : all_sides()) sc.boundary[static_cast<int>(side)] = read_side(boundary.table(to_string(side), true));
  boundary.finish();
  try {
    BoundaryConditions check(sc.grid, sc.boundary);
  } catch (const std::invalid_argument& e) {
    top.fail("boundary", e.what());
  }

  SceneTable physics = top.table("physics", false);
  sc.advection = physics.boolean("advection", true);
  sc.limiter = physics.choice("limiter", {"mc", "none"}, "mc");
  if (physics.has("gravity")) sc.gravity = physics.pair("gravity");
  if (physics.has("forcing")) sc.forcing = physics.expression_pair("forcing");
  physics.finish();

  auto fluids = top.table_array("fluids", true);
  if (fluids.empty()) top.fail("fluids", "at least one [[fluids]] entry is required");
  for (size_t k = 0; k < fluids.size(); ++k) {
    SceneTable& f = fluids[k];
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
  SceneTable interface = top.table("interface", false);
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

  SceneTable prescribed = top.table("prescribed", false);
  if (prescribed.has("u") || prescribed.has("v"))
    sc.prescribed_velocity = std::array<Expression, 2>{prescribed.expression("u"), prescribed.expression("v")};
  prescribed.finish();
  if (sc.prescribed_velocity && sc.fluids.size() < 2 && !top.has("solid"))
    top.fail("prescribed", "a prescribed velocity moves interfaces: the scene needs a second fluid or a solid");

  SceneTable initial = top.table("initial", false);
  sc.initial_u = initial.expression("u", "0");
  sc.initial_v = initial.expression("v", "0");
  initial.finish();

  SceneTable time = top.table("time", true);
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
  SceneTable solid = top.table("solid", false);
  read_solid(solid, solids, sc);
  bounded = bounded || sc.solid_backend != "none";
  if (!bounded && !sc.dt_fixed && sc.dt_max == 0)
    time.fail("dt", "no term of eq. (29) bounds the step of this scene (Stokes, no force, no solid): set time.dt or time.dt_max");
  time.finish();

  SceneTable output = top.table("output", false);
  sc.output_interval = output.number("interval", 0.0);
  if (sc.output_interval < 0) output.fail("interval", "must be >= 0");
  sc.output_restart = output.boolean("restart", true);
  output.finish();

  SceneTable watchdog = top.table("watchdog", false);
  sc.max_velocity = watchdog.number("max_velocity", 1e6);
  if (!(sc.max_velocity > 0)) watchdog.fail("max_velocity", "must be > 0");
  watchdog.finish();

  for (SceneTable& r : top.table_array("reference", false)) {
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

Scene parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
                  const SolidSettingsReaders& solids) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw SceneError(name, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(root, o, name);
  Scene sc = read(root, name, solids);
  return sc;
}

Scene load_scene_text(const std::string& text, const std::string& path, const std::vector<std::string>& overrides,
                      const SolidSettingsReaders& solids) {
  Scene sc = parse_scene(text, path, overrides, solids);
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

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides, const SolidSettingsReaders& solids) {
  std::ifstream in(path);
  if (!in) throw SceneError(path, "cannot read the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_scene_text(ss.str(), path, overrides, solids);
}

}  // namespace fsiv
