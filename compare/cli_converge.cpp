// fsiv converge: a ladder (grid, time step, both, or any numeric scene key) of one scene
// per back-end; quantities measured in every run, errors against a reference, observed
// orders, uncertainty bands, diagnostics, the pair's verdict, and error against run time.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.hpp"
#include "cli_commands.hpp"
#include "cli_launcher.hpp"
#include "convergence_study.hpp"
#include "solid_factory.hpp"
#include "study_tables.hpp"
#include "write_error.hpp"

namespace fsiv {

namespace {

struct ConvergeArgs {
  std::string scene, out, line, norm = "l2", backends = "sls,zfm", ladder, refine = "grid", reference = "extrapolated";
  std::string order_range = "0.5,2.1";
  std::vector<std::string> sets, quantities;
  double time = 0, dt = 0, floor = 0;
  int jobs = default_jobs();
  bool json = false, no_report = false, fresh = false;
  LauncherArgs launcher;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string p; std::getline(in, p, ',');)
    if (!p.empty()) parts.push_back(p);
  return parts;
}

StudySpec study_spec(const ConvergeArgs& a) {
  StudySpec s;
  s.scene = a.scene;
  s.sets = a.sets;
  s.backends = split(a.backends);
  const std::vector<std::string> known = built_solid_backends();
  for (const auto& b : s.backends)
    if (std::find(known.begin(), known.end(), b) == known.end())
      throw std::invalid_argument("--backends: '" + b + "' is not a solid back-end; built: " + built_solid_backend_list());
  s.ladder.refine = a.refine;
  s.ladder.values = parse_ladder_values(a.ladder, "--ladder");
  s.ladder.dt = a.dt;
  if (!a.line.empty()) s.quantities.push_back(parse_quantity("u@" + a.line));
  for (const std::string& q : a.quantities) s.quantities.push_back(parse_quantity(q));
  s.reference = parse_reference(a.reference);
  s.norm = a.norm;
  s.time = a.time;
  s.floor = a.floor;
  const std::vector<double> range = parse_ladder_values(a.order_range, "--order-range");
  if (range.size() != 2 || !(range[0] < range[1]))
    throw std::invalid_argument("--order-range reads MIN,MAX with MIN < MAX, e.g. 0.5,2.1");
  s.range = {range[0], range[1]};
  return s;
}

int converge(const ConvergeArgs& a) {
  StudySpec spec;
  try {
    spec = study_spec(a);
    check_study(spec);
  } catch (const std::exception& e) {  // SceneError, and a bad ladder, quantity or reference
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  const Scene base = load_scene(a.scene, a.sets);
  if (spec.ladder.refine == "grid" && base.dt_fixed)
    std::cerr << fmt::format("note: time.dt = {:g} is fixed on every level of this grid ladder; --refine both scales it\n",
                             *base.dt_fixed);
  else if (spec.ladder.refine == "grid" && base.dt_max > 0)
    std::cerr << fmt::format("note: time.dt_max = {:g} caps the step on every level of this grid ladder\n", base.dt_max);
  std::string dir = a.out.empty() ? "converge-" + std::filesystem::path(a.scene).stem().string() : a.out;
  std::filesystem::create_directories(dir);
  StudyResult result;
  try {
    result = run_study(spec, dir, run_policy(a.jobs, a.fresh, a.launcher));
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  const std::string tables = study_text(spec, result);
  nlohmann::json j = study_json(spec, result);
  j["table"] = tables;
  write_file(dir + "/converge.json", j.dump(2) + "\n");
  write_file(dir + "/converge.md", study_markdown(spec, result));
  write_file(dir + "/converge.tex", study_latex(spec, result));
  if (a.json)
    std::cout << j.dump(2) << "\n";
  else
    std::cout << tables;
  if (!a.no_report)
    if (int rc = make_report(dir, true); rc != exit_ok) return rc;
  if (!a.json) {
    std::cout << "tables     " << dir << "/converge.md, " << dir << "/converge.tex\n";
    if (!a.no_report) std::cout << "report     " << dir << "/report.html\n";
  }
  bool failed = false;
  for (const BackendStudy& s : result.backends) {
    failed = failed || !s.failure.empty();
    for (const RunOutcome& r : s.runs)  // a run that could not write, or ran out of memory, says so
      if (r.exit_code == exit_write_failed || r.exit_code == exit_out_of_memory) return r.exit_code;
  }
  return failed ? exit_blew_up : exit_ok;
}

}  // namespace

CommandRunner add_converge_command(CLI::App& app) {
  auto a = std::make_shared<ConvergeArgs>();
  CLI::App* c = app.add_subcommand("converge", "Run a ladder (grid, time step, both, or a scene key) with each back-end; "
                                               "orders, extrapolated values with a band, the pair's verdict, cost");
  c->add_option("scene", a->scene, "Scene file")->required()->check(CLI::ExistingFile);
  c->add_option("--ladder", a->ladder, "Levels, coarse to fine: cell counts across y (grid, both), time steps (time) "
                                       "or the key's values (KEY), e.g. 51,101,201")
      ->required();
  c->add_option("--refine", a->refine, "What the ladder refines: grid (default), time, both, or a numeric scene key");
  c->add_option("--dt", a->dt, "--refine both: the coarsest level's time step (halved as the cells double)");
  c->add_option("--quantity,-q", a->quantities, "What to measure (repeatable; grammar below)")->allow_extra_args(false);
  c->add_option("--line", a->line, "Shorthand for --quantity u@LINE (x=VALUE or y=VALUE)");
  c->add_option("--reference", a->reference, "extrapolated (default), finest, exact:NAME_OR_EXPRESSION, file:CSV");
  c->add_option("--time", a->time, "End every run at this time, and read series there (default: the scene's time.end)");
  c->add_option("--norm", a->norm, "Norm of a line profile's error: l1, l2 or linf (default l2)")
      ->check(CLI::IsMember({"l1", "l2", "linf"}));
  c->add_option("--order-range", a->order_range, "Orders taken as reasonable, MIN,MAX (default 0.5,2.1): inside, the "
                                                 "band's safety factor is 1.25, else 3");
  c->add_option("--floor", a->floor, "A change at or below this (absolute) is reported as a solver floor (default: "
                                     "1e-12 of the quantity)");
  c->add_option("--backends", a->backends, "Comma-separated back-ends (default sls,zfm; the first two get a verdict)");
  c->add_option("--set", a->sets, "Override a scene key in every run (repeatable)")->allow_extra_args(false);
  c->add_option("--out", a->out, "Output folder (default: converge-SCENE-STEM)");
  c->add_option("--jobs", a->jobs, "Runs at once (default: 2 on two or more cores, else 1)")->check(CLI::Range(1, 64));
  c->add_flag("--no-report", a->no_report, "Skip report.html");
  c->add_flag("--fresh", a->fresh, "Run every level again even where OUT holds a complete run of the same scene");
  add_launcher_options(c, a->launcher);
  c->add_flag("--json", a->json, "Print converge.json");
  c->footer(
      "Quantities: FIELD@x=C or FIELD@y=C (profile along a line), FIELD:l1|l2|linf[:domain|fluid|solid] (over the\n"
      "domain), FIELD@(X,Y) (a point); FIELD is u, v, p or a cell dataset (solid_phi_s, phi_FLUID). series:NAME\n"
      "(its value at --time or the end), series:NAME:mean|max|min|amplitude|period|decay[@T0,T1]; interface@x=C\n"
      "(where the solid's zero level set crosses the line), interface:hausdorff|mean (the zero contour, levels\n"
      "compared by its distance), centroid_x, centroid_y, material_x@(X0,Y0), material_y@(X0,Y0) (where the\n"
      "material point at rest at (X0,Y0) is).\n"
      "References: extrapolated: Richardson from the three finest levels (Celik et al. 2008), Eca-Hoekstra least\n"
      "squares with four or more; profiles use the norms of successive differences. finest: the finest level (biased\n"
      "high: a first-order method reads 1.58 at ratio 2). exact:taylor_green | couette_sandwich | axisym_manufactured\n"
      "| disk_twist (their scenes' solutions) or exact:EXPRESSION of x, y, t. file:CSV: coordinate,value rows along\n"
      "the line.\n"
      "Writes OUT/converge.json, converge.md and converge.tex (tables to paste), report.html. A level whose run file\n"
      "in OUT is complete, of the same resolved scene and newer than fsiv, is reused (--fresh runs it again).\n"
      "Exit codes: 0 ok, 2 bad input, 3 a run failed, 4 a run or this command could not write its output, 5 a run\n"
      "ran out of memory.");
  return [a] { return converge(*a); };
}

}  // namespace fsiv
