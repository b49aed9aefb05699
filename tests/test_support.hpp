#pragma once
/// \file test_support.hpp
/// Helpers shared by the tests: shipped scenes by name, runs to a time, error norms
/// against an exact velocity, observed orders, scratch folders.
#include <sys/types.h>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "simulation.hpp"
#include "solid_factory.hpp"

namespace fsiv::test {

std::string scene_path(const std::string& name);  ///< data/scenes/NAME.toml
Scene scene(const std::string& name, const std::vector<std::string>& overrides = {});

/// Steps the simulation to its scene's end time.
void run_to_end(Simulation& sim);

using VelocityFunction = std::function<double(double x, double y, double t)>;

/// Volume-weighted L2 and max error of u and v over the solved faces at the current time.
struct VelocityError {
  double l2 = 0, linf = 0;
};
VelocityError velocity_error(const Simulation& sim, const VelocityFunction& u, const VelocityFunction& v);

/// A number as a scene override value, with all its digits.
std::string num(double x);

/// log(e_coarse / e_fine) / log(h_coarse / h_fine).
double order(double e_coarse, double e_fine, double refinement = 2.0);

/// Couette sandwich (data/scenes/couette_elastic_layer.toml) with `cells` across, the
/// given solid back-end and solid layer 0 < y < solid_thickness (fluid above, to y = 1),
/// plus scene overrides: max |u - u_exact| / V at t = 4 and t = 4.8.
std::array<double, 2> couette_errors(int cells, const std::string& backend, double solid_thickness = 0.5,
                                     const std::vector<std::string>& extra = {});
/// The same at each of `times` (increasing), the step cut to land on each.
std::vector<double> couette_error_history(int cells, const std::string& backend, const std::vector<double>& times,
                                          double solid_thickness = 0.5, const std::vector<std::string>& extra = {});

/// A prescribed rigid motion stepped to its scene's end: the largest max |sigma| / mu_s
/// and |relative volume change| on the way, and the volume change at the end.
struct RigidMotion {
  double max_stress = 0, max_drift = 0, final_drift = 0;
};
RigidMotion rigid_motion(Simulation& sim);

/// One turn of data/scenes/disk_rigid_rotation.toml at n x n cells with a solid back-end,
/// its figures printed.
RigidMotion rigid_rotation(const std::string& backend, int n);

/// Scene text: a solid disk (axisymmetric: a sphere on the axis) of radius 0.25 centred
/// at y = 0.5 in a unit box of 64^2 cells, no-slip walls, mu_s = 1, with the back-end.
std::string body_in_box_scene(const std::string& backend, bool axisymmetric);

/// A fresh empty folder under the test binary's folder.
std::string scratch_dir(const std::string& name);
/// Runs `fsiv ARGS` in this process: returns its stdout, sets its exit code and stderr.
std::string capture(const std::vector<std::string>& args, int& code, std::string& err);

/// Starts the built fsiv with ARGS as a child process, its stdout into `out_path` and its
/// stderr into `err_path` (into `out_path` too if empty); returns its pid.
pid_t spawn_fsiv(const std::vector<std::string>& args, const std::string& out_path, const std::string& err_path = "");
/// waitpid's status of the child within `limit_s` seconds; none, after a SIGKILL, if it
/// had not ended by then.
std::optional<int> wait_for_exit(pid_t pid, double limit_s);
/// The whole text of a file ("" if it cannot be read).
std::string file_text(const std::string& path);

}  // namespace fsiv::test
