#include "operators.hpp"

#include "weighted_gram.hpp"

namespace fsiv {

using Triplet = Eigen::Triplet<double>;

VelocityLayout::VelocityLayout(const Grid& grid, const BoundaryConditions& bc)
    : grid_(grid),
      u_map_(static_cast<size_t>(grid.nx + 1) * grid.ny, -1),
      v_map_(static_cast<size_t>(grid.nx) * (grid.ny + 1), -1) {
  std::vector<double> volume;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i <= grid.nx; ++i) {
      if (!bc.u_is_unknown(i, j)) continue;
      u_map_[static_cast<size_t>(j) * (grid.nx + 1) + i] = static_cast<int>(faces_.size());
      faces_.push_back({true, i, j});
      bool half = !bc.periodic_x() && (i == 0 || i == grid.nx);
      volume.push_back(grid.radius(grid.x_node(i)) * grid.dx * grid.dy * (half ? 0.5 : 1.0));
    }
  if (bc.periodic_x())
    for (int j = 0; j < grid.ny; ++j)
      u_map_[static_cast<size_t>(j) * (grid.nx + 1) + grid.nx] = u_index(0, j);
  u_count_ = static_cast<int>(faces_.size());
  for (int j = 0; j <= grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      if (!bc.v_is_unknown(i, j)) continue;
      v_map_[static_cast<size_t>(j) * grid.nx + i] = static_cast<int>(faces_.size());
      faces_.push_back({false, i, j});
      bool half = !bc.periodic_y() && (j == 0 || j == grid.ny);
      volume.push_back(grid.cell_volume(i) * (half ? 0.5 : 1.0));
    }
  if (bc.periodic_y())
    for (int i = 0; i < grid.nx; ++i)
      v_map_[static_cast<size_t>(grid.ny) * grid.nx + i] = v_index(i, 0);
  face_volume_ = Eigen::Map<Vector>(volume.data(), static_cast<Eigen::Index>(volume.size()));
}

BlockShape VelocityLayout::block_of(int first, int end) const {
  if (end <= first) return {};
  const Face& a = faces_[static_cast<size_t>(first)];
  const Face& z = faces_[static_cast<size_t>(end - 1)];
  const int mx = z.i - a.i + 1, my = z.j - a.j + 1;
  if (mx <= 0 || static_cast<long>(mx) * my != end - first) return {};
  for (int k = first; k < end; ++k) {
    const Face& f = faces_[static_cast<size_t>(k)];
    if (f.i - a.i != (k - first) % mx || f.j - a.j != (k - first) / mx) return {};
  }
  return {mx, my};
}

void VelocityLayout::gather(const VelocityField& vel, Vector& U) const {
  U.resize(size());
  for (int k = 0; k < size(); ++k) {
    const Face& f = faces_[k];
    U[k] = f.is_u ? vel.u(f.i, f.j) : vel.v(f.i, f.j);
  }
}

void VelocityLayout::scatter(const Vector& U, VelocityField& vel) const {
  for (int k = 0; k < size(); ++k) {
    const Face& f = faces_[k];
    (f.is_u ? vel.u(f.i, f.j) : vel.v(f.i, f.j)) = U[k];
  }
}

namespace {

/// Adds coeff * u(i, j) (or v) to row `row`: the point is resolved through the boundary
/// rule; a wall face contributes nothing (its normal velocity is 0), a moving wall's
/// offset goes into `offset`.
struct RowBuilder {
  const BoundaryConditions& bc;
  const VelocityLayout& layout;
  double t;
  std::vector<Triplet>* triplets;
  Vector& offset;

  void add(bool is_u, int row, int i, int j, double coeff) const {
    GhostImage g = is_u ? bc.resolve_u(i, j, t) : bc.resolve_v(i, j, t);
    int k = is_u ? layout.u_index(g.i, g.j) : layout.v_index(g.i, g.j);
    if (k >= 0 && triplets) triplets->emplace_back(row, k, coeff * g.sign);
    offset[row] += coeff * g.offset;
  }
};

}  // namespace

MacOperators::MacOperators(const Grid& grid, const BoundaryConditions& bc)
    : grid_(grid), bc_(bc), layout_(grid, bc) {
  const int nx = grid.nx, ny = grid.ny;
  // Divergence.
  {
    std::vector<Triplet> trip;
    Vector unused = Vector::Zero(grid.cell_count());
    RowBuilder rb{bc_, layout_, 0.0, &trip, unused};
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        int row = j * nx + i;
        rb.add(true, row, i + 1, j, grid.xface_area(i + 1));
        rb.add(true, row, i, j, -grid.xface_area(i));
        rb.add(false, row, i, j + 1, grid.yface_area(i));
        rb.add(false, row, i, j, -grid.yface_area(i));
      }
    divergence_.resize(static_cast<int>(grid.cell_count()), layout_.size());
    divergence_.setFromTriplets(trip.begin(), trip.end());
    divergence_.prune(0.0);
  }
  for (Side s : all_sides())
    if (bc.side(s).kind == BoundaryKind::outflow) outflow_ = true;
  pinned_ = !outflow_;
  node_x_ = bc.periodic_x() ? nx : nx + 1;
  node_y_ = bc.periodic_y() ? ny : ny + 1;
  for (ViscousForm f : {ViscousForm::strain_rate, ViscousForm::vector_laplacian}) {
    std::vector<Triplet> trip;
    Vector offset = Vector::Zero(rows(f));
    assemble_strain(0.0, f, &trip, offset);
    SparseMatrix& s = f == ViscousForm::strain_rate ? strain_ : gradient_;
    s.resize(rows(f), layout_.size());
    s.setFromTriplets(trip.begin(), trip.end());
    s.prune(0.0);
  }
}

int MacOperators::rows(ViscousForm f) const {
  int nodes = node_x_ * node_y_ * (f == ViscousForm::strain_rate ? 1 : 2);
  return 2 * grid_.nx * grid_.ny + nodes + (grid_.axisymmetric() ? layout_.u_count() : 0);
}

void MacOperators::assemble_strain(double t, ViscousForm form, std::vector<Triplet>* trip, Vector& offset) const {
  const Grid& g = grid_;
  const int nx = g.nx, ny = g.ny;
  RowBuilder rb{bc_, layout_, t, trip, offset};
  int row = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i, ++row) {  // e_xx at cells
      rb.add(true, row, i + 1, j, 1.0 / g.dx);
      rb.add(true, row, i, j, -1.0 / g.dx);
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i, ++row) {  // e_yy at cells
      rb.add(false, row, i, j + 1, 1.0 / g.dy);
      rb.add(false, row, i, j, -1.0 / g.dy);
    }
  const bool coupled = form == ViscousForm::strain_rate;
  const int du_dy = 0, dv_dx = coupled ? 0 : node_x_ * node_y_;  // row offsets of the two parts
  for (int j = 0; j < node_y_; ++j)
    for (int i = 0; i < node_x_; ++i, ++row) {  // gamma = du/dy + dv/dx at nodes, or its two parts
      rb.add(true, row + du_dy, i, j, 1.0 / g.dy);
      rb.add(true, row + du_dy, i, j - 1, -1.0 / g.dy);
      rb.add(false, row + dv_dx, i, j, 1.0 / g.dx);
      rb.add(false, row + dv_dx, i - 1, j, -1.0 / g.dx);
    }
  row += coupled ? 0 : node_x_ * node_y_;
  if (g.axisymmetric())
    for (int k = 0; k < layout_.u_count(); ++k, ++row) {  // hoop rate u_r / r
      const auto& f = layout_.face(k);
      rb.add(true, row, f.i, f.j, 1.0 / g.x_node(f.i));
    }
}

Vector MacOperators::strain_offset(double t, ViscousForm f) const {
  Vector offset = Vector::Zero(rows(f));
  assemble_strain(t, f, nullptr, offset);
  return offset;
}

Vector MacOperators::strain_weights(const CellField& mu, ViscousForm form) const {
  const Grid& g = grid_;
  const int nx = g.nx, ny = g.ny;
  const double normal = form == ViscousForm::strain_rate ? 2.0 : 1.0;  // 2 mu D vs mu grad u
  Vector w(rows(form));
  int row = 0;
  for (int pass = 0; pass < 2; ++pass)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) w[row++] = normal * mu(i, j) * g.cell_volume(i);
  for (int pass = 0; pass < (form == ViscousForm::strain_rate ? 1 : 2); ++pass)
    for (int j = 0; j < node_y_; ++j)
      for (int i = 0; i < node_x_; ++i) {
        double mu_node = 0.25 * (mu(i - 1, j - 1) + mu(i, j - 1) + mu(i - 1, j) + mu(i, j));
        double volume = g.radius(g.x_node(i)) * g.dx * g.dy;
        if (!bc_.periodic_x() && (i == 0 || i == nx)) volume *= 0.5;
        if (!bc_.periodic_y() && (j == 0 || j == ny)) volume *= 0.5;
        w[row++] = mu_node * volume;
      }
  if (g.axisymmetric())
    for (int k = 0; k < layout_.u_count(); ++k) {
      const auto& f = layout_.face(k);
      double mu_face = 0.5 * (mu(f.i - 1, f.j) + mu(f.i, f.j));
      w[row++] = normal * mu_face * layout_.face_volume()[k];
    }
  return w;
}

SparseMatrix MacOperators::viscous_matrix(const Vector& weights, ViscousForm f) const {
  const SparseMatrix& s = strain(f);
  SparseMatrix k = s.transpose() * weights.asDiagonal() * s;
  return k;
}

SparseMatrix MacOperators::projection_matrix(const Vector& inv_rho_m) const {
  SparseMatrix p = divergence_ * inv_rho_m.asDiagonal() * divergence_.transpose();
  if (pinned_) p.coeffRef(0, 0) *= 2.0;
  return p;
}

}  // namespace fsiv

namespace fsiv {

const SparseMatrix& MacOperators::viscous_matrix_fast(const Vector& weights, ViscousForm f) {
  auto& gram = viscous_gram_[f == ViscousForm::strain_rate ? 0 : 1];
  if (!gram) gram = std::make_shared<WeightedGram>(strain(f));
  return (*gram)(weights);
}

const SparseMatrix& MacOperators::projection_matrix_fast(const Vector& inv_rho_m) {
  if (!projection_gram_) projection_gram_ = std::make_shared<WeightedGram>(SparseMatrix(divergence_.transpose()));
  pinned_projection_ = (*projection_gram_)(inv_rho_m);
  if (pinned_) pinned_projection_.coeffRef(0, 0) *= 2.0;
  return pinned_projection_;
}

}  // namespace fsiv
