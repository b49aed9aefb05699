// Bad input, table-driven: each row is a command line, the exit code it must give, words
// its message must contain, and the rule that a rejected run leaves no file behind.
// Rows reach a shipped scene at its own size (or 16 x 16 with five steps) through --set,
// scene files written here, and run files of a short run.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>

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
  };
  REQUIRE(rows.size() >= 33);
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
