#pragma once
/// \file stop_request.hpp
/// A graceful stop on SIGINT or SIGTERM.
///
/// The handler only records the signal. The run loop (run_driver.cpp) looks at it
/// between steps: it finishes the step it is in, writes a final snapshot, and closes the
/// run file with status "interrupted". The process pool (compare/process_pool.cpp)
/// forwards it to its children, which run in process groups of their own so that a
/// Ctrl-C on the terminal reaches them once, through the pool; it then waits for them
/// and stops its command (StopRequested). A second signal ends the process at once
/// (its registered children with it), as the signal would have without a handler.
/// The exit code of an interrupted command is 128 + the signal: 130 for SIGINT, 143 for
/// SIGTERM, the shell's convention.
#include <sys/types.h>

namespace fsiv {

/// Installs the handler for SIGINT and SIGTERM (fsiv's main does, once).
void install_stop_handlers();
/// The signal that asked for a stop, or 0.
int stop_signal();
/// What the handler records on a first signal (tests call it).
void request_stop(int signal);
/// Forgets a request (tests, between in-process runs).
void clear_stop_request();

/// Children that a second signal must take down with the process (at most 256 at once;
/// more are not recorded).
void register_child(pid_t pid);
void unregister_child(pid_t pid);

/// Thrown, past every std::exception handler, by a command whose children were stopped;
/// the command line's main turns it into the exit code 128 + signal.
struct StopRequested {
  int signal;
};

}  // namespace fsiv
