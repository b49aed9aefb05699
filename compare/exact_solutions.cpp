#include "exact_solutions.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "couette_sandwich.hpp"
#include "expression.hpp"

namespace fsiv {

namespace {

double number_at(const toml::table& t, const std::string& path, const std::string& solution) {
  std::optional<double> v = t.at_path(path).value<double>();
  if (!v) throw std::invalid_argument("the exact solution '" + solution + "' needs the scene key " + path);
  return *v;
}

toml::table parse_scene(const std::string& scene_toml) {
  try {
    return toml::parse(scene_toml);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument("the run's scene does not parse: " + std::string(e.description()));
  }
}

void only_fields(const std::string& solution, const std::string& field, std::initializer_list<const char*> fields) {
  for (const char* f : fields)
    if (field == f) return;
  std::string list;
  for (const char* f : fields) list += (list.empty() ? "" : ", ") + std::string(f);
  throw std::invalid_argument("the exact solution '" + solution + "' gives " + list + ", not '" + field + "'");
}

}  // namespace

const std::vector<std::string>& named_exact_solutions() {
  static const std::vector<std::string> names{"couette_sandwich", "taylor_green", "axisym_manufactured",
                                               "disk_twist"};
  return names;
}

ExactField exact_solution(const std::string& spec, const std::string& field, const std::string& scene_toml) {
  if (spec == "couette_sandwich" || spec == "taylor_green") {
    const toml::table scene = parse_scene(scene_toml);
    const double rho = number_at(scene, "fluids[0].density", spec), mu = number_at(scene, "fluids[0].viscosity", spec);
    if (spec == "taylor_green") {
      only_fields(spec, field, {"u", "v", "p"});
      const double nu = mu / rho;
      if (field == "u") return [nu](double x, double y, double t) { return -std::cos(x) * std::sin(y) * std::exp(-2 * nu * t); };
      if (field == "v") return [nu](double x, double y, double t) { return std::sin(x) * std::cos(y) * std::exp(-2 * nu * t); };
      return [nu](double x, double y, double t) {
        return -(std::cos(2 * x) + std::cos(2 * y)) * std::exp(-4 * nu * t) / 4;
      };
    }
    only_fields(spec, field, {"u", "v", "solid_phi_s"});
    if (field == "v") return [](double, double, double) { return 0.0; };
    if (field == "solid_phi_s") return [](double, double y, double) { return y - CouetteSandwich{}.Ls; };
    auto c = std::make_shared<CouetteSandwich>();
    c->rho = rho;
    c->mu_f = mu;
    c->eta_s = mu;
    c->G = number_at(scene, "solid.bodies[0].shear_modulus", spec);
    const double top = scene.at_path("domain.y[1]").value<double>().value_or(1.0);
    c->Lf = top - c->Ls;
    return [c](double, double y, double t) { return c->velocity(y, t); };
  }
  if (spec == "axisym_manufactured") {
    only_fields(spec, field, {"u", "v", "p"});
    if (field == "u")
      return [](double r, double z, double t) {
        return -2 * M_PI * r * (1 - r * r) * std::exp(-t) * std::sin(M_PI * z) * std::cos(M_PI * z);
      };
    if (field == "v")
      return [](double r, double z, double t) { return (2 - 4 * r * r) * std::exp(-t) * std::pow(std::sin(M_PI * z), 2); };
    return [](double, double, double) { return 0.0; };
  }
  if (spec == "disk_twist") {
    // p: a back-end's isotropic stress part moves into it.
    only_fields(spec, field, {"u", "v", "material_x", "material_y", "solid_phi_s"});
    const toml::table scene = parse_scene(scene_toml);
    const std::pair<const char*, double> derived_for[] = {
        {"fluids[0].density", 1.0}, {"fluids[0].viscosity", 0.01}, {"solid.bodies[0].shear_modulus", 1.0}};
    for (const auto& [key, value] : derived_for)
      if (std::fabs(number_at(scene, key, spec) - value) > 1e-12 * value)
        throw std::invalid_argument(fmt::format("the exact solution 'disk_twist' holds for its scene's forcing, derived "
                                                "with {} = {} (the run has {})", key, value,
                                                number_at(scene, key, spec)));
    // theta_t = A omega sin(omega t) q^3, q = 1 - r^2 / R^2 inside the disk, 0 outside.
    constexpr double a = 0.1, omega = 2 * M_PI, radius = 0.3, cx = 0.5, cy = 0.5;
    const auto turn_rate = [=](double x, double y, double t) {
      const double q = 1 - ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (radius * radius);
      return q > 0 ? a * omega * std::sin(omega * t) * q * q * q : 0.0;
    };
    if (field == "material_x" || field == "material_y") {
      // The rest position (X0, Y0) turned by theta(|X0 - c|, t) about the centre.
      const bool along_x = field == "material_x";
      return [=](double x0, double y0, double t) {
        const double q = 1 - ((x0 - cx) * (x0 - cx) + (y0 - cy) * (y0 - cy)) / (radius * radius);
        const double theta = q > 0 ? a * (1 - std::cos(omega * t)) * q * q * q : 0.0;
        const double c = std::cos(theta), s = std::sin(theta);
        return along_x ? cx + c * (x0 - cx) - s * (y0 - cy) : cy + s * (x0 - cx) + c * (y0 - cy);
      };
    }
    if (field == "solid_phi_s") return [=](double x, double y, double) { return std::hypot(x - cx, y - cy) - radius; };
    if (field == "u") return [=](double x, double y, double t) { return -turn_rate(x, y, t) * (y - cy); };
    return [=](double x, double y, double t) { return turn_rate(x, y, t) * (x - cx); };
  }
  auto e = std::make_shared<Expression>(spec);
  return [e](double x, double y, double t) { return (*e)(x, y, t); };
}

}  // namespace fsiv
