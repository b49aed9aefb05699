#include "study_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fsiv {

namespace {

std::string num(double v, const char* format = "{:.4e}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : std::string("-");
}

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string what_error(const StudySpec& spec, const QuantitySpec& q) {
  const bool own_norm = q.kind == QuantitySpec::Kind::field_norm || q.kind == QuantitySpec::Kind::contour;
  const std::string norm = own_norm ? q.norm : (q.profile() ? spec.norm : "abs");
  return norm + " error against " + spec.reference.text;
}

/// Per level, the pairwise order of the error (the level is the finer of the pair).
std::string pairwise_at(const QuantityStudy& q, size_t k) {
  if (k == 0 || k >= q.error.size() || q.orders.pairwise.size() < k) return "";
  return num(q.orders.pairwise[k - 1], "{:.3f}");
}

std::string verdict_of(const StudyResult& r, const std::string& quantity) {
  for (const PairVerdict& v : r.verdicts)
    if (v.quantity == quantity) return v.verdict;
  return "";
}

}  // namespace

double reported_order(const QuantityStudy& q) {
  return q.orders.h.size() >= 2 ? q.orders.least_squares : q.estimate.order;
}

namespace {

/// h_k / h_{k+1} of the ladder's levels, coarse to fine (empty before any level ran).
std::vector<double> refinement_ratios(const StudyResult& result) {
  std::vector<double> r;
  if (result.backends.empty()) return r;
  const std::vector<LadderLevel>& l = result.backends.front().levels;
  for (size_t k = 0; k + 1 < l.size(); ++k) r.push_back(l[k].h / l[k + 1].h);
  return r;
}

}  // namespace

std::string study_text(const StudySpec& spec, const StudyResult& result) {
  std::ostringstream out;
  auto listed = [](const std::vector<double>& v, const char* format) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : ", ") + fmt::format(fmt::runtime(format), x);
    return s;
  };
  const std::vector<double> ratios = refinement_ratios(result);
  out << fmt::format("ladder: {} = {}{}; reference: {}\n", spec.ladder.parameter_name(), listed(spec.ladder.values, "{:g}"),
                     ratios.empty() ? "" : " (refinement ratios " + listed(ratios, "{:.3g}") + ")", spec.reference.text);
  for (const std::string& w : result.warnings) out << "warning: " << w << "\n";
  for (const BackendStudy& b : result.backends) {
    if (!b.failure.empty()) {
      out << b.backend << ": " << b.failure << "\n";
      continue;
    }
    for (const QuantityStudy& q : b.quantities) {
      out << fmt::format("\n{}: {}\n", b.backend, q.quantity.text);
      if (!q.failure.empty()) {
        out << "  not measured: " << q.failure << "\n";
        continue;
      }
      const bool profile = q.quantity.profile();
      size_t width = 6;
      for (const LadderLevel& l : b.levels) width = std::max(width, l.label.size());
      out << fmt::format("{:>{}} {:>11} {:>12} {:>12} {:>8} {:>9}\n", "level", width, "h", profile ? "diff to next" : "value",
                         "error", "order", "wall_s");
      for (size_t k = 0; k < b.levels.size(); ++k) {
        const std::string first = profile ? (k < q.estimate.differences.size() ? num(q.estimate.differences[k]) : "")
                                          : num(q.values[k], "{:.6e}");
        size_t at = 0;
        while (at < q.error_h.size() && q.error_h[at] != b.levels[k].h) ++at;
        const std::string err = at < q.error.size() ? num(q.error[at]) : "";
        out << fmt::format("{:>{}} {:>11.4e} {:>12} {:>12} {:>8} {:>9.2f}\n", b.levels[k].label, width, b.levels[k].h, first, err,
                           pairwise_at(q, at), b.runs[k].wall_s);
      }
      const SequenceEstimate& e = q.estimate;
      if (q.orders.h.size() >= 2)
        out << fmt::format("  {}: least-squares order {:.3f}\n", what_error(spec, q.quantity), q.orders.least_squares);
      std::string triplets;
      for (size_t t = 0; t < e.triplet_orders.size(); ++t)
        triplets += fmt::format("{}{} ({})", t ? ", " : "", num(e.triplet_orders[t], "{:.3f}"), to_string(e.triplet_kinds[t]));
      out << fmt::format("  three-level orders from successive differences, coarse to fine: {}\n", triplets);
      if (profile) {
        out << fmt::format("  finest level: observed order {}, band U = {} (Fs {:g})\n", num(e.order, "{:.3f}"),
                           num(e.band, "{:.3e}"), e.safety_factor);
      } else {
        const ThreeLevel& t = e.finest;
        out << fmt::format("  Richardson (three finest): p = {}, f_ext = {}, GCI_fine = {} %, U = {} (Fs {:g})\n",
                           num(t.order, "{:.3f}"), num(t.extrapolated, "{:.6e}"), num(100 * t.gci_fine, "{:.3g}"),
                           num(t.band, "{:.3e}"), t.safety_factor);
        if (e.least_squares)
          out << fmt::format("  Eca-Hoekstra ({} levels, fit {}{}): p = {}, f0 = {}, sigma = {}, U(finest) = {} (Fs {:g})\n",
                             b.levels.size(), e.least_squares->used.form, e.least_squares->used.weighted ? ", weighted" : "",
                             num(e.least_squares->order, "{:.3f}"), num(e.least_squares->used.f0, "{:.6e}"),
                             num(e.least_squares->used.sigma, "{:.2e}"), num(e.band, "{:.3e}"), e.safety_factor);
      }
      for (const std::string& w : q.warnings) out << "  warning: " << w << "\n";
    }
  }
  if (!result.verdicts.empty()) {
    out << fmt::format("\npair verdict ({} and {}):\n", result.backends[0].backend, result.backends[1].backend);
    for (const PairVerdict& v : result.verdicts)
      out << fmt::format("  {:<32} {:<15} difference {}, band {}; {}\n", v.quantity, v.verdict, num(v.difference, "{:.3e}"),
                         num(v.band, "{:.3e}"), v.why);
  }
  return out.str();
}

nlohmann::json study_json(const StudySpec& spec, const StudyResult& result) {
  nlohmann::json j{{"scene", spec.scene},
                   {"sets", spec.sets},
                   {"refine", spec.ladder.refine},
                   {"ladder", spec.ladder.values},
                   {"reference", spec.reference.text},
                   {"norm", spec.norm},
                   {"order_range", {spec.range.min, spec.range.max}},
                   {"refinement_ratios", refinement_ratios(result)},
                   {"warnings", result.warnings}};
  if (!spec.quantities.empty()) j["metric"] = what_error(spec, spec.quantities.front()) + " of " + spec.quantities.front().text;
  for (const BackendStudy& b : result.backends) {
    nlohmann::json l{{"failure", b.failure}, {"runs", nlohmann::json::array()}, {"quantities", nlohmann::json::array()}};
    const QuantityStudy* first = b.quantities.empty() ? nullptr : &b.quantities.front();
    for (size_t k = 0; k < b.levels.size(); ++k) {
      nlohmann::json r{{"level", b.levels[k].label}, {"value", b.levels[k].value}, {"h", b.levels[k].h},
                       {"wall_s", b.runs[k].wall_s}, {"exit_code", b.runs[k].exit_code}, {"file", b.files[k]}};
      if (b.levels[k].cells > 0) r["cells"] = b.levels[k].cells;
      if (first)
        for (size_t e = 0; e < first->error_h.size(); ++e)
          if (first->error_h[e] == b.levels[k].h) r["error"] = json_number(first->error[e]);
      l["runs"].push_back(r);
    }
    if (first && first->failure.empty())
      l["orders"] = {{"pairwise", first->orders.pairwise}, {"least_squares", json_number(reported_order(*first))}};
    for (const QuantityStudy& q : b.quantities) {
      const SequenceEstimate& e = q.estimate;
      nlohmann::json jq{{"quantity", q.quantity.text}, {"failure", q.failure}, {"warnings", q.warnings}};
      if (q.failure.empty()) {
        nlohmann::json orders = nlohmann::json::array(), kinds = nlohmann::json::array();
        for (double p : e.triplet_orders) orders.push_back(json_number(p));
        for (ConvergenceKind k : e.triplet_kinds) kinds.push_back(to_string(k));
        nlohmann::json errors = nlohmann::json::array();
        for (double x : q.error) errors.push_back(json_number(x));
        jq.update({{"values", q.values}, {"t", q.t}, {"differences", e.differences}, {"error", errors},
                   {"error_h", q.error_h}, {"pairwise", q.orders.pairwise},
                   {"order", json_number(reported_order(q))}, {"observed_order", json_number(e.order)},
                   {"triplet_orders", orders}, {"triplet_kinds", kinds}, {"order_spread", e.order_spread},
                   {"kind", to_string(e.kind)}, {"extrapolated", json_number(e.reference)}, {"band", json_number(e.band)},
                   {"safety_factor", e.safety_factor}, {"at_floor", e.at_floor}});
        if (!q.quantity.profile())
          jq["richardson"] = {{"order", json_number(e.finest.order)}, {"extrapolated", json_number(e.finest.extrapolated)},
                              {"gci_fine", json_number(e.finest.gci_fine)}, {"gci_coarse", json_number(e.finest.gci_coarse)},
                              {"band", json_number(e.finest.band)}, {"safety_factor", e.finest.safety_factor}};
        if (e.least_squares)
          jq["eca_hoekstra"] = {{"order", e.least_squares->order}, {"fit", e.least_squares->used.form},
                                {"weighted", e.least_squares->used.weighted}, {"f0", e.least_squares->used.f0},
                                {"sigma", e.least_squares->used.sigma}, {"uncertainty", e.least_squares->uncertainty},
                                {"safety_factor", e.least_squares->safety_factor}};
      }
      l["quantities"].push_back(jq);
    }
    j["ladders"][b.backend] = l;
  }
  j["verdicts"] = nlohmann::json::array();
  for (const PairVerdict& v : result.verdicts)
    j["verdicts"].push_back({{"quantity", v.quantity}, {"verdict", v.verdict}, {"difference", json_number(v.difference)},
                             {"band", json_number(v.band)}, {"why", v.why}});
  return j;
}

namespace {

struct Row {
  std::string quantity, backend, levels, order, kind, value, band, verdict;
};

std::vector<Row> summary_rows(const StudyResult& result) {
  std::vector<Row> rows;
  for (const BackendStudy& b : result.backends) {
    std::string levels;
    for (const LadderLevel& l : b.levels) levels += (levels.empty() ? "" : "/") + fmt::format("{:g}", l.value);
    for (const QuantityStudy& q : b.quantities) {
      Row r{q.quantity.text, b.backend, levels, "-", "-", "-", "-", verdict_of(result, q.quantity.text)};
      if (q.failure.empty()) {
        r.order = num(reported_order(q), "{:.2f}");
        r.kind = to_string(q.estimate.kind);
        r.value = q.quantity.profile() ? "-" : num(q.estimate.reference, "{:.5g}");
        r.band = num(q.estimate.band, "{:.2e}");
      }
      rows.push_back(r);
    }
  }
  return rows;
}

std::string latex_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '_' || c == '%' || c == '&' || c == '#' || c == '$') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string study_markdown(const StudySpec& spec, const StudyResult& result) {
  std::ostringstream out;
  out << fmt::format("Convergence of `{}` ({}; reference: {})\n\n", spec.scene, spec.ladder.parameter_name(),
                     spec.reference.text);
  out << "| quantity | back-end | levels | order | convergence | extrapolated | band U | verdict |\n"
         "|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : summary_rows(result))
    out << fmt::format("| `{}` | {} | {} | {} | {} | {} | {} | {} |\n", r.quantity, r.backend, r.levels, r.order, r.kind,
                       r.value, r.band, r.verdict);
  return out.str();
}

std::string study_latex(const StudySpec& spec, const StudyResult& result) {
  std::ostringstream out;
  out << "% fsiv converge: " << latex_escape(spec.scene) << ", " << spec.ladder.parameter_name()
      << ", reference " << latex_escape(spec.reference.text) << "\n"
      << "\\begin{tabular}{lllrlrrl}\n\\hline\n"
         "quantity & back-end & levels & order & convergence & extrapolated & band $U$ & verdict \\\\\n\\hline\n";
  for (const Row& r : summary_rows(result))
    out << fmt::format("\\texttt{{{}}} & {} & {} & {} & {} & {} & {} & {} \\\\\n", latex_escape(r.quantity), r.backend,
                       r.levels, r.order, r.kind, r.value, r.band, r.verdict);
  out << "\\hline\n\\end{tabular}\n";
  return out.str();
}

}  // namespace fsiv
