#pragma once
/// \file process_pool.hpp
/// Runs child processes, a few at a time: `fsiv run` for fsiv pair, converge and gate,
/// and the report script. Runs in parallel come from processes, so two cores run two
/// scenes at once without sharing any state.
#include <string>
#include <vector>

namespace fsiv {

struct Job {
  std::vector<std::string> argv;  ///< argv[0] is the program
  std::string stdout_path, stderr_path;  ///< empty: this process's own
};

struct JobResult {
  int exit_code = -1;  ///< the child's exit code; 128 + signal if it was killed
  double wall_s = 0;
};

/// Runs the jobs, at most `parallel` at once; returns when all have finished.
/// Throws std::runtime_error if a process cannot be started. On a stop request
/// (stop_request.hpp) it starts no more, forwards the signal to the running children,
/// waits for them, and throws StopRequested.
std::vector<JobResult> run_jobs(const std::vector<Job>& jobs, int parallel);

/// The path of the running executable (/proc/self/exe).
std::string self_executable();

}  // namespace fsiv
