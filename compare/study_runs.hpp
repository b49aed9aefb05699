#pragma once
/// \file study_runs.hpp
/// The runs behind fsiv pair, converge and gate: each an `fsiv run` child process
/// (process_pool.hpp) writing OUT.h5, its JSON summary OUT.run.json and its log OUT.log.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ladder.hpp"
#include "slurm_launcher.hpp"
#include "solid_factory.hpp"

namespace fsiv {

struct RunRequest {
  std::string scene, backend, out;  ///< out: the run file (.h5)
  std::vector<std::string> sets;
};

struct RunOutcome {
  int exit_code = -1;
  double wall_s = 0;    ///< the solver's wall time, from the run file (0 if it has none)
  std::string log;      ///< the child's standard error
  bool reused = false;  ///< read from a run file made before (reusable_run), not run again
};

/// Runs at once by default: two where the machine has two cores or more, else one.
int default_jobs();

/// How a command's runs are made: how many at once, whether a complete run file left by
/// an earlier command is reused (reusable_run; --fresh turns it off), and where: the
/// local process pool, or with `slurm` set the tasks of a Slurm array job
/// (slurm_launcher.hpp; then `jobs` plays no part, each task has its cpus_per_task).
struct RunPolicy {
  int jobs = default_jobs();
  bool reuse = true;
  std::optional<SlurmOptions> slurm;
};

/// The fsiv executable children run: $FSIV_EXECUTABLE if set, else this process's own.
std::string fsiv_executable();

/// The outcome of a run already made, if request.out holds one: a run file with status
/// "completed", written after the fsiv executable `exe` was (so a rebuilt fsiv runs again),
/// of the same resolved scene (the TOML after overrides), beside a JSON summary whose
/// reference checks all passed. So an interrupted pair, converge or gate, started again
/// into the same folder, runs only what is missing or incomplete.
std::optional<RunOutcome> reusable_run(const RunRequest& request, const std::string& exe);

/// Runs the requests, policy.jobs at a time, reusing complete runs if policy.reuse.
/// Throws std::runtime_error if a child cannot start.
std::vector<RunOutcome> run_requests(const std::vector<RunRequest>& requests, const RunPolicy& policy);

/// Runs one command has already made (fsiv gate: gates on the same runs share them):
/// run_key(request) -> (its file, its outcome).
using RunCache = std::map<std::string, std::pair<std::string, RunOutcome>>;
/// What makes two requests the same run: scene, back-end and overrides, in order.
std::string run_key(const RunRequest& request);

/// The outcomes of `requests`: from the cache where it holds them (their files' paths
/// then replace the requests'), the others run (run_requests) and added to it. A null
/// cache runs them all.
std::vector<RunOutcome> cached_runs(std::vector<RunRequest>& requests, const RunPolicy& policy, RunCache* cache);

/// The runs of a ladder's levels, back-end by back-end and level by level, as
/// run_ladders makes them.
std::vector<RunRequest> ladder_requests(const std::string& scene, const std::vector<std::string>& sets,
                                       const std::vector<std::string>& backends, const std::vector<LadderLevel>& levels,
                                       double time, const std::string& dir);

/// The two runs of a pair (fsiv pair, a gate with backend = "pair"): the registry's first
/// two back-ends (solid_backends), into DIR/NAME.h5.
std::vector<RunRequest> pair_requests(const std::string& scene, const std::vector<std::string>& sets,
                                      const std::string& dir);

/// A run's work for ordering a batch, largest first: cells times cells across (the steps
/// a unit of time takes at a fixed CFL number) times the simulated time. 0 if its scene
/// does not load.
double estimated_work(const RunRequest& request);

}  // namespace fsiv
