#pragma once
/// \file run_writer.hpp
/// One HDF5 file per run, plus XDMF sidecars that ParaView opens (File > Open RUN.xmf).
///
///   /            attributes: scene_file, version, coordinates, solid_backend, status,
///                stop_reason, steps, t_final, wall_s
///   /scene       the resolved TOML, a string dataset (an attribute holds 64 KB at most)
///   /grid        x_nodes (nx+1), y_nodes (ny+1); attributes nx, ny, x0, x1, y0, y1
///   /series      t, dt, dt_stable (eq. 29, +inf if no term applies), max_velocity, kinetic_energy, steady_residual,
///                viscous_iterations, projection_iterations, phase_<name>_s,
///                volume_<fluid> (each fluid after the first), and with a solid
///                solid_volume, solid_volume_change, solid_volume_change_det (from det A),
///                solid_max_velocity_inside, solid_max_stress,
///                solid_elastic_energy, solid_max_displacement, solid_max_stretch
///                and solid_<name> for each of the back-end's extra diagnostics
/// The XDMF sidecars (xdmf_writer.hpp) show every cell field of the snapshots (RUN.xmf)
/// and, for a Lagrangian back-end, each mesh with its node fields (RUN_MESH.xmf).
///   /snapshots/NNNNNN   attributes time, step, last_good; datasets
///                u_xface [ny][nx+1], v_yface [ny+1][nx], p_cell [ny][nx],
///                velocity_cell [ny][nx][3] (face averages, for ParaView), with a solid
///                solid_phi_s [ny][nx] (its signed distance, either back-end), and the
///                fluid model's fields (phi_<fluid>, contour_<fluid>: rows x, y with
///                a NaN row between polylines) and the solid back-end's own fields
///
///   /restart     with status completed or interrupted: the state a run continues
///                from (restart_state.hpp, fsiv run --restart)
///
/// The file is written as RUN.h5.partial and renamed to RUN.h5 by `finish`; if the
/// writer is destroyed unfinished (an exception), the partial file is removed, unless a
/// write failed or `keep` was called.
///
/// A write that fails (no space left, quota, a file-size limit) loses nothing written
/// before it. Each snapshot is written with the series up to it and flushed, so the file
/// on disk always opens as of its last snapshot. Before each write the space it needs is
/// reserved (write_error.hpp's reserve_space, from the last snapshot's size): if it is not
/// there, nothing of the write is begun, the file records status "write_failed" and the
/// reason, and closes whole; if a write fails part-way (a reservation too small, or a file
/// system that cannot reserve), the file is abandoned as the last flush left it. Either
/// way it keeps the name RUN.h5.partial and the writer throws WriteError, saying what the
/// file holds. A run whose restart state could not be written cannot be continued with
/// --restart: run it again.
#include <memory>
#include <string>
#include <vector>

#include "simulation.hpp"
#include "xdmf_writer.hpp"

namespace fsiv {

/// This build's version (git describe at configure time), as the run files record it.
const char* fsiv_version();

/// The pid of a live process other than this one that holds RUN.h5's lock (is writing it),
/// or 0. Its refusal message to a second writer contains run_locked_phrase.
long run_writer_of(const std::string& run);
inline constexpr const char* run_locked_phrase = "is writing this run";

class RunWriter {
 public:
  RunWriter(const std::string& path, const Simulation& sim);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  /// Snapshot of the simulation's current state.
  void write_snapshot(const Simulation& sim);
  /// Snapshot of a saved state (the last good one before a blow-up).
  void write_saved_snapshot(const Simulation& sim, const VelocityField& vel, const CellField& p,
                            double t, long step);
  void append(const StepRecord& record);
  /// Starts the series with the run file `path`'s (the run this one continues); each of
  /// this run's series must be there. Throws RestartError otherwise.
  void continue_series(const std::string& path);
  /// The simulation's state as /restart (Simulation::write_state); before finish.
  void write_restart(const Simulation& sim);
  /// Writes the series and the status, closes, renames, writes the XDMF sidecar.
  void finish(const std::string& status, const std::string& reason, long steps, double t, double wall_s);
  const std::string& path() const { return path_; }
  /// Keeps the .partial file if the writer is destroyed unfinished (the run stopped for a
  /// reason of its own, out of memory say: its snapshots stand).
  void keep();

 private:
  /// Reserves the space of a write of about `bytes`, then writes; on a WriteError records
  /// what it can and rethrows it with what the file keeps (above).
  template <class Write>
  void guarded(long long bytes, Write&& write);
  std::string kept() const;
  void write_header(const Simulation& sim);
  void flush_series();
  void write_fields_now(const Grid& g, const VelocityField& vel, const CellField& p, double t, long step,
                        bool last_good, const Simulation* extras);
  void write_fields(const Grid& g, const VelocityField& vel, const CellField& p, double t, long step,
                    bool last_good, const Simulation* extras);

  /// RUN.h5.lock, holding the writer's pid while it writes: a second fsiv given the
  /// same --out (two gate commands on one folder) is refused instead of writing the
  /// same .partial; a lock whose process has died is taken over.
  class Lock {
   public:
    explicit Lock(const std::string& path);
    ~Lock();
    Lock(const Lock&) = delete;
    Lock& operator=(const Lock&) = delete;

   private:
    std::string path_;
  };
  Lock lock_;
  std::string path_, partial_;
  std::unique_ptr<Hdf5File> file_;
  Grid grid_;
  std::vector<XdmfSnapshot> snapshots_;
  std::vector<std::string> names_;
  bool solid_present_ = false;  ///< the solid figures are among the series (with their units)
  std::vector<std::vector<double>> series_;
  size_t series_flushed_ = 0;   ///< rows of series_ already in the file
  long long snapshot_bytes_ = 0;  ///< what the last snapshot added to the file
  bool finished_ = false, failed_ = false, keep_ = false;
};

}  // namespace fsiv
