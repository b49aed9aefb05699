#include "solid_factory.hpp"

#include "sls_settings.hpp"
#include "sls_solid.hpp"
#include "zfm_settings.hpp"
#include "zfm_solid.hpp"

namespace fsiv {

const std::vector<SolidBackend>& solid_backends() {
  static const std::vector<SolidBackend> backends{
      {{"sls", read_sls_settings, read_sls_body_settings},
       [](const Scene& sc) { return std::make_unique<SlsSolid>(sc); },
       {}},
      {{"zfm", read_zfm_settings, read_zfm_body_settings},
       [](const Scene& sc) { return std::make_unique<ZfmSolid>(sc); },
       ZfmSolid::extra_series()}};
  return backends;
}

const SolidBackend* find_solid_backend(const std::string& name) {
  for (const SolidBackend& b : solid_backends())
    if (b.name() == name) return &b;
  return nullptr;
}

const SolidSettingsReaders& solid_settings_readers() {
  static const SolidSettingsReaders readers = [] {
    SolidSettingsReaders r;
    for (const SolidBackend& b : solid_backends()) r.push_back(b.settings);
    return r;
  }();
  return readers;
}

std::vector<std::string> built_solid_backends() {
  std::vector<std::string> names{"none"};
  for (const SolidBackend& b : solid_backends()) names.push_back(b.name());
  return names;
}

std::string built_solid_backend_list() {
  std::string list;
  for (const auto& b : built_solid_backends()) list += (list.empty() ? "" : ", ") + b;
  return list;
}

std::unique_ptr<SolidModel> make_solid(const Scene& scene) {
  if (scene.solid_backend == "none") return std::make_unique<NoSolid>();
  if (const SolidBackend* b = find_solid_backend(scene.solid_backend)) return b->make(scene);
  throw SceneError(scene.file, 0, "solid.backend",
                   "the '" + scene.solid_backend + "' back-end is not in this build; built: " + built_solid_backend_list());
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  return load_scene(path, overrides, solid_settings_readers());
}

Scene load_scene_text(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  return load_scene_text(text, path, overrides, solid_settings_readers());
}

Scene parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  return parse_scene(text, name, overrides, solid_settings_readers());
}

}  // namespace fsiv
