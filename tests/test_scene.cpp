// Strict scene reading: every kind of bad input names the file, the line and the key,
// the CLI exits with code 2, and nothing is written. Shipped scenes open with a comment
// block saying what they are, their reference, the expected result and how to run them.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include "catch.hpp"
#include "cli.hpp"
#include "run_writer.hpp"
#include "sls_settings.hpp"
#include "test_support.hpp"
#include "zfm_settings.hpp"

using namespace fsiv;
namespace fs = std::filesystem;

namespace {

// Line numbers below refer to this text.
const std::string base_scene = R"([domain]
x = [0.0, 1.0]
y = [0.0, 1.0]
[grid]
nx = 16
ny = 16
[[fluids]]
density = 1.0
viscosity = 0.01
[boundary]
left = { type = "no_slip" }
right = { type = "no_slip" }
bottom = { type = "no_slip" }
top = { type = "moving_wall", velocity = "1" }
[time]
end = 0.1
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_scene(text, "bad.toml", sets);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("The base scene used below is valid", "[scene]") {
  Scene sc = parse_scene(base_scene, "good.toml");
  CHECK(sc.grid.nx == 16);
  CHECK(sc.fluids.size() == 1);
}

TEST_CASE("Each kind of bad input names file, line and key", "[scene]") {
  struct Case {
    const char* what;
    std::string text;
    std::string expect;  // regex on the message
  };
  std::vector<Case> cases{
      {"unknown key", replace(base_scene, "ny = 16", "ny = 16\nnz = 3"), R"(bad\.toml:7: grid\.nz: unknown key)"},
      {"wrong type", replace(base_scene, "nx = 16", "nx = \"sixteen\""), R"(bad\.toml:5: grid\.nx: expected an integer)"},
      {"missing key", replace(base_scene, "viscosity = 0.01\n", ""), R"(bad\.toml:7: fluids\.0\.viscosity: required key is missing)"},
      {"density <= 0", replace(base_scene, "density = 1.0", "density = 0.0"), R"(bad\.toml:8: fluids\.0\.density: must be > 0)"},
      {"viscosity <= 0", replace(base_scene, "viscosity = 0.01", "viscosity = -1"), R"(bad\.toml:9: fluids\.0\.viscosity: must be > 0)"},
      {"too few cells", replace(base_scene, "nx = 16", "nx = 3"), R"(bad\.toml:5: grid\.nx: needs at least 4 cells)"},
      {"negative end", replace(base_scene, "end = 0.1", "end = -1.0"), R"(bad\.toml:16: time\.end: the end time cannot be negative)"},
      {"unknown boundary", replace(base_scene, "left = { type = \"no_slip\" }", "left = { type = \"sticky\" }"),
       R"(bad\.toml:11: boundary\.left\.type: unknown value 'sticky'; valid: no_slip, moving_wall)"},
      {"bad expression", replace(base_scene, "velocity = \"1\"", "velocity = \"sin(x\""),
       R"(bad\.toml:14: boundary\.top\.velocity: expression 'sin\(x' does not parse)"},
      {"unknown variable", replace(base_scene, "velocity = \"1\"", "velocity = \"2*q\""),
       R"(bad\.toml:14: boundary\.top\.velocity: expression '2\*q' does not parse)"},
      {"TOML syntax", replace(base_scene, "nx = 16", "nx = = 16"), R"(bad\.toml:5: )"},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    std::string msg = error_of(c.text);
    INFO(msg);
    CHECK(std::regex_search(msg, std::regex(c.expect)));
  }
}

TEST_CASE("Overrides set any key, and bad overrides are named", "[scene]") {
  Scene sc = parse_scene(base_scene, "good.toml", {"grid.nx=32", "fluids.0.viscosity=0.5", "time.cfl=0.5"});
  CHECK(sc.grid.nx == 32);
  CHECK(sc.fluids[0].viscosity == 0.5);
  CHECK(sc.cfl == 0.5);
  CHECK(sc.resolved.find("nx = 32") != std::string::npos);
  CHECK(std::regex_search(error_of(base_scene, {"grid.nx=2"}), std::regex(R"(bad\.toml \(--set\): grid\.nx: needs at least 4)")));
  CHECK(std::regex_search(error_of(base_scene, {"grid.nz=2"}), std::regex(R"(grid\.nz: unknown key)")));
  CHECK(std::regex_search(error_of(base_scene, {"gridnx"}), std::regex(R"(key=value)")));
  CHECK(std::regex_search(error_of(base_scene, {"solid.backend=fem"}), std::regex(R"(valid: none, sls, zfm)")));
}

TEST_CASE("Each back-end reads its own keys, in its own tables, and refuses the other's", "[scene]") {
  const std::string with_body = base_scene + "[solid]\nbackend = \"sls\"\n[[solid.bodies]]\n"
                                             "region = { type = \"disk\", center = [0.5, 0.5], radius = 0.2 }\n"
                                             "shear_modulus = 1.0\n";
  auto sls_body = [&](const std::vector<std::string>& sets) {
    return settings_as<SlsBodySettings>(parse_scene(with_body, "good.toml", sets).solid_bodies.at(0).settings);
  };
  auto zfm_solid = [&](const std::vector<std::string>& sets) {
    std::vector<std::string> all{"solid.backend=zfm"};
    all.insert(all.end(), sets.begin(), sets.end());
    return settings_as<ZfmSettings>(parse_scene(with_body, "good.toml", all).solid_settings);
  };
  // [solid.zfm]: the mesh and its upkeep.
  CHECK(std::regex_search(error_of(with_body, {"solid.zfm.fold_stretch=0.5"}),
                          std::regex(R"(solid\.zfm\.fold_stretch: must be 0 \(off\) or in \(1, 100\))")));
  CHECK(zfm_solid({}).transfer == "spread");
  CHECK(zfm_solid({"solid.zfm.transfer=\"stress\""}).transfer == "stress");
  CHECK(std::regex_search(error_of(with_body, {"solid.zfm.transfer=nodes"}), std::regex(R"(solid\.zfm\.transfer: .*valid: stress, spread)")));
  CHECK(std::regex_search(error_of(with_body, {"solid.zfm.velocity_extension=\"core\""}),
                          std::regex(R"(bad\.toml \(--set\): solid\.zfm\.velocity_extension: is gone)")));
  // A body's sls = {...}.
  CHECK(error_of(with_body, {"solid.bodies.0.sls.tracked_outside=0"}).empty());
  CHECK(sls_body({}).extend_from == "interface");
  CHECK(sls_body({}).volume_correction);
  CHECK(!sls_body({"solid.bodies.0.sls.volume_correction=false"}).volume_correction);
  CHECK(!error_of(with_body, {"solid.bodies.0.sls.volume_correction=1.5"}).empty());
  CHECK(sls_body({"solid.bodies.0.sls.extend_from=\"core\""}).extend_from == "core");
  CHECK(std::regex_search(error_of(with_body, {"solid.bodies.0.sls.extend_from=\"middle\""}),
                          std::regex(R"(solid\.bodies\.0\.sls\.extend_from: .*valid: interface, core)")));
  CHECK(std::regex_search(error_of(with_body, {"solid.bodies.0.sls.tracked_outside=-0.5"}),
                          std::regex(R"(solid\.bodies\.0\.sls\.tracked_outside: must be in \[0, band_cells / 2\])")));
  CHECK(error_of(with_body, {"solid.bodies.0.sls.divergence_free_outside=0"}).empty());
  CHECK(std::regex_search(error_of(with_body, {"solid.bodies.0.sls.divergence_free_outside=0.5"}),
                          std::regex(R"(solid\.bodies\.0\.sls\.divergence_free_outside: must be 0 \(off\) or in \[1, band_cells\])")));
  // The fit's default per back-end: SLS 5 cells; ZFM 2 with the spread transfer (its
  // default), none with the paper's stress transfer; ZFM accepts at most 2 (it extends
  // its velocity 3 cells).
  auto zfm_fit = [&](const std::vector<std::string>& sets) {
    std::vector<std::string> all{"solid.backend=zfm"};
    all.insert(all.end(), sets.begin(), sets.end());
    return settings_as<ZfmBodySettings>(parse_scene(with_body, "good.toml", all).solid_bodies.at(0).settings)
        .divergence_free_outside;
  };
  CHECK(sls_body({}).divergence_free_outside == 5.0);
  CHECK(zfm_fit({}) == 2.0);
  CHECK(zfm_fit({"solid.zfm.transfer=\"stress\""}) == 0.0);
  CHECK(zfm_fit({"solid.bodies.0.zfm.divergence_free_outside=1"}) == 1.0);
  CHECK(std::regex_search(error_of(with_body, {"solid.backend=zfm", "solid.bodies.0.zfm.divergence_free_outside=3"}),
                          std::regex(R"(solid\.bodies\.0\.zfm\.divergence_free_outside: must be 0 \(off\) or in \[1, 2\])")));
  // The scene keeps the running back-end's settings only; the other's tables are still
  // read and checked, so a paired run finds a typo in either.
  CHECK(parse_scene(with_body, "good.toml", {}).solid_settings != nullptr);
  CHECK(std::regex_search(error_of(with_body, {"solid.zfm.mesh_sise=1"}), std::regex(R"(solid\.zfm\.mesh_sise: unknown key)")));
  CHECK(std::regex_search(error_of(with_body, {"solid.bodies.0.zfm.band_cells=4"}),
                          std::regex(R"(solid\.bodies\.0\.zfm\.band_cells: a key of the sls back-end, not of zfm: write it as solid\.bodies\.0\.sls\.band_cells)")));
  // A back-end's key outside its table is refused with the table it belongs in.
  CHECK(std::regex_search(error_of(with_body, {"solid.mesh_size=1"}),
                          std::regex(R"(bad\.toml \(--set\): solid\.mesh_size: a key of the zfm back-end: write it as solid\.zfm\.mesh_size)")));
  CHECK(std::regex_search(error_of(with_body, {"solid.sls.remesh=false"}),
                          std::regex(R"(solid\.sls\.remesh: a key of the zfm back-end, not of sls: write it as solid\.zfm\.remesh)")));
  CHECK(std::regex_search(error_of(with_body, {"solid.bodies.0.extend_from=\"core\""}),
                          std::regex(R"(solid\.bodies\.0\.extend_from: a key of the sls back-end: write it as solid\.bodies\.0\.sls\.extend_from)")));
  CHECK(std::regex_search(error_of(with_body, {"solid.bodies.0.divergence_free_outside=1"}),
                          std::regex(R"(a key of the sls and zfm back-ends: write it as solid\.bodies\.0\.sls\.divergence_free_outside or solid\.bodies\.0\.zfm\.divergence_free_outside)")));
  const std::string in_file = replace(with_body, "shear_modulus = 1.0\n", "shear_modulus = 1.0\nband_cells = 8\n");
  CHECK(std::regex_search(error_of(in_file), std::regex(R"(bad\.toml:22: solid\.bodies\.0\.band_cells: a key of the sls back-end)")));
}

TEST_CASE("Stokes without a step size is refused with the reason", "[scene]") {
  std::string stokes = replace(base_scene, "[boundary]", "[physics]\nadvection = false\n[boundary]");
  CHECK(std::regex_search(error_of(stokes), std::regex(R"(time\.dt: no term of eq\. \(29\) bounds the step)")));
  CHECK(error_of(stokes, {"time.dt=0.01"}).empty());
}

TEST_CASE("fsiv run on bad input exits 2 and writes nothing", "[scene][cli]") {
  std::string dir = test::scratch_dir("bad_input");
  std::string scene = dir + "/bad.toml";
  std::ofstream(scene) << replace(base_scene, "density = 1.0", "density = -3.0");
  std::string out = dir + "/run.h5";
  std::stringstream err;
  auto* old = std::cerr.rdbuf(err.rdbuf());
  int code = cli_main({"run", scene, "--out", out});
  int code_set = cli_main({"run", test::scene_path("cavity_re100"), "--set", "grid.nx=2", "--out", out});
  int code_solid = cli_main({"run", test::scene_path("cavity_re100"), "--solid", "sls", "--out", out});
  int code_missing = cli_main({"run", dir + "/no_such.toml", "--out", out});
  std::cerr.rdbuf(old);
  CHECK(code == exit_bad_input);
  CHECK(code_set == exit_bad_input);
  CHECK(code_solid == exit_bad_input);
  CHECK(code_missing == exit_bad_input);
  CHECK(err.str().find("fluids.0.density: must be > 0") != std::string::npos);
  for (const auto& entry : fs::directory_iterator(dir)) CHECK(entry.path().filename() == "bad.toml");
}

TEST_CASE("Every shipped scene opens with its description, reference, expectation and command", "[scene]") {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(std::string(FSIV_SOURCE_DIR) + "/data/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    INFO(entry.path().string());
    std::ifstream in(entry.path());
    std::string header, line;
    while (std::getline(in, line) && !line.empty() && line[0] == '#') header += line + "\n";
    CHECK(header.size() > 80);
    CHECK(header.find("Reference:") != std::string::npos);
    CHECK(header.find("Expected:") != std::string::npos);
    CHECK(header.find("Run:") != std::string::npos);
    CHECK_NOTHROW(load_scene(entry.path().string()));
  }
  CHECK(count >= 5);
}

TEST_CASE("fsiv run takes --set before or after the scene, one KEY=VALUE each", "[scene][cli]") {
  CHECK(cli_main({"run", "--set", "grid.nx=8", "--set", "grid.ny=8", test::scene_path("cavity_stokes"), "--set",
                  "time.end=0.01", "--no-output", "--quiet"}) == exit_ok);
}

TEST_CASE("fsiv --version prints the version the run files record, and exits 0", "[cli]") {
  int code = -1;
  std::string err;
  const std::string out = test::capture({"--version"}, code, err);
  CHECK(code == exit_ok);
  CHECK(out == std::string("fsiv ") + fsiv_version() + "\n");
}
