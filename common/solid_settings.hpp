#pragma once
/// \file solid_settings.hpp
/// A solid back-end's own scene keys, read by the back-end, so that common/ reads a solid
/// scene without naming a back-end.
///
/// [solid] and each [[solid.bodies]] hold the keys every back-end reads (backend,
/// coupling; a body's name, region, shear_modulus), which scene.cpp reads. A back-end's
/// own keys sit in a table named after it: [solid.NAME] for the solid as a whole, and
/// NAME = { ... } in a body. Every back-end's tables are read and checked whichever
/// back-end runs, so a paired run of one scene finds a typo in either; the scene keeps the
/// running back-end's settings. A key of one back-end written where another's belong is
/// refused with a message naming its owner. The readers are listed by
/// compare/solid_factory (SolidBackend), the one place that knows every back-end.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace fsiv {

struct Scene;
class SceneTable;

/// A back-end's settings, of the solid ([solid.NAME]) or of one body (NAME = {...}).
struct SolidSettings {
  virtual ~SolidSettings() = default;
};
using SolidSettingsPtr = std::shared_ptr<const SolidSettings>;

/// The settings as the back-end's own type; a logic error when they are another's.
template <class T>
const T& settings_as(const SolidSettingsPtr& p) {
  const T* t = dynamic_cast<const T*>(p.get());
  if (!t) throw std::logic_error("solid settings of another back-end (or none) where a back-end reads its own");
  return *t;
}

/// How scene reading reaches one back-end's keys.
struct SolidSettingsReader {
  std::string backend;  ///< the solid.backend value, and the name of its tables
  /// Reads [solid.NAME] (an empty table when absent). `scene` holds what was read before
  /// the solid: the grid, the fluids, solid.backend.
  std::function<SolidSettingsPtr(SceneTable& table, const Scene& scene)> read_solid;
  /// Reads a body's NAME = {...} (an empty table when absent), given the solid's settings.
  std::function<SolidSettingsPtr(SceneTable& table, const Scene& scene, const SolidSettings& solid)> read_body;
};
using SolidSettingsReaders = std::vector<SolidSettingsReader>;

}  // namespace fsiv
