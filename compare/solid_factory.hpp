#pragma once
/// \file solid_factory.hpp
/// Picks the solid back-end a scene names (solid.backend). The only place that knows
/// every back-end, so common/ never includes sls/ or zfm/.
#include <memory>
#include <string>
#include <vector>

#include "scene.hpp"
#include "solid_model.hpp"

namespace fsiv {

/// Back-ends this build can construct.
std::vector<std::string> built_solid_backends();
/// The same, comma-separated, for messages.
std::string built_solid_backend_list();
/// Throws SceneError (key solid.backend) for a back-end this build lacks.
std::unique_ptr<SolidModel> make_solid(const Scene& scene);

}  // namespace fsiv
