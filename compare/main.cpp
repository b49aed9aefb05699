// fsiv: run and compare fluid-structure scenes with interchangeable solid back-ends.
//
// Sample runs:
//   fsiv run data/scenes/cavity_re100.toml
//   fsiv run data/scenes/cavity_re100.toml --set grid.nx=64 --set grid.ny=64 --json
//   fsiv sample cavity_re100.h5 --field u --line x=0.5 --json
//
// Description:
//   One executable with subcommands; `fsiv --help` and `fsiv SUBCOMMAND --help` list
//   them and their options. See README.md for the scenes and the output layout.
#include <unistd.h>

#include <csignal>
#include <cstdlib>

#include "cli.hpp"
#include "stop_request.hpp"

int main(int argc, char** argv) {
  // The kernels' threads must sleep while they wait, or runs side by side slow each
  // other several times over (common/parallel.hpp). OpenMP reads its wait policy once,
  // when it loads, so fsiv sets it and starts itself again; a policy the environment
  // already gives is kept. SIGINT and SIGTERM are blocked first, so that the threads
  // libraries start before main block them too (stop_request.hpp).
  const bool policy_given = std::getenv("OMP_WAIT_POLICY") != nullptr;
  if (!policy_given || !fsiv::stop_signals_blocked()) {
    if (!policy_given) setenv("OMP_WAIT_POLICY", "passive", 1);
    fsiv::block_stop_signals();
    execv("/proc/self/exe", argv);  // returns only on failure: then run as we are
  }
  fsiv::install_stop_handlers();
  // A write beyond a file-size limit (ulimit -f) fails with EFBIG, reported as a failed
  // write (exit 4) with what the run file keeps, instead of killing fsiv with SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  return fsiv::cli_main(argc, argv);
}
