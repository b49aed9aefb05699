#include "run_file.hpp"

#include <cmath>
#include <stdexcept>

namespace fsiv {

RunFile::RunFile(const std::string& path) : file_(std::make_unique<Hdf5File>(path, Hdf5File::Mode::read)) {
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
    throw std::runtime_error("snapshot " + names_[static_cast<size_t>(k)] + ": " + dataset + " has the wrong size");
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

}  // namespace fsiv
