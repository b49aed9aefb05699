#pragma once
/// \file sls_settings.hpp
/// SLS's own scene keys (solid_settings.hpp): none for the solid as a whole ([solid.sls]
/// is accepted empty), and per body `sls = { ... }`. Their meaning and the measured
/// reasons for their defaults are in sls/README.md.
#include <string>

#include "solid_settings.hpp"

namespace fsiv {

struct SlsSettings final : SolidSettings {};

struct SlsBodySettings final : SolidSettings {
  int reference_refinement = 4;  ///< phi0_s spacing = fluid spacing / this
  int band_cells = 20;           ///< extension band outside the solid, in cells
  /// where the velocity and the map are extended from (sls_solid.hpp): "core", the cells
  /// where the solid's fraction chi is 1 (phi_s < -eps); "interface", the velocity from
  /// phi_s < 0 and the map from phi_s < tracked_outside
  std::string extend_from = "interface";
  /// with extend_from = "interface": the map is extended from the cells with
  /// phi_s < this * dx, so the first cells outside keep their advected map (0: from the
  /// interface, the paper's rule)
  double tracked_outside = 0.7;
  /// in the cells with 0 <= phi_s < this * dx the map moves with the divergence-free fit
  /// of the extended velocity (divergence_free_band.hpp; 0: the extension itself)
  double divergence_free_outside = 5.0;
  /// after each step, move the interface along its normal (in the map) so that the
  /// enclosed volume equals the body's volume at t = 0 (false: the paper's method)
  bool volume_correction = true;
};

SolidSettingsPtr read_sls_settings(SceneTable& table, const Scene& scene);
SolidSettingsPtr read_sls_body_settings(SceneTable& table, const Scene& scene, const SolidSettings& solid);

}  // namespace fsiv
