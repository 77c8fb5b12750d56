#!/usr/bin/python3
"""Runs the validation scenes of docs/validation.md, draws one figure per scene into
docs/figures/ and prints the measured errors (also written to docs/figures/validation.json).

usage: /usr/bin/python3 compare/validation.py [--quick] [--force]
  --quick   coarser resolutions only (a few minutes); default: the resolutions in the docs
"""
import argparse
import json
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import common
from crownsph_io import Run

RUNS = os.path.join(common.ROOT, "runs", "validation")


def hydrostatic(quick):
    d0s = [0.01] if quick else [0.01, 0.005]
    out = {}
    fig, ax = plt.subplots(figsize=(5, 4))
    for d0 in d0s:
        path = os.path.join(RUNS, f"hydrostatic_{d0}")
        s = common.run("hydrostatic_tank", path, [f"resolution.d0={d0}"])
        r = Run(os.path.join(path, "particles.h5"))
        f = r.frame()
        fl = f["kind"] == 0
        y, p = f["y"][fl], f["p"][fl]
        pe = 1000 * 9.81 * (0.2 - y)
        rms = float(np.sqrt(np.mean((p - pe) ** 2)) / (1000 * 9.81 * 0.2))
        vmax = float(np.hypot(f["u"], f["v"])[fl].max())
        out[d0] = {"rms_pressure_error": rms, "max_speed": vmax, "status": s["status"], "wall_time_s": s["wall_time_s"]}
        ax.plot(p, y, ".", ms=2, label=f"SPH d0 = {d0} m (RMS error {100 * rms:.2f}%)")
    yy = np.linspace(0, 0.2, 50)
    ax.plot(1000 * 9.81 * (0.2 - yy), yy, "k-", label=r"$\rho_0 g (H - y)$")
    ax.set_xlabel("p [Pa]")
    ax.set_ylabel("y [m]")
    ax.set_title("Hydrostatic tank at t = 1 s")
    ax.legend(fontsize=7)
    common.save_figure(fig, os.path.join(common.figures_dir(), "validation_hydrostatic.png"), dpi=120)
    return out


EXP = np.array([(0.41, 1.11), (0.84, 1.22), (1.19, 1.44), (1.43, 1.67), (1.63, 1.89), (1.83, 2.11), (1.98, 2.33),
                (2.20, 2.56), (2.32, 2.78), (2.51, 3.00), (2.65, 3.22), (2.83, 3.44), (2.98, 3.67)])


def dam_break(quick):
    d0s = [0.05, 0.025] if quick else [0.05, 0.025, 0.0125]
    out = {}
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(EXP[:, 0], EXP[:, 1], "ks", label="Martin & Moyce (1952)")
    for d0 in d0s:
        path = os.path.join(RUNS, f"dam_{d0}")
        s = common.run("dam_break", path, [f"resolution.d0={d0}"])
        r = Run(os.path.join(path, "particles.h5"))
        T = r.times * np.sqrt(2 * 9.81)
        Z = np.array([r.frame(i)["x"][r.frame(i)["kind"] == 0].max() for i in range(len(r.times))])
        zi = np.interp(EXP[:, 0], T, Z)
        rel = (zi - EXP[:, 1]) / EXP[:, 1]
        out[d0] = {"max_rel_error": float(np.abs(rel).max()), "mean_rel_error": float(rel.mean()),
                   "status": s["status"], "particles": s["particles"]["fluid"], "wall_time_s": s["wall_time_s"]}
        ax.plot(T, Z, "-", label=f"crownsph d0 = a/{round(1 / d0)}")
    TT = np.linspace(0, 3, 10)
    ax.plot(TT, 1 + 2 * TT, "k:", label="shallow water (Ritter) 1 + 2T")
    ax.set_xlim(0, 3.1)
    ax.set_ylim(1, 4.2)
    ax.set_xlabel(r"$T = t\sqrt{2g/a}$")
    ax.set_ylabel("Z = x_front / a")
    ax.set_title("Dam break: surge front")
    ax.legend(fontsize=7)
    common.save_figure(fig, os.path.join(common.figures_dir(), "validation_dam_break.png"), dpi=120)
    return out


def ellipse_ode(times):
    """A, a on `times` by RK4 at 1e-7 s."""
    A, a, t, k, dt = 100.0, 1.0, 0.0, 0, 1e-7
    res = []
    f = lambda A, a: (A * A * (a**4 - 1) / (a**4 + 1), -a * A)
    for T in times:
        while t < T - 1e-12:
            h = min(dt, T - t)
            k1 = f(A, a)
            k2 = f(A + h / 2 * k1[0], a + h / 2 * k1[1])
            k3 = f(A + h / 2 * k2[0], a + h / 2 * k2[1])
            k4 = f(A + h * k3[0], a + h * k3[1])
            A += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            a += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            t += h
        res.append((A, a))
    return np.array(res)


def elliptical(quick):
    d0s = [0.1, 0.05] if quick else [0.1, 0.05, 0.025]
    out = {}
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.8))
    for d0 in d0s:
        path = os.path.join(RUNS, f"ellipse_{d0}")
        s = common.run("elliptical_drop", path, [f"resolution.d0={d0}", "output.interval=0.0001"])
        r = Run(os.path.join(path, "particles.h5"))
        ode = ellipse_ode(r.times)
        m0 = np.mean(r.frame(0)["y"] ** 2)
        b = np.array([np.sqrt(np.mean(r.frame(i)["y"] ** 2) / m0) for i in range(len(r.times))])
        pc = []
        for i in range(len(r.times)):
            f = r.frame(i)
            a = ode[i, 1]
            c = np.hypot(f["x"] / a, f["y"] * a) < 0.2
            pc.append(f["p"][c].mean())
        A, a = ode[:, 0], ode[:, 1]
        dA = A * A * (a**4 - 1) / (a**4 + 1)
        p_exact = 0.5 * 1000 * a * a * (A * A - dA)
        out[d0] = {"b_final": float(b[-1]), "b_exact": float(1 / a[-1]), "b_rel_error": float(abs(b[-1] * a[-1] - 1)),
                   "mean_p_ratio": float(np.mean(pc) / np.mean(p_exact)), "status": s["status"],
                   "particles": s["particles"]["fluid"], "wall_time_s": s["wall_time_s"]}
        ax1.plot(r.times * 1e3, b, label=f"d0 = {d0} m")
        ax2.plot(r.times * 1e3, np.array(pc) / 1e6, label=f"d0 = {d0} m")
    ax1.plot(r.times * 1e3, 1 / a, "k--", label="ODE")
    ax2.plot(r.times * 1e3, p_exact / 1e6, "k--", label="analytic")
    ax1.set_xlabel("t [ms]")
    ax1.set_ylabel("semi-axis b [m]")
    ax2.set_xlabel("t [ms]")
    ax2.set_ylabel("centre pressure [MPa]")
    ax1.legend(fontsize=7)
    ax2.legend(fontsize=7)
    fig.suptitle("Elliptical drop")
    common.save_figure(fig, os.path.join(common.figures_dir(), "validation_elliptical_drop.png"), dpi=120)
    return out


def square(quick):
    """Laplace pressure: cases/square_drop.toml at L/20, L/40, L/80 (the test runs L/20), and the
    stress form of MODEL.md as written at L/40 for comparison. Reports the time mean of the
    inside pressure (r < R/2 about the centroid) over two windows, and the rms speed there."""
    d0s = [1e-4] if quick else [1e-4, 5e-5, 2.5e-5]
    L = 2e-3
    R = L / np.sqrt(np.pi)
    laplace = 0.0728 / R
    windows = [(0.015, 0.03), (0.03, 0.06)]
    variants = [(f"L/{round(L / d0)}", [f"resolution.d0={d0}"]) for d0 in d0s]
    if not quick:
        variants.append(("stress form (7), L/40", ["physics.surface_form=stress", "physics.surface_delta=none",
                                                   "physics.curvature_smoothing=0", "physics.normal_threshold=0.01"]))
    out = {}
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    for label, sets in variants:
        path = os.path.join(RUNS, "square_" + re.sub(r"[^A-Za-z0-9]+", "_", label).strip("_"))
        s = common.run("square_drop", path, sets)
        r = Run(os.path.join(path, "particles.h5"))
        p_in, rms = [], []
        for i in range(len(r.times)):
            f = r.frame(i)
            x, y = f["x"] - f["x"].mean(), f["y"] - f["y"].mean()
            c = np.hypot(x, y) < 0.5 * R
            p_in.append(f["p"][c].mean() if c.any() else np.nan)
            rms.append(float(np.sqrt(np.mean(f["u"] ** 2 + f["v"] ** 2))))
        t = np.asarray(r.times)
        p_in, rms = np.asarray(p_in), np.asarray(rms)
        res = {"status": s["status"], "message": s["message"], "t_end": float(t[-1]), "laplace": laplace}
        for a, b in windows:
            w = (t >= a - 1e-9) & (t <= b + 1e-9)
            if w.sum() < 2:
                continue
            key = f"{a * 1e3:.0f}-{b * 1e3:.0f} ms"
            res[key] = {"p_inside_mean / (sigma/R)": float(np.nanmean(p_in[w]) / laplace),
                        "frame std / (sigma/R)": float(np.nanstd(p_in[w]) / laplace),
                        "rms speed min, max [m/s]": [float(rms[w].min()), float(rms[w].max())]}
        out[label] = res
        axs[0].plot(t * 1e3, p_in / laplace, label=label)
        axs[1].semilogy(t * 1e3, np.maximum(rms, 1e-6) * 1e3, label=label)
    axs[0].axhline(1.0, color="k", ls="--", label=r"$\sigma/R$")
    axs[0].set_ylim(0, 2)
    axs[0].set_xlabel("t [ms]")
    axs[0].set_ylabel(r"inside pressure / ($\sigma/R$)")
    axs[0].set_title("Square drop: inside pressure (r < R/2)")
    axs[0].legend(fontsize=7)
    axs[1].set_xlabel("t [ms]")
    axs[1].set_ylabel("rms speed [mm/s]")
    axs[1].set_title("Square drop: rms speed")
    common.save_figure(fig, os.path.join(common.figures_dir(), "validation_square_drop.png"), dpi=120)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--force", action="store_true", help="(ignored: the cache notices scene and binary changes)")
    a = ap.parse_args()
    os.makedirs(RUNS, exist_ok=True)
    res = {"hydrostatic_tank": hydrostatic(a.quick), "dam_break": dam_break(a.quick),
           "elliptical_drop": elliptical(a.quick), "square_drop": square(a.quick)}
    txt = json.dumps(res, indent=1, default=str)
    print(txt)
    with open(os.path.join(common.figures_dir(), "validation.json"), "w") as f:
        f.write(txt + "\n")


if __name__ == "__main__":
    main()
