#pragma once
/// \file gate_file.hpp
/// Accuracy gates (fsiv gate): a TOML file of `[[gate]]` tables, each a scene, a back-end,
/// a metric and one bound. Malformed files raise SceneError (file, line, key).
///
///   [[gate]]
///   name    = "Couette, SLS, 32 cells: volume kept"   # unique
///   scene   = "data/scenes/couette_elastic_layer.toml" # from the current folder, else
///                                                      # from the gate file's folder up
///   backend = "sls"          # sls | zfm | none: one run;  pair: sls and zfm
///   set     = ["grid.ny=32", "grid.nx=4"]              # overrides (optional)
///   metric  = "max_volume_change"
///   max     = 1e-3           # and/or min = ...
///   divide_by = "an earlier gate's name"   # optional: the value is this gate's metric
///                            # over that gate's value (a scaling check, e.g. a ratio)
///   measured = 2.5e-14       # the value measured when the bound was set
///   why     = "..."          # why a bound is looser than the rule below allows
///
/// A bound holds its measured value beside it and is tight around it (bound_problems):
/// a max within 10 times the measured value, a min within a tenth of it, unless `why`
/// says what makes a wider margin right (round-off that scales with the grid, a known
/// oscillation); pass/fail metrics (completed, blew_up, agree) are exact. `fsiv gate
/// --check-bounds` reports the gates that break this, without running them.
///
/// Metrics of one run: completed (1 or 0), blew_up (1 if it stopped with exit 3),
/// volume_change (|dV/V| at the end), max_volume_change, max_velocity_inside (at the end),
/// max_velocity, max_stress, max_displacement, max_stretch (maxima over the run),
/// displacement (the solid's largest displacement at the end: a loaded state, where
/// max_displacement also holds the start-up transient),
/// dt_over_stable (the largest dt / eq. (29) bound over the steps), remeshes (ZFM's count),
/// wall_s. Gates on the same scene, back-end and overrides share one run. Of a run that
/// blew up only completed, blew_up, dt_over_stable and wall_s are measured; the other
/// metrics fail the gate ("not evaluated") instead of reading the blow-up's values. Of a pair: interface_hausdorff_dx, interface_mean_dx (max over the common
/// snapshots), velocity_linf (max over them of the domain L-inf of |u_sls - u_zfm|).
/// Of a ladder (convergence_study.hpp; `ladder = [16, 32, 64]`, `quantity = "u@x=0.5"` or
/// `line = "x=0.5"` for u on it, optional `refine` (grid | time | both | a scene key), `dt`
/// (both), `reference` (extrapolated | finest | exact:SPEC | file:PATH), `norm` (l2),
/// `time`, `order_range = [0.5, 2.1]`, `floor`): order (study_tables.hpp's reported
/// order), observed_order (from successive differences, Eca-Hoekstra with four levels or
/// more), error (the finest level's against the reference), band (the finest level's
/// absolute uncertainty), band_relative (band / |extrapolated value|, scalars),
/// order_spread (of the triplet orders). A ladder with backend = "pair" runs the first two
/// back-ends: agree (1 for "agree", 0 for "differ" or "not asymptotic"), verdict_band
/// (the combined band), verdict_difference.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fsiv {

struct Gate {
  std::string name, scene, backend, metric;
  std::vector<std::string> sets;
  std::optional<double> max, min;  ///< at least one
  std::string divide_by;           ///< "" or the name of an earlier gate
  std::vector<double> ladder;  ///< empty: not a ladder gate
  std::string refine = "grid", line, quantity, reference = "extrapolated", norm = "l2";
  double dt = 0, time = 0, floor = 0;
  std::optional<std::pair<double, double>> order_range;
  std::optional<double> measured;
  std::string why;
  long line_number = 0;
};

/// What is wrong with a gate's bounds against its measured value (empty: nothing).
std::vector<std::string> bound_problems(const Gate& g);

const std::vector<std::string>& run_metrics();
const std::vector<std::string>& pair_metrics();
const std::vector<std::string>& ladder_metrics();
const std::vector<std::string>& pair_ladder_metrics();

/// Reads and checks a gate file; scene paths come back resolved.
std::vector<Gate> read_gate_file(const std::string& path);

/// The gate file's optional [launcher] table: where its runs are made by default (keys
/// launcher = "local" | "slurm", partition, time, mem, cpus_per_task; the command line's
/// options win). Empty strings and 0 where the table says nothing.
struct GateLauncher {
  std::string launcher, partition, time, mem;
  int cpus_per_task = 0;
};
GateLauncher read_gate_launcher(const std::string& path);

}  // namespace fsiv
