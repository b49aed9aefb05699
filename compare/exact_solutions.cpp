#include "exact_solutions.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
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

void only_fields(const std::string& solution, const std::string& field, std::initializer_list<const char*> fields) {
  for (const char* f : fields)
    if (field == f) return;
  std::string list;
  for (const char* f : fields) list += (list.empty() ? "" : ", ") + std::string(f);
  throw std::invalid_argument("the exact solution '" + solution + "' gives " + list + ", not '" + field + "'");
}

}  // namespace

const std::vector<std::string>& named_exact_solutions() {
  static const std::vector<std::string> names{"couette_sandwich", "taylor_green", "axisym_manufactured"};
  return names;
}

ExactField exact_solution(const std::string& spec, const std::string& field, const std::string& scene_toml) {
  if (spec == "couette_sandwich" || spec == "taylor_green") {
    toml::table scene;
    try {
      scene = toml::parse(scene_toml);
    } catch (const toml::parse_error& e) {
      throw std::invalid_argument("the run's scene does not parse: " + std::string(e.description()));
    }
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
    only_fields(spec, field, {"u", "v"});
    if (field == "v") return [](double, double, double) { return 0.0; };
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
  auto e = std::make_shared<Expression>(spec);
  return [e](double x, double y, double t) { return (*e)(x, y, t); };
}

}  // namespace fsiv
