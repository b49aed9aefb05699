#pragma once
/// \file fields.hpp
/// Fields on the staggered grid, with the grid location in the type (see grid.hpp).
///
/// Each field stores its interior points plus `ghost` layers on every side, so that
/// kernels can read (i-2 .. i+2) without branching; ghost values are filled from the
/// boundary conditions (boundary.hpp). Interior index ranges:
///   CellField   i in [0, nx),  j in [0, ny)
///   XFaceField  i in [0, nx],  j in [0, ny)     (u)
///   YFaceField  i in [0, nx),  j in [0, ny]     (v)
///   NodeField   i in [0, nx],  j in [0, ny]
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "grid.hpp"

namespace fsiv {

enum class Location { cell, xface, yface, node };

template <Location L>
class StaggeredField {
 public:
  static constexpr Location location = L;
  static constexpr int ghost = 3;  // WENO5 reads i-3 .. i+3

  StaggeredField() = default;
  explicit StaggeredField(const Grid& g, double value = 0.0)
      : ni_(g.nx + (L == Location::xface || L == Location::node ? 1 : 0)),
        nj_(g.ny + (L == Location::yface || L == Location::node ? 1 : 0)),
        stride_(ni_ + 2 * ghost),
        data_(static_cast<size_t>(stride_) * (nj_ + 2 * ghost), value) {}

  int ni() const { return ni_; }
  int nj() const { return nj_; }
  double& operator()(int i, int j) { return data_[offset(i, j)]; }
  double operator()(int i, int j) const { return data_[offset(i, j)]; }
  void fill(double value) { std::fill(data_.begin(), data_.end(), value); }

  /// Position of point (i, j) of this field on grid g.
  static double x_at(const Grid& g, int i) {
    return (L == Location::xface || L == Location::node) ? g.x_node(i) : g.x_cell(i);
  }
  static double y_at(const Grid& g, int j) {
    return (L == Location::yface || L == Location::node) ? g.y_node(j) : g.y_cell(j);
  }

  /// Largest |value| over the interior points; NaN if any interior value is not finite.
  double max_abs() const {
    double m = 0;
    for (int j = 0; j < nj_; ++j)
      for (int i = 0; i < ni_; ++i) {
        double a = std::fabs((*this)(i, j));
        if (!std::isfinite(a)) return std::nan("");
        m = std::max(m, a);
      }
    return m;
  }

  /// Every value, ghosts included, row-major with j slowest (a restart's state).
  const std::vector<double>& storage() const { return data_; }
  /// Replaces every value; `values` must have storage()'s size.
  void set_storage(const std::vector<double>& values) {
    if (values.size() != data_.size()) throw std::invalid_argument("a field of another size");
    data_ = values;
  }

  /// Interior values, row-major with j slowest: the layout written to HDF5.
  std::vector<double> interior() const {
    std::vector<double> out;
    out.reserve(static_cast<size_t>(ni_) * nj_);
    for (int j = 0; j < nj_; ++j)
      for (int i = 0; i < ni_; ++i) out.push_back((*this)(i, j));
    return out;
  }

 private:
  size_t offset(int i, int j) const {
    return static_cast<size_t>(j + ghost) * stride_ + (i + ghost);
  }
  int ni_ = 0, nj_ = 0, stride_ = 0;
  std::vector<double> data_;
};

using CellField = StaggeredField<Location::cell>;
using XFaceField = StaggeredField<Location::xface>;
using YFaceField = StaggeredField<Location::yface>;
using NodeField = StaggeredField<Location::node>;

/// Calls f(i, j) for every interior cell, j slowest.
template <class F>
void for_each_cell(const Grid& g, F&& f) {
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) f(i, j);
}

/// A subset of a grid's cells, held as runs of consecutive i along each row j and visited
/// in for_each_cell's order: the cells near an interface that a band-limited kernel
/// visits, so that its cost follows the band rather than the domain.
class CellRegion {
 public:
  /// The cells (i, j) of g for which keep(i, j) holds.
  template <class Keep>
  static CellRegion where(const Grid& g, Keep&& keep) {
    CellRegion r;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        if (!keep(i, j)) continue;
        if (r.runs_.empty() || r.runs_.back().j != j || r.runs_.back().i_end != i) r.runs_.push_back({j, i, i});
        ++r.runs_.back().i_end;
        ++r.cells_;
      }
    return r;
  }
  template <class F>
  void for_each(F&& f) const {
    for (const Run& run : runs_)
      for (int i = run.i_begin; i < run.i_end; ++i) f(i, run.j);
  }
  /// The same with the runs split over the kernels' threads (parallel.hpp).
  template <class F>
  void parallel_for_each(F&& f) const;
  size_t size() const { return cells_; }

 private:
  struct Run {
    int j, i_begin, i_end;
  };
  std::vector<Run> runs_;
  size_t cells_ = 0;
};

/// Calls f(i, j) for the cells of `region`, or for every interior cell if it is null.
template <class F>
void for_each_cell(const Grid& g, const CellRegion* region, F&& f) {
  if (region) region->for_each(f);
  else for_each_cell(g, f);
}

/// Velocity on the MAC grid: u on x-faces, v on y-faces (u_r, u_z when axisymmetric).
struct VelocityField {
  XFaceField u;
  YFaceField v;
  VelocityField() = default;
  explicit VelocityField(const Grid& g) : u(g), v(g) {}
};

}  // namespace fsiv
