#pragma once
/// \file slurm_launcher.hpp
/// Runs a command's `fsiv run` children as the tasks of one Slurm array job, instead of
/// the local process pool (`--launcher slurm` on pair, converge and gate). Each task runs
/// its child's command line in the output folder (which must be on a file system the
/// nodes share, with fsiv at the same path on each) and writes its exit code beside its
/// log; the command polls squeue until every task has ended. A task that ends without
/// an exit code (cancelled, timed out, its node lost) is that run's failure, with
/// Slurm's state in its log. Scripts, Slurm's logs and the submitted job ids are kept in
/// OUT/slurm/. Reference: the sbatch(1) and squeue(1) manuals of Slurm 22.05.
#include <stdexcept>
#include <string>
#include <vector>

#include "process_pool.hpp"

namespace fsiv {

/// sbatch options; an empty string leaves Slurm's default.
struct SlurmOptions {
  std::string partition, time, mem;
  int cpus_per_task = 1;
  bool wait = true;  ///< false: submit and return (RunsSubmitted)
};

/// Thrown after submitting when SlurmOptions::wait is false. Not a std::exception, so
/// that the commands' error handlers let it through to cli_main, as StopRequested.
struct RunsSubmitted {
  std::string job;
  size_t tasks;
  std::string dir;  ///< the command's output folder (its runs' common folder)
  std::string message() const;
};

/// Runs `jobs` (each with its stdout and stderr paths) as one array job, its scripts in
/// `dir`; tasks of an earlier submission still queued for the same stdout path are waited
/// for instead of submitted again. Returns each job's exit code (128 + 9 for a task Slurm
/// ended without one). Throws std::runtime_error if sbatch fails, RunsSubmitted when not
/// waiting, StopRequested (the job cancelled) on a stop signal.
std::vector<JobResult> run_jobs_slurm(const std::vector<Job>& jobs, const SlurmOptions& options, const std::string& dir);

}  // namespace fsiv
