#pragma once
/// \file solid_factory.hpp
/// The registry of solid back-ends: the one place that knows every back-end, so common/
/// never names one. An entry gives a back-end's name (solid.backend), the readers of its
/// own scene keys (solid_settings.hpp), its maker and the names of its extra series.
/// Scene reading, the gate files and `fsiv compare` draw on it; the load_scene functions
/// here are common/'s with this build's back-ends.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "scene.hpp"
#include "solid_model.hpp"

namespace fsiv {

struct SolidBackend {
  SolidSettingsReader settings;  ///< settings.backend is the name
  std::function<std::unique_ptr<SolidModel>(const Scene&)> make;
  /// SolidModel::extra_diagnostic_names of its solids (series "solid_<name>")
  std::vector<std::string> extra_series;
  const std::string& name() const { return settings.backend; }
};

/// The solid back-ends of this build, in the order `fsiv compare` pairs them.
const std::vector<SolidBackend>& solid_backends();
/// The back-end named `name`, or nullptr.
const SolidBackend* find_solid_backend(const std::string& name);
/// Their settings readers, for common/'s scene reading.
const SolidSettingsReaders& solid_settings_readers();
/// "none" and the back-ends' names.
std::vector<std::string> built_solid_backends();
/// The same, comma-separated, for messages.
std::string built_solid_backend_list();
/// The scene's back-end (NoSolid for "none").
std::unique_ptr<SolidModel> make_solid(const Scene& scene);

/// common/'s scene reading (scene.hpp) with this build's back-ends. Throw SceneError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
Scene load_scene_text(const std::string& text, const std::string& path, const std::vector<std::string>& overrides = {});
Scene parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides = {});

}  // namespace fsiv
