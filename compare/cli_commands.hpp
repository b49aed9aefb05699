#pragma once
/// \file cli_commands.hpp
/// Subcommands of `fsiv`: each registers its options on the app and returns a runner.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace fsiv {

using CommandRunner = std::function<int()>;

CommandRunner add_run_command(CLI::App& app);
CommandRunner add_sample_command(CLI::App& app);
CommandRunner add_compare_command(CLI::App& app);
CommandRunner add_pair_command(CLI::App& app);
CommandRunner add_report_command(CLI::App& app);
CommandRunner add_converge_command(CLI::App& app);
CommandRunner add_gate_command(CLI::App& app);

/// Writes DIR/report.html (compare/report.py) from DIR/compare.json and DIR/converge.json,
/// with interface overlays at the snapshots nearest `overlay_times` (none: four spread).
int make_report(const std::string& dir, bool quiet, const std::vector<double>& overlay_times = {});
/// report.py: $FSIV_REPORT_SCRIPT if set, else the installed copy (PREFIX/share/fsiv/,
/// found from the executable's folder), else the source tree's.
std::string report_script();

}  // namespace fsiv
