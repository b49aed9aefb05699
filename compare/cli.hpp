#pragma once
/// \file cli.hpp
/// The `fsiv` command line. Exit codes: 0 success, 1 a gate or check failed, 2 bad
/// input (scene, arguments, missing file), 3 the simulation blew up, 4 an output could
/// not be written (no space, permission, quota: write_error.hpp), 5 out of memory.
#include <string>
#include <vector>

namespace fsiv {

constexpr int exit_ok = 0, exit_check_failed = 1, exit_bad_input = 2, exit_blew_up = 3, exit_write_failed = 4,
              exit_out_of_memory = 5;
/// An interrupted command exits with this plus the signal (130 SIGINT, 143 SIGTERM).
constexpr int exit_interrupted_base = 128;

/// Runs the command line; callable in-process (tests) as well as from main().
int cli_main(int argc, const char* const* argv);
int cli_main(const std::vector<std::string>& args);

}  // namespace fsiv
