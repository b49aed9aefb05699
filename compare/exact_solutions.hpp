#pragma once
/// \file exact_solutions.hpp
/// Exact solutions a convergence study measures against (`--reference exact:SPEC`): one
/// of the named solutions of the shipped scenes, with their parameters read from the
/// run's resolved scene, or an expression of x, y, t (muparser; r, z in axisymmetric
/// scenes are x, y).
///
///   couette_sandwich     u(y, t) of the periodic state of the Couette sandwich
///                        (Sugiyama et al. 2011; couette_sandwich.hpp), v = 0. The lid is
///                        sin(pi t); rho, mu from fluids[0], G from solid.bodies[0], the
///                        layer's top at y = 0.5 (solid_phi_s = y - 0.5), the lid at the
///                        domain's top.
///   taylor_green         u = -cos x sin y e^{-2 nu t}, v = sin x cos y e^{-2 nu t},
///                        p = -(cos 2x + cos 2y) e^{-4 nu t} / 4, nu = mu / rho of fluids[0]
///                        (Taylor & Green 1937).
///   axisym_manufactured  u_r = -2 pi r (1 - r^2) e^{-t} sin(pi z) cos(pi z),
///                        u_z = (2 - 4 r^2) e^{-t} sin^2(pi z), p = 0 (its scene's forcing).
///   disk_twist           a neo-Hookean disk (R = 0.3 about (0.5, 0.5)) twisted by its
///                        scene's forcing: the material at radius r turns by
///                        theta = A (1 - cos(omega t)) q^3, q = 1 - r^2 / R^2, A = 0.1,
///                        omega = 2 pi, so u = r theta_t e_theta inside, 0 outside
///                        (data/scenes/disk_twist.toml, tests/mms/disk_twist.py): u, v,
///                        material_x, material_y (the rest position (x, y) turned by theta
///                        about the centre), solid_phi_s = r - R (the disk keeps its shape).
#include <functional>
#include <string>
#include <vector>

namespace fsiv {

using ExactField = std::function<double(double x, double y, double t)>;

/// The names above.
const std::vector<std::string>& named_exact_solutions();

/// Component `field` ("u", "v", "p"; "material_x", "material_y" of a rest position) of the named solution `spec` with the parameters of
/// `scene_toml`, or `spec` as an expression. Throws std::invalid_argument naming what is
/// wrong (an unknown name is read as an expression; muparser's message says why not).
ExactField exact_solution(const std::string& spec, const std::string& field, const std::string& scene_toml);

}  // namespace fsiv
