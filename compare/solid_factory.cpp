#include "solid_factory.hpp"

#include "sls_solid.hpp"
#include "zfm_solid.hpp"

namespace fsiv {

std::vector<std::string> built_solid_backends() { return {"none", "sls", "zfm"}; }

std::string built_solid_backend_list() {
  std::string list;
  for (const auto& b : built_solid_backends()) list += (list.empty() ? "" : ", ") + b;
  return list;
}

std::unique_ptr<SolidModel> make_solid(const Scene& scene) {
  if (scene.solid_backend == "none") return std::make_unique<NoSolid>();
  if (scene.solid_backend == "sls") return std::make_unique<SlsSolid>(scene);
  if (scene.solid_backend == "zfm") return std::make_unique<ZfmSolid>(scene);
  throw SceneError(scene.file, 0, "solid.backend", "the '" + scene.solid_backend +
                                                       "' back-end is not in this build yet; built: " +
                                                       built_solid_backend_list());
}

}  // namespace fsiv
