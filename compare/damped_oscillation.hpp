#pragma once
/// \file damped_oscillation.hpp
/// The frequency and decay of a damped oscillation a(t), by least squares:
///   a(t) = c + exp(-gamma t) (C cos omega t + S sin omega t),
/// Gauss-Newton with step halving from omega estimated by the zero crossings of
/// a - mean(a), gamma = decay0, and the linear coefficients fitted to those. Used for the
/// period and decay of a capillary mode (the oscillation tests) and as a quantity of a
/// convergence study (`series:NAME:period`, `:decay`).
#include <vector>

namespace fsiv {

struct DampedFit {
  double omega = 0, decay = 0, offset = 0;
};
/// Throws std::runtime_error if a - mean(a) has fewer than three zero crossings.
DampedFit fit_damped_cosine(const std::vector<double>& t, const std::vector<double>& a, double decay0 = 0);

}  // namespace fsiv
