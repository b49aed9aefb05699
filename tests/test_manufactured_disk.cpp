// The twisted disk (data/scenes/disk_twist.toml): a manufactured solution with a curved
// solid interface and a non-zero neo-Hookean stress, whose forcing tests/mms/disk_twist.py
// derives and checks. Both back-ends, 32, 48 and 64 cells, against the exact velocity, the exact
// path of a material point and the exact interface, through fsiv converge as a user runs it.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "catch.hpp"
#include "cli.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {
void use_built_fsiv() { setenv("FSIV_EXECUTABLE", FSIV_CLI, 1); }
}  // namespace

TEST_CASE("The twisted disk: both back-ends converge to the exact velocity, material path and interface at second order",
          "[compare]") {
  use_built_fsiv();
  const std::string dir = test::scratch_dir("manufactured_disk");
  std::ostringstream out;
  auto* old = std::cout.rdbuf(out.rdbuf());
  const int rc = cli_main({"converge", test::scene_path("disk_twist"), "--ladder", "32,48,64", "-q", "u:l2", "-q",
                           "material_y@(0.65,0.5)", "-q", "interface:mean", "--reference", "exact:disk_twist", "--out", dir, "--no-report",
                           "--json"});
  std::cout.rdbuf(old);
  REQUIRE(rc == exit_ok);
  const nlohmann::json j = nlohmann::json::parse(out.str());
  for (const char* backend : {"sls", "zfm"}) {
    const nlohmann::json& q = j["ladders"][backend]["quantities"];
    REQUIRE(q.size() == 3);
    const double u32 = q[0]["error"][0], u64 = q[0]["error"][2], m32 = q[1]["error"][0], m64 = q[1]["error"][2];
    std::printf("twisted disk, %s: L2 error of u %.3e (32) %.3e (64), of the material point's y %.3e %.3e\n", backend, u32,
                u64, m32, m64);
    // Measured at 64 cells: u 2.20e-4 (SLS), 2.67e-4 (ZFM); the point 4.57e-5, 6.68e-5. At
    // least second order from 32 to 64 (measured 3.5 and 2.8 for u, 4.9 and 3.0 for the point).
    CHECK(u64 < (std::string(backend) == "sls" ? 3.0e-4 : 3.5e-4));
    CHECK(m64 < (std::string(backend) == "sls" ? 6.5e-5 : 9.0e-5));
    CHECK(u32 / u64 > 4.0);
    CHECK(m32 / m64 > 4.0);
    // The zero contour's mean distance to the exact circle: 8.07e-5 (SLS) and 9.78e-5 (ZFM)
    // at 64, order 1.95 and 1.97 from 32.
    const double i32 = q[2]["error"][0], i64 = q[2]["error"][2];
    std::printf("twisted disk, %s: mean distance of the interface to the exact one %.3e (32) %.3e (64)\n", backend, i32,
                i64);
    CHECK(i64 < (std::string(backend) == "sls" ? 1.0e-4 : 1.2e-4));
    CHECK(i32 / i64 > 3.2);
  }
}
