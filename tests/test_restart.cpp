// fsiv run --restart (common/restart_state.hpp): a run stopped after some steps, by
// time.max_steps or by SIGTERM, and continued from its file must end with the same
// bits as one run straight through: every dataset of the last snapshot and every series
// but the timings. The cases cover each part of the state: the AB2 history and the
// solvers' kept factors (the two-fluid drop's viscous and pressure solves precondition
// with an older factor), the SLS map, the ZFM mesh with its AB2 velocity and its volume
// correction's kept matrix. What cannot be continued is refused with exit 2.
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "catch.hpp"
#include "hdf5_file.hpp"
#include "run_file.hpp"
#include "test_support.hpp"

namespace fsiv {
namespace {

/// Runs fsiv with ARGS to its end (within two minutes) and returns its exit code.
int run_fsiv(const std::vector<std::string>& args, const std::string& dir) {
  const pid_t pid = test::spawn_fsiv(args, dir + "/out.txt", dir + "/err.txt");
  const std::optional<int> status = test::wait_for_exit(pid, 120);
  REQUIRE(status);
  REQUIRE(WIFEXITED(*status));
  return WEXITSTATUS(*status);
}

/// Equal to the bit, NaN (a contour's separator row) equal to NaN.
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// Every dataset of the last snapshot and every series but phase_*: the same bits.
void check_same_end(const std::string& straight, const std::string& continued) {
  INFO(straight << " against " << continued);
  const Hdf5File a(straight, Hdf5File::Mode::read), b(continued, Hdf5File::Mode::read);
  const Hdf5Group sa = a.root().open_group("snapshots"), sb = b.root().open_group("snapshots");
  const Hdf5Group last_a = sa.open_group(sa.children().back()), last_b = sb.open_group(sb.children().back());
  CHECK(last_a.double_attribute("time") == last_b.double_attribute("time"));
  CHECK(last_a.double_attribute("step") == last_b.double_attribute("step"));
  int datasets = 0;
  for (const std::string& name : last_a.children()) {
    INFO("snapshot dataset " << name);
    REQUIRE(last_b.has(name));
    CHECK(same_bits(last_a.read(name), last_b.read(name)));
    ++datasets;
  }
  CHECK(datasets >= 4);
  const Hdf5Group series_a = a.root().open_group("series"), series_b = b.root().open_group("series");
  for (const std::string& name : series_a.children()) {
    if (name.rfind("phase_", 0) == 0) continue;
    INFO("series " << name);
    REQUIRE(series_b.has(name));
    CHECK(same_bits(series_a.read(name), series_b.read(name)));
  }
  CHECK(a.root().double_attribute("steps") == b.root().double_attribute("steps"));
}

struct RestartCase {
  std::string scene, backend;
  std::vector<std::string> sets;
  int steps;  ///< the first run's; the whole run takes twice as many
};

std::vector<std::string> run_args(const RestartCase& c, const std::string& out, int max_steps) {
  std::vector<std::string> args{"run", test::scene_path(c.scene), "--out", out, "--quiet", "--threads", "1"};
  if (!c.backend.empty()) args.insert(args.end(), {"--solid", c.backend});
  for (const auto& s : c.sets) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--set", "time.max_steps=" + std::to_string(max_steps)});
  return args;
}

}  // namespace

TEST_CASE("A run stopped after N steps and continued with --restart ends with the same bits as one run straight "
          "through") {
  const std::vector<RestartCase> cases{
      {"cavity_elastic_wall", "sls", {"grid.nx=51", "grid.ny=51"}, 30},
      {"cavity_elastic_wall", "zfm", {"grid.nx=51", "grid.ny=51"}, 30},
      {"disk_soft_shear", "zfm", {"grid.nx=32", "grid.ny=16"}, 150},  // re-meshed at steps 131 and 225
      {"oscillating_drop", "", {"grid.nx=32", "grid.ny=32"}, 30},
      {"droplet_pool_sphere", "zfm", {"grid.nx=50", "grid.ny=125"}, 15},  // axisymmetric, two fluids, a solid
  };
  for (const RestartCase& c : cases) {
    INFO(c.scene << " " << c.backend);
    const std::string dir = test::scratch_dir("restart_" + c.scene + "_" + c.backend);
    REQUIRE(run_fsiv(run_args(c, dir + "/straight.h5", 2 * c.steps), dir) == 0);
    REQUIRE(run_fsiv(run_args(c, dir + "/first.h5", c.steps), dir) == 0);
    REQUIRE(run_fsiv({"run", "--restart", dir + "/first.h5", "--set", "time.max_steps=" + std::to_string(2 * c.steps),
                      "--quiet", "--threads", "1"},
                     dir) == 0);
    REQUIRE(std::filesystem::exists(dir + "/first-continued.h5"));  // the default name
    check_same_end(dir + "/straight.h5", dir + "/first-continued.h5");
  }
}

TEST_CASE("A run interrupted by SIGTERM and continued to its end is the run straight through") {
  const std::string dir = test::scratch_dir("restart_signal");
  const std::vector<std::string> scene{test::scene_path("cavity_elastic_wall"), "--solid", "zfm", "--set", "grid.nx=51",
                                       "--set", "grid.ny=51", "--set", "time.end=12", "--quiet", "--threads", "1"};
  auto with = [&](std::vector<std::string> head) {
    head.insert(head.end(), scene.begin(), scene.end());
    return head;
  };
  REQUIRE(run_fsiv(with({"run", "--out", dir + "/straight.h5"}), dir) == 0);
  const pid_t pid = test::spawn_fsiv(with({"run", "--out", dir + "/stopped.h5"}), dir + "/out.txt", dir + "/err.txt");
  for (int k = 0; k < 600 && !std::filesystem::exists(dir + "/stopped.h5.partial"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(pid, SIGTERM);
  const std::optional<int> status = test::wait_for_exit(pid, 60);
  REQUIRE(status);
  REQUIRE(WIFEXITED(*status));
  REQUIRE(WEXITSTATUS(*status) == 143);
  const RunFile stopped(dir + "/stopped.h5");
  REQUIRE(stopped.attribute("status") == "interrupted");
  const double t_stop = stopped.series("t").back();
  INFO("stopped at t = " << t_stop);
  CHECK(t_stop < 12.0);
  REQUIRE(run_fsiv({"run", "--restart", dir + "/stopped.h5", "--out", dir + "/continued.h5", "--quiet"}, dir) == 0);
  const RunFile continued(dir + "/continued.h5");
  CHECK(continued.attribute("status") == "completed");
  CHECK(continued.snapshot_time(0) == t_stop);  // its first snapshot is the state it continued from
  check_same_end(dir + "/straight.h5", dir + "/continued.h5");
}

TEST_CASE("fsiv run --restart refuses what it cannot continue, with exit 2, and writes nothing") {
  const std::string dir = test::scratch_dir("restart_refused"), run = dir + "/run.h5";
  REQUIRE(run_fsiv({"run", test::scene_path("cavity_elastic_wall"), "--solid", "sls", "--set", "grid.nx=24", "--set",
                    "grid.ny=24", "--set", "time.max_steps=3", "--out", run, "--quiet"},
                   dir) == 0);
  // A file without the restart group (output.restart = false, or a blow-up).
  const std::string stateless = dir + "/stateless.h5";
  REQUIRE(run_fsiv({"run", test::scene_path("cavity_elastic_wall"), "--solid", "sls", "--set", "grid.nx=24", "--set",
                    "grid.ny=24", "--set", "time.max_steps=3", "--set", "output.restart=false", "--out", stateless,
                    "--quiet"},
                   dir) == 0);
  CHECK_FALSE(Hdf5File(stateless, Hdf5File::Mode::read).root().has("restart"));
  CHECK(Hdf5File(run, Hdf5File::Mode::read).root().has("restart"));
  struct Refusal {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Refusal> refusals{
      {{"--restart", stateless}, "holds no restart state"},
      {{"--restart", run, "--set", "grid.nx=30"}, "a restart keeps the grid"},
      {{"--restart", run, "--solid", "zfm"}, "keeps the back-end"},
      {{"--restart", run, test::scene_path("cavity_elastic_wall")}, "not both"},
      {{"--restart", run, "--out", run}, "would overwrite the run file"},
      {{"--restart", run, "--set", "time.nonsense=1"}, "time.nonsense"},
  };
  for (const Refusal& r : refusals) {
    std::vector<std::string> args{"run"};
    args.insert(args.end(), r.args.begin(), r.args.end());
    const std::string out = dir + "/refused.h5";
    if (std::find(args.begin(), args.end(), "--out") == args.end()) args.insert(args.end(), {"--out", out});
    INFO(r.says);
    CHECK(run_fsiv(args, dir) == 2);
    CHECK(test::file_text(dir + "/err.txt").find(r.says) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK_FALSE(std::filesystem::exists(out + ".partial"));
  }
  CHECK(RunFile(run).attribute("status") == "completed");  // the file continued from is untouched
}

}  // namespace fsiv
