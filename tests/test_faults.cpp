// Faults a long run meets (common/write_error.hpp, common/run_writer.hpp): a disk that
// fills up, a file-size limit, memory that runs out. fsiv must stop with its own exit
// code (4 a failed write, 5 out of memory) and a message that names the file and the
// cause, never by a signal; the run file keeps every snapshot and series point written
// before, under its .partial name, and opens. The file-size limit (ulimit -f) needs no
// root; the full disk is a 2 MB tmpfs, mounted where the test may (as root in CI), else
// that case says why it did not run.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "catch.hpp"
#include "run_file.hpp"
#include "test_support.hpp"

namespace fsiv {
namespace {

/// Runs `fsiv ARGS` through bash (ulimit in KB) with `limits` first; its stderr into
/// DIR/err.txt. Returns the exit code, or 128 + the signal that ended it.
int fsiv_under(const std::string& limits, const std::string& args, const std::string& dir) {
  const std::string cmd = "bash -c '" + limits + "; exec " + std::string(FSIV_CLI) + " " + args + "' > " + dir +
                          "/out.txt 2> " + dir + "/err.txt";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

const std::string cavity_many_snapshots =
    "--set grid.nx=51 --set grid.ny=51 --set time.end=5 --set output.interval=0.05";

/// The checks of a run stopped by a failed write: exit 4, the cause named, and a partial
/// file with its snapshots and series that fsiv sample reads.
void check_stopped_run(int code, const std::string& dir, const std::string& run, const std::string& cause) {
  const std::string err = test::file_text(dir + "/err.txt");
  INFO(err);
  CHECK(code == 4);
  CHECK(err.find("cannot write " + run + ".partial") != std::string::npos);
  CHECK(err.find(cause) != std::string::npos);
  CHECK(err.find("keeps its") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(run));
  REQUIRE(std::filesystem::exists(run + ".partial"));
  RunFile file(run + ".partial");
  CHECK(file.attribute("status") == "write_failed");
  CHECK(file.attribute("stop_reason").find(cause) != std::string::npos);
  const std::vector<double> times = file.snapshot_times(), t = file.series("t");
  CHECK(times.size() >= 2);
  REQUIRE_FALSE(t.empty());
  CHECK(t.back() == Approx(times.back()).margin(1e-12));  // the series reach the last snapshot
  CHECK(fsiv_under("true", "sample " + run + ".partial --line x=0.5", dir) == 0);
}

}  // namespace

TEST_CASE("A file-size limit stops a run with exit 4 naming it, and its file keeps its snapshots and series",
          "[unit]") {
  const std::string dir = test::scratch_dir("fault_file_size");
  const int code = fsiv_under("ulimit -f 1500",
                              "run " + test::scene_path("cavity_elastic_wall") + " " + cavity_many_snapshots +
                                  " --out " + dir + "/w.h5",
                              dir);
  check_stopped_run(code, dir, dir + "/w.h5", "file too large");
}

TEST_CASE("A full disk stops a run and a pair with exit 4, each file keeping what it wrote", "[unit]") {
  const std::string dir = test::scratch_dir("fault_full_disk"), disk = dir + "/disk";
  std::filesystem::create_directories(disk);
  if (std::system(("mount -t tmpfs -o size=2m tmpfs " + disk + " 2> /dev/null").c_str()) != 0) {
    WARN("a tmpfs could not be mounted (it needs root): the full-disk case did not run");
    return;
  }
  struct Unmount {
    std::string path;
    ~Unmount() { (void)std::system(("umount " + path).c_str()); }
  } unmount{disk};
  const int code = fsiv_under("true",
                              "run " + test::scene_path("cavity_elastic_wall") + " " + cavity_many_snapshots +
                                  " --out " + disk + "/w.h5",
                              dir);
  check_stopped_run(code, dir, disk + "/w.h5", "no space left on device");
  std::filesystem::remove(disk + "/w.h5.partial");
  const int pair = fsiv_under("true",
                              "pair " + test::scene_path("cavity_elastic_wall") + " " + cavity_many_snapshots +
                                  " --no-report --out " + disk + "/p",
                              dir);
  const std::string err = test::file_text(dir + "/err.txt");
  INFO(err);
  CHECK(pair == 4);
  CHECK(err.find("the sls run exited with 4") != std::string::npos);
  CHECK(err.find("the zfm run exited with 4") != std::string::npos);
  // Which run fills the disk first varies; the other may stop before its first snapshot.
  size_t snapshots = 0;
  for (const char* backend : {"sls", "zfm"}) {
    const std::string run = disk + "/p/" + backend + ".h5.partial";
    REQUIRE(std::filesystem::exists(run));
    if (err.find(run + " keeps its") != std::string::npos) snapshots += RunFile(run).snapshot_times().size();
  }
  CHECK(snapshots >= 2);
}

TEST_CASE("Memory that runs out is reported as such with exit 5, with what the grid needs", "[unit]") {
#if defined(__SANITIZE_ADDRESS__)
  WARN("AddressSanitizer reserves its shadow memory beyond any ulimit -v: the out-of-memory case runs in the Release "
       "build only");
  return;
#endif
  const std::string dir = test::scratch_dir("fault_memory");
  const int code = fsiv_under("ulimit -v 300000",
                              "run " + test::scene_path("cavity_elastic_wall") +
                                  " --set grid.nx=401 --set grid.ny=401 --set time.end=0.1 --out " + dir + "/m.h5",
                              dir);
  const std::string err = test::file_text(dir + "/err.txt");
  INFO(err);
  CHECK(code == 5);
  CHECK(err.find("out of memory") != std::string::npos);
  CHECK(err.find("160801 cells") != std::string::npos);
  CHECK(err.find("ulimit -v") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir + "/m.h5"));
  CHECK_FALSE(std::filesystem::exists(dir + "/m.h5.partial"));
}

}  // namespace fsiv
