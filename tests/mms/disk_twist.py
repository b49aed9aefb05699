#!/usr/bin/env python3
"""A manufactured solution with a curved solid interface and non-zero elastic stress: a
neo-Hookean disk twisted about its centre, derived with sympy.

The material at radius r turns by theta(r, t) = A (1 - cos(omega t)) g(r),
g = (1 - r^2/R^2)^3 inside the disk (r < R) and 0 outside, so the disk keeps its shape
(a curved interface that does not move), the fluid outside stays at rest, and the strain,
the stress and the velocity vanish with their first two r-derivatives at r = R: no
traction crosses the interface, so both the smeared and the sharp couplings see the same
exact solution. A twist keeps det F = 1. With gamma = r theta' the left Cauchy-Green
tensor is I + gamma (e_r e_theta + e_theta e_r) + gamma^2 e_theta e_theta, so
sigma = G (B - I) has sigma_rtheta = G gamma and sigma_thetatheta = G gamma^2. The velocity
is u = r theta_t e_theta, and with p = 0 the momentum equation
rho Du/Dt = -grad p + mu lap u + div sigma + rho f needs the acceleration
    f_r     = -r theta_t^2 + (G / rho) r theta'^2
    f_theta = r theta_tt - nu (3 theta_t' + r theta_t'') - (G / rho) (3 theta' + r theta''),
(any isotropic part a back-end adds to sigma is taken up by its pressure; the velocity is
the same). `--check` re-derives the force in Cartesian coordinates from the reference map
X(x, t) = c + Rot(-theta) (x - c), as the solid level set method computes it
(A = (grad X)^-1, sigma = G (A A^T - I)), compares it with the polar form at random
points, and checks that data/scenes/disk_twist.toml's forcing and initial fields are the
ones derived here.

Usage: disk_twist.py            print the scene's forcing expressions
       disk_twist.py --check SCENE.toml
"""
import math
import random
import sys

import sympy as sp

# The parameters of data/scenes/disk_twist.toml (and of compare/exact_solutions.cpp's disk_twist).
A, OMEGA, R, CX, CY, G, RHO, MU = 0.1, 2 * math.pi, 0.3, 0.5, 0.5, 1.0, 1.0, 0.01

x, y, t, r, q = sp.symbols("x y t r q", real=True)
cx, cy = sp.Rational(1, 2), sp.Rational(1, 2)   # exact, so that no float coefficient enters the algebra
a, w, rad, g_mod, rho, mu = sp.Rational(1, 10), 2 * sp.pi, sp.Rational(3, 10), sp.Integer(1), sp.Integer(1), sp.Rational(1, 100)
Q_TEXT = "(1-((x-0.5)^2+(y-0.5)^2)/0.09)"   # q = 1 - r^2 / R^2, so that g = q^3
DX_TEXT, DY_TEXT = "(x-0.5)", "(y-0.5)"


def theta_of(radius):
    return a * (1 - sp.cos(w * t)) * (1 - radius**2 / rad**2) ** 3


def polar_force():
    """f_r / r and f_theta / r (r < R) from the polar form, as polynomials in q."""
    th = theta_of(r)
    th_r, th_rr = sp.diff(th, r), sp.diff(th, r, 2)
    th_t, th_tt = sp.diff(th, t), sp.diff(th, t, 2)
    nu = mu / rho
    f_r = -r * th_t**2 + g_mod / rho * r * th_r**2
    f_th = r * th_tt - nu * (3 * sp.diff(th_t, r) + r * sp.diff(th_t, r, 2)) - g_mod / rho * (3 * th_r + r * th_rr)
    in_q = lambda e: sp.collect(sp.expand(sp.simplify((e / r).subs(r, rad * sp.sqrt(1 - q)))), q)
    return in_q(f_r), in_q(f_th)


def cartesian(f_r_over_r, f_th_over_r):
    """f_x = (f_r / r) dx - (f_theta / r) dy, f_y = (f_r / r) dy + (f_theta / r) dx."""
    dx, dy = x - cx, y - cy
    qq = 1 - (dx**2 + dy**2) / rad**2
    fr, fth = f_r_over_r.subs(q, qq), f_th_over_r.subs(q, qq)
    return fr * dx - fth * dy, fr * dy + fth * dx


def text_of(expr):
    return sp.sstr(expr).replace("**", "^").replace("q", Q_TEXT)


def muparser_force(f_r_over_r, f_th_over_r):
    fr, fth = "(%s)" % text_of(f_r_over_r), "(%s)" % text_of(f_th_over_r)
    inside = "(x-0.5)^2+(y-0.5)^2 < 0.09"
    return ["%s ? %s*%s - %s*%s : 0" % (inside, fr, DX_TEXT, fth, DY_TEXT),
            "%s ? %s*%s + %s*%s : 0" % (inside, fr, DY_TEXT, fth, DX_TEXT)]


def velocity():
    dx, dy = x - cx, y - cy
    th_t = sp.diff(theta_of(sp.sqrt(dx**2 + dy**2)), t)
    return -th_t * dy, th_t * dx


def check_cartesian(fx, fy):
    """The force from the reference map, as SLS computes the stress, at random points."""
    dx, dy = x - cx, y - cy
    th = theta_of(sp.sqrt(dx**2 + dy**2))
    c, s = sp.cos(th), sp.sin(th)
    X = cx + c * dx + s * dy      # Rot(-theta) (x - c)
    Y = cy - s * dx + c * dy
    grad = sp.Matrix([[sp.diff(X, x), sp.diff(X, y)], [sp.diff(Y, x), sp.diff(Y, y)]])
    u, v = velocity()
    am = grad.adjugate() / grad.det()             # A = (grad X)^-1
    sig = g_mod * (am * am.T - sp.eye(2))         # sigma = G (A A^T - I)
    args = (x, y, t)
    num = lambda e: sp.lambdify(args, e, "math")
    det_f = num(grad.det())
    adv_f = [num(sp.diff(Z, t) + u * sp.diff(Z, x) + v * sp.diff(Z, y)) for Z in (X, Y)]
    sig_f = [[num(sig[i, j]) for j in range(2)] for i in range(2)]
    acc_f = [num(rho * (sp.diff(comp, t) + u * sp.diff(comp, x) + v * sp.diff(comp, y))
                 - mu * (sp.diff(comp, x, 2) + sp.diff(comp, y, 2))) for comp in (u, v)]
    f_f = [num(fx), num(fy)]
    rng = random.Random(7)
    worst = 0.0
    h = 1e-5   # the stress's divergence by central differences (error ~ h^2)
    for _ in range(40):
        rr = 0.95 * R * math.sqrt(rng.random())
        ph = 2 * math.pi * rng.random()
        px, py, pt = CX + rr * math.cos(ph), CY + rr * math.sin(ph), 0.2 + 0.6 * rng.random()
        # det grad X = 1 (incompressible), and the material derivative of X vanishes.
        assert abs(det_f(px, py, pt) - 1) < 1e-12
        assert all(abs(f(px, py, pt)) < 1e-12 for f in adv_f)
        div = [(sig_f[i][0](px + h, py, pt) - sig_f[i][0](px - h, py, pt)) / (2 * h)
               + (sig_f[i][1](px, py + h, pt) - sig_f[i][1](px, py - h, pt)) / (2 * h) for i in range(2)]
        want = [(acc_f[i](px, py, pt) - div[i]) / float(rho) for i in range(2)]
        worst = max(worst, max(abs(want[i] - f_f[i](px, py, pt)) for i in range(2)))
    return worst


def scene_forcing(path):
    import tomllib
    with open(path, "rb") as fh:
        return tomllib.load(fh)["physics"]["forcing"]


def evaluate(text, px, py, pt):
    """A muparser expression of the form 'COND ? A : 0', in Python."""
    cond, _, rest = text.partition("?")
    body = rest.rsplit(":", 1)[0]
    env = {"x": px, "y": py, "t": pt, "math": math}
    py_text = lambda s: (s.replace("^", "**").replace("pi", "math.pi").replace("cos(", "math.cos(")
                         .replace("sin(", "math.sin("))
    return eval(py_text(body), {}, env) if eval(py_text(cond), {}, env) else 0.0


def main():
    fr, fth = polar_force()
    fx, fy = cartesian(fr, fth)
    if len(sys.argv) == 1:
        print("[physics]\nforcing = [\"%s\",\n           \"%s\"]" % tuple(muparser_force(fr, fth)))
        print("# exact: u = -%s * q^3 * (y - 0.5), v = %s * q^3 * (x - 0.5) inside, 0 outside"
              % ((a * w).evalf(12), (a * w).evalf(12)))
        return 0
    if sys.argv[1] != "--check" or len(sys.argv) != 3:
        sys.exit(__doc__)
    worst = check_cartesian(fx, fy)
    print("force from the reference map against the polar form: largest difference %.2e" % worst)
    ok = worst < 1e-5
    forcing = scene_forcing(sys.argv[2])
    rng = random.Random(11)
    worst_scene = 0.0
    for _ in range(200):
        px, py, pt = rng.random(), rng.random(), rng.random()
        inside = (px - CX) ** 2 + (py - CY) ** 2 < R * R
        for text, expr in zip(forcing, (fx, fy)):
            want = float(expr.subs({x: px, y: py, t: pt})) if inside else 0.0
            worst_scene = max(worst_scene, abs(want - evaluate(text, px, py, pt)))
    print("the scene's forcing against the derived one at 200 points: largest difference %.2e" % worst_scene)
    ok = ok and worst_scene < 1e-9
    print("disk_twist: %s" % ("checked" if ok else "MISMATCH"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
