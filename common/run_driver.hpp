#pragma once
/// \file run_driver.hpp
/// The run loop around the stepper: time-step choice, output schedule, steady-state
/// stop, the blow-up watchdog, progress on a terminal, and the reference comparison at
/// the end. A blow-up (a non-finite field, |u| past watchdog.max_velocity, or a solver
/// failure) stops the run with the step, time and field named, writes the last good
/// state as a snapshot, and returns status "blew_up". A SIGINT or SIGTERM
/// (stop_request.hpp) stops it between steps: the state reached is written as a final
/// snapshot, and the status is "interrupted".
#include <stdexcept>
#include <string>
#include <vector>

#include "reference_profile.hpp"
#include "simulation.hpp"

namespace fsiv {

struct RunOptions {
  std::string out_path;        ///< "" writes no file
  bool progress = false;       ///< a progress line on stderr
  /// The run file this run continues (fsiv run --restart): its series start the new
  /// file's. The simulation's state was read from its /restart group.
  std::string continues;
};

struct ReferenceResult {
  ReferenceProfile reference;
  ProfileError error;
  bool ok = true;  ///< error.rms <= reference.rms_max, when a bound is given
};

struct RunSummary {
  std::string status;  ///< "completed", "blew_up" or "interrupted"
  std::string reason;
  long steps = 0;
  double t = 0, wall_s = 0;
  std::string out;
  double solid_volume_change = 0;
  PhaseTimes phase_s{};
  std::vector<ReferenceResult> references;
};

/// Memory ran out (std::bad_alloc) during the run: what was asked for, and the run file
/// keeps its snapshots (RUN.h5.partial).
class OutOfMemory : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a grid's run needs against what the process may have: "the grid's 160801 cells
/// need some 659 MB (4 KB a cell; a ZFM solid 2.4 times more), the process may use
/// 300 MB (ulimit -v)". For messages about running out of memory.
std::string memory_context(const Grid& grid);

/// Throws WriteError if the run file cannot be written (what it keeps is in the
/// message), OutOfMemory if memory runs out in a step.
RunSummary run_simulation(Simulation& sim, const RunOptions& options);

/// Compares the simulation's current velocity with one reference profile.
ReferenceResult check_reference(const Simulation& sim, const ReferenceProfile& ref);

}  // namespace fsiv
