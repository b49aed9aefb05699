#include "divergence_free_band.hpp"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "operators.hpp"
#include "spd_solver.hpp"

namespace fsiv {

namespace {

/// One face of the band as an edge between two nodes: psi(b) - psi(a) = flux, fitted with
/// weight w (1 / (metric * spacing)^2, so that the misfit is in velocity units).
struct Edge {
  int a, b;
  double flux, w;
};

/// Node and cell indexing with the periodic sides wrapped.
class BandIndex {
 public:
  BandIndex(const Grid& g, const BoundaryConditions& bc)
      : g_(g), px_(bc.periodic_x()), py_(bc.periodic_y()), nnx_(px_ ? g.nx : g.nx + 1),
        nny_(py_ ? g.ny : g.ny + 1), id_(static_cast<size_t>(nnx_) * nny_, -1) {}

  int wrap_x(int i) const { return px_ ? (i % g_.nx + g_.nx) % g_.nx : i; }
  int wrap_y(int j) const { return py_ ? (j % g_.ny + g_.ny) % g_.ny : j; }
  bool cell_in(int i, int j) const { return wrap_x(i) >= 0 && wrap_x(i) < g_.nx && wrap_y(j) >= 0 && wrap_y(j) < g_.ny; }
  bool xface_on_boundary(int i) const { return !px_ && (i == 0 || i == g_.nx); }
  bool yface_on_boundary(int j) const { return !py_ && (j == 0 || j == g_.ny); }
  /// The unknown of node (i, j), numbered on first sight.
  int node(int i, int j) {
    int& k = id_[static_cast<size_t>(wrap_y(j)) * nnx_ + wrap_x(i)];
    if (k < 0) k = count_++;
    return k;
  }
  int node_if_any(int i, int j) const { return id_[static_cast<size_t>(wrap_y(j)) * nnx_ + wrap_x(i)]; }
  int count() const { return count_; }

 private:
  const Grid& g_;
  bool px_, py_;
  int nnx_, nny_;
  std::vector<int> id_;
  int count_ = 0;
};

constexpr double fixed_weight = 1e6;  ///< the faces that carry the fluid's (or the boundary's) velocity

}  // namespace

/// The last matrix and its factor: reused while the matrix is the same.
struct DivergenceFreeBand::Factor {
  SparseMatrix matrix;
  Eigen::CholmodSupernodalLLT<SparseMatrix> llt;
  bool analysed = false;
  int factorizations = 0;

  static bool same_pattern(const SparseMatrix& a, const SparseMatrix& b) {
    return a.rows() == b.rows() && a.nonZeros() == b.nonZeros() &&
           std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, b.outerIndexPtr()) &&
           std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
  }
  /// Factors `a` unless it equals the last matrix: a new pattern is analysed first.
  void prepare(SparseMatrix&& a) {
    const bool pattern = analysed && same_pattern(a, matrix);
    if (pattern && std::equal(a.valuePtr(), a.valuePtr() + a.nonZeros(), matrix.valuePtr())) return;
    matrix = std::move(a);
    if (!pattern) {
      use_smallest_factor_ordering(llt.cholmod());
      llt.analyzePattern(matrix);
    }
    analysed = true;
    llt.factorize(matrix);
    ++factorizations;
    if (llt.info() != Eigen::Success) {
      analysed = false;
      throw std::runtime_error("divergence-free band: CHOLMOD could not factor the fit's graph Laplacian");
    }
  }
};

DivergenceFreeBand::DivergenceFreeBand() : factor_(std::make_unique<Factor>()) {}
DivergenceFreeBand::~DivergenceFreeBand() = default;
DivergenceFreeBand::DivergenceFreeBand(DivergenceFreeBand&&) noexcept = default;
DivergenceFreeBand& DivergenceFreeBand::operator=(DivergenceFreeBand&&) noexcept = default;
int DivergenceFreeBand::factorizations() const { return factor_->factorizations; }

void make_band_divergence_free(const Grid& grid, const BoundaryConditions& bc, const VelocityField& fluid,
                               const CellField& phi_s, double outside, CellField& uc, CellField& vc) {
  DivergenceFreeBand().apply(grid, bc, fluid, phi_s, outside, uc, vc);
}

void DivergenceFreeBand::apply(const Grid& g, const BoundaryConditions& bc, const VelocityField& fluid,
                               const CellField& phi_s, double outside, CellField& uc, CellField& vc) {
  const double h = g.min_spacing(), inner = -2.0 * h, outer = outside * h;
  BandIndex index(g, bc);
  auto in_band = [&](int i, int j) { return phi_s(i, j) > inner && phi_s(i, j) < outer; };
  auto inside = [&](int i, int j) {
    return index.cell_in(i, j) && phi_s(index.wrap_x(i), index.wrap_y(j)) < 0;
  };
  // An x-face on the axis is a boundary face: only its weight needs r > 0 there.
  auto r_xface = [&](int i) { return g.axisymmetric() ? std::max(g.x_node(i), 0.5 * g.dx) : 1.0; };
  // A face carries the fluid's velocity if a cell beside it is inside, or if it lies on
  // the axis (u_r = 0 by symmetry, for any field); a wall's face beside a cell outside is
  // fitted to the extension (the header says why).
  const bool axis_left = bc.side(Side::left).kind == BoundaryKind::axis;
  auto xface_fixed = [&](int i, int j) {
    return inside(i - 1, j) || inside(i, j) || (axis_left && i == 0 && !bc.periodic_x());
  };
  auto yface_fixed = [&](int i, int j) { return inside(i, j - 1) || inside(i, j); };

  std::vector<char> seen_x(static_cast<size_t>(g.nx + 1) * g.ny, 0), seen_y(static_cast<size_t>(g.nx) * (g.ny + 1), 0);
  std::vector<Edge> edges;
  auto add_xface = [&](int i, int j) {  // i in [0, nx]: between cells i - 1 and i
    const int iw = index.wrap_x(i);
    char& s = seen_x[static_cast<size_t>(j) * (g.nx + 1) + iw];
    if (s) return;
    s = 1;
    double r = r_xface(i), w = 1.0 / (r * g.dy * r * g.dy), u;
    if (xface_fixed(i, j)) {
      u = fluid.u(iw, j);
      w *= fixed_weight;
    } else if (index.xface_on_boundary(i)) {
      u = uc(i == 0 ? 0 : g.nx - 1, j);
    } else {
      u = 0.5 * (uc(index.wrap_x(i - 1), j) + uc(index.wrap_x(i), j));
    }
    edges.push_back({index.node(i, j), index.node(i, j + 1), g.radius(g.x_node(i)) * u * g.dy, w});
  };
  auto add_yface = [&](int i, int j) {  // j in [0, ny]: between cells j - 1 and j
    const int jw = index.wrap_y(j);
    char& s = seen_y[static_cast<size_t>(jw) * g.nx + i];
    if (s) return;
    s = 1;
    double r = g.radius(g.x_cell(i)), w = 1.0 / (r * g.dx * r * g.dx), v;
    if (yface_fixed(i, j)) {
      v = fluid.v(i, jw);
      w *= fixed_weight;
    } else if (index.yface_on_boundary(j)) {
      v = vc(i, j == 0 ? 0 : g.ny - 1);
    } else {
      v = 0.5 * (vc(i, index.wrap_y(j - 1)) + vc(i, index.wrap_y(j)));
    }
    edges.push_back({index.node(i, j), index.node(i + 1, j), -r * v * g.dx, w});
  };
  for_each_cell(g, [&](int i, int j) {
    if (!in_band(i, j)) return;
    add_xface(i, j);
    add_xface(i + 1, j);
    add_yface(i, j);
    add_yface(i, j + 1);
  });
  if (edges.empty()) return;

  // Normal equations of sum_e w_e (psi_b - psi_a - flux_e)^2: a weighted graph Laplacian.
  const int n = index.count();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(4 * edges.size() + n);
  Vector rhs = Vector::Zero(n), diagonal = Vector::Zero(n);
  for (const Edge& e : edges) {
    t.emplace_back(e.a, e.b, -e.w);
    t.emplace_back(e.b, e.a, -e.w);
    diagonal[e.a] += e.w;
    diagonal[e.b] += e.w;
    rhs[e.b] += e.w * e.flux;
    rhs[e.a] -= e.w * e.flux;
  }
  for (int k = 0; k < n; ++k) t.emplace_back(k, k, diagonal[k] * (1 + 1e-12));  // fixes the free constant
  SparseMatrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  use_one_library_thread();
  factor_->prepare(std::move(a));
  const Vector psi = factor_->llt.solve(rhs);

  auto xface_velocity = [&](int i, int j) {
    if (index.xface_on_boundary(i) && xface_fixed(i, j)) return fluid.u(i, j);
    return (psi[index.node_if_any(i, j + 1)] - psi[index.node_if_any(i, j)]) / (g.radius(g.x_node(i)) * g.dy);
  };
  auto yface_velocity = [&](int i, int j) {
    if (index.yface_on_boundary(j) && yface_fixed(i, j)) return fluid.v(i, j);
    return -(psi[index.node_if_any(i + 1, j)] - psi[index.node_if_any(i, j)]) / (g.radius(g.x_cell(i)) * g.dx);
  };
  for_each_cell(g, [&](int i, int j) {
    if (!(phi_s(i, j) >= 0 && phi_s(i, j) < outer)) return;
    uc(i, j) = 0.5 * (xface_velocity(i, j) + xface_velocity(i + 1, j));
    vc(i, j) = 0.5 * (yface_velocity(i, j) + yface_velocity(i, j + 1));
  });
}

}  // namespace fsiv
