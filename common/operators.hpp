#pragma once
/// \file operators.hpp
/// Sparse operators of the projection method on the MAC grid (the SLS paper's eq. 24-28).
///
/// Unknowns U: the u faces that are solved for, then the v faces (VelocityLayout).
/// Every face f has a control volume M_f (r dx dy, halved on an outflow face) and every
/// cell c a volume V_c; D~ is the area-weighted divergence (D~ U)_c = sum_f +-A_f U_f.
///
///   gradient      G = -M^-1 D~^T               (so that G is the adjoint of -div)
///   projection    P = D~ (rho M)^-1 D~^T       symmetric positive (semi-)definite
///   viscous       K = S^T W S                  div(2 mu D) = -M^-1 (K U + S^T W b)
///
/// The viscous term is written in energy form: S maps U to the strain rates that the
/// stress sigma = 2 mu D needs (e_xx, e_yy at cells; gamma = du/dy + dv/dx at nodes; the
/// hoop rate u_r / r on r-faces when axisymmetric), W holds mu times the control volume
/// (2 mu for normal rates), and b is the part of the strain fixed by moving walls.
/// Written so, K is symmetric positive semi-definite for any mu > 0 and in both
/// coordinate systems, and Crank-Nicolson gives an SPD system. This is div(2 mu D), not
/// the paper's div(mu grad u); the two agree where mu is constant and div u = 0.
///
/// Two forms (ViscousForm):
/// - `strain_rate`: the rows above; u and v are coupled through gamma. Any mu.
/// - `vector_laplacian`: rows e_xx, e_yy, du/dy, dv/dx (and u_r/r), every weight mu V.
///   For uniform mu, K_strain = K_laplacian + mu D~^T V^-1 D~ on the planar MAC grid
///   without outflow sides (summation by parts; tests/test_operators.cpp), the extra part being a
///   gradient that the projection absorbs since div u^{n+1} = 0. K_laplacian is block
///   diagonal, so u and v are solved apart: two 5-point systems of N unknowns instead
///   of one 2N system with 13-point rows (three times cheaper at 256^2).
#include <Eigen/Sparse>
#include <memory>
#include <vector>

#include "boundary.hpp"

namespace fsiv {
class WeightedGram;
}

namespace fsiv {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vector = Eigen::VectorXd;

/// How the unknowns of a block lie on the grid: mx per row, my rows, i fastest (0 x 0:
/// not a rectangle).
struct BlockShape {
  int mx = 0, my = 0;
};

class VelocityLayout {
 public:
  VelocityLayout(const Grid& grid, const BoundaryConditions& bc);

  int size() const { return static_cast<int>(faces_.size()); }
  int u_count() const { return u_count_; }
  /// The u and v unknowns' blocks, each a rectangle of faces in row order.
  BlockShape u_block() const { return block_of(0, u_count_); }
  BlockShape v_block() const { return block_of(u_count_, size()); }
  /// Index of the unknown at u(i, j) / v(i, j), or -1 for a wall face. Interior range.
  int u_index(int i, int j) const { return u_map_[static_cast<size_t>(j) * (grid_.nx + 1) + i]; }
  int v_index(int i, int j) const { return v_map_[static_cast<size_t>(j) * grid_.nx + i]; }
  /// Face of unknown k: is_u, i, j.
  struct Face { bool is_u; int i, j; };
  const Face& face(int k) const { return faces_[k]; }
  /// Control volume of each unknown's face.
  const Vector& face_volume() const { return face_volume_; }

  void gather(const VelocityField& vel, Vector& U) const;
  void scatter(const Vector& U, VelocityField& vel) const;

 private:
  BlockShape block_of(int first, int end) const;
  Grid grid_;
  int u_count_ = 0;
  std::vector<int> u_map_, v_map_;
  std::vector<Face> faces_;
  Vector face_volume_;
};

/// Builds and holds the geometric operators; only W (from mu) and rho change in time.
enum class ViscousForm { strain_rate, vector_laplacian };

class MacOperators {
 public:
  MacOperators(const Grid& grid, const BoundaryConditions& bc);

  const VelocityLayout& layout() const { return layout_; }
  /// Area-weighted divergence D~ (cells x unknowns).
  const SparseMatrix& divergence() const { return divergence_; }
  /// Strain operator S (rates x unknowns) of the given form.
  const SparseMatrix& strain(ViscousForm f) const { return f == ViscousForm::strain_rate ? strain_ : gradient_; }
  /// Strain offset b(t) from moving walls.
  Vector strain_offset(double t, ViscousForm f) const;
  /// Diagonal W of the energy form from a cell viscosity field (ghosts filled).
  Vector strain_weights(const CellField& mu, ViscousForm f) const;
  /// K = S^T W S.
  SparseMatrix viscous_matrix(const Vector& weights, ViscousForm f) const;
  /// P = D~ diag(inv_rho_m) D~^T; pinned at cell 0 when no outflow fixes the pressure.
  SparseMatrix projection_matrix(const Vector& inv_rho_m) const;
  /// The same two, with a precomputed value map (weighted_gram.hpp): for every step.
  const SparseMatrix& viscous_matrix_fast(const Vector& weights, ViscousForm f);
  const SparseMatrix& projection_matrix_fast(const Vector& inv_rho_m);
  bool pressure_is_pinned() const { return pinned_; }
  /// True where K_strain = K_laplacian + mu D~^T V^-1 D~ holds exactly for uniform mu:
  /// planar, and no outflow side (whose boundary term breaks the summation by parts).
  bool laplacian_form_is_exact() const { return !grid_.axisymmetric() && !outflow_; }

 private:
  void assemble_strain(double t, ViscousForm f, std::vector<Eigen::Triplet<double>>* triplets,
                       Vector& offset) const;
  int rows(ViscousForm f) const;
  Grid grid_;
  BoundaryConditions bc_;
  VelocityLayout layout_;
  SparseMatrix divergence_, strain_, gradient_;
  int node_x_ = 0, node_y_ = 0;
  bool outflow_ = false, pinned_ = true;
  std::shared_ptr<WeightedGram> viscous_gram_[2], projection_gram_;
  SparseMatrix pinned_projection_;
};

}  // namespace fsiv
