#pragma once
/// \file restart_state.hpp
/// The state a run continues from (fsiv run --restart): the RUN.h5 group "restart",
/// written once the run has stopped (completed or interrupted). Each part of the
/// simulation writes what its next step reads beyond the scene, ghosts included, so
/// that a run continued from it takes the same steps as one run straight through.
/// Caches (factors, orderings, covering tables) are not state: they are rebuilt.
#include <string>
#include <vector>

#include "fields.hpp"
#include "hdf5_file.hpp"
#include "operators.hpp"

namespace fsiv {

/// Raised when a restart group lacks a dataset or holds one of another size than the
/// scene's (a grid changed by --set, say).
struct RestartError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <Location L>
void write_state_field(Hdf5Group& g, const std::string& name, const StaggeredField<L>& f) {
  g.write(name, f.storage());
}

template <Location L>
void read_state_field(const Hdf5Group& g, const std::string& name, StaggeredField<L>& f) {
  if (!g.has(name)) throw RestartError("the restart state has no " + g.path() + "/" + name);
  const std::vector<double> values = g.read(name);
  if (values.size() != f.storage().size())
    throw RestartError("the restart state's " + g.path() + "/" + name + " holds " + std::to_string(values.size()) +
                       " values where this scene's grid has " + std::to_string(f.storage().size()) +
                       ": a restart keeps the grid");
  f.set_storage(values);
}

inline void write_state_field(Hdf5Group& g, const std::string& name, const VelocityField& f) {
  write_state_field(g, name + "_u", f.u);
  write_state_field(g, name + "_v", f.v);
}

inline void read_state_field(const Hdf5Group& g, const std::string& name, VelocityField& f) {
  read_state_field(g, name + "_u", f.u);
  read_state_field(g, name + "_v", f.v);
}

/// A number of the restart group (an attribute).
inline double read_state_number(const Hdf5Group& g, const std::string& name) {
  if (!g.has_attribute(name)) throw RestartError("the restart state has no " + g.path() + " attribute " + name);
  return g.double_attribute(name);
}

/// A dataset of the restart group, any size.
inline std::vector<double> read_state_values(const Hdf5Group& g, const std::string& name) {
  if (!g.has(name)) throw RestartError("the restart state has no " + g.path() + "/" + name);
  return g.read(name);
}

/// A sparse matrix as PREFIX_rows (an attribute), PREFIX_outer, PREFIX_inner and
/// PREFIX_values (compressed columns).
inline void write_state_matrix(Hdf5Group& g, const std::string& prefix, const SparseMatrix& a) {
  g.set_attribute(prefix + "_rows", static_cast<double>(a.rows()));
  g.write(prefix + "_outer", std::vector<int>(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1));
  g.write(prefix + "_inner", std::vector<int>(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros()));
  g.write(prefix + "_values", std::vector<double>(a.valuePtr(), a.valuePtr() + a.nonZeros()));
}

inline SparseMatrix read_state_matrix(const Hdf5Group& g, const std::string& prefix) {
  const auto rows = static_cast<Eigen::Index>(read_state_number(g, prefix + "_rows"));
  const std::vector<double> outer = read_state_values(g, prefix + "_outer"), inner = read_state_values(g, prefix + "_inner"),
                            values = read_state_values(g, prefix + "_values");
  if (rows < 0 || outer.size() != static_cast<size_t>(rows) + 1 || inner.size() != values.size() ||
      outer.back() != static_cast<double>(values.size()))
    throw RestartError("the restart state's " + g.path() + "/" + prefix + " is not a " + std::to_string(rows) +
                       "-row matrix in compressed columns");
  std::vector<int> outer_i(outer.begin(), outer.end()), inner_i(inner.begin(), inner.end());
  return Eigen::Map<const SparseMatrix>(rows, rows, static_cast<Eigen::Index>(values.size()), outer_i.data(),
                                        inner_i.data(), values.data());
}

}  // namespace fsiv
