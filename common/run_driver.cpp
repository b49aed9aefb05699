#include "run_driver.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

#include "run_writer.hpp"
#include "stop_request.hpp"

namespace fsiv {

namespace {

/// Names the first field that is not finite or too large; "" if all are fine.
std::string watchdog(const Simulation& sim) {
  std::ostringstream os;
  double u = sim.velocity().u.max_abs(), v = sim.velocity().v.max_abs(), p = sim.pressure().max_abs();
  double bound = sim.scene().max_velocity;
  if (std::isnan(u)) os << "field u is not finite";
  else if (std::isnan(v)) os << "field v is not finite";
  else if (std::isnan(p)) os << "field p is not finite";
  else if (std::max(u, v) > bound)
    os << "|" << (u > v ? "u" : "v") << "| = " << std::max(u, v) << " exceeds watchdog.max_velocity = " << bound;
  return os.str();
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}

/// A fixed time.dt beyond the eq. (29) bound: the largest excess so far, warned about once.
struct DtExcess {
  double ratio = 1.0;
  std::string message;
};

void note_fixed_dt_excess(const Simulation& sim, double dt, DtExcess& excess) {
  StableDtTerms terms = sim.stable_dt_terms();
  double bound = terms.min();
  if (!(dt > bound) || dt / bound <= excess.ratio) return;
  bool first = excess.message.empty();
  excess.ratio = dt / bound;
  std::ostringstream os;
  os << "time.dt = " << dt << " is " << std::setprecision(3) << excess.ratio << " times the eq. (29) bound "
     << bound << " (its " << terms.limiting() << " term) at t = " << sim.time();
  excess.message = os.str();
  if (first) std::cerr << "warning: " << excess.message << "; the run may blow up\n";
}

}  // namespace

ReferenceResult check_reference(const Simulation& sim, const ReferenceProfile& ref) {
  ReferenceResult r;
  r.reference = ref;
  GridLine line = parse_grid_line(ref.line);
  auto computed = ref.field == "u" ? sample_line(sim.grid(), sim.velocity().u, line)
                                   : sample_line(sim.grid(), sim.velocity().v, line);
  r.error = compare_profile(computed, line, read_reference_csv(ref.file), ref.scale);
  r.ok = !ref.rms_max || r.error.rms <= *ref.rms_max;
  return r;
}

std::string memory_context(const Grid& g) {
  const double cells = static_cast<double>(g.nx) * static_cast<double>(g.ny);
  std::ostringstream os;
  os << "the grid's " << static_cast<long long>(cells) << " cells need some " << std::llround(4096.0 * cells / 1e6)
     << " MB (4 KB a cell; a ZFM solid 2.4 times more)";
  struct rlimit limit {};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    os << ", the process may use " << limit.rlim_cur / 1000000 << " MB (ulimit -v)";
  else
    os << ", the machine has " << std::llround(static_cast<double>(sysconf(_SC_PHYS_PAGES)) *
                                              static_cast<double>(sysconf(_SC_PAGE_SIZE)) / 1e6) << " MB";
  return os.str();
}

RunSummary run_simulation(Simulation& sim, const RunOptions& opt) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
  const Scene& sc = sim.scene();
  RunSummary sum;
  sum.status = "completed";
  sum.reason = "reached time.end";
  std::unique_ptr<RunWriter> writer;
  if (!opt.out_path.empty()) {
    writer = std::make_unique<RunWriter>(opt.out_path, sim);
    if (!opt.continues.empty()) writer->continue_series(opt.continues);
    writer->write_snapshot(sim);
  }
  // On the schedule t_start + k interval, also for a run continued from a restart.
  double next_output = sc.t_end;
  if (sc.output_interval > 0) {
    const double k = std::floor((sim.time() - sc.t_start) / sc.output_interval + 1e-9);
    next_output = sc.t_start + (k + 1) * sc.output_interval;
  }
  VelocityField saved_vel = sim.velocity();
  CellField saved_p = sim.pressure();
  double saved_t = sim.time(), last_progress = -1.0;
  DtExcess excess;
  bool wrote_last = true;
  while (sim.time() < sc.t_end - 1e-12 * std::max(1.0, std::fabs(sc.t_end))) {
    if (sc.max_steps > 0 && sim.steps() >= sc.max_steps) {
      sum.reason = "reached time.max_steps";
      break;
    }
    if (int sig = stop_signal()) {
      std::ostringstream os;
      os << signal_name(sig) << " received: stopped after step " << sim.steps() << " at t = " << sim.time();
      sum.status = "interrupted";
      sum.reason = os.str();
      break;
    }
    saved_vel = sim.velocity();
    saved_p = sim.pressure();
    saved_t = sim.time();
    std::string failure;
    StepRecord rec;
    try {
      double dt = sim.next_dt();
      if (sc.dt_fixed) note_fixed_dt_excess(sim, dt, excess);
      if (!(dt > 0) || !std::isfinite(dt)) {
        std::ostringstream os;
        os << "the time step is " << dt << " (a field may have become non-finite)";
        failure = os.str();
      } else {
        rec = sim.step(dt);
        failure = watchdog(sim);
      }
    } catch (const std::bad_alloc&) {
      if (writer) writer->keep();
      std::ostringstream os;
      os << "out of memory in step " << sim.steps() + 1 << " at t = " << sim.time() << ": " << memory_context(sim.grid())
         << (writer ? "; " + writer->path() + ".partial keeps the snapshots written before" : std::string());
      throw OutOfMemory(os.str());
    } catch (const std::runtime_error& e) {
      failure = e.what();
    } catch (const std::exception& e) {  // a library's logic_error: still a failed step, not bad input
      failure = std::string("internal error in the step: ") + e.what();
    }
    if (!failure.empty()) {
      std::ostringstream os;
      os << "step " << sim.steps() + (sim.time() == saved_t ? 1 : 0) << ", t = " << sim.time() << ": " << failure;
      if (!excess.message.empty()) os << "; " << excess.message;
      sum.status = "blew_up";
      sum.reason = os.str();
      if (writer) writer->write_saved_snapshot(sim, saved_vel, saved_p, saved_t, sim.steps() - 1);
      break;
    }
    for (int k = 0; k < phase_count; ++k) sum.phase_s[k] += rec.phase_s[k];
    if (writer) writer->append(rec);
    wrote_last = false;
    if (writer && sim.time() >= next_output - 1e-12 * std::max(1.0, std::fabs(next_output))) {
      writer->write_snapshot(sim);
      wrote_last = true;
      while (next_output <= sim.time() + 1e-12) next_output += sc.output_interval > 0 ? sc.output_interval : sc.t_end;
    }
    if (sc.steady_tol > 0 && rec.steady_residual < sc.steady_tol) {
      std::ostringstream os;
      os << "steady state: max|du/dt| = " << rec.steady_residual << " < time.steady_tol = " << sc.steady_tol;
      sum.reason = os.str();
      break;
    }
    if (opt.progress && elapsed() - last_progress > 0.25) {
      last_progress = elapsed();
      double frac = (sim.time() - sc.t_start) / (sc.t_end - sc.t_start);
      std::fprintf(stderr, "\rstep %ld  t = %.5g / %.5g  dt = %.3g  about %.0f s left   ", sim.steps(), sim.time(),
                   sc.t_end, rec.dt, frac > 0 ? elapsed() * (1 - frac) / frac : 0.0);
    }
  }
  if (opt.progress) std::fprintf(stderr, "\n");
  const bool stopped_well = sum.status != "blew_up";
  if (stopped_well && writer && !wrote_last) writer->write_snapshot(sim);
  if (sum.status == "completed")
    for (const auto& ref : sc.references) sum.references.push_back(check_reference(sim, ref));
  sum.steps = sim.steps();
  sum.t = stopped_well ? sim.time() : saved_t;
  sum.solid_volume_change = sim.solid().diagnostics(false).volume_change;
  sum.wall_s = elapsed();
  if (writer) {
    if (stopped_well && sc.output_restart) writer->write_restart(sim);
    writer->finish(sum.status, sum.reason, sum.steps, sum.t, sum.wall_s);
    sum.out = writer->path();
  }
  return sum;
}

}  // namespace fsiv
