// fsiv gate: accuracy gates from a TOML file (gate_file.hpp); exit 1 if any fails, JUnit
// XML for CI systems.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <map>
#include <set>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "cli_commands.hpp"
#include "cli_launcher.hpp"
#include "convergence_study.hpp"
#include "gate_file.hpp"
#include "run_comparison.hpp"
#include "study_runs.hpp"
#include "study_tables.hpp"
#include "write_error.hpp"

namespace fsiv {

namespace {

struct GateArgs {
  std::string file, junit, out;
  int jobs = default_jobs();
  bool json = false, fresh = false, check_bounds = false;
  LauncherArgs launcher;
};

struct GateResult {
  std::optional<double> value;  ///< none: the gate could not be evaluated
  std::optional<double> raw;    ///< the metric before any divide_by
  std::string message;          ///< why it failed, or what was measured
  bool passed = false;
  double seconds = 0;  ///< the solver's wall time of the gate's runs (a shared run counts for each gate)
};

std::string slug(const std::string& name) {
  std::string s;
  for (char c : name) s += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  return s;
}

/// A metric of one run (gate_file.hpp lists them).
double run_metric(const std::string& metric, bool blew_up, const RunFacts& f) {
  if (metric == "completed") return f.status == "completed" && !blew_up ? 1.0 : 0.0;
  if (metric == "blew_up") return blew_up ? 1.0 : 0.0;
  if (metric == "volume_change") return std::fabs(f.volume_change_final);
  if (metric == "max_volume_change") return f.volume_change_max;
  if (metric == "max_velocity_inside") return f.max_velocity_inside_final;
  if (metric == "max_velocity") return f.max_velocity;
  if (metric == "max_stress") return f.max_stress;
  if (metric == "max_displacement") return f.max_displacement;
  if (metric == "displacement") return f.displacement_final;
  if (metric == "max_stretch") return f.max_stretch;
  if (metric == "dt_over_stable") return f.dt_over_stable;
  if (metric == "remeshes") return f.remeshes;
  if (metric == "wall_s") return f.wall_s;
  throw std::logic_error("gate metric '" + metric + "' has no run value");
}

/// The study of a ladder gate: its back-end, or the first two for a pair.
StudySpec gate_study(const Gate& g) {
  StudySpec s;
  s.scene = g.scene;
  s.sets = g.sets;
  if (g.backend == "pair")
    for (size_t k = 0; k < 2; ++k) s.backends.push_back(solid_backends().at(k).name());
  else
    s.backends = {g.backend};
  s.ladder.refine = g.refine;
  s.ladder.values = g.ladder;
  s.ladder.dt = g.dt;
  s.quantities = {parse_quantity(g.quantity.empty() ? "u@" + g.line : g.quantity)};
  s.reference = parse_reference(g.reference);
  s.norm = g.norm;
  s.time = g.time;
  s.floor = g.floor;
  if (g.order_range) s.range = {g.order_range->first, g.order_range->second};
  return s;
}

/// A ladder gate's metric (gate_file.hpp lists them).
double ladder_metric(const std::string& metric, const StudyResult& r) {
  if (metric == "agree") return r.verdicts.front().verdict == "agree" ? 1.0 : 0.0;
  if (metric == "verdict_band") return r.verdicts.front().band;
  if (metric == "verdict_difference") return r.verdicts.front().difference;
  const QuantityStudy& q = r.backends.front().quantities.front();
  const SequenceEstimate& e = q.estimate;
  if (metric == "order") return reported_order(q);
  if (metric == "observed_order") return e.order;
  if (metric == "error") return q.error.empty() ? std::numeric_limits<double>::quiet_NaN() : q.error.back();
  if (metric == "band") return e.band;
  if (metric == "band_relative") return q.values.empty() ? std::numeric_limits<double>::quiet_NaN() : e.band / std::fabs(e.reference);
  if (metric == "order_spread") return e.order_spread;
  throw std::logic_error("gate metric '" + metric + "' has no ladder value");
}

/// The runs a gate reads, where it writes them (its folder `dir`).
std::vector<RunRequest> gate_requests(const Gate& g, const std::string& dir) {
  if (!g.ladder.empty()) {
    const StudySpec s = gate_study(g);
    return study_requests(s, check_study(s), dir);
  }
  if (g.backend == "pair") return pair_requests(g.scene, g.sets, dir);
  return {{g.scene, g.backend, dir + "/run.h5", g.sets}};
}

/// Every gate's runs in one batch, before any gate is evaluated, the largest first:
/// gate by gate, the cores idled while a gate's largest run (a ladder's finest level)
/// ran alone. A run two gates share is made once, in the first one's folder. A gate
/// whose runs cannot be planned (its scene does not load) is left to report that itself.
void make_all_runs(const std::vector<Gate>& gates, const std::string& dir, const RunPolicy& policy, RunCache& runs) {
  std::vector<RunRequest> all;
  std::set<std::string> seen;
  for (const Gate& g : gates) {
    try {
      for (RunRequest& r : gate_requests(g, dir + "/" + slug(g.name)))
        if (seen.insert(run_key(r)).second) all.push_back(std::move(r));
    } catch (const std::exception&) {
      continue;
    }
  }
  if (all.size() < 2) return;
  std::vector<double> work(all.size());
  for (size_t k = 0; k < all.size(); ++k) work[k] = estimated_work(all[k]);
  std::vector<size_t> order(all.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return work[a] > work[b]; });
  std::vector<RunRequest> sorted;
  for (size_t k : order) {
    sorted.push_back(all[k]);
    std::filesystem::create_directories(std::filesystem::path(all[k].out).parent_path());
  }
  std::cerr << fmt::format("fsiv gate: {} runs, {} at a time, the largest first\n", sorted.size(), policy.jobs);
  try {
    cached_runs(sorted, policy, &runs);
  } catch (const std::exception& e) {  // a child that cannot start: each gate then reports it for its own runs
    std::cerr << "fsiv gate: the batch stopped (" << e.what() << "); each gate makes the runs it still needs\n";
  }
}

GateResult evaluate(const Gate& g, const std::string& dir, const RunPolicy& policy, RunCache& runs) {
  GateResult res;
  std::filesystem::create_directories(dir);
  if (!g.ladder.empty()) {
    const StudySpec spec = gate_study(g);
    const StudyResult r = run_study(spec, dir, policy, &runs);
    for (const BackendStudy& b : r.backends)
      for (const RunOutcome& o : b.runs) res.seconds += o.wall_s;
    for (const BackendStudy& b : r.backends) {
      if (!b.failure.empty()) return res.message = b.failure, res;
      if (!b.quantities.front().failure.empty()) return res.message = b.quantities.front().failure, res;
    }
    res.value = ladder_metric(g.metric, r);
    std::string text;
    for (const BackendStudy& b : r.backends) {
      const QuantityStudy& q = b.quantities.front();
      std::string triplets;
      for (double p : q.estimate.triplet_orders) triplets += fmt::format("{}{:.3f}", triplets.empty() ? "" : ", ", p);
      text += fmt::format("{}{}: {} against {}, order {:.3f}, triplet orders {}, {}, band {:.3e}", text.empty() ? "" : "; ",
                          b.backend, q.quantity.text, spec.reference.text, reported_order(q), triplets,
                          to_string(q.estimate.kind), q.estimate.band);
      if (!q.error.empty()) text += fmt::format(", errors {:.3e} .. {:.3e}", q.error.front(), q.error.back());
    }
    if (!r.verdicts.empty()) text += "; verdict: " + r.verdicts.front().verdict + " (" + r.verdicts.front().why + ")";
    res.message = text;
    return res;
  }
  if (g.backend == "pair") {
    std::vector<RunRequest> req = gate_requests(g, dir);
    auto out = cached_runs(req, policy, &runs);
    res.seconds = out[0].wall_s + out[1].wall_s;
    for (size_t k = 0; k < out.size(); ++k)
      if (out[k].exit_code != exit_ok && out[k].exit_code != exit_check_failed) {
        res.message = "the " + req[k].backend + " run exited with " + std::to_string(out[k].exit_code) + ": " + out[k].log;
        return res;
      }
    RunComparison c = compare_runs(req[0].out, req[1].out, {});
    double v = 0;
    for (const ComparedTime& t : c.times) {
      if (g.metric == "velocity_linf") v = std::max(v, t.velocity_domain.linf);
      else if (t.interface)
        v = std::max(v, (g.metric == "interface_hausdorff_dx" ? t.interface->hausdorff : t.interface->mean) / c.dx);
    }
    res.value = v;
    res.message = fmt::format("over {} common snapshots", c.times.size());
    return res;
  }
  // Gates on the same scene, back-end and overrides share one run.
  std::vector<RunRequest> one = gate_requests(g, dir);
  RunPolicy single = policy;  // the same launcher, one run
  single.jobs = 1;
  const RunOutcome o = cached_runs(one, single, &runs).front();
  const RunRequest& req = one.front();
  res.seconds = o.wall_s;
  if (o.exit_code == exit_bad_input || !std::filesystem::exists(req.out)) {
    res.message = "the run exited with " + std::to_string(o.exit_code) + ": " + o.log;
    return res;
  }
  RunFacts f = read_run_facts(req.out);
  // A run that blew up has no accuracy figure: only whether and when it stopped count.
  const bool blew_up = f.status == "blew_up" || o.exit_code == exit_blew_up;
  const bool about_stopping = g.metric == "completed" || g.metric == "blew_up" || g.metric == "dt_over_stable" ||
                              g.metric == "wall_s";
  if (!blew_up || about_stopping) res.value = run_metric(g.metric, blew_up, f);
  // What a stability case reports: completed or stopped (time and reason), and the step.
  res.message = fmt::format("{} at t = {:.4g} after {:.0f} steps, dt up to {:.3g} of the eq. (29) bound; {}", f.status,
                            f.t_final, f.steps, f.dt_over_stable, f.reason);
  return res;
}

std::string bound_text(const Gate& g) {
  if (g.max && g.min) return fmt::format("in [{:.4g}, {:.4g}]", *g.min, *g.max);
  return g.max ? fmt::format("<= {:.4g}", *g.max) : fmt::format(">= {:.4g}", *g.min);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

int gate(const GateArgs& a) {
  std::vector<Gate> gates;
  RunPolicy policy;
  try {
    gates = read_gate_file(a.file);
    const GateLauncher file = read_gate_launcher(a.file);
    policy = run_policy(a.jobs, a.fresh,
                        with_defaults(a.launcher, {file.launcher, file.partition, file.time, file.mem, file.cpus_per_task}));
  } catch (const SceneError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  if (a.check_bounds) {
    int loose = 0;
    for (const Gate& g : gates)
      for (const std::string& p : bound_problems(g)) {
        std::cout << fmt::format("{}:{}: {}: {}\n", a.file, g.line_number, g.name, p);
        ++loose;
      }
    std::cout << fmt::format("{} of {} gates have bounds tied to their measured values\n",
                             std::count_if(gates.begin(), gates.end(), [](const Gate& g) { return bound_problems(g).empty(); }),
                             gates.size());
    return loose ? exit_check_failed : exit_ok;
  }
  std::string dir = a.out.empty() ? "gate-" + std::filesystem::path(a.file).stem().string() : a.out;
  std::vector<GateResult> results;
  int failures = 0;
  std::map<std::string, size_t> by_name;
  RunCache runs;
  make_all_runs(gates, dir, policy, runs);
  if (!a.json) std::cout << fmt::format("{:<48} {:>12} {:>14} {:>6} {:>8}\n", "gate", "value", "bound", "", "run_s");
  for (const Gate& g : gates) {
    by_name[g.name] = results.size();
    GateResult r;
    try {
      r = evaluate(g, dir + "/" + slug(g.name), policy, runs);
    } catch (const std::exception& e) {
      r.message = e.what();
    }
    r.raw = r.value;
    if (!g.divide_by.empty() && r.value) {
      const GateResult& base = results[by_name.at(g.divide_by)];
      if (base.raw && *base.raw != 0) {
        r.message = fmt::format("{:.4g} / {:.4g} ('{}'); {}", *r.value, *base.raw, g.divide_by, r.message);
        r.value = *r.value / *base.raw;
      } else {
        r.message = "'" + g.divide_by + "' has no nonzero value to divide by; " + r.message;
        r.value.reset();
      }
    }
    r.passed = r.value && std::isfinite(*r.value) && (!g.max || *r.value <= *g.max) && (!g.min || *r.value >= *g.min);
    if (!r.passed) ++failures;
    if (!a.json)
      std::cout << fmt::format("{:<48} {:>12} {:>14} {:>6} {:>8.1f}{}\n", g.name,
                               r.value ? fmt::format("{:.4g}", *r.value) : "-",
                               bound_text(g),
                               r.passed ? "pass" : "FAIL", r.seconds, r.message.empty() ? "" : "  " + r.message);
    results.push_back(r);
  }
  if (a.json) {
    nlohmann::json j = nlohmann::json::array();
    for (size_t k = 0; k < gates.size(); ++k)
      j.push_back({{"name", gates[k].name}, {"metric", gates[k].metric},
                   {"value", results[k].value ? nlohmann::json(*results[k].value) : nlohmann::json(nullptr)},
                   {"max", gates[k].max ? nlohmann::json(*gates[k].max) : nlohmann::json(nullptr)},
                   {"min", gates[k].min ? nlohmann::json(*gates[k].min) : nlohmann::json(nullptr)},
                   {"passed", results[k].passed}, {"message", results[k].message}, {"seconds", results[k].seconds}});
    std::cout << nlohmann::json{{"file", a.file}, {"failures", failures}, {"gates", j}}.dump(2) << "\n";
  } else {
    std::cout << fmt::format("{} of {} gates passed\n", gates.size() - failures, gates.size());
    size_t reused = 0;
    for (const auto& run : runs) reused += run.second.second.reused ? 1 : 0;
    if (reused > 0)
      std::cout << fmt::format("{} of the runs were not made again: their files in {}/ were complete (--fresh runs "
                               "them again)\n", reused, dir);
  }
  if (!a.junit.empty()) {
    double total = 0;
    for (const auto& r : results) total += r.seconds;
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n"
      << fmt::format(" <testsuite name=\"fsiv gate {}\" tests=\"{}\" failures=\"{}\" time=\"{:.3f}\">\n",
                     xml_escape(a.file), gates.size(), failures, total);
    for (size_t k = 0; k < gates.size(); ++k) {
      const Gate& g = gates[k];
      const GateResult& r = results[k];
      x << fmt::format("  <testcase classname=\"fsiv.gate.{}\" name=\"{}\" time=\"{:.3f}\"", xml_escape(g.metric),
                       xml_escape(g.name), r.seconds);
      if (r.passed) {
        x << "/>\n";
        continue;
      }
      std::string what = r.value ? fmt::format("{} = {:.6g}, bound {}", g.metric, *r.value, bound_text(g)) : "not evaluated";
      x << ">\n   <failure message=\"" << xml_escape(what) << "\">" << xml_escape(r.message) << "</failure>\n  </testcase>\n";
    }
    x << " </testsuite>\n</testsuites>\n";
    write_file(a.junit, x.str());
  }
  for (const auto& [key, run] : runs)  // a run that could not write, or ran out of memory: its own code
    if (run.second.exit_code == exit_write_failed || run.second.exit_code == exit_out_of_memory)
      return run.second.exit_code;
  return failures ? exit_check_failed : exit_ok;
}

}  // namespace

CommandRunner add_gate_command(CLI::App& app) {
  auto a = std::make_shared<GateArgs>();
  CLI::App* c = app.add_subcommand("gate", "Check accuracy gates from a TOML file (data/gates/*.toml); exit 1 if any fails");
  c->add_option("file", a->file, "Gate file")->required()->check(CLI::ExistingFile);
  c->add_option("--junit", a->junit, "Also write JUnit XML here (one testcase per gate)");
  c->add_option("--out", a->out, "Folder for the gates' runs (default: gate-FILE-STEM)");
  c->add_option("--jobs", a->jobs, "Runs at once, the cores divided among them (default: 2 on two or more cores, else 1)")->check(CLI::Range(1, 64));
  c->add_flag("--json", a->json, "Print the results as JSON");
  c->add_flag("--fresh", a->fresh, "Run every gate's runs again even where OUT holds complete ones of the same scene");
  c->add_flag("--check-bounds", a->check_bounds,
              "Run nothing: report each gate whose bound has no measured value beside it, or is looser than 10 times "
              "it without a why (exit 1 if any)");
  add_launcher_options(c, a->launcher);
  c->footer("Gate file format, metrics and bounds: compare/gate_file.hpp and the README.\n"
            "A run whose file in OUT is complete, of the same resolved scene and newer than fsiv, is reused.\n"
            "Exit codes: 0 all gates pass, 1 a gate fails (or could not be evaluated), 2 a malformed gate file, 4 a run\n"
            "or this command could not write its output, 5 a run ran out of memory.");
  return [a] { return gate(*a); };
}

}  // namespace fsiv
