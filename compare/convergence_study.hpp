#pragma once
/// \file convergence_study.hpp
/// A convergence study (fsiv converge, a gate's ladder): a ladder of one scene run with
/// each back-end, quantities measured in every run, their errors against a reference,
/// observed orders, an uncertainty band, diagnostics, and the pair's verdict.
///
/// References (`--reference`):
///   extrapolated   (default) scalars: Richardson from the three finest levels (Celik's
///                  procedure), with four or more levels Eca & Hoekstra's least squares
///                  (discretization_error.hpp); the error of level k is |f_k - f_ext|.
///                  Profiles: the norms of successive differences d_k give the order and
///                  the band Fs d / (r^p - 1) of the finest level; no pointwise value.
///   finest         the finest level (the error of each other level against it). Biased:
///                  a first-order method reads 1.58 on a ratio-2 ladder. For comparison.
///   exact:SPEC     a named exact solution or an expression of x, y, t
///                  (exact_solutions.hpp), at the level's time: for profiles at their
///                  points, for FIELD@(X,Y) at the point, for material_x@(X0,Y0) at
///                  the rest position; other scalars take an expression (read at
///                  x = y = 0).
///   file:PATH      "coordinate,value" rows along a profile's line (reference_profile.hpp).
///
/// Diagnostics per quantity: monotone, oscillatory or divergent (each overlapping triplet
/// of levels), the spread of the triplet orders, a refinement ratio below 1.3 (Celik et al.
/// 2008), a floor (the finest change below `floor`, or 1e-12 of the quantity's size), and
/// an order that falls by more than half from one triplet to the next (a solver tolerance
/// or round-off reached before the asymptotic range).
///
/// The pair's verdict, per quantity, from the first two back-ends: D is the difference of
/// their extrapolated values (scalars) or the norm of the difference of their finest
/// profiles, U = sqrt(U_a^2 + U_b^2) the combined band of their finest levels;
///   "agree"          D <= U and both asymptotic (monotone, order in the reasonable range,
///                    not at a floor),
///   "differ"         D > U and both asymptotic,
///   "not asymptotic" otherwise: no verdict.
/// A wide band makes "agree" cheap, so the band is printed beside it and a gate can bound it.
#include <optional>
#include <string>
#include <vector>

#include "discretization_error.hpp"
#include "ladder.hpp"
#include "metrics.hpp"
#include "study_quantity.hpp"
#include "study_runs.hpp"

namespace fsiv {

struct ReferenceSpec {
  enum class Kind { extrapolated, finest, exact, file };
  Kind kind = Kind::extrapolated;
  std::string text = "extrapolated";  ///< as given
  std::string detail;                 ///< exact: the solution; file: the path
};
/// Throws std::invalid_argument for anything else than the four forms above.
ReferenceSpec parse_reference(const std::string& text);

struct StudySpec {
  std::string scene;
  std::vector<std::string> sets, backends;
  LadderSpec ladder;
  std::vector<QuantitySpec> quantities;
  ReferenceSpec reference;
  std::string norm = "l2";  ///< of a line profile
  double time = 0;          ///< every run ends here if > 0
  OrderRange range;
  double floor = 0;
};

struct QuantityStudy {
  QuantitySpec quantity;
  std::vector<double> values;   ///< scalars: one per level
  std::vector<double> t;        ///< the time each level was read at
  std::vector<double> error;    ///< against the reference, in the study's norm; may be empty
  std::vector<double> error_h;  ///< the levels' h for `error`
  OrderTable orders;            ///< of `error` (pairwise and least squares), if two or more
  SequenceEstimate estimate;    ///< from the values (scalars) or successive differences
  std::vector<std::string> warnings;
  std::string failure;          ///< why nothing could be measured ("" if it could)
  std::vector<Measure> finest;  ///< profiles: the finest level's measure, for the verdict
};

struct BackendStudy {
  std::string backend;
  std::vector<LadderLevel> levels;
  std::vector<RunOutcome> runs;  ///< one per level
  std::vector<std::string> files;
  std::vector<QuantityStudy> quantities;
  std::string failure;  ///< a run failed: no quantity measured
};

struct PairVerdict {
  std::string quantity, verdict;  ///< "agree", "differ", "not asymptotic"
  double difference = 0, band = 0;
  std::string why;
};

struct StudyResult {
  std::vector<BackendStudy> backends;
  std::vector<PairVerdict> verdicts;  ///< with two back-ends or more, one per quantity
  std::vector<std::string> warnings;  ///< of the ladder (ratios)
};

/// Checks every level's scene and the quantities' grammar; throws SceneError or
/// std::invalid_argument before any run.
std::vector<LadderLevel> check_study(const StudySpec& spec);

/// The run requests of the study, back-end by back-end and level by level, into DIR.
std::vector<RunRequest> study_requests(const StudySpec& spec, const std::vector<LadderLevel>& levels,
                                       const std::string& dir);

/// Makes (or reuses) the runs and measures every quantity.
StudyResult run_study(const StudySpec& spec, const std::string& dir, const RunPolicy& policy,
                      RunCache* cache = nullptr);

}  // namespace fsiv
