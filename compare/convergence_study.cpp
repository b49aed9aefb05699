#include "convergence_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "reference_profile.hpp"
#include "run_file.hpp"

namespace fsiv {

namespace {

const double nan = std::numeric_limits<double>::quiet_NaN();

bool asymptotic(const QuantityStudy& q, const OrderRange& range, std::string& why) {
  const SequenceEstimate& e = q.estimate;
  if (!q.failure.empty()) return why = q.failure, false;
  if (e.kind != ConvergenceKind::monotone) return why = std::string(to_string(e.kind)) + " convergence", false;
  if (!std::isfinite(e.order) || !range.contains(e.order))
    return why = fmt::format("order {:.3g} outside [{:g}, {:g})", e.order, range.min, range.max), false;
  if (e.at_floor) return why = "at the floor", false;
  return true;
}

/// The finest value's size, for the round-off floor.
double scale_of(const QuantityStudy& q) {
  if (!q.values.empty()) return std::fabs(q.values.back());
  double s = 0;
  for (const Measure& m : q.finest)
    for (double v : m.values) s = std::max(s, std::fabs(v));
  return s;
}

void diagnose(QuantityStudy& q, const StudySpec& spec) {
  const SequenceEstimate& e = q.estimate;
  for (size_t k = 0; k < e.triplet_kinds.size(); ++k)
    if (e.triplet_kinds[k] != ConvergenceKind::monotone)
      q.warnings.push_back(fmt::format("triplet {}: {} convergence", k + 1, to_string(e.triplet_kinds[k])));
  if (e.triplet_orders.size() > 1 && e.order_spread > 0.5)
    q.warnings.push_back(fmt::format("the triplet orders spread over {:.2f}: not yet in the asymptotic range", e.order_spread));
  for (size_t k = 1; k < e.triplet_orders.size(); ++k)
    if (std::isfinite(e.triplet_orders[k]) && std::isfinite(e.triplet_orders[k - 1]) &&
        e.triplet_orders[k] < 0.5 * e.triplet_orders[k - 1])
      q.warnings.push_back(fmt::format("the order falls from {:.2f} to {:.2f}: the changes may have met a solver "
                                       "tolerance or round-off",
                                       e.triplet_orders[k - 1], e.triplet_orders[k]));
  if (e.at_floor)
    q.warnings.push_back(fmt::format("the finest change {:.3g} is at the floor ({:.3g}): solver tolerance or round-off, "
                                     "not discretization",
                                     std::fabs(e.differences.back()), std::max(spec.floor, 1e-12 * scale_of(q))));
  if (!std::isfinite(e.order)) q.warnings.push_back("no observed order");
  else if (!spec.range.contains(e.order))
    q.warnings.push_back(fmt::format("observed order {:.3g} outside [{:g}, {:g}): safety factor 3", e.order,
                                     spec.range.min, spec.range.max));
}

QuantityStudy measure_quantity(const StudySpec& spec, const QuantitySpec& qs, const std::vector<LadderLevel>& levels,
                               const std::vector<std::string>& files) {
  QuantityStudy q;
  q.quantity = qs;
  const size_t n = levels.size();
  std::vector<double> h;
  for (const LadderLevel& l : levels) h.push_back(l.h);
  const double time = spec.time > 0 ? spec.time : -1.0;
  std::vector<Measure> m;
  std::vector<std::string> scenes;
  try {
    for (const std::string& f : files) {
      RunFile run(f);
      m.push_back(measure(qs, run, qs.kind == QuantitySpec::Kind::series ? time : -1.0));
      scenes.push_back(run.scene());
      q.t.push_back(m.back().t);
    }
  } catch (const std::exception& e) {
    q.failure = e.what();
    return q;
  }
  const std::string norm = qs.kind == QuantitySpec::Kind::field_norm ? qs.norm : spec.norm;
  const double floor_rel = 1e-12;
  try {
    if (qs.profile()) {
      q.finest = {m.back()};
      std::vector<double> d;
      for (size_t k = 0; k + 1 < n; ++k) d.push_back(measure_distance(qs, m[k], m[k + 1], norm));
      q.estimate = estimate_from_differences(h, d, spec.range, std::max(spec.floor, floor_rel * scale_of(q)));
    } else {
      for (const Measure& x : m) q.values.push_back(x.value);
      q.estimate = estimate_sequence(h, q.values, spec.range, std::max(spec.floor, floor_rel * scale_of(q)));
    }
    const ReferenceSpec& ref = spec.reference;
    std::vector<std::pair<double, double>> rows;
    if (ref.kind == ReferenceSpec::Kind::file) rows = read_reference_csv(ref.detail);
    for (size_t k = 0; k < n; ++k) {
      double e = nan;
      switch (ref.kind) {
        case ReferenceSpec::Kind::finest:
          if (k + 1 == n) continue;
          e = qs.profile() ? measure_distance(qs, m[k], m.back(), norm) : std::fabs(q.values[k] - q.values.back());
          break;
        case ReferenceSpec::Kind::extrapolated:
          if (qs.profile()) continue;
          e = std::fabs(q.values[k] - q.estimate.reference);
          break;
        case ReferenceSpec::Kind::exact: {
          // Fields and points read the named solution's component; other scalars need an expression.
          const bool at_point = qs.kind == QuantitySpec::Kind::point || qs.kind == QuantitySpec::Kind::material;
          const bool has_field = qs.profile() || at_point;
          const auto& names = named_exact_solutions();
          if (!has_field && std::find(names.begin(), names.end(), ref.detail) != names.end())
            throw std::invalid_argument("exact:" + ref.detail + " gives fields; a scalar's exact value is an expression "
                                        "(for example exact:0.0113 or exact:exp(-t))");
          const std::string field = qs.kind == QuantitySpec::Kind::material ? "material_" + qs.field : qs.field;
          const ExactField exact = exact_solution(ref.detail, has_field ? field : "u", scenes[k]);
          if (qs.profile()) e = measure_error(qs, m[k], exact, norm);
          else if (at_point) e = std::fabs(q.values[k] - exact(qs.x, qs.y, m[k].t));
          else e = std::fabs(q.values[k] - exact(0, 0, m[k].t));
          break;
        }
        case ReferenceSpec::Kind::file:
          e = norm_of(profile_error(m[k], qs, rows), norm);
          break;
      }
      q.error.push_back(e);
      q.error_h.push_back(h[k]);
    }
    bool positive = q.error.size() >= 2;
    for (double e : q.error) positive = positive && e > 0 && std::isfinite(e);
    if (positive) q.orders = observed_orders(q.error_h, q.error);
    else if (q.error.size() >= 2) q.warnings.push_back("an error is zero or not finite: no order against the reference");
  } catch (const std::exception& e) {
    q.failure = e.what();
    return q;
  }
  diagnose(q, spec);
  return q;
}

}  // namespace

ReferenceSpec parse_reference(const std::string& text) {
  ReferenceSpec r;
  r.text = text;
  if (text == "extrapolated") return r;
  if (text == "finest") {
    r.kind = ReferenceSpec::Kind::finest;
    return r;
  }
  if (text.rfind("exact:", 0) == 0 && text.size() > 6) {
    r.kind = ReferenceSpec::Kind::exact;
    r.detail = text.substr(6);
    return r;
  }
  if (text.rfind("file:", 0) == 0 && text.size() > 5) {
    r.kind = ReferenceSpec::Kind::file;
    r.detail = text.substr(5);
    return r;
  }
  throw std::invalid_argument("--reference: '" + text + "' is none of extrapolated, finest, exact:NAME_OR_EXPRESSION, "
                              "file:PATH");
}

std::vector<LadderLevel> check_study(const StudySpec& spec) {
  const Scene base = load_scene(spec.scene, spec.sets);
  std::vector<LadderLevel> levels = ladder_levels(base, spec.ladder);
  for (const LadderLevel& l : levels) {  // every level's scene is valid before any run
    std::vector<std::string> sets = spec.sets;
    sets.insert(sets.end(), l.sets.begin(), l.sets.end());
    load_scene(spec.scene, sets);
  }
  if (spec.quantities.empty()) throw std::invalid_argument("a study needs a quantity (--quantity or --line)");
  if (spec.reference.kind == ReferenceSpec::Kind::exact) {
    const auto& names = named_exact_solutions();  // an expression that does not parse is refused now
    if (std::find(names.begin(), names.end(), spec.reference.detail) == names.end())
      exact_solution(spec.reference.detail, "u", "");
  }
  if (spec.reference.kind == ReferenceSpec::Kind::file) {
    read_reference_csv(spec.reference.detail);
    for (const QuantitySpec& q : spec.quantities)
      if (q.kind != QuantitySpec::Kind::line)
        throw std::invalid_argument("--reference file: is for profiles along a line, not '" + q.text + "'");
  }
  return levels;
}

std::vector<RunRequest> study_requests(const StudySpec& spec, const std::vector<LadderLevel>& levels,
                                       const std::string& dir) {
  return ladder_requests(spec.scene, spec.sets, spec.backends, levels, spec.time, dir);
}

StudyResult run_study(const StudySpec& spec, const std::string& dir, const RunPolicy& policy, RunCache* cache) {
  const std::vector<LadderLevel> levels = check_study(spec);
  std::vector<RunRequest> requests = study_requests(spec, levels, dir);
  const std::vector<RunOutcome> outcomes = cached_runs(requests, policy, cache);
  StudyResult result;
  for (size_t k = 0; k + 1 < levels.size(); ++k)
    if (ratio_too_small(levels[k].h / levels[k + 1].h))
      result.warnings.push_back(fmt::format("the refinement ratio from level {} to {} is {:.3g}, below 1.3 (Celik et al. "
                                            "2008): the differences may be lost in noise",
                                            k + 1, k + 2, levels[k].h / levels[k + 1].h));
  const size_t n = levels.size();
  for (size_t b = 0; b < spec.backends.size(); ++b) {
    BackendStudy s;
    s.backend = spec.backends[b];
    s.levels = levels;
    for (size_t k = 0; k < n; ++k) {
      s.runs.push_back(outcomes[b * n + k]);
      s.files.push_back(requests[b * n + k].out);
      if (s.failure.empty() && s.runs.back().exit_code != 0)
        s.failure = "the " + s.backend + " run at " + levels[k].label + " exited with " +
                    std::to_string(s.runs.back().exit_code) + ": " + s.runs.back().log;
    }
    if (s.failure.empty())
      for (const QuantitySpec& q : spec.quantities) s.quantities.push_back(measure_quantity(spec, q, levels, s.files));
    result.backends.push_back(std::move(s));
  }
  if (result.backends.size() >= 2 && result.backends[0].failure.empty() && result.backends[1].failure.empty()) {
    const BackendStudy &a = result.backends[0], &b = result.backends[1];
    for (size_t i = 0; i < spec.quantities.size(); ++i) {
      const QuantityStudy &qa = a.quantities[i], &qb = b.quantities[i];
      PairVerdict v;
      v.quantity = spec.quantities[i].text;
      v.band = std::hypot(qa.estimate.band, qb.estimate.band);
      if (qa.failure.empty() && qb.failure.empty()) {
        if (spec.quantities[i].profile()) {
          const QuantitySpec& qs = spec.quantities[i];
          const std::string norm = qs.kind == QuantitySpec::Kind::field_norm ? qs.norm : spec.norm;
          v.difference = measure_distance(qs, qa.finest.front(), qb.finest.front(), norm);
        } else {
          v.difference = std::fabs(qa.estimate.reference - qb.estimate.reference);
        }
      } else {
        v.difference = nan;
      }
      std::string why_a, why_b;
      const bool ok_a = asymptotic(qa, spec.range, why_a), ok_b = asymptotic(qb, spec.range, why_b);
      if (!ok_a || !ok_b) {
        v.verdict = "not asymptotic";
        v.why = (ok_a ? "" : a.backend + ": " + why_a) + (!ok_a && !ok_b ? "; " : "") + (ok_b ? "" : b.backend + ": " + why_b);
      } else {
        v.verdict = v.difference <= v.band ? "agree" : "differ";
        v.why = fmt::format("|{} - {}| = {:.3e} {} the combined band {:.3e}", a.backend, b.backend, v.difference,
                            v.difference <= v.band ? "within" : "outside", v.band);
      }
      result.verdicts.push_back(v);
    }
  }
  return result;
}

}  // namespace fsiv
