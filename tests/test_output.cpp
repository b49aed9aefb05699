// Output: the HDF5 file round-trips (fsiv sample on it reproduces the in-memory field),
// the XDMF sidecars point at datasets that exist and show every field, nothing partial is left behind, and
// a blow-up exits 3 with a readable, finite last snapshot.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "catch.hpp"
#include "hdf5_file.hpp"
#include "solid_model.hpp"
#include "cli.hpp"
#include "run_driver.hpp"
#include "run_file.hpp"
#include "test_support.hpp"

using namespace fsiv;
namespace fs = std::filesystem;

namespace {

std::string capture_stdout(const std::vector<std::string>& args, int& code) {
  std::stringstream out;
  auto* old = std::cout.rdbuf(out.rdbuf());
  code = cli_main(args);
  std::cout.rdbuf(old);
  return out.str();
}

}  // namespace

TEST_CASE("A run file round-trips through fsiv sample", "[output]") {
  std::string dir = test::scratch_dir("roundtrip");
  std::string out = dir + "/cavity.h5";
  Scene sc = test::scene("cavity_re100", {"grid.nx=16", "grid.ny=24", "time.end=0.5", "output.interval=0.25",
                                          "time.steady_tol=0"});
  sc.references.clear();
  Simulation sim(sc, nullptr);
  RunOptions opt;
  opt.out_path = out;
  RunSummary s = run_simulation(sim, opt);
  REQUIRE(s.status == "completed");
  CHECK(fs::exists(out));
  CHECK(!fs::exists(out + ".partial"));
  CHECK(fs::exists(dir + "/cavity.xmf"));

  RunFile run(out);
  CHECK(run.grid().nx == 16);
  CHECK(run.grid().ny == 24);
  CHECK(run.attribute("status") == "completed");
  CHECK(run.scene().find("nx = 16") != std::string::npos);
  CHECK(run.snapshot_times().size() == 3);  // t = 0, 0.25, 0.5
  CHECK(run.snapshot_time(run.snapshot_at(-1)) == Approx(0.5));
  CHECK(run.series("t").size() == static_cast<size_t>(s.steps));

  for (const std::string line : {"x=0.5", "y=0.3"}) {
    for (const std::string field : {"u", "v"}) {
      INFO(field << " on " << line);
      int code = 0;
      auto j = nlohmann::json::parse(capture_stdout({"sample", out, "--field", field, "--line", line, "--json"}, code));
      REQUIRE(code == exit_ok);
      CHECK(j["field"] == field);
      CHECK(j["time"].get<double>() == Approx(0.5));
      GridLine gl = parse_grid_line(line);
      auto mem = field == "u" ? sample_line(sim.grid(), sim.velocity().u, gl) : sample_line(sim.grid(), sim.velocity().v, gl);
      REQUIRE(j["points"].size() == mem.size());
      for (size_t k = 0; k < mem.size(); ++k) {
        CHECK(j["points"][k][0].get<double>() == mem[k].x);
        CHECK(j["points"][k][1].get<double>() == mem[k].y);
        CHECK(j["points"][k][2].get<double>() == mem[k].value);  // bit for bit
      }
    }
  }
  // Every dataset the XDMF names exists in the file.
  std::ifstream xin(dir + "/cavity.xmf");
  std::stringstream xmf;
  xmf << xin.rdbuf();
  const std::string text = xmf.str();
  std::regex item(R"(cavity\.h5:(/[A-Za-z0-9_/]+))");
  Hdf5File file(out, Hdf5File::Mode::read);
  int items = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), item); it != std::sregex_iterator(); ++it) {
    std::string path = (*it)[1];
    INFO(path);
    CHECK(H5Lexists(file.root().id(), path.c_str(), H5P_DEFAULT) > 0);
    ++items;
  }
  CHECK(items == 3 * 4);  // 3 snapshots x (x, y, p, velocity)
}

TEST_CASE("fsiv sample reports a bad field, line or file with exit 2", "[output][cli]") {
  std::string dir = test::scratch_dir("sample_errors");
  int code = 0;
  std::stringstream err;
  auto* old = std::cerr.rdbuf(err.rdbuf());
  capture_stdout({"run", test::scene_path("cavity_re100"), "--set", "grid.nx=8", "--set", "grid.ny=8", "--set",
                  "time.end=0.05", "--out", dir + "/r.h5", "--quiet"},
                 code);
  REQUIRE(code == exit_check_failed);  // 8 x 8 misses the Ghia bounds: exit 1, file written
  capture_stdout({"sample", dir + "/r.h5", "--line", "x=7"}, code);
  CHECK(code == exit_bad_input);
  capture_stdout({"sample", dir + "/r.h5", "--line", "w=0.5"}, code);
  CHECK(code == exit_bad_input);
  capture_stdout({"sample", dir + "/r.h5", "--field", "q", "--line", "x=0.5"}, code);
  CHECK(code == exit_bad_input);
  capture_stdout({"sample", dir + "/missing.h5", "--line", "x=0.5"}, code);
  CHECK(code == exit_bad_input);
  std::cerr.rdbuf(old);
  CHECK(err.str().find("lies outside") != std::string::npos);
}

namespace {

/// The datasets an XDMF file names (FILE.h5:/path), each checked to exist in `h5`, and
/// the names of its attributes.
std::pair<int, std::set<std::string>> check_xdmf(const std::string& xmf, const std::string& h5) {
  std::ifstream in(xmf);
  std::stringstream text;
  text << in.rdbuf();
  const std::string t = text.str();
  const std::string stem = fs::path(h5).filename().string();
  std::regex item(std::regex_replace(stem, std::regex(R"(\.)"), R"(\.)") + R"(:(/[A-Za-z0-9_/]+))");
  Hdf5File file(h5, Hdf5File::Mode::read);
  int items = 0;
  for (auto it = std::sregex_iterator(t.begin(), t.end(), item); it != std::sregex_iterator(); ++it) {
    const std::string path = (*it)[1];
    INFO(xmf << " names " << path);
    CHECK(H5Lexists(file.root().id(), path.c_str(), H5P_DEFAULT) > 0);
    ++items;
  }
  std::set<std::string> names;
  std::regex attribute(R"re(<Attribute Name="([^"]+)")re");
  for (auto it = std::sregex_iterator(t.begin(), t.end(), attribute); it != std::sregex_iterator(); ++it)
    names.insert((*it)[1]);
  return {items, names};
}

}  // namespace

TEST_CASE("The XDMF sidecars show every cell field, and ZFM's mesh in a file of its own with its node fields",
          "[output]") {
  for (const std::string backend : {"sls", "zfm"}) {
    INFO(backend);
    const std::string dir = test::scratch_dir("xdmf_" + backend), out = dir + "/wall.h5";
    int code = -1;
    capture_stdout({"run", test::scene_path("cavity_elastic_wall"), "--set", "grid.nx=24", "--set", "grid.ny=24",
                    "--set", "time.max_steps=3", "--solid", backend, "--out", out, "--quiet"},
                   code);
    REQUIRE(code == exit_ok);
    auto [items, names] = check_xdmf(dir + "/wall.xmf", out);
    std::set<std::string> expected{"p", "velocity", "solid_phi_s"};
    if (backend == "sls") expected.insert({"sls_wall_X", "sls_wall_Y", "sls_wall_phi_s"});
    else expected.insert({"zfm_wall_phi_s"});
    CHECK(names == expected);
    CHECK(items == static_cast<int>(2 * (2 + expected.size())));  // 2 snapshots x (x, y and each field)
    CHECK(fs::exists(dir + "/wall_zfm_wall.xmf") == (backend == "zfm"));
    if (backend == "zfm") {
      auto [mesh_items, mesh_names] = check_xdmf(dir + "/wall_zfm_wall.xmf", out);
      CHECK(mesh_items == 2 * (2 + 6));  // triangles, nodes; six node fields
      CHECK(mesh_names == std::set<std::string>{"reference_X", "reference_Y", "stress_xx", "stress_yy", "stress_xy",
                                                "stress_hoop"});
    }
  }
}

TEST_CASE("Each back-end's run file holds the solid figures of one table, each series with its unit", "[output]") {
  REQUIRE(solid_backends().size() >= 2);
  for (const SolidBackend& entry : solid_backends()) {
    const std::string backend = entry.name();
    INFO(backend);
    const std::string out = test::scratch_dir("figures_" + backend) + "/wall.h5";
    int code = -1;
    capture_stdout({"run", test::scene_path("cavity_elastic_wall"), "--set", "grid.nx=24", "--set", "grid.ny=24",
                    "--set", "time.max_steps=3", "--solid", backend, "--out", out, "--quiet"},
                   code);
    REQUIRE(code == exit_ok);
    Hdf5File file(out, Hdf5File::Mode::read);
    Hdf5Group series = file.root().open_group("series");
    REQUIRE(solid_figures().size() == static_cast<size_t>(SolidColumn::count));
    for (const SolidFigure& f : solid_figures()) {
      INFO(f.series);
      REQUIRE(series.has(f.series));
      CHECK(series.read(f.series).size() == 3);
      hid_t attr = H5Aopen_by_name(series.id(), f.series, "unit", H5P_DEFAULT, H5P_DEFAULT);
      REQUIRE(attr >= 0);
      hid_t type = H5Aget_type(attr);
      std::string unit(H5Tget_size(type), '\0');
      H5Aread(attr, type, unit.data());
      H5Tclose(type);
      H5Aclose(attr);
      CHECK(unit == f.unit);
    }
    for (const std::string& extra : entry.extra_series)  // the registry's names of its own figures
      CHECK(series.has("solid_" + extra));
  }
}

TEST_CASE("A blow-up stops with exit 3, names step, time and field, and keeps the last good state", "[output][cli]") {
  std::string dir = test::scratch_dir("blowup");
  std::string out = dir + "/blown.h5";
  int code = 0;
  std::stringstream err;
  auto* old = std::cerr.rdbuf(err.rdbuf());
  // Explicit advection at 40x the stable step of eq. (29).
  std::string printed = capture_stdout({"run", test::scene_path("cavity_re100"), "--set", "grid.nx=32", "--set",
                                        "grid.ny=32", "--set", "time.dt=0.6", "--set", "watchdog.max_velocity=100",
                                        "--out", out, "--json"},
                                       code);
  std::cerr.rdbuf(old);
  CHECK(code == exit_blew_up);
  auto j = nlohmann::json::parse(printed);
  CHECK(j["status"] == "blew_up");
  INFO(err.str());
  CHECK(std::regex_search(err.str(), std::regex(R"(step \d+, t = [0-9.e+-]+: (\|[uv]\| = .* exceeds watchdog|field [uvp] is not finite))")));
  REQUIRE(fs::exists(out));
  CHECK(!fs::exists(out + ".partial"));
  RunFile run(out);
  CHECK(run.attribute("status") == "blew_up");
  int last = run.snapshot_at(-1);
  for (const std::string f : {"u", "v", "p"}) {
    StoredField s = run.field(last, f);
    for (double x : s.values) REQUIRE(std::isfinite(x));
  }
  StoredField u = run.field(last, "u");
  double umax = 0;
  for (double x : u.values) umax = std::max(umax, std::fabs(x));
  CHECK(umax <= 100.0);
}
