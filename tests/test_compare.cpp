// fsiv run with both back-ends, then compare/: SLS and ZFM on the Couette sandwich agree;
// fsiv converge reports their orders; fsiv gate exits 1 on a failing gate and names it;
// ZFM's re-meshing keeps a sheared disk's stress, and without it the run stops with
// exit code 3 naming the element.
// Label long: the elastic-wall cavity at 101^2 with both back-ends (issue 5's cavity test).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "catch.hpp"
#include "cli.hpp"
#include "run_comparison.hpp"
#include "solid_factory.hpp"
#include "test_support.hpp"

using namespace fsiv;

TEST_CASE("SLS and ZFM on the Couette sandwich: interfaces within 1 dx, velocities within 1 % of V", "[compare]") {
  std::string dir = test::scratch_dir("compare_couette");
  for (const char* backend : {"sls", "zfm"})
    REQUIRE(cli_main({"run", test::scene_path("couette_elastic_layer"), "--solid", backend, "--out",
                      dir + "/" + backend + ".h5", "--quiet", "--set", "grid.ny=32", "--set", "grid.nx=4"}) == exit_ok);
  RunComparison c = compare_runs(dir + "/sls.h5", dir + "/zfm.h5", {4.0, 4.8}, "x=0.0625");
  REQUIRE(c.times.size() == 2);
  for (const ComparedTime& t : c.times) {
    REQUIRE(t.interface);
    std::printf("t = %.3f: Hausdorff %.3f dx, |du| Linf %.3e, u on x = 0.0625 L2 %.3e\n", t.t,
                t.interface->hausdorff / c.dx, t.velocity_domain.linf, t.velocity_line->l2);
    CHECK(t.interface->hausdorff < c.dx);
    CHECK(t.velocity_domain.linf < 0.01);
  }
  CHECK(c.a.backend == "sls");
  CHECK(c.b.backend == "zfm");
  // ParaView sees ZFM's mesh at each snapshot, in a file of its own beside the grid's.
  std::ifstream xmf(dir + "/zfm_zfm_layer.xmf");
  std::string text((std::istreambuf_iterator<char>(xmf)), std::istreambuf_iterator<char>());
  CHECK(text.find("TopologyType=\"Triangle\"") != std::string::npos);
  CHECK(text.find("zfm_layer_triangles") != std::string::npos);
  CHECK_THROWS_AS(compare_runs(dir + "/sls.h5", dir + "/missing.h5", {}), std::exception);
}

TEST_CASE("Elastic-wall cavity, 101^2: ZFM's steady state, volume change and interface within 1 dx of SLS's",
          "[zfm][long]") {
  // Issue 5's cavity test: the scene as it is (both back-ends' defaults), to t = 69.6.
  // SLS's own figures are tests/test_sls.cpp's; here SLS gives the interface to compare with.
  // Measured (6.5 minutes): max |u| inside 9.996e-6, volume change 7.7e-13 at most,
  // Hausdorff 0.121 dx at most over the 8 snapshots (zfm/README.md). With the
  // paper's stress transfer and no fit, the release before: 8.994e-5, failing the first.
  std::string dir = test::scratch_dir("cavity_pair");
  for (const char* backend : {"sls", "zfm"})
    REQUIRE(cli_main({"run", test::scene_path("cavity_elastic_wall"), "--solid", backend, "--out",
                      dir + "/" + backend + ".h5", "--quiet"}) == exit_ok);
  RunComparison c = compare_runs(dir + "/sls.h5", dir + "/zfm.h5", {});
  REQUIRE(c.times.size() >= 7);
  double worst = 0;
  for (const ComparedTime& t : c.times) {
    REQUIRE(t.interface);
    worst = std::max(worst, t.interface->hausdorff / c.dx);
  }
  std::printf("cavity 101^2, ZFM: max |u| inside %.3e at t = %.1f (paper < 3e-5), volume change %.3e at most "
              "(paper < 8e-4); SLS-ZFM Hausdorff %.3f dx at most over %zu snapshots\n",
              c.b.max_velocity_inside_final, c.b.t_final, c.b.volume_change_max, worst, c.times.size());
  CHECK(c.b.volume_change_max < 8e-4);
  CHECK(worst < 1.0);
  CHECK(c.b.max_velocity_inside_final < 3e-5);
}

namespace {

/// A disk carried by the simple shear u = y - 0.5 (prescribed), gamma = t.
std::string sheared_disk_scene(const std::string& dir) {
  std::string path = dir + "/sheared_disk.toml";
  std::ofstream(path) << R"(
[domain]
x = [0.0, 1.0]
y = [0.0, 1.0]
[grid]
nx = 64
ny = 64
[[fluids]]
density = 1.0
viscosity = 1.0
[prescribed]
u = "y - 0.5"
v = "0"
[boundary]
left = { type = "periodic" }
right = { type = "periodic" }
bottom = { type = "free_slip" }
top = { type = "free_slip" }
[solid]
backend = "zfm"
zfm = { remesh_quality = 0.45 }
[[solid.bodies]]
region = { type = "disk", center = [0.5, 0.5], radius = 0.2 }
shear_modulus = 1.0
[time]
end = 1.0
cfl = 0.5
)";
  return path;
}

}  // namespace

TEST_CASE("ZFM re-meshes a sheared disk and keeps its stress, and with re-meshing off it stops with exit 3", "[zfm]") {
  std::string dir = test::scratch_dir("remesh");
  Scene sc = load_scene(sheared_disk_scene(dir));
  Simulation sim(sc, make_solid(sc));
  while (sim.time() < sc.t_end - 1e-12) sim.step(std::min(sim.next_dt(), sc.t_end - sim.time()));
  SolidDiagnostics d = sim.solid().diagnostics(false);
  // Simple shear gamma = 1: sigma_xx = mu gamma^2, sigma_xy = mu gamma, sigma_yy = 0.
  const double exact = std::sqrt(1.0 + 2.0);
  std::printf("sheared disk, gamma = 1: %g re-meshes, min quality %.3f, max |sigma| / mu_s = %.4f (exact %.4f), "
              "area drift %.3e\n", d.extra.at(3), d.extra.at(0), d.max_stress, exact, d.volume_change);
  CHECK(d.extra.at(3) >= 1);
  CHECK(d.max_stress == Approx(exact).epsilon(0.05));
  // The re-mesh moves no node and corrects the transferred reference to the current
  // patch volumes, so the area is kept to round-off (1.4e-12 measured).
  CHECK(std::fabs(d.volume_change) < 1e-9);

  std::ostringstream err;
  auto* old = std::cerr.rdbuf(err.rdbuf());
  int rc = cli_main({"run", sheared_disk_scene(dir), "--out", dir + "/run.h5", "--quiet", "--set", "solid.zfm.remesh=false"});
  std::cerr.rdbuf(old);
  CHECK(rc == exit_blew_up);
  CHECK(err.str().find("quality") != std::string::npos);
  CHECK(err.str().find("solid.zfm.remesh = false") != std::string::npos);
  CHECK(std::filesystem::exists(dir + "/run.h5"));
}

namespace {

/// Runs the built fsiv for the commands that start child processes.
void use_built_fsiv() { setenv("FSIV_EXECUTABLE", FSIV_CLI, 1); }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `fsiv gate FILE --out DIR/runs --junit DIR/gates.xml`, echoing its table: the
/// exit code and the JUnit XML.
std::pair<int, std::string> run_gate_file(const std::string& file, const std::string& dir) {
  std::ostringstream out;
  auto* old = std::cout.rdbuf(out.rdbuf());
  int rc = cli_main({"gate", file, "--out", dir + "/runs", "--junit", dir + "/gates.xml"});
  std::cout.rdbuf(old);
  std::printf("%s", out.str().c_str());
  return {rc, read_text(dir + "/gates.xml")};
}

/// Checks that `fsiv gate` exited 1 with one failing gate, `name`; its position in the XML.
size_t only_failure(int rc, const std::string& xml, const std::string& name) {
  CHECK(rc == exit_check_failed);
  CHECK(xml.find("failures=\"1\"") != std::string::npos);
  size_t at = xml.find("name=\"" + name + "\"");
  REQUIRE(at != std::string::npos);
  return at;
}

}  // namespace

TEST_CASE("fsiv converge on the Couette sandwich against its exact solution, and the finest run as reference reads high",
          "[compare]") {
  use_built_fsiv();
  std::string dir = test::scratch_dir("converge_couette");
  auto orders = [&](const std::string& reference) {
    std::ostringstream out;
    auto* old = std::cout.rdbuf(out.rdbuf());
    int rc = cli_main({"converge", test::scene_path("couette_elastic_layer"), "--ladder", "24,48,96", "--line",
                       "x=0.0625", "--reference", reference, "--out", dir, "--no-report", "--json"});
    std::cout.rdbuf(old);
    REQUIRE(rc == exit_ok);
    auto j = nlohmann::json::parse(out.str());
    std::map<std::string, double> p;
    for (const char* backend : {"sls", "zfm"}) p[backend] = j["ladders"][backend]["orders"]["least_squares"];
    return p;
  };
  auto exact = orders("exact:couette_sandwich"), finest = orders("finest");
  for (const char* backend : {"sls", "zfm"})
    std::printf("fsiv converge, Couette 24/48/96, %s: L2 order %.3f against the exact solution, %.3f against the "
                "96-cell run\n", backend, exact[backend], finest[backend]);
  // Measured 0.746 (SLS) and 1.257 (ZFM) against the exact periodic state.
  CHECK(exact["sls"] > 0.6);
  CHECK(exact["sls"] < 0.9);
  CHECK(exact["zfm"] > 1.1);
  CHECK(exact["zfm"] < 1.45);
  // The finest level as the truth biases the order upward (0.907 and 2.145 here).
  CHECK(finest["sls"] > exact["sls"] + 0.1);
  CHECK(finest["zfm"] > exact["zfm"] + 0.5);
  CHECK(cli_main({"converge", test::scene_path("couette_elastic_layer"), "--ladder", "24,12,96", "--line", "x=0.0625",
                  "--out", dir}) == exit_bad_input);
}

TEST_CASE("fsiv gate: one passing and one failing gate exit 1 and the JUnit XML names the failing one", "[compare]") {
  use_built_fsiv();
  std::string dir = test::scratch_dir("gate");
  std::string gates = dir + "/gates.toml";
  std::ofstream(gates) << "[[gate]]\nname = \"couette completes\"\nscene = \"" << test::scene_path("couette_elastic_layer")
                       << "\"\nbackend = \"sls\"\nset = [\"grid.ny=16\", \"grid.nx=4\", \"time.end=0.5\"]\n"
                       << "metric = \"completed\"\nmin = 1\n\n"
                       << "[[gate]]\nname = \"interfaces identical\"\nscene = \"" << test::scene_path("couette_elastic_layer")
                       << "\"\nbackend = \"pair\"\nset = [\"grid.ny=16\", \"grid.nx=4\", \"time.end=0.5\", \"output.interval=0.25\"]\n"
                       << "metric = \"interface_hausdorff_dx\"\nmax = 1e-9\n";
  auto [rc, xml] = run_gate_file(gates, dir);
  auto failing = only_failure(rc, xml, "interfaces identical");
  CHECK(xml.find("<failure", failing) != std::string::npos);
  CHECK(xml.find("<failure") > xml.find("name=\"couette completes\""));

  std::string bad = dir + "/bad.toml";
  std::ofstream(bad) << "[[gate]]\nname = \"x\"\nscene = \"" << test::scene_path("couette_elastic_layer")
                     << "\"\nbackend = \"sls\"\nmetric = \"completed\"\nmin = 1\ntolerance = 3\n";
  std::ostringstream err;
  auto* old_err = std::cerr.rdbuf(err.rdbuf());
  rc = cli_main({"gate", bad});
  std::cerr.rdbuf(old_err);
  CHECK(rc == exit_bad_input);
  CHECK(err.str().find("bad.toml:7") != std::string::npos);
  CHECK(err.str().find("gate.tolerance") != std::string::npos);
}

TEST_CASE("fsiv gate: ladder gates in two norms share their runs, and read the orders a ladder of its own gives",
          "[compare]") {
  use_built_fsiv();
  const std::string dir = test::scratch_dir("gate_ladders");
  auto ladder_gate = [&](const std::string& name, const std::string& norm) {
    return "[[gate]]\nname = \"" + name + "\"\nscene = \"" + test::scene_path("couette_elastic_layer") +
           "\"\nbackend = \"sls\"\nset = [\"time.end=1\"]\nladder = [12, 24, 48]\nline = \"x=0.0625\"\nnorm = \"" +
           norm + "\"\nmetric = \"order\"\nmin = 0.1\n";
  };
  auto values = [&](const std::string& file, const std::string& out) {
    std::ostringstream text;
    auto* old = std::cout.rdbuf(text.rdbuf());
    const int rc = cli_main({"gate", file, "--out", out, "--json"});
    std::cout.rdbuf(old);
    REQUIRE(rc == exit_ok);
    const nlohmann::json j = nlohmann::json::parse(text.str());
    std::vector<double> v;
    for (const auto& g : j["gates"]) v.push_back(g["value"].get<double>());
    return v;
  };
  std::ofstream(dir + "/both.toml") << ladder_gate("l1", "l1") << ladder_gate("l2", "l2");
  std::ofstream(dir + "/l2.toml") << ladder_gate("l2", "l2");
  const std::vector<double> both = values(dir + "/both.toml", dir + "/both"), alone = values(dir + "/l2.toml", dir + "/alone");
  REQUIRE(both.size() == 2);
  CHECK(both[1] == alone.at(0));  // the same runs, read again
  CHECK(both[0] != both[1]);
  CHECK(std::filesystem::exists(dir + "/both/l1/sls_48.h5"));
  CHECK_FALSE(std::filesystem::exists(dir + "/both/l2/sls_48.h5"));  // l2 read l1's runs
}

TEST_CASE("fsiv gate: divide_by and two-sided bounds, and gates on the same run share it", "[compare]") {
  use_built_fsiv();
  std::string dir = test::scratch_dir("gate_ratio");
  std::string gates = dir + "/gates.toml";
  const std::string scene = test::scene_path("couette_elastic_layer");
  auto gate = [&](const std::string& name, const std::string& sets, const std::string& rest) {
    return "[[gate]]\nname = \"" + name + "\"\nscene = \"" + scene + "\"\nbackend = \"sls\"\nset = [" + sets +
           "]\nmetric = \"max_velocity\"\n" + rest + "\n";
  };
  const std::string coarse = "\"grid.ny=16\", \"grid.nx=4\", \"time.end=0.5\"";
  std::ofstream(gates) << gate("base", coarse, "max = 10") << gate("same run", coarse, "divide_by = \"base\"\nmin = 0.999\nmax = 1.001")
                       << gate("other run", "\"grid.ny=8\", \"grid.nx=4\", \"time.end=0.5\"",
                               "divide_by = \"base\"\nmin = 2\nmax = 3");
  auto [rc, xml] = run_gate_file(gates, dir);
  auto failing = only_failure(rc, xml, "other run");
  CHECK(xml.find("bound in [2, 3]", failing) != std::string::npos);
  CHECK(std::filesystem::exists(dir + "/runs/base/run.h5"));
  CHECK_FALSE(std::filesystem::exists(dir + "/runs/same_run/run.h5"));  // it read base's run
  CHECK(std::filesystem::exists(dir + "/runs/other_run/run.h5"));

  for (const auto& [rest, key] : std::vector<std::pair<std::string, std::string>>{
           {"divide_by = \"nope\"\nmax = 1", "gate.divide_by"}, {"min = 2\nmax = 1", "gate.min"}}) {
    std::string bad = dir + "/bad.toml";
    std::ofstream(bad) << gate("base", coarse, "max = 10") << gate("second", coarse, rest);
    std::ostringstream err;
    auto* old_err = std::cerr.rdbuf(err.rdbuf());
    rc = cli_main({"gate", bad});
    std::cerr.rdbuf(old_err);
    INFO(err.str());
    CHECK(rc == exit_bad_input);
    CHECK(err.str().find(key) != std::string::npos);
  }
}

TEST_CASE("fsiv converge again into the same folder runs only what is missing or changed, and --fresh runs all",
          "[compare]") {
  use_built_fsiv();
  const std::string dir = test::scratch_dir("converge_reuse");
  auto converge = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"converge", test::scene_path("couette_elastic_layer"), "--ladder", "12,24,48", "--line",
                                  "x=0.0625", "--backends", "sls", "--reference", "finest", "--out", dir, "--no-report",
                                  "--json", "--time", "0.5"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::ostringstream out;
    auto* old = std::cout.rdbuf(out.rdbuf());
    const int rc = cli_main(args);
    std::cout.rdbuf(old);
    REQUIRE(rc == exit_ok);
    return nlohmann::json::parse(out.str())["ladders"]["sls"]["orders"]["least_squares"].get<double>();
  };
  auto stamps = [&] {
    std::vector<std::filesystem::file_time_type> t;
    for (const char* level : {"12", "24", "48"}) t.push_back(std::filesystem::last_write_time(dir + "/sls_" + level + ".h5"));
    return t;
  };
  const double first = converge({});
  const auto made = stamps();
  CHECK(converge({}) == first);  // the same runs, read again
  CHECK(stamps() == made);
  std::filesystem::remove(dir + "/sls_24.h5");  // as an interrupted ladder leaves it: no complete file
  CHECK(converge({}) == first);
  const auto again = stamps();
  CHECK(again[0] == made[0]);
  CHECK(again[1] != made[1]);
  CHECK(again[2] == made[2]);
  converge({"--set", "time.cfl=0.4"});  // another resolved scene: every level runs
  const auto changed = stamps();
  for (size_t k = 0; k < 3; ++k) CHECK(changed[k] != again[k]);
  converge({"--set", "time.cfl=0.4", "--fresh"});
  const auto fresh = stamps();
  for (size_t k = 0; k < 3; ++k) CHECK(fresh[k] != changed[k]);
}

TEST_CASE("Two fsiv gate commands at once on one folder, with more jobs than cores: both pass, every file whole",
          "[compare]") {
  const std::string dir = test::scratch_dir("gate_twice");
  const std::string couette = test::scene_path("couette_elastic_layer");
  std::ofstream(dir + "/g.toml") << "[[gate]]\nname = \"ladder\"\nscene = \"" << couette
                                 << "\"\nbackend = \"sls\"\nset = [\"time.end=0.3\"]\nladder = [12, 24, 48]\n"
                                    "line = \"x=0.0625\"\nmetric = \"order\"\nmin = 0.1\n\n"
                                 << "[[gate]]\nname = \"pair\"\nscene = \"" << couette
                                 << "\"\nbackend = \"pair\"\nset = [\"time.end=0.3\", \"output.interval=0.1\"]\n"
                                    "metric = \"interface_hausdorff_dx\"\nmax = 1.0\n\n"
                                 << "[[gate]]\nname = \"one run\"\nscene = \"" << couette
                                 << "\"\nbackend = \"zfm\"\nset = [\"time.end=0.3\"]\nmetric = \"completed\"\nmin = 1\n";
  // Each command waits for the runs the other is writing and takes them (study_runs.hpp).
  const std::string gate = std::string("FSIV_EXECUTABLE=") + FSIV_CLI + " " + FSIV_CLI + " gate " + dir + "/g.toml --out " +
                           dir + "/runs --jobs 6";
  const std::string both = "(" + gate + " > " + dir + "/one.txt 2>&1; echo $? > " + dir + "/one.rc) & (" + gate + " > " +
                           dir + "/two.txt 2>&1; echo $? > " + dir + "/two.rc) & wait";
  REQUIRE(std::system(("sh -c '" + both + "'").c_str()) == 0);
  for (const char* name : {"one", "two"}) {
    const std::string table = read_text(dir + "/" + name + ".txt");
    std::printf("%s", table.c_str());
    INFO(table);
    CHECK(read_text(dir + "/" + name + ".rc") == "0\n");
    CHECK(table.find("3 of 3 gates passed") != std::string::npos);
  }
  int run_files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir + "/runs")) {
    if (!e.is_regular_file()) continue;
    const std::string path = e.path().string(), ext = e.path().extension().string();
    INFO(path);
    CHECK(ext != ".partial");
    CHECK(ext != ".lock");
    CHECK((ext == ".h5" || ext == ".xmf" || ext == ".log" || ext == ".json"));  // no command's leftovers
    if (ext != ".h5") continue;
    ++run_files;
    CHECK(read_run_facts(path).status == "completed");
  }
  CHECK(run_files == 6);  // a three-level ladder, a pair and one run
}
