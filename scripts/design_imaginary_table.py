#!/usr/bin/env python3
"""Designs crownsph's SPH_IMAG2_<s> and SPH_DAMPED2_<s> tables: explicit, second order, s stages,
with a stability polynomial R(z) = 1 + z + z^2/2 + sum_{k>=3} g_k z^k that keeps |R| <= 1 on the
imaginary segment [-iY, iY] (where `crownsph spectrum` finds the impact's extreme eigenvalues:
docs/integrators.md, "Stability predicted"; left out with --no-axis, the DAMPED tables), on the
damped rays z = y(-eps + i), and on the real segment [-X, 0]. In the manner of Ketcheson & Ahmadia (2012): for fixed Y the constraints are
convex in g (R is affine in g); |R| <= 1 is imposed through M = 64 projections
Re(R e^(-i phi_m)) <= t cos(pi/M), which imply |R| <= t, at |z| > 0.5, and <= t at |z| <= 0.5
(where R ~ e^z keeps |R| ~ 1 and the stricter bound cannot hold; the result is checked on a fine
grid there). The largest Y with t <= 1 is found by bisection. The margin Y = fraction * Y_max is then used, minimising max |R| over the design set.

The polynomial is realised by the "nested" table Y_1 = y, Y_i = y + a_i h f(Y_(i-1)),
y_(n+1) = y + h f(Y_s), whose R(z) = 1 + z(1 + a_s z(1 + a_(s-1) z(... (1 + a_2 z)))): so
gamma_k = a_s a_(s-1) ... a_(s-k+2), i.e. a_s = 1/2 and a_(s-k+1) = g_(k+1)/g_k. Its order is 2 for
any f (b = e_s, c_s = a_s = 1/2). Embedded: y + h f(Y_(s-1)), order 1.

  /usr/bin/python3 scripts/design_imaginary_table.py [--stages 16] [--fraction 0.99] [--eps 0.02] [--real 0.2]
                                                    [--no-axis]
prints the coefficients for src/integrators/erk_tables.cpp and the checks.
"""
import argparse

import numpy as np
from scipy.optimize import linprog

M = 64
PHI = np.linspace(0, 2 * np.pi, M, endpoint=False)


def design_points(Y, eps, X, axis=True, n=1500):
    y = np.linspace(0, Y, n)[1:]
    parts = [1j * y] if axis else []
    return np.concatenate(parts + [y * (-eps + 1j), -np.linspace(0, X, n // 4)[1:]])


def solve(s, Y, eps, X, axis=True):
    """min t s.t. the projections of R on the design set are <= t; returns (g_3..g_s, t)."""
    z = design_points(Y, eps, X, axis)
    base = 1 + z + z * z / 2
    P = np.stack([(z / Y) ** k for k in range(3, s + 1)], axis=1)  # scaled: the LP stays well posed
    shrink = np.where(np.abs(z) > 0.5, np.cos(np.pi / M), 1.0)[:, None]
    A = np.vstack([np.hstack([(P * np.exp(-1j * p)).real, -shrink]) for p in PHI])
    b = np.concatenate([-(base * np.exp(-1j * p)).real for p in PHI])
    c = np.zeros(s - 1)
    c[-1] = 1
    res = linprog(c, A_ub=A, b_ub=b, bounds=[(None, None)] * (s - 1), method="highs")
    if res.status != 0:
        return None, np.inf
    return res.x[:-1] / Y ** np.arange(3, s + 1), res.x[-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stages", type=int, default=16)
    ap.add_argument("--fraction", type=float, default=0.99, help="Y as a fraction of the largest feasible")
    ap.add_argument("--eps", type=float, default=0.02, help="damping of the design rays, Re z / Im z")
    ap.add_argument("--real", type=float, default=0.2, help="X: the real segment [-X, 0] kept stable")
    ap.add_argument("--no-axis", dest="axis", action="store_false",
                    help="drop the imaginary segment: stable on the damped rays only (a damped spectrum)")
    a = ap.parse_args()
    s = a.stages
    lo, hi = 0.5, float(s)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        g, t = solve(s, mid, a.eps, a.real, a.axis)
        lo, hi = (mid, hi) if t <= 1 + 1e-12 else (lo, mid)
    Y = a.fraction * lo
    g, t = solve(s, Y, a.eps, a.real, a.axis)
    gamma = np.concatenate([[1.0, 1.0, 0.5], g])
    R = np.polynomial.Polynomial(gamma)
    yy = np.linspace(0, Y, 200001)
    print(f"stages {s}: largest feasible Y {lo:.4f}, used Y {Y:.4f} ({Y / s:.4f} per stage)")
    print(f"max |R| on the imaginary segment (fine grid) {np.abs(R(1j * yy)).max():.15f}, design max {t:.6f}")
    print(f"max |R| on the ray y(-{a.eps} + i) (fine grid) {np.abs(R(yy * (-a.eps + 1j))).max():.15f}")
    print("gamma", list(gamma))
    a_coef = [0.0] * (s + 1)  # a_2..a_s (1-based stages)
    a_coef[s] = 0.5
    for k in range(2, s):
        a_coef[s - k + 1] = gamma[k + 1] / gamma[k]
    print("a_2..a_s", [float(x) for x in a_coef[2:]])


if __name__ == "__main__":
    main()
