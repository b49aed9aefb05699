#include "cli_launcher.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "cli.hpp"

namespace fsiv {

void add_launcher_options(CLI::App* c, LauncherArgs& a) {
  c->add_option("--launcher", a.launcher,
                "Where the runs are made: local (a process pool on this machine) or slurm (the tasks of one sbatch "
                "--array job; the output folder must be on a file system the nodes share, and fsiv at the same path "
                "on each)")
      ->check(CLI::IsMember({"local", "slurm"}));
  c->add_option("--partition", a.partition, "Slurm: the partition (default: the cluster's)");
  c->add_option("--time-limit", a.time, "Slurm: each task's time limit, passed to sbatch --time (e.g. 01:30:00)");
  c->add_option("--mem", a.mem, "Slurm: each task's memory, as sbatch --mem takes it (e.g. 4G)");
  c->add_option("--cpus-per-task", a.cpus_per_task, "Slurm: cores a task has, and the kernel threads its run uses (1)")
      ->check(CLI::Range(1, 256));
  c->add_flag("--no-wait", a.no_wait,
              "Slurm: submit the runs and return; `fsiv collect DIR` (or the same command again) finishes from the files");
}

RunPolicy run_policy(int jobs, bool fresh, const LauncherArgs& a) {
  RunPolicy p{jobs, !fresh, std::nullopt};
  if (a.launcher != "slurm") {
    if (a.no_wait || !a.partition.empty() || !a.time.empty() || !a.mem.empty() || a.cpus_per_task != 0)
      throw std::invalid_argument("--no-wait, --partition, --time-limit, --mem and --cpus-per-task need --launcher slurm");
    return p;
  }
  p.slurm = SlurmOptions{a.partition, a.time, a.mem, a.cpus_per_task > 0 ? a.cpus_per_task : 1, !a.no_wait};
  return p;
}

LauncherArgs with_defaults(LauncherArgs a, const LauncherArgs& d) {
  if (a.launcher.empty()) a.launcher = d.launcher;
  if (a.launcher != "slurm") return a;  // the file's Slurm options serve a Slurm launcher only
  if (a.partition.empty()) a.partition = d.partition;
  if (a.time.empty()) a.time = d.time;
  if (a.mem.empty()) a.mem = d.mem;
  if (a.cpus_per_task == 0) a.cpus_per_task = d.cpus_per_task;
  return a;
}

void save_submitted_command(const std::string& dir, int argc, const char* const* argv) {
  std::filesystem::create_directories(dir + "/slurm");
  std::ofstream out(dir + "/slurm/command.txt");
  out << std::filesystem::current_path().string() << "\n";  // where its relative paths start
  for (int k = 1; k < argc; ++k)
    if (std::string(argv[k]) != "--no-wait") out << argv[k] << "\n";
}

CommandRunner add_collect_command(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand(
      "collect", "Finish a pair, converge or gate submitted with --launcher slurm --no-wait: wait for its tasks, then "
                 "compare, order and report as the command does");
  c->add_option("dir", *dir, "The folder the submission printed")->required()->check(CLI::ExistingDirectory);
  c->footer("It runs the submitted command again (DIR/slurm/command.txt): complete runs are read from their files,\n"
            "tasks still queued are waited for, and failed ones are submitted again.");
  return [dir] {
    std::ifstream in(*dir + "/slurm/command.txt");
    if (!in) {
      std::cerr << "error: " << *dir << "/slurm/command.txt: no submitted command here (fsiv collect takes the folder "
                << "that a --no-wait submission printed)\n";
      return exit_bad_input;
    }
    std::string cwd;
    std::getline(in, cwd);
    std::vector<std::string> args;
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) args.push_back(line);
    std::error_code ec;
    std::filesystem::current_path(cwd, ec);
    if (ec) {
      std::cerr << "error: " << *dir << "/slurm/command.txt: cannot enter the submission's folder " << cwd << ": "
                << ec.message() << "\n";
      return exit_bad_input;
    }
    return cli_main(args);
  };
}

}  // namespace fsiv
