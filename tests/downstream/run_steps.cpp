// run_steps SCENE BACKEND STEPS: steps a scene with the installed libraries and prints
// the kinetic energy as `fsiv run` prints it, so the two can be compared.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "scene.hpp"
#include "simulation.hpp"
#include "sls_solid.hpp"
#include "zfm_solid.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: run_steps SCENE sls|zfm STEPS\n");
    return 2;
  }
  const fsiv::Scene scene = fsiv::load_scene(argv[1]);
  const std::string backend = argv[2];
  std::unique_ptr<fsiv::SolidModel> solid;
  if (backend == "sls") solid = std::make_unique<fsiv::SlsSolid>(scene);
  else solid = std::make_unique<fsiv::ZfmSolid>(scene);
  fsiv::Simulation sim(scene, std::move(solid));
  for (int k = 0, n = std::atoi(argv[3]); k < n; ++k) sim.step(sim.next_dt());
  std::printf("kinetic energy %.6g\n", sim.kinetic_energy());
  return 0;
}
