// Bad input, table-driven: each row is a command line, the exit code it must give, words
// its message must contain, and the rule that a rejected run leaves no file behind.
// Rows reach a shipped scene at its own size (or 16 x 16 with five steps) through --set,
// scene and gate files written here, and run files of a short run, some damaged here.
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>

#include "catch.hpp"
#include "cli.hpp"
#include "run_file.hpp"
#include "test_support.hpp"

using namespace fsiv;
namespace fs = std::filesystem;

namespace {

struct Row {
  const char* what;
  std::vector<std::string> args;  ///< after "fsiv"; DIR stands for the row's folder
  int code;
  std::string message;  ///< a regex the message (stderr, or stdout on success) must match
};

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

/// Runs one row in its own folder, holding `inputs` (name, text); returns stderr + stdout.
std::string run_row(const Row& row, const std::string& dir, int& code) {
  std::vector<std::string> args;
  for (std::string a : row.args) {
    for (size_t at; (at = a.find("DIR")) != std::string::npos;) a.replace(at, 3, dir);
    args.push_back(a);
  }
  std::string err;
  const std::string out = test::capture(args, code, err);
  return err + out;
}

/// The shipped soft disk in shear (disk_soft_shear.toml) with its body's region table
/// given instead of the disk.
std::string soft_disk_with_region(const std::string& region) {
  std::ifstream in(test::scene_path("disk_soft_shear"));
  std::stringstream ss;
  ss << in.rdbuf();
  return std::regex_replace(ss.str(), std::regex(R"(region = \{[^\n]*\})"), "region = { " + region + " }",
                            std::regex_constants::format_first_only);
}

/// "[x, y]" with enough digits that a polygon's vertices stay distinct.
std::string fmt_pair(double x, double y) {
  std::ostringstream os;
  os.precision(12);
  os << "[" << x << ", " << y << "]";
  return os.str();
}

/// Copies the run file `from` to `to` and damages it there with the HDF5 C API.
void damage_copy(const std::string& from, const std::string& to, const std::function<void(hid_t)>& damage) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  hid_t file = H5Fopen(to.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(file >= 0);
  damage(file);
  H5Fclose(file);
}

/// Replaces dataset `name` of snapshot 000000 with 10 doubles.
void shorten(hid_t file, const std::string& name) {
  const std::string path = "/snapshots/000000/" + name;
  REQUIRE(H5Ldelete(file, path.c_str(), H5P_DEFAULT) >= 0);
  const hsize_t n = 10;
  const std::vector<double> ten(n, 0.0);
  hid_t space = H5Screate_simple(1, &n, nullptr);
  hid_t set = H5Dcreate2(file, path.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, ten.data());
  H5Dclose(set);
  H5Sclose(space);
}

/// The text of one [[gate]] on the scene, with extra lines.
std::string gate_text(const std::string& scene, const std::string& lines) {
  return "[[gate]]\nname = \"g\"\nscene = \"" + scene + "\"\n" + lines;
}

}  // namespace

TEST_CASE("Bad input: every row exits with its code, names what is wrong and leaves no file", "[cli]") {
  const std::string cavity = test::scene_path("cavity_elastic_wall"), pair = test::scene_path("two_disks_shear");
  const std::string vortex = test::scene_path("taylor_green");
  auto run16 = [&](const std::string& scene, std::vector<std::string> sets) {
    std::vector<std::string> a{"run", scene, "--out", "DIR/run.h5", "--set", "grid.nx=16", "--set", "grid.ny=16",
                               "--set", "time.max_steps=5"};
    for (auto& s : sets) a.insert(a.end(), {"--set", s});
    return a;
  };
  // A valid short run, for the rows on run files.
  const std::string good_dir = test::scratch_dir("bad_input_good");
  REQUIRE(cli_main({"run", vortex, "--out", good_dir + "/good.h5", "--set", "grid.nx=16", "--set", "grid.ny=16",
                    "--set", "time.max_steps=4", "--set", "output.interval=0", "--quiet"}) == exit_ok);
  const std::string good = good_dir + "/good.h5";
  // Run files that are damaged, unfinished, on another grid, or not run files at all.
  REQUIRE(cli_main({"run", vortex, "--out", good_dir + "/good24.h5", "--set", "grid.nx=24", "--set", "grid.ny=16",
                    "--set", "time.max_steps=2", "--set", "output.interval=0", "--quiet"}) == exit_ok);
  damage_copy(good, good_dir + "/unfinished.h5.partial", [](hid_t f) {
    REQUIRE(H5Adelete(f, "stop_reason") >= 0);
  });
  damage_copy(good, good_dir + "/short_velocity.h5", [](hid_t f) { shorten(f, "velocity_cell"); });
  damage_copy(good, good_dir + "/short_u.h5", [](hid_t f) { shorten(f, "u_xface"); });
  H5Fclose(H5Fcreate((good_dir + "/empty.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  // Gate files with one bad entry each.
  auto gate_file = [&](const std::string& name, const std::string& lines) {
    std::ofstream(good_dir + "/" + name) << gate_text(vortex, lines);
    return good_dir + "/" + name;
  };
  const std::string bound = "backend = \"none\"\nmetric = \"completed\"\nmin = 1\n";
  const std::string gate_set = gate_file("set.toml", bound + "set = [\"grid.nx=-3\"]\n");
  const std::string gate_metric = gate_file("metric.toml", "backend = \"none\"\nmetric = \"speed\"\nmax = 1\n");
  const std::string gate_backend = gate_file("backend.toml", "backend = \"sps\"\nmetric = \"completed\"\nmin = 1\n");
  const std::string gate_bounds = gate_file("bounds.toml", "backend = \"none\"\nmetric = \"completed\"\nmin = 2\nmax = 1\n");
  const std::string gate_unbounded = gate_file("unbounded.toml", "backend = \"none\"\nmetric = \"completed\"\n");
  const std::string gate_ladder = gate_file("ladder.toml", "backend = \"sls\"\nmetric = \"order\"\nladder = [16, 32, 64]\nmin = 1\n");
  std::ofstream(good_dir + "/noscene.toml")
      << "[[gate]]\nname = \"g\"\nscene = \"no_such_scene.toml\"\n" << bound;
  const std::string gate_noscene = good_dir + "/noscene.toml";
  // A bow-tie polygon and a scene whose body is one.
  const std::string bowtie =
      soft_disk_with_region(R"(type = "polygon", vertices = [[0.3, 0.3], [0.7, 0.7], [0.7, 0.3], [0.3, 0.7]])");
  std::vector<Row> rows{
      // Sizes that cannot fit: refused before anything is allocated.
      {"a grid of 2e8 rows", {"run", cavity, "--out", "DIR/run.h5", "--set", "grid.ny=200000000"}, exit_bad_input,
       R"(grid\.ny: 101 x 200000000 cells would need about .* GB.*use fewer cells)"},
      {"a grid of 1.2e8 columns", {"run", cavity, "--out", "DIR/run.h5", "--set", "grid.nx=123456789"}, exit_bad_input,
       R"(grid\.nx: 123456789 x 101 cells .* GB)"},
      // Every number is finite.
      {"time.end = inf", run16(cavity, {"time.end=inf"}), exit_bad_input, R"(time\.end: must be a finite number)"},
      {"time.end = nan", run16(cavity, {"time.end=nan"}), exit_bad_input, R"(time\.end: must be a finite number)"},
      {"density = inf", run16(cavity, {"fluids.0.density=inf"}), exit_bad_input, R"(fluids\.0\.density: must be a finite)"},
      {"viscosity = inf", run16(cavity, {"fluids.0.viscosity=inf"}), exit_bad_input, R"(fluids\.0\.viscosity: must be a finite)"},
      {"output.interval = nan", run16(cavity, {"output.interval=nan"}), exit_bad_input, R"(output\.interval: must be a finite)"},
      {"time.dt_max = nan", run16(cavity, {"time.dt_max=nan"}), exit_bad_input, R"(time\.dt_max: must be a finite)"},
      {"half_width = inf", run16(cavity, {"interface.half_width=inf"}), exit_bad_input, R"(interface\.half_width: must be a finite)"},
      {"time.cfl = nan", run16(cavity, {"time.cfl=nan"}), exit_bad_input, R"(time\.cfl: must be a finite)"},
      {"time.start = -inf", run16(cavity, {"time.start=-inf"}), exit_bad_input, R"(time\.start: must be a finite)"},
      {"time.dt = inf", run16(cavity, {"time.dt=inf"}), exit_bad_input, R"(time\.dt: must be a finite)"},
      {"watchdog = inf", run16(cavity, {"watchdog.max_velocity=inf"}), exit_bad_input, R"(watchdog\.max_velocity: must be a finite)"},
      {"shear modulus = inf", run16(cavity, {"solid.bodies.0.shear_modulus=inf"}), exit_bad_input,
       R"(solid\.bodies\.0\.shear_modulus: must be a finite)"},
      {"a domain to inf", run16(cavity, {"domain.x=[0.0, inf]"}), exit_bad_input, R"(domain\.x: must be a finite)"},
      {"gravity nan", run16(cavity, {"physics.gravity=[0.0, nan]"}), exit_bad_input, R"(physics\.gravity: must be a finite)"},
      {"a disk's radius inf", run16(pair, {"solid.bodies.0.region.radius=inf"}), exit_bad_input,
       R"(solid\.bodies\.0\.region\.radius: must be a finite)"},
      {"a disk's centre nan", run16(pair, {"solid.bodies.0.region.center=[nan, 0.5]"}), exit_bad_input,
       R"(solid\.bodies\.0\.region\.center: must be a finite)"},
      // Bodies that cannot be meshed or mapped.
      {"a body outside the domain", run16(cavity, {"solid.bodies.0.region.point=[0.0, -5.0]"}), exit_bad_input,
       R"(solid\.bodies\.0\.region: the body holds no cell centre: it lies outside the domain)"},
      {"a disk outside the domain", run16(pair, {"solid.bodies.0.region.center=[5.0, 5.0]"}), exit_bad_input,
       R"(solid\.bodies\.0\.region: the body holds no cell centre)"},
      {"a disk thinner than a cell", run16(pair, {"solid.bodies.0.region.radius=0.001"}), exit_bad_input,
       R"(thinner than a cell)"},
      {"two overlapping bodies", {"run", pair, "--out", "DIR/run.h5", "--set", "solid.bodies.1.region.center=[0.8, 0.45]",
                                  "--set", "time.max_steps=2"},
       exit_bad_input, R"(solid\.bodies\.1\.region: overlaps body 'lower' .*bodies may touch but not overlap)"},
      {"a self-intersecting polygon", {"run", "DIR/bowtie.toml", "--out", "DIR/run.h5"}, exit_bad_input,
       R"(bowtie\.toml:\d+: solid\.bodies\.0\.region\.type: edges 0 and 2 of the polygon cross)"},
      // Outputs that would destroy an input.
      {"--out the scene itself", {"run", "DIR/bowtie.toml", "--out", "DIR/bowtie.toml"}, exit_bad_input,
       R"(would overwrite the scene file)"},
      // Sampling a run file.
      {"sample --line x=nan", {"sample", good, "--line", "x=nan"}, exit_bad_input, R"(no finite number after '=')"},
      {"sample --line y=inf", {"sample", good, "--line", "y=inf"}, exit_bad_input, R"(no finite number after '=')"},
      {"sample --line x=", {"sample", good, "--line", "x="}, exit_bad_input, R"(no finite number after '=')"},
      {"sample --line x=50 (outside)", {"sample", good, "--line", "x=50"}, exit_bad_input, R"(lies outside this field's points)"},
      {"sample --time nan", {"sample", good, "--line", "x=0.5", "--time", "nan"}, exit_bad_input, R"(--time must be a finite number)"},
      {"sample --time -0.001: the first snapshot", {"sample", good, "--line", "x=0.5", "--time", "-0.001"}, exit_ok,
       R"(# u at t = 0 along x=0\.5)"},
      {"sample --field w", {"sample", good, "--line", "x=0.5", "--field", "w"}, exit_bad_input, R"(--field)"},
      // Gate files.
      {"a gate file with no gate", {"gate", "DIR/empty.toml", "--out", "DIR/gates"}, exit_bad_input,
       R"(empty\.toml: the file holds no \[\[gate\]\] table)"},
      {"a gate file that does not parse", {"gate", "DIR/bowtie.toml", "--out", "DIR/gates"}, exit_bad_input,
       R"(bowtie\.toml:\d+: .*unknown key; a gate file holds \[\[gate\]\] tables)"},
      {"a gate whose --set breaks its scene", {"gate", gate_set, "--out", "DIR/gates"}, exit_bad_input,
       R"(set\.toml:\d+: gate\.set: .*grid\.nx: needs at least 4 cells)"},
      {"a gate with an unknown metric", {"gate", gate_metric, "--out", "DIR/gates"}, exit_bad_input,
       R"(metric\.toml:\d+: gate\.metric: 'speed' is not one of)"},
      {"a gate with an unknown back-end", {"gate", gate_backend, "--out", "DIR/gates"}, exit_bad_input,
       R"(backend\.toml:\d+: gate\.backend: 'sps' is not one of sls, zfm, none, pair)"},
      {"a gate whose min is above its max", {"gate", gate_bounds, "--out", "DIR/gates"}, exit_bad_input,
       R"(gate\.min: is above max)"},
      {"a gate with no bound", {"gate", gate_unbounded, "--out", "DIR/gates"}, exit_bad_input, R"(give a bound: max, min or both)"},
      {"a ladder gate with no line", {"gate", gate_ladder, "--out", "DIR/gates"}, exit_bad_input,
       R"(gate\.quantity: a ladder gate gives one quantity, or a line)"},
      {"a gate whose scene does not exist", {"gate", gate_noscene, "--out", "DIR/gates"}, exit_bad_input,
       R"(gate\.scene: no such file: .*no_such_scene\.toml)"},
      // Run files given to compare and sample.
      {"compare an unfinished run (.partial)", {"compare", good_dir + "/unfinished.h5.partial", good}, exit_bad_input,
       R"(the run has not finished \(status "running"\): a \.partial file belongs to a run)"},
      {"compare a run whose velocity has the wrong shape", {"compare", good_dir + "/short_velocity.h5", good, "--time", "0"},
       exit_bad_input, R"(short_velocity\.h5, snapshot 000000: velocity_cell holds 10 values, not 16 x 16 x 3 .*damaged)"},
      {"sample a run whose u has the wrong size", {"sample", good_dir + "/short_u.h5", "--line", "x=0.5", "--time", "0"},
       exit_bad_input, R"(short_u\.h5, snapshot 000000: u_xface holds 10 values, not 17 x 16 .*damaged)"},
      {"compare runs on different grids", {"compare", good, good_dir + "/good24.h5"}, exit_bad_input,
       R"(are on different grids \(16 x 16 and 24 x 16\))"},
      {"compare a scene file as a run", {"compare", vortex, good}, exit_bad_input, R"(taylor_green\.toml: not an HDF5 file, so not a run file)"},
      {"sample a scene file as a run", {"sample", vortex, "--line", "x=0.5"}, exit_bad_input, R"(not an HDF5 file, so not a run file)"},
      {"compare an HDF5 file that is not a run", {"compare", good_dir + "/empty.h5", good}, exit_bad_input,
       R"(empty\.h5: not an fsiv run file \(no /grid or /snapshots\))"},
      {"compare --time nan", {"compare", good, good, "--time", "nan"}, exit_bad_input, R"(--time must be a finite number)"},
      {"compare --line x=nan", {"compare", good, good, "--line", "x=nan"}, exit_bad_input, R"(no finite number after '=')"},
      {"sample a file that does not exist", {"sample", "DIR/none.h5", "--line", "x=0.5"}, exit_bad_input, R"(File does not exist)"},
      // Studies: refused before any run starts.
      {"converge --ladder 16,abc,64", {"converge", vortex, "--ladder", "16,abc,64", "--line", "y=0.5", "--out", "DIR/cv"},
       exit_bad_input, R"(--ladder: 'abc' is not a number)"},
      {"converge --backends sls,foo", {"converge", vortex, "--ladder", "16,32,64", "--line", "y=0.5", "--backends", "sls,foo",
                                       "--out", "DIR/cv"},
       exit_bad_input, R"(--backends: 'foo' is not a solid back-end; built: none, sls, zfm)"},
      {"converge --ladder 64,32,16", {"converge", vortex, "--ladder", "64,32,16", "--line", "y=0.5", "--out", "DIR/cv"},
       exit_bad_input, R"(ladder levels must be increasing)"},
      {"converge --ladder 16,32", {"converge", vortex, "--ladder", "16,32", "--line", "y=0.5", "--out", "DIR/cv"},
       exit_bad_input, R"(three or more levels)"},
      {"pair --line q=1", {"pair", vortex, "--line", "q=1", "--out", "DIR/pair"}, exit_bad_input, R"(a line reads x=VALUE or y=VALUE)"},
      // Scene overrides of the wrong kind.
      {"--set an unknown key", run16(cavity, {"grid.nz=3"}), exit_bad_input, R"(\(--set\): grid\.nz: unknown key)"},
      {"--set without a value", run16(cavity, {"grid.nx"}), exit_bad_input, R"(grid\.nx: an override reads key=value)"},
      {"--solid foo", {"run", cavity, "--out", "DIR/run.h5", "--solid", "foo"}, exit_bad_input,
       R"(solid\.backend: unknown value 'foo'; valid: none, sls, zfm)"},
      {"grid.nx = 1.5", run16(cavity, {"grid.nx=1.5"}), exit_bad_input, R"(grid\.nx: expected an integer, got a float)"},
      {"a density that is a string", run16(cavity, {"fluids.0.density=\"water\""}), exit_bad_input,
       R"(fluids\.0\.density: expected a number, got a string)"},
      {"time.end = -1", run16(cavity, {"time.end=-1"}), exit_bad_input, R"(time\.end: the end time cannot be negative)"},
  };
  REQUIRE(rows.size() >= 60);
  for (const Row& row : rows) {
    INFO(row.what);
    const std::string dir = test::scratch_dir(std::string("bad_input_rows"));
    std::ofstream(dir + "/bowtie.toml") << bowtie;
    std::ofstream(dir + "/empty.toml") << "# no gate here\n";
    const std::set<std::string> before{"bowtie.toml", "empty.toml"};
    int code = -1;
    const std::string message = run_row(row, dir, code);
    INFO(message);
    CHECK(code == row.code);
    CHECK(std::regex_search(message, std::regex(row.message)));
    if (row.code != exit_ok) {
      const std::vector<std::string> left = files_in(dir);
      CHECK(std::set<std::string>(left.begin(), left.end()) == before);
    }
  }
}

TEST_CASE("A scene over 64 KB runs, and its run file keeps the whole scene", "[cli]") {
  // The soft disk's body as a polygon of 3000 vertices: some 110 KB of TOML, more than an
  // HDF5 attribute holds (the scene was one, and the run stopped: "cannot write attribute").
  std::string vertices;
  for (int k = 0; k < 3000; ++k) {
    const double a = 2 * M_PI * k / 3000;
    vertices += (k ? ", " : "") + fmt_pair(1.0 + 0.2 * std::cos(a), 0.5 + 0.2 * std::sin(a));
  }
  const std::string text = soft_disk_with_region("type = \"polygon\", vertices = [" + vertices + "]");
  REQUIRE(text.size() > 65536);
  const std::string dir = test::scratch_dir("big_scene");
  std::ofstream(dir + "/big.toml") << text;
  int code = -1;
  std::string err;
  test::capture({"run", dir + "/big.toml", "--out", dir + "/big.h5", "--set", "grid.nx=32", "--set", "grid.ny=16",
                 "--set", "time.max_steps=2", "--quiet"},
                code, err);
  INFO(err);
  REQUIRE(code == exit_ok);
  CHECK(RunFile(dir + "/big.h5").scene().size() > 65536);
  CHECK(!fs::exists(dir + "/big.h5.partial"));
}
