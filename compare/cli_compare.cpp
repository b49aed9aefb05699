// fsiv compare, fsiv pair, fsiv report: SLS against ZFM (or any two runs of a scene).
#include <fmt/format.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "cli_commands.hpp"
#include "cli_launcher.hpp"
#include "line_sample.hpp"
#include "process_pool.hpp"
#include "run_comparison.hpp"
#include "study_runs.hpp"
#include "scene.hpp"
#include "solid_factory.hpp"
#include "write_error.hpp"

namespace fsiv {

namespace {

nlohmann::json facts_json(const RunFacts& f) {
  nlohmann::json j{{"path", f.path},
                   {"backend", f.backend},
                   {"status", f.status},
                   {"reason", f.reason},
                   {"steps", f.steps},
                   {"wall_s", f.wall_s},
                   {"t_final", f.t_final},
                   {"volume_change_final", f.volume_change_final},
                   {"volume_change_max", f.volume_change_max},
                   {"volume_change_det_final", f.volume_change_det_final},
                   {"max_velocity_inside_final", f.max_velocity_inside_final},
                   {"kinetic_energy_final", f.kinetic_energy_final},
                   {"elastic_energy_final", f.elastic_energy_final}};
  for (const auto& [p, s] : f.phase_s) j["phase_s"][p] = s;
  return j;
}

nlohmann::json norms_json(const Norms& n) { return {{"l1", n.l1}, {"l2", n.l2}, {"linf", n.linf}}; }

nlohmann::json comparison_json(const RunComparison& c) {
  nlohmann::json j{{"a", facts_json(c.a)}, {"b", facts_json(c.b)}, {"dx", c.dx}, {"line", c.line}};
  j["times"] = nlohmann::json::array();
  for (const ComparedTime& t : c.times) {
    nlohmann::json e{{"t", t.t}, {"velocity_domain", norms_json(t.velocity_domain)},
                     {"velocity_solid", norms_json(t.velocity_solid)}};
    if (t.interface)
      e["interface"] = {{"hausdorff", t.interface->hausdorff}, {"mean", t.interface->mean},
                        {"hausdorff_dx", t.interface->hausdorff / c.dx}, {"mean_dx", t.interface->mean / c.dx}};
    if (t.velocity_line) e["velocity_line"] = norms_json(*t.velocity_line);
    j["times"].push_back(e);
  }
  return j;
}

void print_comparison(const RunComparison& c) {
  auto row = [](const RunFacts& f) {
    return fmt::format("{:<5} {:<10} {:>8.0f} {:>9.2f} {:>13.3e} {:>13.3e} {:>13.3e} {:>12.3e}  {}\n", f.backend, f.status,
                       f.steps, f.wall_s, f.volume_change_final, f.volume_change_max, f.volume_change_det_final,
                       f.max_velocity_inside_final, f.path);
  };
  std::cout << fmt::format("{:<5} {:<10} {:>8} {:>9} {:>13} {:>13} {:>13} {:>12}  {}\n", "run", "status", "steps",
                           "wall_s", "dV/V final", "max |dV/V|", "det A: final", "max|u| in", "file");
  std::cout << row(c.a) << row(c.b);
  if (c.b.wall_s > 0) std::cout << fmt::format("cost ratio {}/{} = {:.3f}\n", c.a.backend, c.b.backend, c.a.wall_s / c.b.wall_s);
  std::cout << fmt::format("\n{:>10} {:>12} {:>12} {:>12} {:>12} {:>12}{}\n", "t", "Hausdorff/dx", "mean/dx",
                           "|du| L2", "|du| Linf", "solid Linf", c.line.empty() ? "" : "   u on " + c.line + " L1, L2");
  for (const ComparedTime& t : c.times) {
    std::cout << fmt::format("{:>10.4g} {:>12} {:>12} {:>12.3e} {:>12.3e} {:>12.3e}", t.t,
                             t.interface ? fmt::format("{:.3f}", t.interface->hausdorff / c.dx) : "-",
                             t.interface ? fmt::format("{:.3f}", t.interface->mean / c.dx) : "-", t.velocity_domain.l2,
                             t.velocity_domain.linf, t.velocity_solid.linf);
    if (t.velocity_line) std::cout << fmt::format("   {:.3e}, {:.3e}", t.velocity_line->l1, t.velocity_line->l2);
    std::cout << "\n";
  }
}

struct CompareArgs {
  std::string a, b, line;
  std::vector<double> times;
  bool json = false;
};

int compare(const CompareArgs& a) {
  for (double t : a.times)
    if (!std::isfinite(t)) {
      std::cerr << "error: --time must be a finite number (a snapshot's time; the nearest snapshot is compared)\n";
      return exit_bad_input;
    }
  try {
    RunComparison c = compare_runs(a.a, a.b, a.times, a.line);
    if (a.json)
      std::cout << comparison_json(c).dump(2) << "\n";
    else
      print_comparison(c);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  return exit_ok;
}

}  // namespace

std::string report_script() {
  if (const char* env = std::getenv("FSIV_REPORT_SCRIPT"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / FSIV_REPORT_INSTALL_DIR / "report.py";
    if (std::filesystem::exists(installed)) return installed.string();
  }
  return FSIV_REPORT_SCRIPT;
}

int make_report(const std::string& dir, bool quiet, const std::vector<double>& overlay_times) {
  const char* env = std::getenv("FSIV_PYTHON");
  std::string python = env && *env ? env : FSIV_PYTHON;
  const std::string script = report_script();
  if (!std::filesystem::exists(script)) {
    std::cerr << "error: the report script " << script
              << " is missing: reinstall fsiv, or point FSIV_REPORT_SCRIPT at compare/report.py\n";
    return exit_bad_input;
  }
  Job job;
  job.argv = {python, script, dir};
  for (double t : overlay_times) job.argv.push_back(fmt::format("{:.17g}", t));
  if (quiet) job.stdout_path = "/dev/null";
  int rc = 0;
  try {
    rc = run_jobs({job}, 1).front().exit_code;
  } catch (const std::runtime_error& e) {  // not started
    std::cerr << "error: " << e.what() << " (the report's Python: set FSIV_PYTHON to python3)\n";
    return exit_bad_input;
  }
  if (rc != 0) {
    std::cerr << "error: the report script failed (" << python << " " << script << " " << dir << ", exit " << rc
              << "); it needs python3-matplotlib and python3-h5py\n";
    return exit_bad_input;
  }
  return exit_ok;
}

namespace {

struct PairArgs {
  std::string scene, out, line;
  std::vector<std::string> sets;
  std::vector<double> overlays;
  int jobs = default_jobs();
  bool json = false, quiet = false, no_report = false, fresh = false;
  LauncherArgs launcher;
};

int pair(const PairArgs& a) {
  std::string stem = std::filesystem::path(a.scene).stem().string();
  std::string dir = a.out.empty() ? "pair-" + stem : a.out;
  RunPolicy policy;
  try {
    load_scene(a.scene, a.sets);  // bad input stops here, before any run starts
    if (!a.line.empty()) parse_grid_line(a.line);
    policy = run_policy(a.jobs, a.fresh, a.launcher);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::cerr << "error: cannot create " << dir << ": " << ec.message() << "\n";
    return exit_bad_input;
  }
  std::vector<RunRequest> requests = pair_requests(a.scene, a.sets, dir);
  if (!a.quiet && !a.json)
    std::cout << fmt::format("running {} with {} and {} ({} at a time) into {}/\n", a.scene, requests[0].backend,
                             requests[1].backend, a.jobs, dir);
  std::vector<RunOutcome> res;
  try {
    res = run_requests(requests, policy);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  for (size_t k = 0; k < res.size(); ++k)
    if (res[k].reused && !a.quiet && !a.json)
      std::cout << fmt::format("reused     {} (complete, same scene; --fresh runs it again)\n", requests[k].out);
  bool blew_up = false;
  int failed = exit_ok;  // the first run's code that stops the comparison, after both are reported
  for (size_t k = 0; k < res.size(); ++k) {
    if (res[k].exit_code == exit_ok || res[k].exit_code == exit_check_failed) continue;
    std::cerr << "the " << requests[k].backend << " run exited with " << res[k].exit_code << ":\n" << res[k].log;
    if (res[k].exit_code == exit_blew_up) blew_up = true;
    else if (failed == exit_ok)
      failed = res[k].exit_code == exit_write_failed || res[k].exit_code == exit_out_of_memory ? res[k].exit_code
                                                                                              : exit_bad_input;
  }
  if (failed != exit_ok) return failed;
  try {
    RunComparison c = compare_runs(requests[0].out, requests[1].out, {}, a.line);
    nlohmann::json j = comparison_json(c);
    j["scene"] = a.scene;
    j["sets"] = a.sets;
    write_file(dir + "/compare.json", j.dump(2) + "\n");
    if (a.json)
      std::cout << j.dump(2) << "\n";
    else if (!a.quiet)
      print_comparison(c);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  if (!a.no_report) {
    if (int rc = make_report(dir, a.quiet || a.json, a.overlays); rc != exit_ok) return rc;
    if (!a.quiet && !a.json) std::cout << "report     " << dir << "/report.html\n";
  }
  return blew_up ? exit_blew_up : exit_ok;
}

}  // namespace

CommandRunner add_compare_command(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* c = app.add_subcommand("compare", "Compare two run files of one scene (interface distance, velocity norms)");
  c->add_option("a", a->a, "First run file")->required()->check(CLI::ExistingFile);
  c->add_option("b", a->b, "Second run file (same grid)")->required()->check(CLI::ExistingFile);
  c->add_option("--time", a->times, "Compare at the snapshots nearest these times (default: every common snapshot)");
  c->add_option("--line", a->line, "Also compare u along x=VALUE or y=VALUE");
  c->add_flag("--json", a->json, "Print the comparison as JSON");
  c->footer("Distances are in length units and in grid spacings (dx = the smaller spacing); velocity norms\n"
            "are of |u_a - u_b| of the cell-centred velocity, weighted by cell area (volume when axisymmetric).");
  return [a] { return compare(*a); };
}

CommandRunner add_pair_command(CLI::App& app) {
  auto a = std::make_shared<PairArgs>();
  CLI::App* c = app.add_subcommand("pair", "Run a scene with both solid back-ends (SLS, ZFM), compare, and report");
  c->add_option("scene", a->scene, "Scene file (data/scenes/*.toml) with a solid")->required()->check(CLI::ExistingFile);
  c->add_option("--set", a->sets, "Override a scene key for both runs (repeatable)")->allow_extra_args(false);
  c->add_option("--out", a->out, "Output folder (default: pair-SCENE-STEM)");
  c->add_option("--jobs", a->jobs, "Runs at once (default: 2 on two or more cores, else 1)")->check(CLI::Range(1, 64));
  c->add_option("--line", a->line, "Also compare u along x=VALUE or y=VALUE");
  c->add_option("--overlay", a->overlays, "Draw the interfaces at the snapshot nearest this time (repeatable)");
  c->add_flag("--no-report", a->no_report, "Skip report.html");
  c->add_flag("--fresh", a->fresh, "Run both again even where OUT holds a complete run of the same scene");
  add_launcher_options(c, a->launcher);
  c->add_flag("--json", a->json, "Print the comparison as JSON");
  c->add_flag("--quiet", a->quiet, "Print nothing but errors");
  c->footer("Writes OUT/sls.h5, OUT/zfm.h5 (+ .xmf), their logs, OUT/compare.json and OUT/report.html.\n"
            "A run whose file in OUT is complete, of the same resolved scene and newer than fsiv, is reused.\n"
            "Exit codes: 0 ok, 2 bad input or a run failed to start, 3 a run blew up (compared up to its last snapshot),\n"
            "4 a run or this command could not write its output, 5 a run ran out of memory.");
  return [a] { return pair(*a); };
}

CommandRunner add_report_command(CLI::App& app) {
  struct ReportArgs {
    std::string dir;
    std::vector<double> times;
    bool json = false;
  };
  auto a = std::make_shared<ReportArgs>();
  CLI::App* c = app.add_subcommand("report", "Write DIR/report.html (PNG plots) from the outputs of fsiv pair / converge");
  c->add_option("dir", a->dir, "Folder written by fsiv pair or fsiv converge")->required()->check(CLI::ExistingDirectory);
  c->add_option("--time", a->times, "Draw the interfaces at the snapshot nearest this time (repeatable)");
  c->add_flag("--json", a->json, "Print {\"report\": PATH}");
  return [a] {
    int rc = make_report(a->dir, a->json, a->times);
    if (rc == exit_ok && a->json) std::cout << nlohmann::json{{"report", a->dir + "/report.html"}}.dump() << "\n";
    return rc;
  };
}

}  // namespace fsiv
