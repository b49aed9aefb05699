#pragma once
/// \file run_file.hpp
/// Read access to a run's HDF5 file (layout in run_writer.hpp), for `fsiv sample` and
/// the comparison tools; they never see solver internals.
#include <memory>
#include <string>
#include <vector>

#include "hdf5_file.hpp"
#include "line_sample.hpp"

namespace fsiv {

struct StoredField {
  Location location;
  int ni = 0, nj = 0;
  std::vector<double> values;  ///< interior, row by row
};

class RunFile {
 public:
  /// Throws std::runtime_error if the file cannot be opened or is not a run file.
  explicit RunFile(const std::string& path);

  const Grid& grid() const { return grid_; }
  std::string attribute(const std::string& name) const { return file_->root().string_attribute(name); }
  /// The resolved scene the run read (the /scene dataset; an attribute in older files).
  std::string scene() const {
    const Hdf5Group& root = file_->root();
    return root.has("scene") ? root.read_text("scene") : root.string_attribute("scene");
  }
  std::vector<double> snapshot_times() const { return times_; }
  /// Index of the snapshot closest to t; the last one if t is negative.
  int snapshot_at(double t) const;
  /// The snapshot whose time is nearest t (any t, negative included).
  int snapshot_nearest(double t) const;
  double snapshot_time(int k) const { return times_.at(static_cast<size_t>(k)); }
  /// Field "u", "v" or "p" of snapshot k. Throws std::invalid_argument for other names.
  StoredField field(int k, const std::string& name) const;
  std::vector<double> series(const std::string& name) const;
  bool has_series(const std::string& name) const;
  /// Any dataset of snapshot k (e.g. "solid_phi_s", "velocity_cell"); empty if absent.
  std::vector<double> snapshot_dataset(int k, const std::string& name) const;
  /// A cell dataset of snapshot k with `components` values a cell; empty if absent.
  /// Throws std::runtime_error, naming the file, snapshot and dataset, if its size is not
  /// nx * ny * components.
  std::vector<double> cell_dataset(int k, const std::string& name, int components = 1) const;
  /// Whether the run ended and closed its file: a RUN.h5.partial of a run that was
  /// killed, or is still going, has the status "running" and no stop reason.
  bool finished() const { return file_->root().has_attribute("stop_reason"); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<Hdf5File> file_;
  Grid grid_;
  std::vector<std::string> names_;
  std::vector<double> times_;
};

}  // namespace fsiv
