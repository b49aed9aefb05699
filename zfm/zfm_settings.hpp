#pragma once
/// \file zfm_settings.hpp
/// ZFM's own scene keys (solid_settings.hpp): its mesh and the mesh's upkeep in
/// [solid.zfm], and per body `zfm = { ... }`. Their meaning and the measured reasons for
/// their defaults are in zfm/README.md.
#include <string>

#include "solid_settings.hpp"

namespace fsiv {

struct ZfmSettings final : SolidSettings {
  double mesh_size = 0.5;         ///< target element size, in fluid spacings
  double min_angle = 20.0;        ///< degrees, the mesher's minimum-angle bound (<= 30)
  bool volume_correction = true;  ///< minimize ||det A - 1||_2 after each advance
  bool remesh = true;             ///< re-mesh when quality falls below remesh_quality
  double remesh_quality = 0.3;    ///< 4 sqrt(3) area / sum of squared edges (1: equilateral)
  /// After a re-mesh, the reference positions of the nodes of an element inverted or
  /// stretched more than this against its transferred reference (the old mesh folded) are
  /// smoothed (smooth_folded_reference, mesh_generation.hpp); 0: never
  double fold_stretch = 20.0;
  /// How the solid's stress reaches the fluid: "spread" (default), the elements' nodal
  /// forces spread with the weights of the node velocity's interpolation, its adjoint
  /// (force_spreading.hpp), or "stress", the paper's: the recovered nodal stress sampled
  /// at the cells and taken through div(chi sigma) (solid_coupling.hpp)
  std::string transfer = "spread";
};

struct ZfmBodySettings final : SolidSettings {
  /// In the cells with 0 <= phi_s < this * dx the nodes move with the divergence-free fit
  /// of the extended velocity (divergence_free_band.hpp; 0: the extension itself). At most
  /// 2: the velocity is extended 3 cells. Default 2 with transfer = "spread", 0 with "stress".
  double divergence_free_outside = 2.0;
};

SolidSettingsPtr read_zfm_settings(SceneTable& table, const Scene& scene);
SolidSettingsPtr read_zfm_body_settings(SceneTable& table, const Scene& scene, const SolidSettings& solid);

}  // namespace fsiv
