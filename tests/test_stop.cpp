// A graceful stop (common/stop_request.hpp): fsiv run and fsiv pair, started as
// processes, are sent SIGTERM or SIGINT while they step. They must finish the step in
// progress, keep the state reached in a complete run file with status "interrupted",
// exit with 128 + the signal, and leave no child behind. A second signal, or SIGKILL,
// ends the run at once; its RUN.h5.partial must still open. Two runs on one output path
// must not both write it. Every thread of fsiv but one blocks both signals, so that no
// library's handler takes them (METIS swaps SIGTERM's around each ordering), and the
// programs fsiv starts block neither.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "catch.hpp"
#include "run_file.hpp"
#include "stop_request.hpp"
#include "test_support.hpp"

namespace fsiv {
namespace {

/// Starts the built fsiv with ARGS, its output into DIR/out.txt and DIR/err.txt.
pid_t start_fsiv(const std::vector<std::string>& args, const std::string& dir) {
  return test::spawn_fsiv(args, dir + "/out.txt", dir + "/err.txt");
}

/// Waits until PATH exists (the run has written its first snapshot), then a little more.
void wait_for(const std::string& path, double settle_s) {
  for (int k = 0; k < 600 && !std::filesystem::exists(path); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  REQUIRE(std::filesystem::exists(path));
  std::this_thread::sleep_for(std::chrono::duration<double>(settle_s));
}

/// waitpid's status, within a minute.
int wait_exit(pid_t pid) {
  std::optional<int> status = test::wait_for_exit(pid, 60);
  if (!status) FAIL("fsiv did not stop within a minute of the signal");
  return *status;
}

/// The run file's status, and that its last snapshot holds the last step's time.
void check_interrupted(const std::string& path, const std::string& signal) {
  INFO(path);
  REQUIRE(std::filesystem::exists(path));
  CHECK_FALSE(std::filesystem::exists(path + ".partial"));
  RunFile f(path);
  CHECK(f.attribute("status") == "interrupted");
  CHECK(f.attribute("stop_reason").find(signal + " received") != std::string::npos);
  const std::vector<double> t = f.series("t");
  REQUIRE(t.size() > 1);
  CHECK(f.snapshot_times().back() == t.back());
}

std::string cavity_51() { return test::scene_path("cavity_elastic_wall"); }

/// The signals blocked, as /proc's SigBlk line of STATUS gives them (hexadecimal).
unsigned long long blocked_mask(const std::string& status) {
  std::ifstream in(status);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("SigBlk:", 0) == 0) return std::stoull(line.substr(7), nullptr, 16);
  FAIL("no SigBlk line in " << status);
  return 0;
}

bool blocks_stop_signals(unsigned long long mask) {
  return (mask >> (SIGINT - 1) & 1) && (mask >> (SIGTERM - 1) & 1);
}

std::string first_line(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace

TEST_CASE("fsiv run stops on SIGTERM and SIGINT after its step, with the state reached") {
  for (auto [sig, name, code] : {std::tuple{SIGTERM, "SIGTERM", 143}, std::tuple{SIGINT, "SIGINT", 130}}) {
    const std::string dir = test::scratch_dir(std::string("stop_run_") + name), out = dir + "/run.h5";
    pid_t pid = start_fsiv({"run", cavity_51(), "--set", "grid.nx=51", "--set", "grid.ny=51", "--solid", "sls",
                            "--out", out, "--threads", "1"},
                           dir);
    wait_for(out + ".partial", 1.0);
    kill(pid, sig);
    int status = wait_exit(pid);
    INFO(name);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == code);
    check_interrupted(out, name);
  }
}

TEST_CASE("A second signal, or SIGKILL, ends fsiv run at once, and the .partial file still opens") {
  for (bool twice : {true, false}) {
    const std::string dir = test::scratch_dir(twice ? "stop_twice" : "stop_kill"), out = dir + "/run.h5";
    pid_t pid = start_fsiv({"run", cavity_51(), "--set", "grid.nx=51", "--set", "grid.ny=51", "--solid", "zfm",
                            "--out", out, "--threads", "1"},
                           dir);
    wait_for(out + ".partial", 1.0);
    if (twice) {
      // Two signals while it is stopped, delivered together when it continues: the same
      // signal twice would be delivered once, and a run that stops faster than the
      // second arrives never sees it.
      kill(pid, SIGSTOP);
      kill(pid, SIGINT);
      kill(pid, SIGTERM);
      kill(pid, SIGCONT);
    } else {
      kill(pid, SIGKILL);
    }
    int status = wait_exit(pid);
    REQUIRE(WIFSIGNALED(status));
    if (twice) CHECK((WTERMSIG(status) == SIGTERM || WTERMSIG(status) == SIGINT));
    else CHECK(WTERMSIG(status) == SIGKILL);
    RunFile f(out + ".partial");
    CHECK(f.snapshot_times().size() >= 1);
    CHECK(f.grid().nx == 51);
  }
}

TEST_CASE("Two runs given one --out: the second is refused and the first's file stays whole, and a dead writer's lock is "
          "taken over") {
  const std::string dir = test::scratch_dir("stop_lock"), out = dir + "/run.h5";
  const std::vector<std::string> run{"run", cavity_51(), "--set", "grid.nx=51", "--set", "grid.ny=51", "--solid", "sls",
                                     "--out", out, "--threads", "1"};
  pid_t first = start_fsiv(run, dir);
  wait_for(out + ".partial", 0.5);
  const std::string second_dir = dir + "/second";
  std::filesystem::create_directories(second_dir);
  int status = wait_exit(start_fsiv(run, second_dir));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
  CHECK(test::file_text(second_dir + "/err.txt").find("another fsiv (pid " + std::to_string(first) + ") is writing this run") != std::string::npos);
  kill(first, SIGTERM);
  status = wait_exit(first);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 143);
  check_interrupted(out, "SIGTERM");
  CHECK_FALSE(std::filesystem::exists(out + ".lock"));
  // A writer killed outright leaves its lock; the next run on that path takes it over.
  pid_t killed = start_fsiv(run, dir);
  wait_for(out + ".partial", 0.5);
  kill(killed, SIGKILL);
  wait_exit(killed);
  REQUIRE(std::filesystem::exists(out + ".lock"));
  std::vector<std::string> short_run = run;
  short_run.insert(short_run.end(), {"--set", "time.max_steps=3"});
  status = wait_exit(start_fsiv(short_run, dir));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(RunFile(out).attribute("status") == "completed");
  CHECK_FALSE(std::filesystem::exists(out + ".lock"));
}

TEST_CASE("Every thread of a running fsiv but its signal thread blocks SIGINT and SIGTERM, and a program it starts "
          "blocks neither") {
  const std::string dir = test::scratch_dir("stop_mask"), out = dir + "/run.h5";
  // ZFM: CHOLMOD orders its matrices with METIS, whose GKlib installs a SIGTERM handler
  // of its own around each ordering; the OpenMP and OpenBLAS threads are there too.
  pid_t pid = start_fsiv({"run", cavity_51(), "--set", "grid.nx=51", "--set", "grid.ny=51", "--solid", "zfm",
                          "--out", out, "--threads", "2"},
                         dir);
  wait_for(out + ".partial", 0.5);
  int signal_threads = 0, others = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    const std::string name = first_line(task.path() / "comm");
    INFO("thread " << task.path().filename().string() << " (" << name << ")");
    if (name == stop_thread_name) {
      ++signal_threads;
    } else {
      ++others;
      CHECK(blocks_stop_signals(blocked_mask((task.path() / "status").string())));
    }
  }
  CHECK(signal_threads == 1);
  CHECK(others >= 2);
  kill(pid, SIGTERM);
  int status = wait_exit(pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 143);
  check_interrupted(out, "SIGTERM");
  // fsiv report starts its Python; a stand-in records the mask it was given.
  const std::string python = dir + "/python";
  {
    std::ofstream script(python);
    script << "#!/bin/sh\ngrep SigBlk /proc/self/status > \"$2/mask.txt\"\n";
  }
  std::filesystem::permissions(python, std::filesystem::perms::owner_all);
  setenv("FSIV_PYTHON", python.c_str(), 1);
  status = wait_exit(start_fsiv({"report", dir}, dir));
  unsetenv("FSIV_PYTHON");
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  const std::string mask = dir + "/mask.txt";
  REQUIRE(std::filesystem::exists(mask));
  CHECK(blocked_mask(mask) == 0);
}

TEST_CASE("fsiv pair forwards SIGTERM to its runs, waits for them, and leaves no child") {
  const std::string dir = test::scratch_dir("stop_pair"), runs = dir + "/pair";
  pid_t pid = start_fsiv({"pair", cavity_51(), "--set", "grid.nx=51", "--set", "grid.ny=51", "--out", runs}, dir);
  wait_for(runs + "/zfm.h5.partial", 1.0);
  wait_for(runs + "/sls.h5.partial", 0.0);
  kill(pid, SIGTERM);
  int status = wait_exit(pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 143);
  for (const char* b : {"sls", "zfm"}) {
    check_interrupted(runs + "/" + b + ".h5", "SIGTERM");
    // Each run's log is in place beside its file, and no command's own copy is left.
    const std::string log = runs + "/" + b + ".log";
    REQUIRE(std::filesystem::exists(log));
    CHECK(test::file_text(log).find("interrupted") != std::string::npos);
  }
  for (const auto& f : std::filesystem::directory_iterator(runs)) {
    INFO(f.path().filename().string());
    CHECK(f.path().filename().string().find(".log.") == std::string::npos);
    CHECK(f.path().filename().string().find(".run.json.") == std::string::npos);
  }
  // No process still runs with this output folder in its command line.
  for (const auto& p : std::filesystem::directory_iterator("/proc")) {
    CHECK(test::file_text(p.path() / "cmdline").find(runs + "/") == std::string::npos);
  }
}

}  // namespace fsiv
