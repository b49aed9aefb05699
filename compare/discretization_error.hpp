#pragma once
/// \file discretization_error.hpp
/// The discretization error of one quantity from a ladder of solutions, as code
/// verification practice estimates it; plain numbers in, so tested on their own.
///
/// Three levels (Roache; Celik et al. 2008, J. Fluids Eng. 130, 078001). Level 1 is the
/// finest: spacings h1 < h2 < h3, ratios r21 = h2/h1, r32 = h3/h2, values f1, f2, f3,
/// e21 = f2 - f1, e32 = f3 - f2, s = sign(e32/e21). The observed order solves
///   p = | ln|e32/e21| + q(p) | / ln r21,   q(p) = ln((r21^p - s) / (r32^p - s))
/// by fixed-point iteration (q = 0 for equal ratios); then
///   f_ext = (r21^p f1 - f2) / (r21^p - 1),   e_a = |e21 / f1|,
///   GCI21 = Fs e_a / (r21^p - 1)  (relative),   U = Fs |e21| / (r21^p - 1)  (absolute),
/// with Fs = 1.25 for a reasonable order (in [0.5, 2.1), the range of Eca & Hoekstra's
/// 1.25) and 3 otherwise (Roache's factor for doubtful data). e32 / e21 < 0 is
/// oscillatory convergence, |e21| > |e32| divergence.
///
/// Four or more levels (Eca & Hoekstra 2014, J. Comput. Phys. 262, 104-130): least-squares
/// fits of f = f0 + a h^p (p free; unweighted, and with weights proportional to 1/h,
/// the one with the smaller standard deviation kept) and of the fixed forms a h, a h^2,
/// a1 h + a2 h^2. The error estimate eps_i = |f_fit(h_i) - f0| comes from
///   0.5 <= p < 2: the p fit;  p >= 2: the smaller of the p fit's and the h^2 fit's;
///   p < 0.5: the fixed form with the smallest standard deviation,
/// and with the data range D = (max f - min f) / (n - 1) and the fit's standard
/// deviation sigma, Fs = 1.25 if 0.5 <= p < 2.1 and sigma < D, else 3;
///   U_i = Fs eps_i + sigma + |f_i - f_fit(h_i)|                 (sigma < D)
///   U_i = 3 (sigma / D) (eps_i + sigma + |f_i - f_fit(h_i)|)     (otherwise).
/// The p >= 2 branch is this code's reading of the paper's; the others are its own.
///
/// Why successive differences: the error against the finest level of the same ladder,
/// C (h_k^p - h_N^p), reads log2(2^p + 1) on a ratio-2 ladder, 1.58 for p = 1.
#include <optional>
#include <string>
#include <vector>

namespace fsiv {

enum class ConvergenceKind { monotone, oscillatory, divergent, stalled };
/// "monotone", "oscillatory", "divergent", "stalled" (no change between two levels).
const char* to_string(ConvergenceKind kind);

/// The range of orders taken as reasonable (Fs = 1.25; the pair's asymptotic test).
struct OrderRange {
  double min = 0.5, max = 2.1;
  bool contains(double p) const { return p >= min && p < max; }
};

struct ThreeLevel {
  ConvergenceKind kind = ConvergenceKind::monotone;
  double order = 0;         ///< observed p (NaN where none: stalled)
  double extrapolated = 0;  ///< f_ext (the finest value where no order)
  double e_a = 0, e_ext = 0;  ///< relative changes: |e21 / f1|, |(f_ext - f1) / f_ext|
  double gci_fine = 0, gci_coarse = 0;  ///< relative: GCI21, GCI32
  double band = 0;           ///< absolute uncertainty of f1: Fs |e21| / (r21^p - 1)
  double safety_factor = 3;  ///< Fs used
  int iterations = 0;        ///< fixed-point iterations for p
};
/// Levels ordered finest first. Throws std::invalid_argument unless h1 < h2 < h3.
ThreeLevel three_level(double h1, double h2, double h3, double f1, double f2, double f3,
                       const OrderRange& range = {});

struct PowerFit {
  std::string form;  ///< "p", "h", "h2", "h+h2"
  bool weighted = false;
  double f0 = 0, a = 0, a2 = 0, p = 0;  ///< f = f0 + a h^p (+ a2 h^2 for "h+h2")
  double sigma = 0;                     ///< standard deviation of the fit
  double at(double h) const;            ///< the fit's value at h
};

struct LeastSquaresUncertainty {
  PowerFit p_fit;                 ///< the free-order fit kept (weighted or not)
  std::vector<PowerFit> fixed;    ///< h, h2, h+h2
  PowerFit used;                  ///< the fit the error estimate comes from
  double order = 0, data_range = 0, safety_factor = 3;
  std::vector<double> uncertainty;  ///< U_i per level, in the input's order
};
/// Any order of levels; n >= 4 distinct positive spacings. Throws std::invalid_argument.
LeastSquaresUncertainty eca_hoekstra(const std::vector<double>& h, const std::vector<double>& f,
                                     const OrderRange& range = {});

/// One quantity's sequence over a ladder, levels ordered coarse to fine (as run).
struct SequenceEstimate {
  std::vector<double> differences;  ///< f_{k+1} - f_k, one fewer than levels
  std::vector<double> triplet_orders;           ///< three-level p of each overlapping triplet
  std::vector<ConvergenceKind> triplet_kinds;   ///< one per triplet
  double order_spread = 0;  ///< max - min of the finite triplet orders
  ThreeLevel finest;        ///< the three finest levels
  std::optional<LeastSquaresUncertainty> least_squares;  ///< four or more levels
  double reference = 0;     ///< the extrapolated value (EH's f0 with four levels or more)
  double band = 0;          ///< its uncertainty at the finest level
  double order = 0;         ///< the order the band rests on
  double safety_factor = 3;
  ConvergenceKind kind = ConvergenceKind::monotone;  ///< of the finest triplet
  bool at_floor = false;    ///< the finest change is below the floor given
};
/// Throws std::invalid_argument for fewer than three levels or spacings not decreasing.
/// `floor` (absolute, >= 0): a change at or below it is reported as at the floor.
SequenceEstimate estimate_sequence(const std::vector<double>& h, const std::vector<double>& f,
                                   const OrderRange& range = {}, double floor = 0);

/// For a profile or field, whose levels differ on different points: the norms of
/// successive differences d_k = ||f_{k+1} - f_k|| (one fewer than levels, coarse to fine),
/// with h the levels' spacings. Orders from consecutive norms, p = ln(d_k / d_{k+1}) /
/// ln(r) (Celik's iteration with s = +1 for unequal ratios); the band of the finest level
/// is Fs d_last / (r^p - 1). A norm that grows is divergent.
SequenceEstimate estimate_from_differences(const std::vector<double>& h, const std::vector<double>& d,
                                           const OrderRange& range = {}, double floor = 0);

/// Celik's ratio warning: refinement ratios below 1.3 are not recommended.
bool ratio_too_small(double r);

}  // namespace fsiv
