#pragma once
/// \file run_comparison.hpp
/// Two run files of the same scene (typically SLS and ZFM, or a run and a finer
/// reference) compared through what both back-ends write alike: the solid's signed
/// distance solid_phi_s, the velocity, and the time series (run_writer.hpp).
///
/// At each compared time (a snapshot of both runs):
///   interface   Hausdorff and mean symmetric distance between the zero contours of
///               solid_phi_s, in length units and in grid spacings (dx = min spacing);
///   velocity    norms of |u_a - u_b| of the cell-centred velocity: over the domain
///               and over the cells inside the solid in both runs (weights: cell area,
///               or volume when axisymmetric); along a line, of u on its own points
///               (weights: the spacing along the line).
/// Per run: status, steps, wall time, solid volume change (final and max |.|), max |u|
/// inside the solid at the end, kinetic and elastic energy at the end (their histories
/// are the series kinetic_energy and solid_elastic_energy), maxima over the run of |u|,
/// the solid's displacement and stretch, the largest dt against the eq. (29) bound, and
/// per-phase time totals.
#include <optional>
#include <string>
#include <vector>

#include "metrics.hpp"

namespace fsiv {

struct RunFacts {
  std::string path, backend, status, reason;
  double steps = 0, wall_s = 0, t_final = 0;
  double volume_change_final = 0, volume_change_max = 0, max_velocity_inside_final = 0;
  double volume_change_det_final = 0;  ///< the same change read from det A (solid_volume_change_det)
  double kinetic_energy_final = 0, elastic_energy_final = 0;
  /// maxima over the run: |u| in the domain, the solid's stress, displacement and principal stretch
  double max_velocity = 0, max_stress = 0, max_displacement = 0, max_stretch = 0;
  double displacement_final = 0;  ///< the solid's largest displacement at the end of the run
  double remeshes = 0;  ///< a Lagrangian back-end's re-meshes over the run (solid_remeshes at the end)
  /// max over the steps of dt / dt_stable (eq. 29, without the cfl factor); 0 if no term applied
  double dt_over_stable = 0;
  std::vector<std::pair<std::string, double>> phase_s;  ///< totals per phase
};
RunFacts read_run_facts(const std::string& path);

struct ComparedTime {
  double t = 0;
  std::optional<InterfaceDistance> interface;  ///< when both runs have a solid
  Norms velocity_domain, velocity_solid;
  std::optional<Norms> velocity_line;
};

struct RunComparison {
  RunFacts a, b;
  double dx = 0;
  std::string line;  ///< "" when no line was asked for
  std::vector<ComparedTime> times;
};

/// Compares at the given times (each matched to the nearest snapshot of each run; none:
/// every time that has a snapshot in both). Throws std::runtime_error if the grids differ
/// or a file is not a run file, std::invalid_argument for a bad line.
RunComparison compare_runs(const std::string& a, const std::string& b, const std::vector<double>& times,
                           const std::string& line = "");

}  // namespace fsiv
