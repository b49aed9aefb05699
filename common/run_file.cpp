#include "run_file.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace fsiv {

namespace {

/// Opens `path` for reading, or says why a run file cannot be there.
std::unique_ptr<Hdf5File> open_run_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": no such file, or it cannot be read");
  char head[8] = {};
  in.read(head, sizeof head);
  if (std::string(head, static_cast<size_t>(in.gcount())) != std::string("\x89HDF\r\n\x1a\n", 8))
    throw std::runtime_error(path + ": not an HDF5 file, so not a run file (fsiv run writes RUN.h5)");
  return std::make_unique<Hdf5File>(path, Hdf5File::Mode::read);
}

}  // namespace

RunFile::RunFile(const std::string& path) : path_(path), file_(open_run_file(path)) {
  const Hdf5Group& root = file_->root();
  if (!root.has("grid") || !root.has("snapshots"))
    throw std::runtime_error(path + ": not an fsiv run file (no /grid or /snapshots)");
  Hdf5Group g = root.open_group("grid");
  Coordinates c = root.string_attribute("coordinates") == "axisymmetric" ? Coordinates::axisymmetric
                                                                          : Coordinates::planar;
  grid_ = Grid(static_cast<int>(g.double_attribute("nx")), static_cast<int>(g.double_attribute("ny")),
               g.double_attribute("x0"), g.double_attribute("x1"), g.double_attribute("y0"),
               g.double_attribute("y1"), c);
  Hdf5Group snaps = root.open_group("snapshots");
  names_ = snaps.children();
  for (const auto& n : names_) times_.push_back(snaps.open_group(n).double_attribute("time"));
  if (names_.empty()) throw std::runtime_error(path + ": the run holds no snapshot");
}

int RunFile::snapshot_at(double t) const {
  if (t < 0) return static_cast<int>(times_.size()) - 1;
  return snapshot_nearest(t);
}

int RunFile::snapshot_nearest(double t) const {
  int best = 0;
  for (size_t k = 1; k < times_.size(); ++k)
    if (std::fabs(times_[k] - t) < std::fabs(times_[static_cast<size_t>(best)] - t)) best = static_cast<int>(k);
  return best;
}

StoredField RunFile::field(int k, const std::string& name) const {
  Hdf5Group s = file_->root().open_group("snapshots").open_group(names_.at(static_cast<size_t>(k)));
  StoredField f;
  std::string dataset;
  if (name == "u") { f.location = Location::xface; f.ni = grid_.nx + 1; f.nj = grid_.ny; dataset = "u_xface"; }
  else if (name == "v") { f.location = Location::yface; f.ni = grid_.nx; f.nj = grid_.ny + 1; dataset = "v_yface"; }
  else if (name == "p") { f.location = Location::cell; f.ni = grid_.nx; f.nj = grid_.ny; dataset = "p_cell"; }
  else throw std::invalid_argument("unknown field '" + name + "'; valid: u, v, p");
  f.values = s.read(dataset);
  if (f.values.size() != static_cast<size_t>(f.ni) * f.nj)
    throw std::runtime_error(path_ + ", snapshot " + names_[static_cast<size_t>(k)] + ": " + dataset + " holds " +
                             std::to_string(f.values.size()) + " values, not " + std::to_string(f.ni) + " x " +
                             std::to_string(f.nj) + " (the grid's): the file is damaged");
  return f;
}

std::vector<double> RunFile::series(const std::string& name) const {
  return file_->root().open_group("series").read(name);
}

bool RunFile::has_series(const std::string& name) const { return file_->root().open_group("series").has(name); }

std::vector<double> RunFile::snapshot_dataset(int k, const std::string& name) const {
  Hdf5Group s = file_->root().open_group("snapshots").open_group(names_.at(static_cast<size_t>(k)));
  return s.has(name) ? s.read(name) : std::vector<double>{};
}

std::vector<double> RunFile::cell_dataset(int k, const std::string& name, int components) const {
  std::vector<double> values = snapshot_dataset(k, name);
  const size_t expected = static_cast<size_t>(grid_.nx) * grid_.ny * components;
  if (!values.empty() && values.size() != expected)
    throw std::runtime_error(path_ + ", snapshot " + names_.at(static_cast<size_t>(k)) + ": " + name + " holds " +
                             std::to_string(values.size()) + " values, not " + std::to_string(grid_.ny) + " x " +
                             std::to_string(grid_.nx) + (components > 1 ? " x " + std::to_string(components) : "") +
                             " (the grid's cells): the file is damaged");
  return values;
}

}  // namespace fsiv
