#pragma once
/// \file volume_correction.hpp
/// ZFM's volume correction (Zhao, Freund & Moser 2008, section 2.4): the velocity interpolated from the MAC grid to the nodes is not exactly
/// divergence free, so after each advance the nodes get a correction displacement dx
/// that minimizes the L2 norm of (det A - 1) over the mesh,
///
///   E(x) = sum_k V0_k (J_k - 1)^2,   J_k = V_k / V0_k (= det A_e on an element k = e),
///
/// V_e the element's area (planar) or area times centroid radius (axisymmetric; the
/// volume of revolution over 2 pi, Pappus), k over elements or node patches (below).
/// Gauss-Newton with a Levenberg term: with r_k = (V_k - V0_k) / sqrt(V0_k) and G = dr/dx
/// over the free coordinates,
///
///   (G^T G + lambda D) dx = -G^T r,   D = diag(G^T G),  lambda = 1e-6,
///
/// computed in the equivalent dual form (G D^-1 G^T + lambda I) y = r, dx = -D^-1 G^T y
/// (one unknown per residual instead of per free coordinate), solved by conjugate
/// gradients preconditioned with a kept CHOLMOD supernodal Cholesky factor of an
/// earlier M (SuiteSparse), refactored only when CG needs more than 10 iterations. CG
/// applies M as G D^-1 G^T without forming it, stops at a linear residual of a tenth of
/// the tolerance (an inexact Newton step), and starts from the last step's solution;
/// the second iteration keeps the first one's G (a chord step). While the mesh's
/// topology and held nodes stay the same, G (and M, when it is factored) are refilled
/// in place on their planned patterns, and the ordering and symbolic factor are kept.
/// The reference volumes V0_k are kept too: they depend on X alone, so a caller that
/// changes X (a re-mesh) calls reset().
/// Per step on the cavity (bench_solid_step) this took the correction from 120 to 9.1
/// ms at 101^2 and from 1051 to 54 ms at 201^2. The
/// Levenberg term makes the step the
/// smallest one (in the D-norm) when the mesh has more free coordinates than elements,
/// and the least-squares step when walls hold so many nodes that it has fewer; a trust
/// region caps each node's move per iteration (`max_step`), and the iteration stops
/// when an iteration gains less than 10 % (the least-squares floor). A
/// displacement that keeps every element's area (a simple shear, a rotation) gets no
/// correction.
#include <array>
#include <memory>
#include <vector>

#include "hdf5_file.hpp"
#include "triangle_mesh.hpp"

namespace fsiv {

/// What det A - 1 is measured on: each element, or each node's patch (a third of each
/// element around it: V_n = sum V_e / 3, J_n = V_n / V0_n, the nodal-averaged Jacobian
/// of Bonet & Burton 1998). Linear triangles lock when every element must keep its
/// area (about two constraints per node on two coordinates per node): the element
/// correction of the elastic-wall cavity could not reach its floor and left node-scale
/// noise that the grid's velocity never removes (the run blew up by t = 3); one
/// constraint per node does not lock.
enum class VolumeMeasure { element, nodal };

/// sqrt(sum V0_k (J_k - 1)^2 / sum V0_k) over elements or node patches k.
double volume_error(const TriangleMesh& mesh, bool axisymmetric, VolumeMeasure measure);

struct VolumeCorrectionReport {
  int iterations = 0;
  double initial_error = 0.0, final_error = 0.0;  ///< volume_error before and after
  double max_displacement = 0.0;                  ///< max over nodes of |dx|, length units
};

class VolumeCorrector {
 public:
  /// `max_step`: the largest move of a node in one Gauss-Newton iteration.
  VolumeCorrector(double max_step, VolumeMeasure measure);
  ~VolumeCorrector();
  VolumeCorrector(VolumeCorrector&&) noexcept;
  VolumeCorrector& operator=(VolumeCorrector&&) noexcept;
  /// Moves the free node coordinates (fixed[n][c] holds coordinate c of node n) until
  /// the error is below `tolerance`, stops decreasing, or `max_iterations` is reached.
  VolumeCorrectionReport correct(TriangleMesh& mesh, const std::vector<std::array<bool, 2>>& fixed, bool axisymmetric,
                                 double tolerance = 1e-12, int max_iterations = 10);
  /// Forgets the symbolic factor and the reference volumes (call after a re-mesh, or
  /// whenever the reference positions X change).
  void reset();
  /// What the next correction reads besides the mesh: the matrix whose factor
  /// preconditions it, and the last step's first solution (a restart, restart_state.hpp).
  /// The factor itself is made again from that matrix by read_state, to the same bits.
  void write_state(Hdf5Group& state) const;
  void read_state(const Hdf5Group& state);
  /// Conjugate-gradient iterations preconditioned by the kept factor before M is
  /// factored afresh (volume_correction.cpp says why).
  static constexpr int max_cg_iterations = 10;

 private:
  struct Factor;
  std::unique_ptr<Factor> factor_;
  double max_step_;
  VolumeMeasure measure_;
};

/// A one-off correction without a trust region (tests).
VolumeCorrectionReport correct_volume(TriangleMesh& mesh, const std::vector<std::array<bool, 2>>& fixed,
                                      bool axisymmetric, VolumeMeasure measure, double tolerance = 1e-12,
                                      int max_iterations = 10);

}  // namespace fsiv
