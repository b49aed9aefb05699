#include "solid_model.hpp"

#include <stdexcept>

namespace fsiv {

const std::vector<SolidFigure>& solid_figures() {
  using C = SolidColumn;
  using D = SolidDiagnostics;
  static const std::vector<SolidFigure> table{
      {C::volume, "solid_volume", &D::volume, "L^2 planar (per unit depth), L^3 axisymmetric"},
      {C::volume_change, "solid_volume_change", &D::volume_change, "1"},
      {C::volume_change_det, "solid_volume_change_det", &D::volume_change_det, "1"},
      {C::max_velocity_inside, "solid_max_velocity_inside", &D::max_velocity_inside, "L / T"},
      {C::max_stress, "solid_max_stress", &D::max_stress, "M L^-1 T^-2"},
      {C::elastic_energy, "solid_elastic_energy", &D::elastic_energy, "M L T^-2 planar (per unit depth), M L^2 T^-2 axisymmetric"},
      {C::max_displacement, "solid_max_displacement", &D::max_displacement, "L"},
      {C::max_stretch, "solid_max_stretch", &D::max_stretch, "1"}};
  static const bool ordered = [] {
    for (size_t k = 0; k < table.size(); ++k)
      if (static_cast<size_t>(table[k].column) != k) return false;
    return table.size() == static_cast<size_t>(C::count);
  }();
  if (!ordered) throw std::logic_error("solid_figures: the table is not in SolidColumn order");
  return table;
}

std::vector<double> SolidModel::step_figures() const {
  const SolidDiagnostics d = diagnostics(false);
  std::vector<double> r;
  for (const SolidFigure& f : solid_figures()) r.push_back(d.*f.member);
  r.insert(r.end(), d.extra.begin(), d.extra.end());
  return r;
}

}  // namespace fsiv
