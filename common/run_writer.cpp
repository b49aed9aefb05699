#include "run_writer.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "hdf5_file.hpp"
#include "restart_state.hpp"
#include "write_error.hpp"

#ifndef FSIV_VERSION
#define FSIV_VERSION "unknown"
#endif

namespace fsiv {

const char* fsiv_version() { return FSIV_VERSION; }

namespace {

const std::vector<std::string>& series_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n{"t", "dt", "dt_stable", "max_velocity", "kinetic_energy", "steady_residual",
                               "viscous_iterations", "projection_iterations"};
    for (const char* p : phase_names) n.push_back(std::string("phase_") + p + "_s");
    return n;
  }();
  return names;
}

/// The pid in a lock file if that process is alive, else 0.
long live_lock_owner(const std::string& lock) {
  long owner = 0;
  std::ifstream(lock) >> owner;
  return owner > 0 && kill(static_cast<pid_t>(owner), 0) == 0 ? owner : 0;
}

/// The size of a file on disk, 0 if it cannot be read.
long long file_size(const std::string& path) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(path, ec);
  return ec ? 0 : static_cast<long long>(n);
}

/// Room kept beyond every reservation: enough to record why a run stopped and close
/// its file when the next write does not fit.
constexpr long long status_room = 64 * 1024;

}  // namespace

long run_writer_of(const std::string& run) {
  const long owner = live_lock_owner(run + ".lock");
  return owner != getpid() ? owner : 0;
}

RunWriter::Lock::Lock(const std::string& run) : path_(run + ".lock") {
  // The pid is written to a file of this process's own first, then linked to the lock's
  // name, which fails if the lock exists: so a lock is never seen empty. Created empty and
  // then written, a second fsiv could read it between the two, take it for a dead
  // writer's and remove it, and both wrote the same .partial (two gate commands on one
  // folder: HDF5 could not create the file).
  const std::string mine = path_ + "." + std::to_string(getpid());
  const bool written = static_cast<bool>(std::ofstream(mine) << getpid() << "\n");
  int error = errno;
  for (int attempt = 0; written && attempt < 2; ++attempt) {
    if (link(mine.c_str(), path_.c_str()) == 0) {
      std::remove(mine.c_str());
      return;
    }
    error = errno;
    if (error != EEXIST) break;
    if (const long owner = live_lock_owner(path_)) {
      std::remove(mine.c_str());
      throw std::runtime_error(run + ": another fsiv (pid " + std::to_string(owner) + ") " + run_locked_phrase +
                               "; wait for it, or give another --out");
    }
    std::remove(path_.c_str());  // its writer has died (killed): take the lock over
  }
  std::remove(mine.c_str());
  throw WriteError(path_, errno_text(error));
}

RunWriter::Lock::~Lock() { std::remove(path_.c_str()); }

RunWriter::RunWriter(const std::string& path, const Simulation& sim)
    : lock_(path), path_(path), partial_(path + ".partial"), grid_(sim.grid()), names_(series_names()),
      solid_present_(sim.solid().present()) {
  for (const auto& region : sim.fluid().region_names()) names_.push_back("volume_" + region);
  if (solid_present_) {
    names_.insert(names_.end(), solid_column_names().begin(), solid_column_names().end());
    for (const auto& n : sim.solid().extra_diagnostic_names()) names_.push_back("solid_" + n);
  }
  series_.resize(names_.size());
  try {
    file_ = std::make_unique<Hdf5File>(partial_, Hdf5File::Mode::create);
    write_header(sim);
  } catch (const WriteError&) {  // nothing of the run yet: no file is left
    if (file_) file_->abandon();
    std::remove(partial_.c_str());
    throw;
  }
  // The first snapshot's size, before one is measured: some sixteen cell arrays.
  snapshot_bytes_ = 8LL * (grid_.nx + 1) * (grid_.ny + 1) * 16;
}

void RunWriter::write_header(const Simulation& sim) {
  Hdf5Group& root = file_->root();
  root.write_text("scene", sim.scene().resolved);  // a dataset: a scene may exceed an attribute's 64 KB
  // Absolute: a run continued from this file (fsiv run --restart) finds the scene's
  // reference files from it, from any folder.
  std::error_code ec;
  const std::filesystem::path scene_file = std::filesystem::absolute(sim.scene().file, ec);
  root.set_attribute("scene_file", ec ? sim.scene().file : scene_file.lexically_normal().string());
  root.set_attribute("version", std::string(fsiv_version()));
  root.set_attribute("coordinates", to_string(grid_.coordinates));
  root.set_attribute("solid_backend", sim.solid().name());
  root.set_attribute("status", std::string("running"));
  Hdf5Group g = root.create_group("grid");
  std::vector<double> xs, ys;
  for (int i = 0; i <= grid_.nx; ++i) xs.push_back(grid_.x_node(i));
  for (int j = 0; j <= grid_.ny; ++j) ys.push_back(grid_.y_node(j));
  g.write("x_nodes", xs);
  g.write("y_nodes", ys);
  g.set_attribute("nx", grid_.nx);
  g.set_attribute("ny", grid_.ny);
  g.set_attribute("x0", grid_.x0);
  g.set_attribute("x1", grid_.x1());
  g.set_attribute("y0", grid_.y0);
  g.set_attribute("y1", grid_.y1());
  root.create_group("snapshots");
  Hdf5Group series = root.create_group("series");
  for (const std::string& n : names_) series.append(n, {});
  if (solid_present_)
    for (const SolidFigure& f : solid_figures()) series.set_dataset_attribute(f.series, "unit", f.unit);
  file_->flush();
}

RunWriter::~RunWriter() {
  if (!finished_ && !failed_ && !keep_) {
    file_.reset();
    std::remove(partial_.c_str());
  }
}

void RunWriter::keep() { keep_ = true; }

template <class Write>
void RunWriter::guarded(long long bytes, Write&& write) {
  if (failed_) throw std::logic_error("RunWriter: a write after a failed one");
  try {
    reserve_space(partial_, bytes + status_room);
  } catch (const WriteError& e) {
    // Nothing of this write has reached the file: it is as the last flush left it, so it
    // can still record why the run stops, in the room kept for that, and close whole.
    failed_ = true;
    try {
      reserve_space(partial_, status_room);
      file_->root().set_attribute("status", std::string("write_failed"));
      file_->root().set_attribute("stop_reason", std::string(e.what()));
      file_->close();
    } catch (const WriteError&) {
      file_->abandon();
    }
    throw WriteError(e.file(), e.cause() + kept());
  }
  try {
    write();
  } catch (const WriteError& e) {
    failed_ = true;
    file_->abandon();  // a half-written part stays unreferenced: the last flush is what opens
    throw WriteError(e.file(), e.cause() + kept());
  }
}

std::string RunWriter::kept() const {
  if (snapshots_.empty()) return "";
  return "; " + partial_ + " keeps its " + std::to_string(snapshots_.size()) + " snapshot" +
         (snapshots_.size() == 1 ? "" : "s") + " to t = " + std::to_string(snapshots_.back().t) +
         " and the series to then (it opens as it is; the run's end and its restart state are not in it)";
}

void RunWriter::flush_series() {
  Hdf5Group series = file_->root().open_group("series");
  for (size_t k = 0; k < series_.size(); ++k)
    series.append(names_[k], std::vector<double>(series_[k].begin() + static_cast<std::ptrdiff_t>(series_flushed_),
                                                 series_[k].end()));
  series_flushed_ = series_.empty() ? 0 : series_[0].size();
}

void RunWriter::write_fields(const Grid& g, const VelocityField& vel, const CellField& p, double t, long step,
                             bool last_good, const Simulation* extras) {
  const long long before = file_size(partial_);
  guarded(2 * snapshot_bytes_ + 8LL * static_cast<long long>(series_.size()) *
                                    static_cast<long long>(series_.empty() ? 0 : series_[0].size() - series_flushed_),
          [&] { write_fields_now(g, vel, p, t, step, last_good, extras); });
  snapshot_bytes_ = std::max(snapshot_bytes_ / 2, file_size(partial_) - before);
}

void RunWriter::write_fields_now(const Grid& g, const VelocityField& vel, const CellField& p, double t, long step,
                                 bool last_good, const Simulation* extras) {
  char name[16];
  std::snprintf(name, sizeof name, "%06zu", snapshots_.size());
  Hdf5Group snaps = file_->root().open_group("snapshots");
  Hdf5Group s = snaps.create_group(name);
  s.set_attribute("time", t);
  s.set_attribute("step", static_cast<double>(step));
  s.set_attribute("last_good", last_good ? 1.0 : 0.0);
  hsize_t nx = static_cast<hsize_t>(g.nx), ny = static_cast<hsize_t>(g.ny);
  s.write("u_xface", vel.u.interior(), {ny, nx + 1});
  s.write("v_yface", vel.v.interior(), {ny + 1, nx});
  s.write("p_cell", p.interior(), {ny, nx});
  std::vector<double> cell(static_cast<size_t>(3 * nx * ny));
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      size_t k = 3 * (static_cast<size_t>(j) * nx + i);
      cell[k] = 0.5 * (vel.u(i, j) + vel.u(i + 1, j));
      cell[k + 1] = 0.5 * (vel.v(i, j) + vel.v(i, j + 1));
      cell[k + 2] = 0.0;
    }
  s.write("velocity_cell", cell, {ny, nx, 3});
  if (extras) {
    extras->fluid().write(s);
    extras->solid().write(s);
    if (extras->solid().present()) {  // the back-end neutral shape compare/ reads
      CellField phi(g);
      extras->solid().signed_distance(phi);
      s.write("solid_phi_s", phi.interior(), {ny, nx});
    }
  }
  flush_series();
  file_->flush();
  snapshots_.push_back({name, t, snapshot_datasets(s), extras ? extras->solid().snapshot_meshes() : std::vector<SnapshotMesh>{}});
}

void RunWriter::write_snapshot(const Simulation& sim) {
  write_fields(sim.grid(), sim.velocity(), sim.pressure(), sim.time(), sim.steps(), false, &sim);
}

void RunWriter::write_saved_snapshot(const Simulation& sim, const VelocityField& vel, const CellField& p,
                                     double t, long step) {
  write_fields(sim.grid(), vel, p, t, step, true, nullptr);
}

void RunWriter::append(const StepRecord& r) {
  std::vector<double> row{r.t, r.dt, r.dt_stable, r.max_velocity, r.kinetic_energy, r.steady_residual,
                          static_cast<double>(r.viscous_iterations), static_cast<double>(r.projection_iterations)};
  row.insert(row.end(), r.phase_s.begin(), r.phase_s.end());
  row.insert(row.end(), r.region_volumes.begin(), r.region_volumes.end());
  row.insert(row.end(), r.solid.begin(), r.solid.end());
  row.resize(series_.size(), 0.0);
  for (size_t k = 0; k < row.size(); ++k) series_[k].push_back(row[k]);
}

void RunWriter::continue_series(const std::string& path) {
  const Hdf5File before(path, Hdf5File::Mode::read);
  if (!before.root().has("series")) throw RestartError(path + " has no series: it is not a finished run file");
  const Hdf5Group series = before.root().open_group("series");
  for (size_t k = 0; k < names_.size(); ++k) {
    if (!series.has(names_[k])) throw RestartError(path + " has no series " + names_[k] + ": it is of another scene");
    series_[k] = series.read(names_[k]);
    if (series_[k].size() != series_[0].size()) throw RestartError(path + ": its series differ in length");
  }
}

void RunWriter::write_restart(const Simulation& sim) {
  // The fields, the solvers' history and the solid's state: 3.0 to 3.7 snapshots measured
  // (SLS and ZFM, 64^2 and 101^2).
  guarded(6 * snapshot_bytes_, [&] {
    Hdf5Group state = file_->root().create_group("restart");
    sim.write_state(state);
    file_->flush();
  });
}

void RunWriter::finish(const std::string& status, const std::string& reason, long steps, double t, double wall_s) {
  guarded(8LL * static_cast<long long>(series_.size()) *
              static_cast<long long>(series_.empty() ? 0 : series_[0].size() - series_flushed_),
          [&] {
            flush_series();
            Hdf5Group& root = file_->root();
            root.set_attribute("status", status);
            root.set_attribute("stop_reason", reason);
            root.set_attribute("steps", static_cast<double>(steps));
            root.set_attribute("t_final", t);
            root.set_attribute("wall_s", wall_s);
            file_->close();  // only a file whose every write reached the disk takes the final name
          });
  release_reserve(partial_);
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    failed_ = true;
    throw WriteError(path_, "cannot rename " + partial_ + " to it: " + errno_text(errno));
  }
  finished_ = true;
  try {
    write_xdmf(path_, grid_, snapshots_);
  } catch (const WriteError& e) {
    throw WriteError(e.file(), e.cause() + " (" + path_ + " is complete; ParaView needs the .xmf beside it, which "
                                           "fsiv report DIR or a run of the same scene writes again)");
  }
}

}  // namespace fsiv
