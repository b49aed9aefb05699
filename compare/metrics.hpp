#pragma once
/// \file metrics.hpp
/// The comparison metrics of compare/, on plain data so that they
/// apply to outputs of either back-end and are tested on their own.
///
/// Interface distance between two sets of polylines A and B (zero contours; open or
/// closed), with d(p, B) the distance from a point to the nearest segment of B:
///   Hausdorff  max( max_{p in A} d(p, B), max_{q in B} d(q, A) )
///   mean       ( int_A d(., B) ds + int_B d(., A) ds ) / (|A| + |B|)
/// both evaluated on the segments subdivided to `resolution` (the integrals by the
/// midpoint rule, the maxima over the subdivision points).
///
/// Observed orders from a ladder of spacings h_k with errors e_k: pairwise
///   p_k = log(e_k / e_{k+1}) / log(h_k / h_{k+1}),
/// and the least-squares slope of log e against log h over the whole ladder.
/// Richardson from three solutions f_1, f_2, f_3 on spacings refined by r each time
/// (f_3 finest): p = log((f_1 - f_2) / (f_2 - f_3)) / log r, and the extrapolated value
/// f_3 + (f_3 - f_2) / (r^p - 1).
#include <string>
#include <vector>

#include "contour.hpp"

namespace fsiv {

struct InterfaceDistance {
  double hausdorff = 0.0, mean = 0.0;  ///< length units
};
/// Throws std::invalid_argument if either set is empty.
InterfaceDistance interface_distance(const std::vector<Polyline>& a, const std::vector<Polyline>& b,
                                     double resolution);

struct Norms {
  double l1 = 0.0, l2 = 0.0, linf = 0.0;
};
/// Weighted norms of a - b: L1 = sum w |d|, L2 = sqrt(sum w d^2), Linf = max over w > 0.
/// Weights are cell areas or volumes (0 leaves a point out).
Norms difference_norms(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& w);

struct OrderTable {
  std::vector<double> h, error;
  std::vector<double> pairwise;  ///< one fewer than h
  double least_squares = 0.0;
};
/// Throws std::invalid_argument for fewer than two points or non-positive values.
OrderTable observed_orders(const std::vector<double>& h, const std::vector<double>& error);

struct Richardson {
  double order = 0.0, extrapolated = 0.0;
};
/// Throws std::invalid_argument if the differences do not shrink monotonically.
Richardson richardson(double coarse, double medium, double fine, double ratio);

/// The order table as aligned text (h, error, pairwise order; least squares last).
std::string format_orders(const OrderTable& t, const std::string& label);

}  // namespace fsiv
