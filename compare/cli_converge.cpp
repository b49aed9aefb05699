// fsiv converge: a grid ladder of one scene per back-end, errors against the finest run,
// observed orders, and error against run time.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.hpp"
#include "cli_commands.hpp"
#include "cli_launcher.hpp"
#include "line_sample.hpp"
#include "solid_factory.hpp"
#include "study_runs.hpp"

namespace fsiv {

namespace {

struct ConvergeArgs {
  std::string scene, out, line, norm = "l2", backends = "sls,zfm", ladder;
  std::vector<std::string> sets;
  double time = 0;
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

/// The table of one ladder: cells, h, the three norms, the order in the chosen norm, run time.
std::string ladder_table(const LadderStudy& s, const std::string& norm) {
  std::ostringstream out;
  out << fmt::format("{} (error of u against the {}-cell run)\n", s.backend, s.levels.back().cells);
  out << fmt::format("{:>6} {:>11} {:>11} {:>11} {:>11} {:>8} {:>9}\n", "cells", "h", "L1", "L2", "Linf",
                     "order", "wall_s");
  for (size_t k = 0; k < s.errors.size(); ++k)
    out << fmt::format("{:>6} {:>11.4e} {:>11.4e} {:>11.4e} {:>11.4e} {:>8} {:>9.2f}\n", s.levels[k].cells,
                       s.levels[k].h, s.errors[k].l1, s.errors[k].l2, s.errors[k].linf,
                       k == 0 ? std::string("") : fmt::format("{:.3f}", s.orders.pairwise[k - 1]), s.runs[k].wall_s);
  out << fmt::format("{:>6} {:>11} {:>47} {:>9.2f}\n", s.levels.back().cells, "reference", "", s.runs.back().wall_s);
  out << fmt::format("least-squares order ({}): {:.3f}\n", norm, s.orders.least_squares);
  return out.str();
}

int converge(const ConvergeArgs& a) {
  std::vector<int> cells;
  try {
    for (const auto& c : split(a.ladder)) {
      size_t used = 0;
      int n = 0;
      try {
        n = std::stoi(c, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != c.size())
        throw std::invalid_argument("--ladder: '" + c + "' is not a cell count; give them comma-separated, e.g. 51,101,201");
      cells.push_back(n);
    }
    const std::vector<std::string> known = built_solid_backends();
    for (const auto& b : split(a.backends))
      if (std::find(known.begin(), known.end(), b) == known.end())
        throw std::invalid_argument("--backends: '" + b + "' is not a solid back-end; built: " +
                                    built_solid_backend_list());
    Scene base = load_scene(a.scene, a.sets);
    for (const LadderLevel& l : ladder_levels(base, cells)) {  // every level's scene is valid before any run
      std::vector<std::string> sets = a.sets;
      sets.insert(sets.end(), l.sets.begin(), l.sets.end());
      load_scene(a.scene, sets);
    }
    parse_grid_line(a.line);
  } catch (const std::exception& e) {  // SceneError, and a bad --line or ladder
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  std::string dir = a.out.empty() ? "converge-" + std::filesystem::path(a.scene).stem().string() : a.out;
  std::filesystem::create_directories(dir);
  std::vector<LadderStudy> studies;
  try {
    studies = run_ladders(a.scene, a.sets, split(a.backends), cells, a.line, a.norm, a.time, dir,
                          run_policy(a.jobs, a.fresh, a.launcher));
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  nlohmann::json j{{"scene", a.scene},
                   {"sets", a.sets},
                   {"line", a.line},
                   {"norm", a.norm},
                   {"metric", fmt::format("{} error of u on {} against the finest run", a.norm, a.line)}};
  std::string tables;
  bool failed = false;
  for (const LadderStudy& s : studies) {
    nlohmann::json l{{"failure", s.failure}, {"runs", nlohmann::json::array()}};
    for (size_t k = 0; k < s.levels.size(); ++k) {
      nlohmann::json r{{"cells", s.levels[k].cells}, {"h", s.levels[k].h}, {"wall_s", s.runs[k].wall_s},
                       {"exit_code", s.runs[k].exit_code}};
      if (k < s.errors.size())
        r.update({{"error", s.errors[k].get(a.norm)}, {"l1", s.errors[k].l1}, {"l2", s.errors[k].l2},
                  {"linf", s.errors[k].linf}});
      l["runs"].push_back(r);
    }
    if (s.failure.empty()) {
      l["orders"] = {{"pairwise", s.orders.pairwise}, {"least_squares", s.orders.least_squares}};
      tables += ladder_table(s, a.norm) + "\n";
    } else {
      failed = true;
      tables += s.backend + ": " + s.failure + "\n";
    }
    j["ladders"][s.backend] = l;
  }
  j["table"] = tables;
  std::ofstream(dir + "/converge.json") << j.dump(2) << "\n";
  if (a.json)
    std::cout << j.dump(2) << "\n";
  else
    std::cout << tables;
  if (!a.no_report)
    if (int rc = make_report(dir, true); rc != exit_ok) return rc;
  if (!a.json && !a.no_report) std::cout << "report     " << dir << "/report.html\n";
  return failed ? exit_blew_up : exit_ok;
}

}  // namespace

CommandRunner add_converge_command(CLI::App& app) {
  auto a = std::make_shared<ConvergeArgs>();
  CLI::App* c = app.add_subcommand("converge", "Run a grid ladder with each back-end; errors, observed orders, cost");
  c->add_option("scene", a->scene, "Scene file")->required()->check(CLI::ExistingFile);
  c->add_option("--ladder", a->ladder, "Cells across y per level, coarse to fine, e.g. 16,32,64 (the last is the reference)")
      ->required();
  c->add_option("--line", a->line, "Measure u along x=VALUE or y=VALUE")->required();
  c->add_option("--time", a->time, "End every run at this time (default: the scene's time.end)");
  c->add_option("--norm", a->norm, "Norm of the order: l1, l2 or linf (default l2)")
      ->check(CLI::IsMember({"l1", "l2", "linf"}));
  c->add_option("--backends", a->backends, "Comma-separated back-ends (default sls,zfm)");
  c->add_option("--set", a->sets, "Override a scene key in every run (repeatable)")->allow_extra_args(false);
  c->add_option("--out", a->out, "Output folder (default: converge-SCENE-STEM)");
  c->add_option("--jobs", a->jobs, "Runs at once (default: 2 on two or more cores, else 1)")->check(CLI::Range(1, 64));
  c->add_flag("--no-report", a->no_report, "Skip report.html");
  c->add_flag("--fresh", a->fresh, "Run every level again even where OUT holds a complete run of the same scene");
  add_launcher_options(c, a->launcher);
  c->add_flag("--json", a->json, "Print converge.json");
  c->footer("Each level keeps the scene's aspect ratio (nx = N nx0 / ny0). Errors are of u along the line in the\n"
            "last snapshot, against the finest level interpolated along the line; orders pairwise and by least\n"
            "squares; wall_s is each run's solver time. A level whose run file in OUT is complete, of the same\n"
            "resolved scene and newer than fsiv, is reused (--fresh runs it again).\n"
            "Exit codes: 0 ok, 2 bad input, 3 a run failed.");
  return [a] { return converge(*a); };
}

}  // namespace fsiv
