// --launcher slurm against a real one-node Slurm (.ci/slurm-up; CTest skips these when no
// node is idle): the Couette ladder's orders through Slurm equal the local pool's to the
// printed digits, and a task cancelled with scancel is that run's failure.
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <sys/wait.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "catch.hpp"
#include "cli.hpp"
#include "test_support.hpp"

using namespace fsiv;

namespace {

std::string shell(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return out;
  std::array<char, 512> buf{};
  for (size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  pclose(p);
  return out;
}

/// Each back-end's least-squares order in DIR/converge.json, as printed (4 digits).
std::vector<std::string> printed_orders(const std::string& dir) {
  std::ifstream in(dir + "/converge.json");
  const auto j = nlohmann::json::parse(in);
  std::vector<std::string> out;
  for (const auto& [backend, ladder] : j.at("ladders").items())
    out.push_back(backend + " " + fmt::format("{:.4g}", ladder.at("orders").at("least_squares").get<double>()));
  return out;
}

}  // namespace

TEST_CASE("Slurm: the Couette ladder 24/48/96 of both back-ends gives the local launcher's orders", "[slurm]") {
  setenv("FSIV_EXECUTABLE", FSIV_CLI, 1);  // the children are the built fsiv, not this test
  const std::string local = test::scratch_dir("slurm_local"), slurm = test::scratch_dir("slurm_array");
  const std::vector<std::string> ladder{"converge", test::scene_path("couette_elastic_layer"), "--ladder", "24,48,96",
                                        "--line", "x=0.0625", "--backends", "sls,zfm", "--no-report", "--json"};
  int code = -1;
  std::string err;
  auto with = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args = ladder;
    args.insert(args.end(), {"--out", out});
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  test::capture(with({}, local), code, err);
  REQUIRE(code == exit_ok);
  test::capture(with({"--launcher", "slurm"}, slurm), code, err);
  INFO(err);
  REQUIRE(code == exit_ok);
  const auto a = printed_orders(local), b = printed_orders(slurm);
  REQUIRE(a.size() == 2);
  CHECK(a == b);
  CHECK(std::filesystem::exists(slurm + "/slurm/submitted.txt"));
  CHECK(std::filesystem::exists(slurm + "/sls_96.run.json.exit"));
}

TEST_CASE("Slurm: a task cancelled with scancel is reported as that run's failure", "[slurm]") {
  const std::string dir = test::scratch_dir("slurm_cancel");
  const pid_t pid = test::spawn_fsiv({"pair", test::scene_path("cavity_elastic_wall"), "--set", "grid.nx=64", "--set",
                                      "grid.ny=64", "--set", "time.end=20", "--out", dir, "--no-report", "--quiet",
                                      "--launcher", "slurm"},
                                     dir + ".stdout", dir + ".stderr");
  std::string job;
  for (int k = 0; k < 300 && job.empty(); ++k) {  // the array job, once a task runs
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string q = shell("squeue -h -n fsiv -t RUNNING -o %F 2>/dev/null");
    job = q.substr(0, q.find('\n'));
  }
  REQUIRE(!job.empty());
  shell("scancel " + job);
  const std::optional<int> status = test::wait_for_exit(pid, 60);
  REQUIRE(status.has_value());
  REQUIRE(WIFEXITED(*status));
  CHECK(WEXITSTATUS(*status) == exit_bad_input);
  const std::string err = test::file_text(dir + ".stderr");
  INFO(err);
  CHECK(err.find("ended CANCELLED without an exit code") != std::string::npos);
}
