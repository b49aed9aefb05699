#pragma once
/// \file cli_launcher.hpp
/// Where pair, converge and gate make their runs: `--launcher local` (the process pool,
/// the default) or `--launcher slurm` (one array job; slurm_launcher.hpp) with the sbatch
/// options, and `fsiv collect DIR`, which finishes a command submitted with --no-wait.
#include <CLI/CLI.hpp>
#include <string>

#include "cli_commands.hpp"
#include "study_runs.hpp"

namespace fsiv {

/// The options as given: empty strings and 0 where the command line says nothing.
struct LauncherArgs {
  std::string launcher, partition, time, mem;
  int cpus_per_task = 0;
  bool no_wait = false;
};

/// --launcher, --partition, --time-limit (sbatch --time; converge has its own --time), --mem,
/// --cpus-per-task, --no-wait.
void add_launcher_options(CLI::App* command, LauncherArgs& args);
/// The run policy of a command (launcher local unless given; a task has 1 core unless
/// given); throws std::invalid_argument for Slurm options without --launcher slurm.
RunPolicy run_policy(int jobs, bool fresh, const LauncherArgs& args);
/// `given` with what it leaves unset taken from `defaults` (a gate file's [launcher]).
LauncherArgs with_defaults(LauncherArgs given, const LauncherArgs& defaults);
/// Keeps a submission's working folder and command line (one argument a line) in
/// DIR/slurm/command.txt, for fsiv collect.
void save_submitted_command(const std::string& dir, int argc, const char* const* argv);

CommandRunner add_collect_command(CLI::App& app);

}  // namespace fsiv
