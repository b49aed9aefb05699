#pragma once
/// \file phase_timer.hpp
/// Named phases of one time step (Basilisk-style events) and their wall-clock timing.
/// A phase that a scene does not build still appears, with zero time: the stepper times a
/// phase only when its module is present (forces: body forces and surface tension;
/// coupling: the solid's force on the fluid; interfaces: the fluid level sets; solid: the
/// solid's advance; properties: rho and mu when interfaces move; advection: momentum).
#include <array>
#include <chrono>

namespace fsiv {

enum class Phase { forces, coupling, interfaces, solid, properties, advection, viscous, projection, diagnostics };
constexpr int phase_count = 9;
constexpr std::array<const char*, phase_count> phase_names{"forces",    "coupling", "interfaces", "solid",      "properties",
                                                           "advection", "viscous",  "projection", "diagnostics"};

using PhaseTimes = std::array<double, phase_count>;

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

/// A Stopwatch on one phase's slot of a step's times.
class ScopedPhase : public Stopwatch {
 public:
  ScopedPhase(PhaseTimes& times, Phase p) : Stopwatch(times[static_cast<int>(p)]) {}
};

}  // namespace fsiv
