// Properties of the discrete operators that the projection method relies on.
#include <random>

#include "catch.hpp"
#include "operators.hpp"
#include "separable_solver.hpp"
#include "spd_solver.hpp"
#include "test_support.hpp"
#include "weighted_gram.hpp"

using namespace fsiv;

namespace {

std::array<SideCondition, 4> sides(BoundaryKind l, BoundaryKind r, BoundaryKind b, BoundaryKind t) {
  std::array<SideCondition, 4> s{};
  s[0].kind = l;
  s[1].kind = r;
  s[2].kind = b;
  s[3].kind = t;
  for (auto& c : s)
    if (c.kind == BoundaryKind::moving_wall) c.tangential_velocity = Expression("0.5 + x*y");
  return s;
}

struct Setup {
  const char* name;
  Grid grid;
  std::array<SideCondition, 4> sides;
};

std::vector<Setup> setups() {
  using K = BoundaryKind;
  return {
      {"planar walls", Grid(12, 10, 0, 1, 0, 0.8, Coordinates::planar), sides(K::no_slip, K::no_slip, K::no_slip, K::moving_wall)},
      {"periodic", Grid(12, 10, 0, 1, 0, 1, Coordinates::planar), sides(K::periodic, K::periodic, K::periodic, K::periodic)},
      {"channel with outflow", Grid(12, 10, 0, 2, 0, 1, Coordinates::planar), sides(K::free_slip, K::outflow, K::no_slip, K::no_slip)},
      {"free-slip box", Grid(12, 10, 0, 2, 0, 1, Coordinates::planar), sides(K::free_slip, K::free_slip, K::no_slip, K::moving_wall)},
      {"axisymmetric", Grid(10, 12, 0, 1, 0, 1.5, Coordinates::axisymmetric), sides(K::axis, K::moving_wall, K::no_slip, K::outflow)},
      {"planar walls, 14 x 12", Grid(14, 12, 0, 1, 0, 1, Coordinates::planar), sides(K::no_slip, K::no_slip, K::no_slip, K::moving_wall)},
  };
}

Vector random_vector(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  Vector v(n);
  for (int k = 0; k < n; ++k) v[k] = d(gen);
  return v;
}

}  // namespace

TEST_CASE("Viscous energy operator K = S^T W S is symmetric positive semi-definite", "[operators]") {
  for (const auto& s : setups()) {
    INFO(s.name);
    BoundaryConditions bc(s.grid, s.sides);
    MacOperators ops(s.grid, bc);
    CellField mu(s.grid);
    std::mt19937 gen(3);
    for (int j = 0; j < s.grid.ny; ++j)
      for (int i = 0; i < s.grid.nx; ++i) mu(i, j) = 0.1 + std::uniform_real_distribution<double>(0, 5)(gen);
    bc.fill_ghosts(mu);
    SparseMatrix k = ops.viscous_matrix(ops.strain_weights(mu, ViscousForm::strain_rate), ViscousForm::strain_rate);
    SparseMatrix asym = k - SparseMatrix(k.transpose());
    CHECK(asym.norm() <= 1e-12 * k.norm());
    for (unsigned seed = 0; seed < 5; ++seed) {
      Vector x = random_vector(ops.layout().size(), seed);
      CHECK(x.dot(k * x) > 0.0);
    }
  }
}

TEST_CASE("Uniform mu: strain-rate form = vector Laplacian + mu grad div (planar MAC identity)", "[operators]") {
  for (const auto& s : setups()) {
    // Axisymmetric, the two differ at O(h^2) through the r weights; at an outflow,
    // summation by parts leaves a boundary term. The stepper splits neither.
    if (s.grid.axisymmetric() || std::string(s.name).find("outflow") != std::string::npos) continue;
    INFO(s.name);
    BoundaryConditions bc(s.grid, s.sides);
    MacOperators ops(s.grid, bc);
    const double mu_value = 0.7;
    CellField mu(s.grid, mu_value);
    SparseMatrix k_strain = ops.viscous_matrix(ops.strain_weights(mu, ViscousForm::strain_rate), ViscousForm::strain_rate);
    SparseMatrix k_lap =
        ops.viscous_matrix(ops.strain_weights(mu, ViscousForm::vector_laplacian), ViscousForm::vector_laplacian);
    Vector inv_volume(s.grid.cell_count());
    for (int j = 0; j < s.grid.ny; ++j)
      for (int i = 0; i < s.grid.nx; ++i) inv_volume[j * s.grid.nx + i] = 1.0 / s.grid.cell_volume(i);
    SparseMatrix grad_div = mu_value * SparseMatrix(ops.divergence().transpose()) * inv_volume.asDiagonal() * ops.divergence();
    SparseMatrix diff = k_strain - k_lap - grad_div;
    CHECK(diff.norm() <= 1e-12 * k_strain.norm());
    // The Laplacian form does not couple u and v.
    const int nu = ops.layout().u_count();
    CHECK(SparseMatrix(k_lap.block(0, nu, nu, ops.layout().size() - nu)).norm() == 0.0);
  }
}

TEST_CASE("Projection leaves a discretely divergence-free velocity", "[operators]") {
  for (const auto& s : setups()) {
    INFO(s.name);
    BoundaryConditions bc(s.grid, s.sides);
    MacOperators ops(s.grid, bc);
    const Vector& m = ops.layout().face_volume();
    Vector inv_rho_m(m.size());
    for (int k = 0; k < m.size(); ++k) inv_rho_m[k] = 1.0 / ((k % 7 == 0 ? 1000.0 : 1.0) * m[k]);
    SpdSolver solver("test Poisson");
    solver.set_matrix(ops.projection_matrix(inv_rho_m));
    Vector u = random_vector(ops.layout().size(), 11);
    if (ops.pressure_is_pinned()) {
      // Closed or periodic: the net boundary flux is zero by construction.
      CHECK(std::fabs((ops.divergence() * u).sum()) <= 1e-12 * u.norm());
    }
    Vector rhs = -(ops.divergence() * u);
    Vector phi = Vector::Zero(rhs.size());
    solver.solve(rhs, phi);
    u += inv_rho_m.cwiseProduct(ops.divergence().transpose() * phi);
    CHECK((ops.divergence() * u).lpNorm<Eigen::Infinity>() <= 1e-10);
  }
}

TEST_CASE("Ghost rule: a no-slip or moving wall holds its velocity midway", "[operators]") {
  using K = BoundaryKind;
  Grid g(8, 8, 0, 1, 0, 1, Coordinates::planar);
  BoundaryConditions bc(g, sides(K::free_slip, K::no_slip, K::no_slip, K::moving_wall));
  VelocityField vel(g);
  std::mt19937 gen(5);
  for (int j = 0; j < vel.u.nj(); ++j)
    for (int i = 0; i < vel.u.ni(); ++i) vel.u(i, j) = std::uniform_real_distribution<double>(-1, 1)(gen);
  for (int j = 0; j < vel.v.nj(); ++j)
    for (int i = 0; i < vel.v.ni(); ++i) vel.v(i, j) = std::uniform_real_distribution<double>(-1, 1)(gen);
  bc.fill_ghosts(vel, 0.0);
  for (int i = 1; i < g.nx; ++i) {
    CHECK(0.5 * (vel.u(i, g.ny - 1) + vel.u(i, g.ny)) == Approx(0.5 + g.x_node(i) * 1.0));  // lid
    CHECK(0.5 * (vel.u(i, 0) + vel.u(i, -1)) == Approx(0.0).margin(1e-15));                // bottom
  }
  for (int j = 0; j <= g.ny; ++j) {
    CHECK(vel.v(-1, j) == vel.v(0, j));  // free slip: zero shear
    CHECK(0.5 * (vel.v(g.nx - 1, j) + vel.v(g.nx, j)) == Approx(0.0).margin(1e-15));
  }
  for (int j = 0; j < g.ny; ++j) {
    CHECK(vel.u(0, j) == 0.0);
    CHECK(vel.u(-1, j) == -vel.u(1, j));  // odd reflection of the normal component
  }
}

TEST_CASE("SpdSolver reuses its factor as a preconditioner, then refactors when the matrix settles", "[operators]") {
  Grid g(16, 16, 0, 1, 0, 1, Coordinates::planar);
  using K = BoundaryKind;
  BoundaryConditions bc(g, sides(K::no_slip, K::no_slip, K::no_slip, K::no_slip));
  MacOperators ops(g, bc);
  Vector inv_m = ops.layout().face_volume().cwiseInverse();
  SpdSolver solver("test", 8, 1e-11, 3);
  solver.set_matrix(ops.projection_matrix(inv_m));
  Vector b = random_vector(static_cast<int>(g.cell_count()), 2);
  b.array() -= b.mean();
  Vector x = Vector::Zero(b.size());
  CHECK(solver.solve(b, x).iterations == 0);
  CHECK(solver.factorizations() == 1);
  solver.set_matrix(ops.projection_matrix(inv_m * 1.05));  // coefficients drift by 5 %
  Vector y = x;
  SolveReport r = solver.solve(b, y);
  CHECK(r.iterations > 0);
  CHECK(r.iterations <= 8);
  CHECK(solver.factorizations() == 1);
  CHECK((solver.matrix() * y - b).norm() <= 1e-10 * b.norm());
  solver.solve(b, y);
  r = solver.solve(b, y);  // third solve with the same matrix: refactor
  CHECK(r.refactored);
  CHECK(solver.factorizations() == 2);
  CHECK(solver.solve(b, y).iterations == 0);
}

TEST_CASE("WeightedGram gives B^T diag(w) B for changing w, with a fixed pattern", "[operators]") {
  for (const auto& s : setups()) {
    INFO(s.name);
    BoundaryConditions bc(s.grid, s.sides);
    MacOperators ops(s.grid, bc);
    for (ViscousForm f : {ViscousForm::strain_rate, ViscousForm::vector_laplacian}) {
      const SparseMatrix& b = ops.strain(f);
      WeightedGram gram(b);
      for (unsigned seed = 1; seed < 4; ++seed) {
        Vector w = random_vector(static_cast<int>(b.rows()), seed).cwiseAbs();
        SparseMatrix direct = SparseMatrix(b.transpose()) * w.asDiagonal() * b;
        CHECK((gram(w) - direct).norm() <= 1e-12 * direct.norm());
      }
    }
    Vector d = random_vector(ops.layout().size(), 9).cwiseAbs();
    CHECK((ops.projection_matrix_fast(d) - ops.projection_matrix(d)).norm() <= 1e-12 * ops.projection_matrix(d).norm());
  }
}

namespace {

/// The three systems of a constant-coefficient step: pressure (pinned where it is pure
/// Neumann), and the u and v blocks of (rho M / dt + theta K), uniform rho and mu.
struct StepSystems {
  SparseMatrix pressure, u_block, v_block;
  BlockShape cells, u_shape, v_shape;
};

StepSystems step_systems(const Setup& s) {
  BoundaryConditions bc(s.grid, s.sides);
  MacOperators ops(s.grid, bc);
  const double rho = 1.3, mu = 0.07, dt = 0.01, theta = 0.5;
  StepSystems sys;
  sys.pressure = ops.projection_matrix_fast(ops.layout().face_volume().cwiseInverse() / rho);
  CellField mu_field(s.grid);
  mu_field.fill(mu);
  SparseMatrix a = theta * ops.viscous_matrix(ops.strain_weights(mu_field, ViscousForm::vector_laplacian), ViscousForm::vector_laplacian);
  a.diagonal() += rho * ops.layout().face_volume() / dt;
  const int nu = ops.layout().u_count(), nv = ops.layout().size() - nu;
  sys.u_block = a.block(0, 0, nu, nu);
  sys.v_block = a.block(nu, nu, nv, nv);
  sys.cells = {s.grid.nx, s.grid.ny};
  sys.u_shape = ops.layout().u_block();
  sys.v_shape = ops.layout().v_block();
  return sys;
}

}  // namespace

TEST_CASE("SpdSolver solves the constant-coefficient systems by transforms, to CHOLMOD's solution", "[operators]") {
  // Which of the setups' systems have a real-transform form: every one of a rectangle of
  // walls or periodic sides; the outflow's u block and every axisymmetric one (r-weighted)
  // do not. The periodic box is transformed in both directions; the others along x, but
  // the 14 x 12 box along y (transform lengths 28 = 4 x 7 against 24 = 8 x 3).
  struct Expect { bool pressure, u, v; };
  const std::vector<Expect> expected{{true, true, true}, {true, true, true}, {true, false, true},
                                     {true, true, true}, {false, false, false}, {true, true, true}};
  const auto all = setups();
  for (size_t n = 0; n < all.size(); ++n) {
    INFO(all[n].name);
    const StepSystems sys = step_systems(all[n]);
    const std::vector<std::tuple<const char*, const SparseMatrix*, BlockShape, bool>> systems{
        {"pressure", &sys.pressure, sys.cells, expected[n].pressure},
        {"u", &sys.u_block, sys.u_shape, expected[n].u},
        {"v", &sys.v_block, sys.v_shape, expected[n].v}};
    for (const auto& [what, a, shape, fast] : systems) {
      INFO(what);
      SpdSolver transforms("transforms"), cholmod("cholmod");
      transforms.set_block_shape(shape);
      transforms.set_matrix(*a);
      cholmod.set_matrix(*a);
      Vector b = random_vector(static_cast<int>(a->rows()), 7);
      if (std::string(what) == "pressure") b.array() -= b.mean();  // a divergence sums to zero
      Vector x = Vector::Zero(b.size()), y = x;
      transforms.solve(b, x);
      cholmod.solve(b, y);
      CHECK(transforms.uses_transforms() == fast);
      CHECK(!cholmod.uses_transforms());
      CHECK((x - y).lpNorm<Eigen::Infinity>() <= 1e-11 * y.lpNorm<Eigen::Infinity>());
      CHECK((*a * x - b).norm() <= 1e-12 * b.norm() * a->diagonal().maxCoeff() / a->diagonal().minCoeff());
      CHECK(transforms.factorizations() == (fast ? 0 : 1));
    }
  }
  const auto pressure_solver = [&](size_t n) {
    const StepSystems sys = step_systems(all[n]);
    return SeparableSolver::recognize(sys.pressure, sys.cells);
  };
  CHECK(pressure_solver(1)->transforms_both());
  CHECK((!pressure_solver(0)->transforms_both() && pressure_solver(0)->transforms_along_x()));
  CHECK((!pressure_solver(5)->transforms_both() && !pressure_solver(5)->transforms_along_x()));
}

TEST_CASE("A variable-coefficient matrix is not taken for a separable one", "[operators]") {
  const Setup s = setups()[0];
  BoundaryConditions bc(s.grid, s.sides);
  MacOperators ops(s.grid, bc);
  Vector inv_m = ops.layout().face_volume().cwiseInverse();
  SparseMatrix uniform = ops.projection_matrix_fast(inv_m);
  REQUIRE(SeparableSolver::recognize(uniform, {s.grid.nx, s.grid.ny}));
  CHECK_FALSE(SeparableSolver::recognize(uniform, {s.grid.ny, s.grid.nx}));  // the wrong shape
  inv_m[static_cast<long>(inv_m.size()) / 3] *= 1.001;  // one face of another density
  CHECK_FALSE(SeparableSolver::recognize(ops.projection_matrix_fast(inv_m), {s.grid.nx, s.grid.ny}));
}
