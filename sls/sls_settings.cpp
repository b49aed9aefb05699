#include "sls_settings.hpp"

#include <memory>

#include "scene_table.hpp"

namespace fsiv {

SolidSettingsPtr read_sls_settings(SceneTable&, const Scene&) { return std::make_shared<SlsSettings>(); }

SolidSettingsPtr read_sls_body_settings(SceneTable& b, const Scene&, const SolidSettings&) {
  auto s = std::make_shared<SlsBodySettings>();
  s->reference_refinement = static_cast<int>(b.integer("reference_refinement", 4));
  if (s->reference_refinement < 1) b.fail("reference_refinement", "must be >= 1");
  s->band_cells = static_cast<int>(b.integer("band_cells", 20));
  if (s->band_cells < 2) b.fail("band_cells", "must be >= 2");
  s->extend_from = b.choice("extend_from", {"interface", "core"}, "interface");
  s->tracked_outside = b.number("tracked_outside", 0.7);
  if (!(s->tracked_outside >= 0 && s->tracked_outside <= 0.5 * s->band_cells))
    b.fail("tracked_outside", "must be in [0, band_cells / 2] (cells outside the interface)");
  // The fit must stay inside the band the velocity is extended over.
  s->divergence_free_outside = b.number("divergence_free_outside", 5.0);
  if (!(s->divergence_free_outside == 0 || (s->divergence_free_outside >= 1 && s->divergence_free_outside <= s->band_cells)))
    b.fail("divergence_free_outside", "must be 0 (off) or in [1, band_cells] (cells outside the interface)");
  s->volume_correction = b.boolean("volume_correction", true);
  return s;
}

}  // namespace fsiv
