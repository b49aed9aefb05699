// fsiv run: one simulation of a scene, written to one HDF5 file (+ XDMF sidecar).
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <new>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "cli_commands.hpp"
#include "hdf5_file.hpp"
#include "parallel.hpp"
#include "restart_state.hpp"
#include "run_driver.hpp"
#include "stop_request.hpp"
#include "solid_factory.hpp"
#include "write_error.hpp"

namespace fsiv {

namespace {

struct RunArgs {
  std::string scene;
  std::vector<std::string> sets;
  std::string solid;
  std::string out;
  std::string restart;  ///< a run file to continue from
  bool no_output = false, json = false, timings = false, quiet = false;
  int threads = 0;  ///< 0: every core
};

std::string default_output(const std::string& scene) {
  std::string stem = scene.substr(scene.find_last_of('/') + 1);
  auto dot = stem.rfind(".toml");
  return (dot == std::string::npos ? stem : stem.substr(0, dot)) + ".h5";
}

/// RUN.h5 continued: RUN-continued.h5 beside it.
std::string continued_output(const std::string& run) {
  const std::string stem = run.size() > 3 && run.compare(run.size() - 3, 3, ".h5") == 0 ? run.substr(0, run.size() - 3) : run;
  return stem + "-continued.h5";
}

/// The simulation a run file's /restart continues: its stored scene with `sets` on top.
std::unique_ptr<Simulation> restarted_simulation(const std::string& run, const std::vector<std::string>& sets) {
  const Hdf5File file(run, Hdf5File::Mode::read);
  const Hdf5Group& root = file.root();
  const std::string status = root.has_attribute("status") ? root.string_attribute("status") : "";
  if (!root.has("restart"))
    throw RestartError(run + " holds no restart state (status \"" + status +
                       "\"): only a run that completed or was interrupted can be continued");
  const std::string scene_file = root.string_attribute("scene_file");
  Scene scene = load_scene_text(root.read_text("scene"), scene_file, sets);
  auto sim = std::make_unique<Simulation>(scene, make_solid(scene));
  sim->read_state(root.open_group("restart"));
  return sim;
}

void print_timings(const RunSummary& s, const Simulation& sim) {
  double total = 0;
  for (double p : s.phase_s) total += p;
  long steps = std::max(1L, s.steps);
  std::cout << fmt::format("{:<12} {:>10} {:>13} {:>7}\n", "phase", "total_s", "per_step_ms", "share");
  for (int k = 0; k < phase_count; ++k)
    std::cout << fmt::format("{:<12} {:>10.3f} {:>13.3f} {:>6.1f}%\n", phase_names[k], s.phase_s[k],
                             1e3 * s.phase_s[k] / steps, total > 0 ? 100 * s.phase_s[k] / total : 0.0);
  std::cout << fmt::format("{:<12} {:>10.3f} {:>13.3f}\n", "step", total, 1e3 * total / steps);
  std::cout << fmt::format("throughput   {:.3f} M cell-steps/s ({} cells, {} steps, {} factorizations)\n",
                           total > 0 ? sim.grid().cell_count() * static_cast<double>(steps) / total / 1e6 : 0.0,
                           sim.grid().cell_count(), s.steps, sim.factorizations());
}

/// The kernels' thread count for one command, restored after it (fsiv runs in-process
/// from the tests too).
class KernelThreadsFor {
 public:
  explicit KernelThreadsFor(int n) : threads_(kernel_threads()), min_cells_(min_parallel_cells()) { set_kernel_threads(n); }
  ~KernelThreadsFor() { set_kernel_threads(threads_, min_cells_); }
  KernelThreadsFor(const KernelThreadsFor&) = delete;
  KernelThreadsFor& operator=(const KernelThreadsFor&) = delete;

 private:
  int threads_;
  std::ptrdiff_t min_cells_;
};

int run(const RunArgs& a) {
  const KernelThreadsFor threads(a.threads);
  std::vector<std::string> sets = a.sets;
  if (!a.solid.empty()) sets.push_back("solid.backend=" + a.solid);
  const bool restart = !a.restart.empty();
  if (restart == !a.scene.empty()) {
    std::cerr << "error: give a scene file, or --restart RUN.h5 to continue a run (not both)\n";
    return exit_bad_input;
  }
  if (restart && !a.solid.empty()) {
    std::cerr << "error: --solid: a continued run keeps the back-end of " << a.restart << "\n";
    return exit_bad_input;
  }
  const std::string source = restart ? a.restart : a.scene;
  const std::string out_path =
      a.no_output ? "" : (!a.out.empty() ? a.out : restart ? continued_output(a.restart) : default_output(a.scene));
  if (!out_path.empty()) {
    std::error_code ec;
    namespace fs = std::filesystem;
    const fs::path out = fs::weakly_canonical(out_path, ec), source_path = fs::weakly_canonical(source, ec);
    const fs::path sidecar = fs::path(out).replace_extension(".xmf");
    if (out == source_path || sidecar == source_path) {
      std::cerr << "error: --out " << out_path << " would overwrite " << (restart ? "the run file " : "the scene file ")
                << source << " (the run writes RUN.h5 and RUN.xmf): name another file\n";
      return exit_bad_input;
    }
  }
  std::unique_ptr<Simulation> sim;
  std::string memory_note;  // the grid's needs, once the scene is read
  try {
    if (restart) {
      sim = restarted_simulation(a.restart, sets);
    } else {
      Scene scene = load_scene(a.scene, sets);
      memory_note = ": " + memory_context(scene.grid);
      sim = std::make_unique<Simulation>(scene, make_solid(scene));
    }
  } catch (const SceneError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: " << source << ": out of memory while building the simulation (its fields, matrices and "
              << "solid)" << memory_note << "\n";
    return exit_out_of_memory;
  } catch (const std::exception& e) {
    std::cerr << "error: " << source << ": " << e.what() << "\n";
    return exit_bad_input;
  }
  RunOptions opt;
  opt.out_path = out_path;
  if (restart) opt.continues = a.restart;
  opt.progress = !a.quiet && !a.json && isatty(STDERR_FILENO);
  RunSummary s;
  try {
    s = run_simulation(*sim, opt);
  } catch (const WriteError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_write_failed;
  } catch (const OutOfMemory& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_out_of_memory;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory writing the run's output: " << memory_context(sim->grid()) << "\n";
    return exit_out_of_memory;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return exit_bad_input;
  }
  bool refs_ok = true;
  for (const auto& r : s.references) refs_ok = refs_ok && r.ok;
  if (a.json) {
    nlohmann::json j{{"status", s.status}, {"reason", s.reason}, {"steps", s.steps}, {"t", s.t},
                     {"wall_s", s.wall_s}, {"out", s.out}, {"solid_volume_change", s.solid_volume_change}};
    for (int k = 0; k < phase_count; ++k) j["phase_s"][phase_names[k]] = s.phase_s[k];
    j["references"] = nlohmann::json::array();
    for (const auto& r : s.references)
      j["references"].push_back({{"field", r.reference.field}, {"line", r.reference.line},
                                 {"file", r.reference.file}, {"rms", r.error.rms}, {"max", r.error.max},
                                 {"points", r.error.points}, {"ok", r.ok}});
    std::cout << j.dump(2) << "\n";
  } else if (!a.quiet) {
    const Grid& g = sim->grid();
    std::cout << fmt::format("scene      {} ({}, {} x {} cells, solid back-end: {})\n", restart ? a.restart + " (continued)" : a.scene,
                             to_string(g.coordinates), g.nx, g.ny, sim->solid().name());
    std::cout << fmt::format("status     {} ({})\n", s.status, s.reason);
    std::cout << fmt::format("steps      {}, t = {:.6g}, wall {:.2f} s\n", s.steps, s.t, s.wall_s);
    std::cout << fmt::format("max |u|    {:.6g}, kinetic energy {:.6g}\n",
                             std::max(sim->velocity().u.max_abs(), sim->velocity().v.max_abs()),
                             sim->kinetic_energy());
    for (const auto& r : s.references)
      std::cout << fmt::format("reference  {} on {} vs {}: RMS {:.3e}, max {:.3e} over {} points{}\n",
                               r.reference.field, r.reference.line, r.reference.file, r.error.rms, r.error.max,
                               r.error.points,
                               r.reference.rms_max ? fmt::format(" (bound {:.1e}: {})", *r.reference.rms_max,
                                                                 r.ok ? "ok" : "FAILED")
                                                   : "");
    if (!s.out.empty()) std::cout << fmt::format("output     {} (ParaView: open the .xmf beside it)\n", s.out);
  }
  if (a.timings && !a.json) print_timings(s, *sim);
  if (s.status == "interrupted") {
    std::cerr << "interrupted: " << s.reason << "\n";
    if (!s.out.empty()) std::cerr << "the state reached is the last snapshot of " << s.out << "\n";
    return exit_interrupted_base + stop_signal();
  }
  if (s.status == "blew_up") {
    std::cerr << "error: the simulation blew up: " << s.reason << "\n";
    if (!s.out.empty()) std::cerr << "the last good state is the last snapshot of " << s.out << "\n";
    return exit_blew_up;
  }
  return refs_ok ? exit_ok : exit_check_failed;
}

}  // namespace

CommandRunner add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* c = app.add_subcommand("run", "Run one scene and write RUN.h5 (+ RUN.xmf for ParaView)");
  c->add_option("scene", a->scene, "Scene file (data/scenes/*.toml)")->check(CLI::ExistingFile);
  c->add_option("--restart", a->restart,
                "Continue the run in RUN.h5 (completed or interrupted) from its last state, its scene with any\n"
                "--set on top (time.end=T to go further); writes RUN-continued.h5 unless --out names a file")
      ->check(CLI::ExistingFile);
  c->add_option("--set", a->sets, "Override a scene key, e.g. --set grid.nx=201 (repeatable)")
      ->allow_extra_args(false);  // one KEY=VALUE per --set, so the scene may follow
  c->add_option("--solid", a->solid, "Solid back-end: none, sls or zfm (overrides solid.backend)");
  c->add_option("--out", a->out, "Output file (default: SCENE-STEM.h5 in the current folder)");
  c->add_flag("--no-output", a->no_output, "Write no file (summary only)");
  c->add_flag("--json", a->json, "Print the run summary as JSON");
  c->add_flag("--timings", a->timings, "Print the per-phase timing table and cell-steps per second");
  c->add_flag("--quiet", a->quiet, "Print nothing but errors");
  c->add_option("--threads", a->threads,
                "Threads for the cell kernels (default 0: every core; the result is the same bits on any number)")
      ->check(CLI::Range(0, 1024));
  c->footer(
      "A progress line (step, t, dt, time left) shows on a terminal only. Exit codes: 0 ok, 1 a reference\n"
      "check in the scene failed, 2 bad input, 3 blow-up (the file keeps the last good state), 130 or 143\n"
      "stopped by SIGINT or SIGTERM after the step in progress (the file keeps the state reached, status\n"
      "\"interrupted\"; a second signal ends the run at once and leaves RUN.h5.partial).");
  return [a] { return run(*a); };
}

}  // namespace fsiv
