// run_steps SCENE BACKEND STEPS: steps a scene with the installed libraries and prints
// the kinetic energy as `fsiv run` prints it, so the two can be compared.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "scene.hpp"
#include "solid_factory.hpp"
#include "simulation.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: run_steps SCENE sls|zfm STEPS\n");
    return 2;
  }
  const std::string backend = argv[2];
  const fsiv::Scene scene = fsiv::load_scene(argv[1], {"solid.backend=" + backend});
  fsiv::Simulation sim(scene, fsiv::make_solid(scene));
  for (int k = 0, n = std::atoi(argv[3]); k < n; ++k) sim.step(sim.next_dt());
  std::printf("kinetic energy %.6g\n", sim.kinetic_energy());
  return 0;
}
