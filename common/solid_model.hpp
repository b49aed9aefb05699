#pragma once
/// \file solid_model.hpp
/// The seam between the shared fluid solver and a solid back-end.
///
/// The stepper calls a back-end only through this interface, so SLS (sls/, Eulerian
/// reference map) and ZFM (zfm/, Lagrangian mesh) are interchangeable and compare/
/// measures both the same way. Both present their shape and stress on the Eulerian
/// grid: a signed distance phi_s (negative inside, the SLS paper, section 3.2) and the
/// coupling acceleration chi B + F_sf = (1/rho) div(chi sigma) on the velocity faces.
///
/// `NoSolid` is the null object of a fluid-only scene: it limits no time step, adds no
/// force, owns no field, and writes nothing; the stepper runs the same loop either way.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "contour.hpp"
#include "fields.hpp"
#include "hdf5_file.hpp"

namespace fsiv {

/// What the fluid solver exposes to a solid back-end at time level n (borrowed).
struct FluidState {
  const Grid& grid;
  const VelocityField& velocity;  ///< u^n, ghosts filled
  const CellField& pressure;
  const CellField& density;
  double t;
};


struct SolidDiagnostics {
  double volume = 0.0;               ///< area (planar) or volume of revolution (axisymmetric)
  double volume_change = 0.0;        ///< (V - V0) / V0
  /// The same change from the map's Jacobian: (V - W) / W, W = integral of det A^-1 over
  /// the solid (weighted by chi), the resting volume of the material it now holds, so
  /// V / W - 1 is the mean of det A - 1 over that material. It differs from
  /// volume_change where the interface has moved through the material (cells entering or
  /// leaving the solid with their map) rather than the material dilating.
  double volume_change_det = 0.0;
  double max_velocity_inside = 0.0;  ///< max |u| where phi_s < 0
  double max_stress = 0.0;           ///< max |sigma| (Frobenius)
  /// (mu_s / 2) integral of (tr(A A^T) - d) over the solid: d = 2 planar (per unit
  /// depth); axisymmetric, d = 3 with the hoop stretch, over the volume of revolution
  double elastic_energy = 0.0;
  double max_displacement = 0.0;  ///< max |x - X| over the solid (length units)
  /// max principal stretch, sqrt of the largest eigenvalue of A A^T (hoop stretch r/R
  /// included when axisymmetric); 1 at rest
  double max_stretch = 1.0;
  std::vector<Polyline> interface;
  /// Back-end specific figures, in the order of SolidModel::extra_diagnostic_names().
  std::vector<double> extra;
};

/// The figures every back-end reports, in their order as series columns (StepRecord::solid).
enum class SolidColumn : size_t {
  volume,
  volume_change,
  volume_change_det,
  max_velocity_inside,
  max_stress,
  elastic_energy,
  max_displacement,
  max_stretch,
  count
};

/// One of them: its time series in the run file, where SolidDiagnostics holds it, and its
/// unit in the scene's units (L length, T time, and the scene's density units for M).
struct SolidFigure {
  SolidColumn column;
  const char* series;
  double SolidDiagnostics::*member;
  const char* unit;
};
/// The table, in SolidColumn order: the one list from which the series names, a step's
/// record and the comparison's reads are made.
const std::vector<SolidFigure>& solid_figures();
/// The series name of one figure ("solid_volume_change", ...).
inline const char* solid_series(SolidColumn c) { return solid_figures().at(static_cast<size_t>(c)).series; }

/// A mesh a back-end writes into each snapshot: NAME_nodes (nodes x 2), NAME_triangles
/// (triangles x 3), and scalar node fields NAME_FIELD (one value a node), which the XDMF
/// sidecar shows (ParaView's Xdmf3 readers skip a column cut from a wider dataset).
struct SnapshotMesh {
  std::string name;
  size_t nodes = 0, triangles = 0;
  std::vector<std::string> node_fields;
};

class SolidModel {
 public:
  virtual ~SolidModel() = default;
  /// The back-end's name, as solid.backend spells it ("none" for NoSolid).
  virtual std::string name() const = 0;
  virtual bool present() const = 0;
  /// Elastic-wave term of eq. (29), (dx / 3) sqrt(rho_s / mu_s), rho_s the lightest of
  /// `density` (the fluid's, at the cell centres now) under the coupling force; +inf when absent.
  virtual double max_stable_dt(const CellField& density) const = 0;
  /// Signed distance of the solid on the cell centres (negative inside).
  virtual void signed_distance(CellField& phi_s) const = 0;
  /// Adds chi B + F_sf (an acceleration) to `accel` on every velocity face.
  virtual void add_coupling_force(const FluidState& state, VelocityField& accel) const = 0;
  /// Moves the solid with u^n over dt (the SLS paper's sub-step 3).
  virtual void advance(const FluidState& state, double dt) = 0;
  /// Volume, its change, max |u| inside (at the last advance), max stress; the interface
  /// polylines too when asked (they cost a contour pass).
  virtual SolidDiagnostics diagnostics(bool with_interface) const = 0;
  /// A step's record (StepRecord::solid): the solid_figures() of diagnostics(false) in
  /// SolidColumn order, then the extra figures.
  virtual std::vector<double> step_figures() const;
  /// Names of SolidDiagnostics::extra (time-series columns "solid_<name>"); none by default.
  virtual std::vector<std::string> extra_diagnostic_names() const { return {}; }
  /// The meshes `write` puts into a snapshot (none for an Eulerian back-end).
  virtual std::vector<SnapshotMesh> snapshot_meshes() const { return {}; }
  /// Writes the back-end's own fields into a snapshot group.
  virtual void write(Hdf5Group& snapshot) const = 0;
  /// Writes / reads back everything the next step reads beyond the scene
  /// (restart_state.hpp); read_state throws RestartError on a missing or misfit part.
  virtual void write_state(Hdf5Group& state) const = 0;
  virtual void read_state(const Hdf5Group& state) = 0;
};

class NoSolid final : public SolidModel {
 public:
  std::string name() const override { return "none"; }
  bool present() const override { return false; }
  double max_stable_dt(const CellField&) const override { return std::numeric_limits<double>::infinity(); }
  void signed_distance(CellField& phi_s) const override { phi_s.fill(std::numeric_limits<double>::max()); }
  void add_coupling_force(const FluidState&, VelocityField&) const override {}
  void advance(const FluidState&, double) override {}
  SolidDiagnostics diagnostics(bool) const override { return {}; }
  std::vector<double> step_figures() const override { return {}; }
  void write(Hdf5Group&) const override {}
  void write_state(Hdf5Group&) const override {}
  void read_state(const Hdf5Group&) override {}
};

}  // namespace fsiv
