#include "test_support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "catch.hpp"
#include "cli.hpp"
#include "couette_sandwich.hpp"
#include "solid_factory.hpp"

extern char** environ;

namespace fsiv::test {

std::string scene_path(const std::string& name) {
  return std::string(FSIV_SOURCE_DIR) + "/data/scenes/" + name + ".toml";
}

Scene scene(const std::string& name, const std::vector<std::string>& overrides) {
  return load_scene(scene_path(name), overrides);
}

void run_to_end(Simulation& sim) {
  while (sim.time() < sim.scene().t_end - 1e-12) sim.step(sim.next_dt());
}

RigidMotion rigid_motion(Simulation& sim) {
  RigidMotion m;
  while (sim.time() < sim.scene().t_end - 1e-12) {
    sim.step(sim.next_dt());
    SolidDiagnostics d = sim.solid().diagnostics(false);
    m.max_stress = std::max(m.max_stress, d.max_stress);
    m.max_drift = std::max(m.max_drift, std::fabs(d.volume_change));
    m.final_drift = d.volume_change;
  }
  return m;
}

RigidMotion rigid_rotation(const std::string& backend, int n) {
  Scene sc = scene("disk_rigid_rotation",
                   {"grid.nx=" + std::to_string(n), "grid.ny=" + std::to_string(n), "solid.backend=" + backend});
  Simulation sim(sc, make_solid(sc));
  RigidMotion m = rigid_motion(sim);
  std::printf("%s rigid rotation %d^2: max |sigma| / mu_s = %.3e, area drift %.3e\n", backend.c_str(), n, m.max_stress,
              m.final_drift);
  return m;
}

VelocityError velocity_error(const Simulation& sim, const VelocityFunction& u, const VelocityFunction& v) {
  const Grid& g = sim.grid();
  const BoundaryConditions& bc = sim.boundary();
  double sum = 0, volume = 0;
  VelocityError e;
  double t = sim.time();
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i <= g.nx; ++i) {
      if (!bc.u_is_unknown(i, j) || (bc.periodic_x() && i == g.nx)) continue;
      double d = sim.velocity().u(i, j) - u(g.x_node(i), g.y_cell(j), t);
      double w = g.radius(g.x_node(i)) * g.dx * g.dy;
      sum += w * d * d;
      volume += w;
      e.linf = std::max(e.linf, std::fabs(d));
    }
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      if (!bc.v_is_unknown(i, j) || (bc.periodic_y() && j == g.ny)) continue;
      double d = sim.velocity().v(i, j) - v(g.x_cell(i), g.y_node(j), t);
      double w = g.cell_volume(i);
      sum += w * d * d;
      volume += w;
      e.linf = std::max(e.linf, std::fabs(d));
    }
  e.l2 = std::sqrt(sum / volume);
  return e;
}

std::string num(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

double order(double e_coarse, double e_fine, double refinement) {
  return std::log(e_coarse / e_fine) / std::log(refinement);
}

std::string body_in_box_scene(const std::string& backend, bool axisymmetric) {
  const std::string centre = axisymmetric ? "[0.0, 0.5]" : "[0.5, 0.5]";
  return std::string(R"(
[domain]
x = [0.0, 1.0]
y = [0.0, 1.0]
)") + (axisymmetric ? "coordinates = \"axisymmetric\"\n" : "") + R"(
[grid]
nx = 64
ny = 64
[[fluids]]
density = 1.0
viscosity = 1.0
[boundary]
left = { type = ")" + (axisymmetric ? "axis" : "no_slip") + R"(" }
right = { type = "no_slip" }
bottom = { type = "no_slip" }
top = { type = "no_slip" }
[solid]
backend = ")" + backend + R"("
[[solid.bodies]]
region = { type = "disk", center = )" + centre + R"(, radius = 0.25 }
shear_modulus = 1.0
[time]
end = 1.0
)";
}

std::string capture(const std::vector<std::string>& args, int& code, std::string& err) {
  std::stringstream out, errs;
  auto* old_out = std::cout.rdbuf(out.rdbuf());
  auto* old_err = std::cerr.rdbuf(errs.rdbuf());
  code = cli_main(args);
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  err = errs.str();
  return out.str();
}

std::string scratch_dir(const std::string& name) {
  std::filesystem::path p = std::filesystem::current_path() / ("scratch_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

std::vector<double> couette_error_history(int cells, const std::string& backend, const std::vector<double>& times,
                                          double solid_thickness, const std::vector<std::string>& extra) {
  std::vector<std::string> set{"grid.ny=" + std::to_string(cells), "grid.nx=" + std::to_string(std::max(4, cells / 8)),
                               "solid.backend=" + backend,
                               "solid.bodies.0.region.point=[0.0, " + num(solid_thickness) + "]"};
  set.insert(set.end(), extra.begin(), extra.end());
  Scene sc = scene("couette_elastic_layer", set);
  Simulation sim(sc, make_solid(sc));
  CouetteSandwich exact;
  exact.Ls = solid_thickness;
  exact.Lf = 1.0 - solid_thickness;
  std::vector<double> err;
  for (double t_check : times) {
    while (sim.time() < t_check - 1e-12) sim.step(std::min(sim.next_dt(), t_check - sim.time()));
    double e = 0;
    for (int j = 0; j < sim.grid().ny; ++j)
      e = std::max(e, std::fabs(sim.velocity().u(0, j) - exact.velocity(sim.grid().y_cell(j), sim.time())));
    err.push_back(e);
  }
  return err;
}

std::array<double, 2> couette_errors(int cells, const std::string& backend, double solid_thickness,
                                     const std::vector<std::string>& extra) {
  const std::vector<double> e = couette_error_history(cells, backend, {4.0, 4.8}, solid_thickness, extra);
  return {e[0], e[1]};
}

pid_t spawn_fsiv(const std::vector<std::string>& args, const std::string& out_path, const std::string& err_path) {
  std::vector<std::string> all{FSIV_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (err_path.empty())
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  else
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, FSIV_CLI, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE(rc == 0);
  return pid;
}

std::optional<int> wait_for_exit(pid_t pid, double limit_s) {
  int status = 0;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < limit_s) {
    if (waitpid(pid, &status, WNOHANG) == pid) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return std::nullopt;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace fsiv::test
