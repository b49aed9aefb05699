#include "fluid_model.hpp"

#include <cmath>

#include "restart_state.hpp"

namespace fsiv {

double smoothed_heaviside(double phi, double eps) {
  if (phi < -eps) return 0.0;
  if (phi > eps) return 1.0;
  return 0.5 + phi / (2.0 * eps) + std::sin(M_PI * phi / eps) / (2.0 * M_PI);
}

double smoothed_delta(double phi, double eps) {
  if (std::fabs(phi) > eps) return 0.0;
  return 1.0 / (2.0 * eps) + std::cos(M_PI * phi / eps) / (2.0 * eps);
}

void SingleFluid::properties(CellField& rho, CellField& mu) const {
  rho.fill(rho_);
  mu.fill(mu_);
}

FluidLayers::FluidLayers(const Grid& grid, const BoundaryConditions& bc, const std::vector<FluidSpec>& fluids,
                         InterfaceSettings settings)
    : grid_(grid), tools_(grid, bc), fluids_(fluids), settings_(settings) {
  for (size_t k = 1; k < fluids.size(); ++k) {
    CellField phi(grid);
    const Shape& region = *fluids[k].region;
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i) phi(i, j) = region.distance(grid.x_cell(i), grid.y_cell(j));
    bc.fill_ghosts(phi);
    phi_.push_back(phi);
    phi_old_.push_back(std::move(phi));
  }
}

void FluidLayers::properties(CellField& rho, CellField& mu) const {
  const double eps = settings_.half_width;
  for (int j = 0; j < grid_.ny; ++j)
    for (int i = 0; i < grid_.nx; ++i) {
      double w0 = 1.0, sum_w = 0.0, sum_rho = 0.0, sum_mu = 0.0;
      for (size_t k = 0; k < phi_.size(); ++k) {
        double h = smoothed_heaviside(0.5 * (phi_[k](i, j) + phi_old_[k](i, j)), eps);  // eq. (26)
        w0 *= h;
        double w = 1.0 - h;
        sum_w += w;
        sum_rho += w * fluids_[k + 1].density;
        sum_mu += w * fluids_[k + 1].viscosity;
      }
      sum_w += w0;
      sum_rho += w0 * fluids_[0].density;
      sum_mu += w0 * fluids_[0].viscosity;
      rho(i, j) = sum_rho / sum_w;
      mu(i, j) = sum_mu / sum_w;
    }
}

bool FluidLayers::uniform_viscosity() const {
  for (const auto& f : fluids_)
    if (f.viscosity != fluids_[0].viscosity) return false;
  return true;
}

void FluidLayers::advance(const LevelSetTools::VelocityAt& velocity, double t, double dt) {
  ++steps_;
  for (size_t k = 0; k < phi_.size(); ++k) {
    phi_old_[k] = phi_[k];
    tools_.advect(phi_[k], velocity, t, dt);
    if (settings_.reinit_every > 0 && steps_ % settings_.reinit_every == 0 &&
        (settings_.reinit_tolerance <= 0 ||
         tools_.distance_defect(phi_[k], settings_.half_width) > settings_.reinit_tolerance)) {
      tools_.reinitialize(phi_[k], settings_.reinit_iterations, settings_.subcell_fix);
      ++reinitializations_;
    }
  }
}

bool FluidLayers::surface_force(VelocityField& force) const {
  force.u.fill(0.0);
  force.v.fill(0.0);
  const double eps = settings_.half_width;
  CellField kappa(grid_), h(grid_);
  for (size_t k = 0; k < phi_.size(); ++k) {
    double sigma = fluids_[k + 1].surface_tension;
    if (sigma == 0.0) continue;
    tools_.curvature(phi_[k], kappa, settings_.curvature_at_interface);
    for (int j = -CellField::ghost; j < grid_.ny + CellField::ghost; ++j)
      for (int i = -CellField::ghost; i < grid_.nx + CellField::ghost; ++i) h(i, j) = smoothed_heaviside(phi_[k](i, j), eps);
    for (int j = 0; j < force.u.nj(); ++j)
      for (int i = 0; i < force.u.ni(); ++i) {
        double dh = h(i, j) - h(i - 1, j);
        if (dh != 0.0) force.u(i, j) -= sigma * 0.5 * (kappa(i - 1, j) + kappa(i, j)) * dh / grid_.dx;
      }
    for (int j = 0; j < force.v.nj(); ++j)
      for (int i = 0; i < force.v.ni(); ++i) {
        double dh = h(i, j) - h(i, j - 1);
        if (dh != 0.0) force.v(i, j) -= sigma * 0.5 * (kappa(i, j - 1) + kappa(i, j)) * dh / grid_.dy;
      }
  }
  return true;
}

double FluidLayers::max_stable_dt() const {
  double dt = std::numeric_limits<double>::infinity();
  double h = grid_.min_spacing();
  for (size_t k = 1; k < fluids_.size(); ++k) {
    double sigma = fluids_[k].surface_tension;
    if (sigma > 0)
      dt = std::min(dt, std::sqrt((fluids_[k].density + fluids_[0].density) * h * h * h / (8.0 * M_PI * sigma)));
  }
  return dt;
}

std::vector<std::string> FluidLayers::region_names() const {
  std::vector<std::string> names;
  for (size_t k = 1; k < fluids_.size(); ++k) names.push_back(fluids_[k].name);
  return names;
}

std::vector<double> FluidLayers::region_volumes() const {
  std::vector<double> v;
  for (const auto& phi : phi_) v.push_back(tools_.enclosed_volume(phi, settings_.half_width));
  return v;
}

void FluidLayers::write(Hdf5Group& snapshot) const {
  for (size_t k = 0; k < phi_.size(); ++k) {
    const std::string& name = fluids_[k + 1].name;
    snapshot.write("phi_" + name, phi_[k].interior(), {static_cast<hsize_t>(grid_.ny), static_cast<hsize_t>(grid_.nx)});
    // Zero contour: rows (x, y), one NaN row between polylines; closed ones repeat their start.
    std::vector<double> xy;
    for (const Polyline& line : zero_contours(grid_, phi_[k])) {
      if (!xy.empty()) xy.insert(xy.end(), {std::nan(""), std::nan("")});
      for (size_t p = 0; p < line.x.size(); ++p) xy.insert(xy.end(), {line.x[p], line.y[p]});
      if (line.closed && !line.x.empty()) xy.insert(xy.end(), {line.x[0], line.y[0]});
    }
    snapshot.write("contour_" + name, xy, {static_cast<hsize_t>(xy.size() / 2), 2});
  }
}

std::unique_ptr<FluidModel> make_fluid_model(const Scene& scene, const BoundaryConditions& bc) {
  if (scene.fluids.size() == 1) return std::make_unique<SingleFluid>(scene.fluids[0]);
  return std::make_unique<FluidLayers>(scene.grid, bc, scene.fluids,
                                       InterfaceSettings{scene.interface_half_width, scene.reinit_every,
                                                         scene.reinit_iterations, scene.subcell_fix,
                                                         scene.reinit_tolerance, scene.curvature == "zero_contour"});
}

void FluidLayers::write_state(Hdf5Group& state) const {
  Hdf5Group g = state.create_group("fluid");
  for (size_t k = 0; k < phi_.size(); ++k) {
    write_state_field(g, "phi_" + std::to_string(k), phi_[k]);
    write_state_field(g, "phi_old_" + std::to_string(k), phi_old_[k]);
  }
  g.set_attribute("steps", static_cast<double>(steps_));
  g.set_attribute("reinitializations", static_cast<double>(reinitializations_));
}

void FluidLayers::read_state(const Hdf5Group& state) {
  if (!state.has("fluid")) throw RestartError("the restart state has no fluid interfaces: it is of another scene");
  Hdf5Group g = state.open_group("fluid");
  for (size_t k = 0; k < phi_.size(); ++k) {
    read_state_field(g, "phi_" + std::to_string(k), phi_[k]);
    read_state_field(g, "phi_old_" + std::to_string(k), phi_old_[k]);
  }
  steps_ = static_cast<long>(read_state_number(g, "steps"));
  reinitializations_ = static_cast<long>(read_state_number(g, "reinitializations"));
}

}  // namespace fsiv
