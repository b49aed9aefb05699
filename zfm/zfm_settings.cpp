#include "zfm_settings.hpp"

#include <memory>

#include "scene_table.hpp"

namespace fsiv {

SolidSettingsPtr read_zfm_settings(SceneTable& t, const Scene&) {
  auto s = std::make_shared<ZfmSettings>();
  s->mesh_size = t.number("mesh_size", 0.5);
  if (!(s->mesh_size >= 0.25 && s->mesh_size <= 8)) t.fail("mesh_size", "must be in [0.25, 8] fluid spacings");
  s->min_angle = t.number("mesh_min_angle", 20.0);
  if (!(s->min_angle > 0 && s->min_angle <= 30))
    t.fail("mesh_min_angle", "must be in (0, 30] degrees (the mesher's guaranteed range)");
  s->volume_correction = t.boolean("volume_correction", true);
  s->remesh = t.boolean("remesh", true);
  s->remesh_quality = t.number("remesh_quality", 0.3);
  if (!(s->remesh_quality > 0 && s->remesh_quality < 1)) t.fail("remesh_quality", "must be in (0, 1)");
  s->fold_stretch = t.number("fold_stretch", 20.0);
  if (!(s->fold_stretch == 0 || (s->fold_stretch > 1 && s->fold_stretch < 100)))
    t.fail("fold_stretch", "must be 0 (off) or in (1, 100): 100 stops the run (a torn solid)");
  if (t.has("velocity_extension"))
    t.fail("velocity_extension", "is gone: ZFM's boundary nodes read the velocity extended from phi_s < 0, as "
                                 "\"interface\" did; \"core\" let the stiff wall's vibration grow (zfm/README.md)");
  s->transfer = t.choice("transfer", {"stress", "spread"}, "spread");
  return s;
}

SolidSettingsPtr read_zfm_body_settings(SceneTable& b, const Scene&, const SolidSettings& solid) {
  // Fitted 3 or 5 cells out, beyond the 3-cell extension, the nodes read the fluid's
  // shear and the cavity wall crept; with the paper's stress transfer ZFM does not fit
  // by default (zfm/README.md).
  const auto& zfm = dynamic_cast<const ZfmSettings&>(solid);
  auto s = std::make_shared<ZfmBodySettings>();
  s->divergence_free_outside = b.number("divergence_free_outside", zfm.transfer == "spread" ? 2.0 : 0.0);
  if (!(s->divergence_free_outside == 0 || (s->divergence_free_outside >= 1 && s->divergence_free_outside <= 2)))
    b.fail("divergence_free_outside", "must be 0 (off) or in [1, 2] (cells outside the interface; ZFM extends 3)");
  return s;
}

}  // namespace fsiv
