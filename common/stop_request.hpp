#pragma once
/// \file stop_request.hpp
/// A graceful stop on SIGINT or SIGTERM.
///
/// The signal is only recorded. The run loop (run_driver.cpp) looks at it between
/// steps: it finishes the step it is in, writes a final snapshot, and closes the run
/// file with status "interrupted". The process pool (compare/process_pool.cpp) forwards
/// it to its children, which run in process groups of their own so that a Ctrl-C on the
/// terminal reaches them once, through the pool; it then waits for them and stops its
/// command (StopRequested). A second signal ends the process at once (its registered
/// children with it), as the signal would have without a handler. The exit code of an
/// interrupted command is 128 + the signal: 130 for SIGINT, 143 for SIGTERM, the
/// shell's convention.
///
/// Why one thread takes the signals (sigwait) and every other blocks them: METIS, which
/// CHOLMOD calls to order a matrix, swaps in a handler of its own for SIGTERM around
/// each ordering (GKlib's gk_sigtrap) and restores ours without SA_RESTART. A SIGTERM
/// that arrived during an ordering was taken by METIS and lost, and the run went on to
/// its end (3 of 77 pairs under load). A blocked signal waits for sigwait, whatever
/// handler is installed. The mask must hold in threads that libraries start before
/// main (OpenBLAS's), so fsiv's main blocks both signals before it starts itself
/// again (main.cpp): a mask is kept across exec.
#include <sys/types.h>

namespace fsiv {

/// Blocks SIGINT and SIGTERM in the calling thread, and so in the threads it starts and
/// in a program it becomes by exec.
void block_stop_signals();
/// Whether the calling thread blocks both.
bool stop_signals_blocked();
/// Blocks both and starts the thread that takes them; also installs a handler with the
/// same rule for a thread that does not block them. fsiv's main calls it; once is enough.
void install_stop_handlers();
/// That thread's name (/proc/PID/task/TID/comm), the one thread that does not block them.
inline constexpr const char* stop_thread_name = "fsiv-signals";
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
