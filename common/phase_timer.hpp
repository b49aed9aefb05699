#pragma once
/// \file phase_timer.hpp
/// Named phases of one time step (Basilisk-style events) and their wall-clock timing.
/// A phase that a scene does not build still appears, with zero time: the stepper calls
/// every phase (an absent module is a null object that does nothing) but times only the
/// phases the scene declares, a set fixed when the simulation is built (forces: body
/// forces and surface tension; coupling: the solid's force on the fluid; interfaces: the
/// fluid level sets; solid: the solid's advance; properties: rho and mu when interfaces
/// move; advection: momentum).
#include <array>
#include <chrono>
#include <optional>

namespace fsiv {

enum class Phase { forces, coupling, interfaces, solid, properties, advection, viscous, projection, diagnostics };
constexpr int phase_count = 9;
constexpr std::array<const char*, phase_count> phase_names{"forces",    "coupling", "interfaces", "solid",      "properties",
                                                           "advection", "viscous",  "projection", "diagnostics"};

using PhaseTimes = std::array<double, phase_count>;
/// The phases a scene declares, by Phase.
using PhaseSet = std::array<bool, phase_count>;

/// Adds its lifetime, in seconds, to `sink`: a back-end's own split of its phases.
class Stopwatch {
 public:
  explicit Stopwatch(double& sink) : sink_(sink), start_(std::chrono::steady_clock::now()) {}
  ~Stopwatch() { sink_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  Stopwatch(const Stopwatch&) = delete;
  Stopwatch& operator=(const Stopwatch&) = delete;

 private:
  double& sink_;
  std::chrono::steady_clock::time_point start_;
};

/// A Stopwatch on one phase's slot of a step's times; with `declared`, it times the phase
/// only if the scene declares it (the slot of an absent module stays 0).
class ScopedPhase {
 public:
  ScopedPhase(PhaseTimes& times, Phase p) { watch_.emplace(times[static_cast<int>(p)]); }
  ScopedPhase(PhaseTimes& times, Phase p, const PhaseSet& declared) {
    if (declared[static_cast<int>(p)]) watch_.emplace(times[static_cast<int>(p)]);
  }

 private:
  std::optional<Stopwatch> watch_;
};

}  // namespace fsiv
