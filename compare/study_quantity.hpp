#pragma once
/// \file study_quantity.hpp
/// What a convergence study measures in each run file (`fsiv converge --quantity Q`).
///
/// Fields (u, v, p, or any cell dataset of a snapshot: solid_phi_s, phi_FLUID, a back-end's
/// own cell fields), at the snapshot nearest the study's time (the last by default):
///   FIELD@x=C, FIELD@y=C    along a grid line: a profile, at the field's own points
///   FIELD:NORM[:REGION]     over the domain: NORM is l1, l2 or linf, REGION domain
///                           (default), fluid (solid_phi_s > 0) or solid (<= 0)
///   FIELD@(X,Y)             the value at a point (bilinear): a scalar
/// Series of the run (run_writer.hpp lists them), over [T0, T1] (default: the whole run):
///   series:NAME             the value at the study's time (the last by default)
///   series:NAME:REDUCTION[@T0,T1]   REDUCTION: mean (time average), max, min,
///                           amplitude ((max - min) / 2), period and decay (2 pi / omega and
///                           gamma of the damped-cosine fit, damped_oscillation.hpp)
/// The solid (solid_phi_s of the snapshot):
///   interface@x=C, interface@y=C   where the zero level set crosses the line (the first
///                           crossing from the line's low end, linear between points)
///   centroid_x, centroid_y  the centroid of the cells with solid_phi_s <= 0 (in
///                           axisymmetric scenes weighted by r)
///   interface:hausdorff, interface:mean   the zero contour as a whole: levels compared
///                           by the Hausdorff or mean distance of their contours
///                           (metrics.hpp), an exact level set's contour sampled on a
///                           grid four times finer than the run's
///   material_x@(X0,Y0), material_y@(X0,Y0)   where the material point at rest at
///                           (X0, Y0) is now (material_point.hpp)
///
/// Profiles are compared at the coarser run's points, with the finer run's field (or an
/// exact solution) evaluated there by bilinear interpolation; the weights are ds along a
/// line and the cell area over the domain, so the norms are
///   L1 = sum w |e|,  L2 = sqrt(sum w e^2),  Linf = max |e|.
#include <optional>
#include <string>
#include <vector>

#include "contour.hpp"
#include "exact_solutions.hpp"
#include "grid.hpp"
#include "line_sample.hpp"
#include "metrics.hpp"
#include "run_file.hpp"

namespace fsiv {

struct QuantitySpec {
  enum class Kind { line, field_norm, point, series, crossing, centroid, material, contour };
  std::string text;  ///< as given
  Kind kind = Kind::line;
  std::string field;  ///< field, series name, or "x" / "y" for a centroid or material point
  GridLine line;
  std::string norm = "l2", region = "domain";
  double x = 0, y = 0;  ///< a point, or a material point's rest position
  std::string reduction;  ///< series: "" (the value at the time) or a reduction
  std::optional<double> t0, t1;
  /// A profile (line, field norm, contour): compared as a whole, not as one number.
  bool profile() const { return kind == Kind::line || kind == Kind::field_norm || kind == Kind::contour; }
};

/// Throws std::invalid_argument with the grammar above if `text` is not a quantity.
QuantitySpec parse_quantity(const std::string& text);

/// One run's measure of a quantity.
struct Measure {
  double value = 0;  ///< a scalar quantity
  double t = 0;      ///< the snapshot's time (profiles), or the time read (series)
  // A profile: the points compared, their weights, and the field to interpolate.
  std::vector<double> px, py, w, values;
  Grid grid;
  StoredField field;
  std::vector<Polyline> contours;  ///< interface:DISTANCE
};

/// Throws std::runtime_error naming the file if the run lacks what the quantity needs.
Measure measure(const QuantitySpec& q, const RunFile& run, double time);

/// The field of `m` at (x, y), bilinear over its points (clamped at their ends).
double interpolate(const Measure& m, double x, double y);

/// Norms of a - b at a's points (b interpolated there).
Norms profile_difference(const Measure& a, const Measure& b);
/// Norms of a - exact at a's points, at a's time.
Norms profile_error(const Measure& a, const ExactField& exact);
/// A profile against "coordinate,value" rows along its line (reference_profile.hpp):
/// L1 the mean |e|, L2 the root mean square, Linf the largest, over the rows' points.
Norms profile_error(const Measure& a, const QuantitySpec& q, const std::vector<std::pair<double, double>>& rows);

/// How far apart two levels' measures of a profile quantity are: the norm `norm` of
/// their difference at a's points, or the contours' distance for interface:DISTANCE.
double measure_distance(const QuantitySpec& q, const Measure& a, const Measure& b, const std::string& norm);
/// The same against an exact solution (for the interface, a level set: negative inside).
double measure_error(const QuantitySpec& q, const Measure& a, const ExactField& exact, const std::string& norm);

/// The norm named "l1", "l2" or "linf" of n.
double norm_of(const Norms& n, const std::string& name);

}  // namespace fsiv
