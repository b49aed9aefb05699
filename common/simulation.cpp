#include "simulation.hpp"

#include "level_set.hpp"
#include "restart_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fsiv {

namespace {

std::unique_ptr<MomentumAdvection> make_advection(const Scene& sc) {
  if (!sc.advection) return std::make_unique<NoAdvection>();
  return std::make_unique<MusclAdvection>(
      sc.grid, sc.limiter == "mc" ? SlopeLimiter::monotonized_central : SlopeLimiter::none);
}

BodyForces make_forces(const Scene& sc) {
  BodyForces f;
  if (sc.gravity) f.push_back(std::make_unique<Gravity>(*sc.gravity));
  if (sc.forcing) f.push_back(std::make_unique<ForcingExpression>((*sc.forcing)[0], (*sc.forcing)[1]));
  return f;
}

}  // namespace

double StableDtTerms::min() const { return std::min({advection, interfaces, capillary, body_force, solid}); }

std::string StableDtTerms::limiting() const {
  const std::pair<const char*, double> terms[] = {
      {"advection", advection}, {"interfaces", interfaces}, {"capillary", capillary}, {"body_force", body_force}, {"solid", solid}};
  const char* name = "none";
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [n, v] : terms)
    if (v < best) {
      best = v;
      name = n;
    }
  return name;
}

const std::vector<std::string>& solid_column_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const SolidFigure& f : solid_figures()) n.emplace_back(f.series);
    return n;
  }();
  return names;
}

Simulation::Simulation(const Scene& scene, std::unique_ptr<SolidModel> solid)
    : scene_(scene),
      grid_(scene.grid),
      bc_(grid_, scene.boundary),
      ops_(grid_, bc_),
      fluid_(make_fluid_model(scene, bc_)),
      solid_(solid ? std::move(solid) : std::make_unique<NoSolid>()),
      advection_(make_advection(scene)),
      forces_(make_forces(scene)),
      vel_(grid_), accel_(grid_), surface_force_(grid_),
      p_(grid_), rho_(grid_), mu_(grid_),
      viscous_(fluid_->uniform_viscosity() && ops_.laplacian_form_is_exact() ? ViscousForm::vector_laplacian
                                                                           : ViscousForm::strain_rate,
               ops_.layout().u_count(), ops_.layout().u_block(), ops_.layout().v_block()),
      t_(scene.t_start) {
  declared_[static_cast<int>(Phase::forces)] = !forces_.empty() || fluid_->has_interfaces();
  declared_[static_cast<int>(Phase::coupling)] = solid_->present();
  declared_[static_cast<int>(Phase::interfaces)] = fluid_->has_interfaces();
  declared_[static_cast<int>(Phase::solid)] = solid_->present();
  declared_[static_cast<int>(Phase::properties)] = fluid_->properties_change();
  declared_[static_cast<int>(Phase::advection)] = advection_->present();
  for (Phase p : {Phase::viscous, Phase::projection, Phase::diagnostics}) declared_[static_cast<int>(p)] = true;
  if (prescribed()) {  // transport only: no flow to solve, no matrices to build
    set_prescribed_faces(t_);
    update_face_masses();  // for the kinetic energy
    return;
  }
  for (int j = 0; j < vel_.u.nj(); ++j)
    for (int i = 0; i < vel_.u.ni(); ++i)
      vel_.u(i, j) = scene.initial_u(grid_.x_node(i), grid_.y_cell(j), t_);
  for (int j = 0; j < vel_.v.nj(); ++j)
    for (int i = 0; i < vel_.v.ni(); ++i)
      vel_.v(i, j) = scene.initial_v(grid_.x_cell(i), grid_.y_node(j), t_);
  bc_.fill_ghosts(vel_, t_);
  poisson_.set_block_shape({grid_.nx, grid_.ny});
  update_properties();
  // Start from a discretely divergence-free field; the pressure starts at zero.
  Vector U;
  ops_.layout().gather(vel_, U);
  project(U, 1.0, false, 0.0);
  ops_.layout().scatter(U, vel_);
  bc_.fill_ghosts(vel_, t_);
  compute_forces(t_, accel_);
  add_surface_tension(accel_);
  Vector F;
  ops_.layout().gather(accel_, F);
  project(F, 1.0, true, 0.0);
  strain_offset_now_ = ops_.strain_offset(t_, viscous_.form());
}

void Simulation::write_state(Hdf5Group& state) const {
  state.set_attribute("t", t_);
  state.set_attribute("steps", static_cast<double>(steps_));
  state.set_attribute("dt_current", dt_current_);
  write_state_field(state, "velocity", vel_);
  write_state_field(state, "pressure", p_);
  advection_->write_state(state);
  viscous_.write_state(state);
  poisson_.write_state(state, "poisson");
  fluid_->write_state(state);
  Hdf5Group solid = state.create_group("solid");
  solid.set_attribute("backend", solid_->name());
  solid_->write_state(solid);
}

void Simulation::read_state(const Hdf5Group& state) {
  if (!state.has("solid")) throw RestartError("the restart state has no solid group");
  const Hdf5Group solid = state.open_group("solid");
  if (solid.string_attribute("backend") != solid_->name())
    throw RestartError("the restart state is of solid back-end " + solid.string_attribute("backend") +
                       ", this scene's is " + solid_->name());
  t_ = read_state_number(state, "t");
  steps_ = static_cast<long>(read_state_number(state, "steps"));
  dt_current_ = read_state_number(state, "dt_current");
  read_state_field(state, "velocity", vel_);
  read_state_field(state, "pressure", p_);
  advection_->read_state(state);
  fluid_->read_state(state);
  solid_->read_state(solid);
  dt_terms_.reset();
  if (prescribed()) {
    set_prescribed_faces(t_);
    update_face_masses();
    return;
  }
  // What the last step left derived from this state: the properties at its midpoint
  // (from phi^n and phi^{n-1}) and the walls' offset at t.
  if (fluid_->properties_change()) update_properties();
  strain_offset_now_ = ops_.strain_offset(t_, viscous_.form());
  wall_term_.resize(0);
  // The solvers as they were: the factors that precondition their next solves.
  viscous_.read_state(state);
  poisson_.read_state(state, "poisson");
}

void Simulation::update_face_masses() {
  fluid_->properties(rho_, mu_);
  bc_.fill_ghosts(rho_);
  bc_.fill_ghosts(mu_);
  const VelocityLayout& layout = ops_.layout();
  rho_m_.resize(layout.size());
  for (int k = 0; k < layout.size(); ++k) {
    const auto& f = layout.face(k);
    double rho_face = f.is_u ? 0.5 * (rho_(f.i - 1, f.j) + rho_(f.i, f.j))
                             : 0.5 * (rho_(f.i, f.j - 1) + rho_(f.i, f.j));
    rho_m_[k] = rho_face * layout.face_volume()[k];
  }
}

void Simulation::add_surface_tension(VelocityField& accel) {
  VelocityField& force = surface_force_;
  if (!fluid_->surface_force(force)) return;
  const VelocityLayout& layout = ops_.layout();
  for (int k = 0; k < layout.size(); ++k) {
    const auto& f = layout.face(k);
    double per_mass = layout.face_volume()[k] / rho_m_[k];
    if (f.is_u)
      accel.u(f.i, f.j) += force.u(f.i, f.j) * per_mass;
    else
      accel.v(f.i, f.j) += force.v(f.i, f.j) * per_mass;
  }
}

void Simulation::update_properties() {
  update_face_masses();
  inv_rho_m_ = rho_m_.cwiseInverse();
  weights_ = ops_.strain_weights(mu_, viscous_.form());
  wall_term_.resize(0);
  viscous_.set_operator(ops_.viscous_matrix_fast(weights_, viscous_.form()));
  poisson_.set_matrix(ops_.projection_matrix_fast(inv_rho_m_));
}

StableDtTerms Simulation::stable_dt_terms() const {
  // The state these terms read (u, t, the solid) changes only in a step, so the terms of
  // the current step are computed once, though next_dt, the run loop and step all ask.
  if (dt_terms_ && dt_terms_->first == steps_) return dt_terms_->second;
  const double inf = std::numeric_limits<double>::infinity();
  StableDtTerms terms{inf, inf, fluid_->max_stable_dt(), inf, solid_->max_stable_dt(rho_)};
  terms.advection = advection_->max_stable_dt(vel_, bc_.max_wall_speed(t_));
  if (fluid_->has_interfaces()) {
    double umax = std::max(vel_.u.max_abs(), vel_.v.max_abs());
    terms.interfaces = umax > 0 ? grid_.min_spacing() / (2.0 * umax) : (std::isnan(umax) ? 0.0 : inf);
  }
  double fmax = 0;
  for (const auto& f : forces_) fmax = std::max(fmax, f->max_magnitude(grid_, t_));
  if (fmax > 0) terms.body_force = std::sqrt(2.0 * grid_.min_spacing() / fmax);
  dt_terms_.emplace(steps_, terms);
  return terms;
}

double Simulation::next_dt() {
  double dt;
  if (scene_.dt_fixed) {
    dt = *scene_.dt_fixed;
  } else {
    double stable = scene_.cfl * stable_dt_terms().min();
    double cap = scene_.dt_max > 0 ? scene_.dt_max : std::numeric_limits<double>::infinity();
    double upper = std::min(stable, cap);
    if (dt_current_ <= 0 || dt_current_ > upper || dt_current_ < 0.5 * upper)
      dt_current_ = std::min(0.9 * stable, cap);
    dt = dt_current_;
  }
  double left = scene_.t_end - t_;
  if (dt > left || left - dt < 1e-9 * dt) dt = left;
  return dt;
}

const Vector& Simulation::wall_term(double dt, double theta) {
  // S^T W ((1 - theta) b^n + theta b^{n+1}); recomputed only when the walls move in
  // time, W changed, or theta changed.
  if (bc_.time_dependent() || wall_term_.size() == 0 || theta != wall_theta_) {
    Vector next = ops_.strain_offset(t_ + dt, viscous_.form());
    const SparseMatrix& strain = ops_.strain(viscous_.form());
    wall_term_ = strain.transpose() * weights_.cwiseProduct((1.0 - theta) * strain_offset_now_ + theta * next);
    strain_offset_now_ = std::move(next);
    wall_theta_ = theta;
  }
  return wall_term_;
}

void Simulation::compute_forces(double t, VelocityField& accel, PhaseTimes* times) const {
  accel.u.fill(0.0);
  accel.v.fill(0.0);
  PhaseTimes unused{};
  PhaseTimes& slots = times ? *times : unused;
  {
    ScopedPhase timer(slots, Phase::forces, declared_);
    for (const auto& f : forces_) f->add(grid_, t, accel);
  }
  {
    ScopedPhase timer(slots, Phase::coupling, declared_);
    solid_->add_coupling_force(FluidState{grid_, vel_, p_, rho_, t_}, accel);
  }
}

void Simulation::project(Vector& U, double dt, bool update_pressure, double rotational) {
  Vector rhs = -(ops_.divergence() * U) / dt;
  Vector phi = Vector::Zero(rhs.size());
  poisson_.solve(rhs, phi);
  U += dt * inv_rho_m_.cwiseProduct(ops_.divergence().transpose() * phi);
  if (update_pressure)
    for (int j = 0; j < grid_.ny; ++j)
      for (int i = 0; i < grid_.nx; ++i) {
        int c = j * grid_.nx + i;
        double div_star = -dt * rhs[c] / grid_.cell_volume(i);
        p_(i, j) += phi[c] - rotational * mu_(i, j) * div_star;
      }
}

void Simulation::set_prescribed_faces(double t) {
  const auto& f = *scene_.prescribed_velocity;
  for (int j = 0; j < vel_.u.nj(); ++j)
    for (int i = 0; i < vel_.u.ni(); ++i) vel_.u(i, j) = f[0](grid_.x_node(i), grid_.y_cell(j), t);
  for (int j = 0; j < vel_.v.nj(); ++j)
    for (int i = 0; i < vel_.v.ni(); ++i) vel_.v(i, j) = f[1](grid_.x_cell(i), grid_.y_node(j), t);
  bc_.fill_ghosts(vel_, t);
}

StepRecord Simulation::step_prescribed(double dt) {
  StepRecord rec;
  {
    ScopedPhase timer(rec.phase_s, Phase::interfaces, declared_);
    fluid_->advance([&](double t, CellField& uc, CellField& vc) { prescribed_cell_velocity(t, uc, vc); }, t_, dt);
  }
  if (solid_->present()) {  // the solid moves with the midpoint velocity, set on the faces for it alone
    ScopedPhase timer(rec.phase_s, Phase::solid);
    set_prescribed_faces(t_ + 0.5 * dt);
    solid_->advance(FluidState{grid_, vel_, p_, rho_, t_}, dt);
  }
  t_ += dt;
  ++steps_;
  {
    ScopedPhase timer(rec.phase_s, Phase::diagnostics);
    set_prescribed_faces(t_);
    rec.t = t_;
    rec.dt = dt;
    rec.max_velocity = std::max(vel_.u.max_abs(), vel_.v.max_abs());
    rec.kinetic_energy = kinetic_energy();
    rec.region_volumes = fluid_->region_volumes();
    rec.solid = solid_->step_figures();
  }
  return rec;
}

void Simulation::prescribed_cell_velocity(double t, CellField& uc, CellField& vc) {
  const auto& f = *scene_.prescribed_velocity;
  const bool steady = !f[0].uses_time() && !f[1].uses_time();
  if (steady && !prescribed_cells_.empty()) {  // a steady field is evaluated once
    uc = prescribed_cells_[0];
    vc = prescribed_cells_[1];
    return;
  }
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) {
      uc(i, j) = f[0](grid_.x_cell(i), grid_.y_cell(j), t);
      vc(i, j) = f[1](grid_.x_cell(i), grid_.y_cell(j), t);
    }
  if (steady) prescribed_cells_ = {uc, vc};
}

StepRecord Simulation::step(double dt) {
  const double dt_stable = stable_dt_terms().min();
  StepRecord rec = prescribed() ? step_prescribed(dt) : step_flow(dt);
  rec.dt_stable = dt_stable;
  return rec;
}

StepRecord Simulation::step_flow(double dt) {
  StepRecord rec;
  compute_forces(t_ + 0.5 * dt, accel_, &rec.phase_s);
  {  // with u^n over the whole step (the SLS paper's sub-step 3)
    ScopedPhase timer(rec.phase_s, Phase::interfaces, declared_);
    fluid_->advance([&](double, CellField& uc, CellField& vc) { cell_velocity(grid_, vel_, uc, vc); }, t_, dt);
  }
  {
    ScopedPhase timer(rec.phase_s, Phase::solid, declared_);
    solid_->advance(FluidState{grid_, vel_, p_, rho_, t_}, dt);
  }
  if (fluid_->properties_change()) {  // moving interfaces: rho, mu and the matrices at n+1/2
    ScopedPhase timer(rec.phase_s, Phase::properties);
    update_properties();
  }
  {  // of the moved interfaces, per unit mass of the faces' n+1/2 densities
    ScopedPhase timer(rec.phase_s, Phase::forces, declared_);
    add_surface_tension(accel_);
  }
  {
    ScopedPhase timer(rec.phase_s, Phase::advection, declared_);
    advection_->subtract_extrapolated(vel_, accel_);
  }
  // Crank-Nicolson (theta = 1/2), after `startup_steps` backward-Euler steps (theta = 1).
  const double theta = steps_ < startup_steps || scene_.viscous_scheme == "backward_euler" ? 1.0 : 0.5;
  const VelocityLayout& layout = ops_.layout();
  Vector U_old, U;
  {
    ScopedPhase timer(rec.phase_s, Phase::viscous);
    layout.gather(vel_, U_old);
    U = predict_velocity(U_old, dt, theta, rec.viscous_iterations);
  }
  {
    ScopedPhase timer(rec.phase_s, Phase::projection);
    project(U, dt, true, theta);
    layout.scatter(U, vel_);
    t_ += dt;
    ++steps_;
    bc_.fill_ghosts(vel_, t_);
  }
  {
    ScopedPhase timer(rec.phase_s, Phase::diagnostics);
    rec.t = t_;
    rec.dt = dt;
    rec.steady_residual = (U - U_old).lpNorm<Eigen::Infinity>() / dt;
    rec.max_velocity = std::max(vel_.u.max_abs(), vel_.v.max_abs());
    rec.kinetic_energy = 0.5 * rho_m_.dot(U.cwiseProduct(U));
    rec.region_volumes = fluid_->region_volumes();
    rec.solid = solid_->step_figures();
  }
  return rec;
}

Vector Simulation::predict_velocity(const Vector& U_old, double dt, double theta, int& iterations) {
  const VelocityLayout& layout = ops_.layout();
  Vector F;
  layout.gather(accel_, F);
  Vector rhs = rho_m_.cwiseProduct(U_old / dt + F) - (1.0 - theta) * (viscous_.viscous_operator() * U_old) -
               wall_term(dt, theta);
  Vector p_now(grid_.cell_count());
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) p_now[j * grid_.nx + i] = p_(i, j);
  rhs += ops_.divergence().transpose() * p_now;  // -M G p^{n-1/2}
  Vector U = U_old;
  iterations = viscous_.solve(rho_m_, dt, theta, rhs, U);
  return U;
}

double Simulation::kinetic_energy() const {
  Vector U;
  ops_.layout().gather(vel_, U);
  return 0.5 * rho_m_.dot(U.cwiseProduct(U));
}

}  // namespace fsiv
