#include "viscous_solve.hpp"

#include <utility>

#include "restart_state.hpp"

namespace fsiv {

ViscousSolve::ViscousSolve(ViscousForm form, int u_count, BlockShape u_shape, BlockShape v_shape)
    : form_(form), u_count_(u_count) {
  if (form_ == ViscousForm::vector_laplacian) {
    coupled_.set_block_shape(u_shape);
    v_block_.set_block_shape(v_shape);
  }
}

void ViscousSolve::set_operator(SparseMatrix k) {
  k_ = std::move(k);
  matrix_dt_ = -1.0;  // the factors must be rebuilt
}

int ViscousSolve::solve(const Vector& rho_m, double dt, double theta, const Vector& rhs, Vector& U) {
  const int nu = u_count_, nv = static_cast<int>(k_.rows()) - u_count_;
  if (dt != matrix_dt_ || theta != matrix_theta_) {
    SparseMatrix a = theta * k_;
    a.diagonal() += rho_m / dt;
    if (form_ == ViscousForm::strain_rate) {
      coupled_.set_matrix(std::move(a));
    } else {
      coupled_.set_matrix(a.block(0, 0, nu, nu));
      v_block_.set_matrix(a.block(nu, nu, nv, nv));
    }
    matrix_dt_ = dt;
    matrix_theta_ = theta;
  }
  if (form_ == ViscousForm::strain_rate) return coupled_.solve(rhs, U).iterations;
  Vector uu = U.head(nu), vv = U.tail(nv);
  int iterations = coupled_.solve(rhs.head(nu), uu).iterations;
  iterations += v_block_.solve(rhs.tail(nv), vv).iterations;
  U << uu, vv;
  return iterations;
}

void ViscousSolve::write_state(Hdf5Group& state) const {
  state.set_attribute("viscous_matrix_dt", matrix_dt_);
  state.set_attribute("viscous_matrix_theta", matrix_theta_);
  coupled_.write_state(state, "viscous");
  v_block_.write_state(state, "viscous_v");
}

void ViscousSolve::read_state(const Hdf5Group& state) {
  matrix_dt_ = read_state_number(state, "viscous_matrix_dt");
  matrix_theta_ = read_state_number(state, "viscous_matrix_theta");
  coupled_.read_state(state, "viscous");
  v_block_.read_state(state, "viscous_v");
}

}  // namespace fsiv
