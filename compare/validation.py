#!/usr/bin/python3
"""Runs the validation scenes of docs/validation.md, draws one figure per scene into
docs/figures/ and prints the measured errors (also written to docs/figures/validation.json).

usage: /usr/bin/python3 compare/validation.py [--quick] [--force] [--only SCENE ...] [--set KEY=VALUE ...]
                        [--scheduler tcp://HOST:PORT | --workers N]
  --quick   coarser resolutions only (a few minutes); default: the resolutions in the docs
  --force   rerun what the cache holds (runs are cached by content: compare/sweep.py)
  --scheduler, --workers  where the runs go (default: a LocalCluster of one worker per core)
  --only    these scenes only (hydrostatic_tank dam_break dam_break_buchner elliptical_drop square_drop poiseuille
            couette taylor_green cavity taylor_culick laplace_disc capillary_times laplace_realisations
            oscillating_drop axisymmetric taylor_green_shift); their entries in validation.json are replaced, the others kept
  --set KEY=VALUE  an override for every run (repeatable), e.g. --set physics.alpha_pi=1: the
            entries go to validation.json as "SCENE [KEY=VALUE]", runs and figures to runs/validation/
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
import crownsph_io
import sweep
from crownsph_io import Run

RUNS = os.path.join(common.ROOT, "runs", "validation")
# The Laplace drops (cases/laplace_disc.toml, laplace_square.toml): the square's area as a disc.
R_DROP, SIGMA_DROP = 2.2568e-3 / 2, 0.0728
# --set KEY=VALUE ...: overrides added to every run (a sensitivity study), and the tag that keeps
# its run folders, results and figures apart from the shipped settings'.
EXTRA, TAG = [], ""


def figure(name):
    """Where a figure goes: docs/figures/, or with --set runs/validation/figures_TAG/."""
    d = os.path.join(RUNS, "figures" + TAG) if TAG else common.figures_dir()
    os.makedirs(d, exist_ok=True)
    return os.path.join(d, name)


def series(eng, scene, variants):
    """{label: (folder name, overrides)} -> {label: (summary, run folder)}, all run at once."""
    return series_of(eng, {label: (scene, name, sets) for label, (name, sets) in variants.items()})


def series_of(eng, variants):
    """{label: (scene, folder name, overrides)} -> {label: (summary, run folder)}, all at once."""
    runs = {label: sweep.Run(scene, tuple(sets) + tuple(EXTRA), os.path.join(RUNS, name + TAG))
            for label, (scene, name, sets) in variants.items()}
    res = eng.map({f"{r.scene} {label}": r for label, r in runs.items()})
    return {label: (res[f"{r.scene} {label}"], r.out) for label, r in runs.items()}


def hydrostatic(eng, quick):
    d0s = [0.01] if quick else [0.01, 0.005]
    out = {}
    fig, ax = plt.subplots(figsize=(5, 4))
    done = series(eng, "hydrostatic_tank", {d0: (f"hydrostatic_{d0}", [f"resolution.d0={d0}"]) for d0 in d0s})
    for d0 in d0s:
        s, path = done[d0]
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
    common.save_figure(fig, figure("validation_hydrostatic.png"), dpi=120)
    return out


EXP = np.array([(0.41, 1.11), (0.84, 1.22), (1.19, 1.44), (1.43, 1.67), (1.63, 1.89), (1.83, 2.11), (1.98, 2.33),
                (2.20, 2.56), (2.32, 2.78), (2.51, 3.00), (2.65, 3.22), (2.83, 3.44), (2.98, 3.67)])


def dam_break(eng, quick):
    d0s = [0.05, 0.025] if quick else [0.05, 0.025, 0.0125]
    out = {}
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(EXP[:, 0], EXP[:, 1], "ks", label="Martin & Moyce (1952)")
    done = series(eng, "dam_break", {d0: (f"dam_{d0}", [f"resolution.d0={d0}"]) for d0 in d0s})
    for d0 in d0s:
        s, path = done[d0]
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
    common.save_figure(fig, figure("validation_dam_break.png"), dpi=120)
    return out


def ellipse_ode(times):
    """A, a on `times` by RK4 at 1e-7 s."""
    A, a, t, dt = 100.0, 1.0, 0.0, 1e-7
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


def elliptical(eng, quick):
    d0s = [0.1, 0.05] if quick else [0.1, 0.05, 0.025]
    out = {}
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.8))
    done = series(eng, "elliptical_drop",
                  {d0: (f"ellipse_{d0}", [f"resolution.d0={d0}", "output.interval=0.0001"]) for d0 in d0s})
    for d0 in d0s:
        s, path = done[d0]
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
    common.save_figure(fig, figure("validation_elliptical_drop.png"), dpi=120)
    return out


def inside_pressure(path):
    """diagnostics.csv's drop measures of a run (output.measures = ["drop"]): times [s], the mean
    pressure within R/2 of the centroid [Pa] (R: the radius of a disc of the liquid's area), the rms
    speed [m/s] (from the kinetic energy), the largest distance from the centroid [m] and the
    median speed [m/s] of each frame (the rms is a few fast particles' where the median is far
    below it)."""
    d = Run(path).diagnostics()
    rms = np.sqrt(2 * d["kinetic_energy [J/m]"] / d["mass [kg/m]"])
    return (d["t [s]"], d["drop_pressure_inside [Pa]"], rms, d["drop_radius_max [m]"],
            d["drop_speed_median [m/s]"])


def frames_in(t, a, b=np.inf):
    """The frames whose times t [s] lie in [a, b], within the frames' rounding of 1 ns."""
    return (t >= a - 1e-9) & (t <= b + 1e-9)


def square(eng, quick):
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
        variants.append(("stress form (7), L/40", ["physics.surface_form=stress"]))
    out = {}
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    done = series(eng, "square_drop", {label: ("square_" + re.sub(r"[^A-Za-z0-9]+", "_", label).strip("_"), sets)
                                       for label, sets in variants})
    for label, sets in variants:
        s, path = done[label]
        t, p_in, rms, _, _ = inside_pressure(path)
        res = {"status": s["status"], "message": s["message"], "t_end": float(t[-1]), "laplace": laplace}
        for a, b in windows:
            w = frames_in(t, a, b)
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
    common.save_figure(fig, figure("validation_square_drop.png"), dpi=120)
    return out


def laplace_disc(eng, quick):
    """The pairwise form (physics.surface_form = "pairwise") on the Laplace tests: the disc at rest
    (cases/laplace_disc.toml) at R/d0 = 11, 23, 45, beside the stress form (7) with the interface
    delta at R/d0 = 23; and the square drop (cases/laplace_square.toml, the pairwise form at
    c = 20 m/s) at L/20, L/40, L/80 (to 200 ms), at L/40 also to 200 ms and at the csf scene's
    c = 5 m/s.
    Reports the time mean of the inside pressure over 30-60 ms (and 30-200 ms), the rms speed
    and the largest radius there."""
    R = R_DROP
    laplace = SIGMA_DROP / R
    d0s = [1e-4] if quick else [1e-4, 5e-5, 2.5e-5]
    runs = {}  # the longest first, so that two workers finish together
    long = ["output.end_time=0.2", "output.interval=0.004"]  # to 200 ms
    for d0 in sorted(d0s):
        runs[f"square, pairwise, L/{round(2e-3 / d0)}"] = ("laplace_square", f"square_pairwise_{round(2e-3 / d0)}",
                                                          [f"resolution.d0={d0}"] + (long if d0 == 2.5e-5 else []))
        if d0 == 2.5e-5:
            runs["square, pairwise, L/40, to 200 ms"] = ("laplace_square", "square_pairwise_40_long", long)
        runs[f"disc, pairwise, R/d0 = {R / d0:.0f}"] = ("laplace_disc", f"disc_pairwise_{round(R / d0)}",
                                                      [f"resolution.d0={d0}"])
    if not quick:
        runs["square, pairwise, L/40, c = 5 m/s"] = ("laplace_square", "square_pairwise_40_c5", ["fluid.c=5"])
    done = series_of(eng, runs)
    out = {}
    fig, axs = plt.subplots(1, 2, figsize=(11, 4))
    for label, (s, path) in done.items():
        if not os.path.exists(os.path.join(path, "particles.h5")):  # failed before its first frame
            out[label] = {"status": s.get("status"), "message": s.get("message")}
            continue
        t, p_in, rms, rmax, median = inside_pressure(path)
        late, window = frames_in(t, 0.03), frames_in(t, 0.03, 0.06)
        res = {"status": s["status"], "message": s["message"], "t_end [s]": float(t[-1])}
        if late.sum() > 1:
            res.update({"30-60 ms: p_inside / (sigma/R)": float(np.nanmean(p_in[window]) / laplace),
                        "30-60 ms: frame std / (sigma/R)": float(np.nanstd(p_in[window]) / laplace),
                        "30-60 ms: rms speed max [m/s]": float(rms[window].max()),
                        "30-60 ms: median particle speed, largest frame [m/s]": float(median[window].max()),
                        "30-60 ms: largest radius / R": float(rmax[window].max() / R)})
        if t[-1] > 0.1:
            res.update({"30-200 ms: p_inside / (sigma/R)": float(np.nanmean(p_in[late]) / laplace),
                        "30-200 ms: rms speed max [m/s]": float(rms[late].max()),
                        "30-200 ms: median particle speed, largest frame [m/s]": float(median[late].max()),
                        "150-200 ms: p_inside / (sigma/R)": float(np.nanmean(p_in[t >= 0.15]) / laplace)})
        out[label] = res
        ls = "-" if label.startswith("disc") else ":"
        axs[0].plot(t * 1e3, p_in / laplace, ls, label=label)
        axs[1].semilogy(t * 1e3, np.maximum(rms, 1e-6) * 1e3, ls, label=label)
    axs[0].axhline(1.0, color="k", ls="--")
    common.finish_axes(axs[0], "t [ms]", r"inside pressure / ($\sigma/R$)", "Laplace: the pairwise form", 6)
    axs[0].set_ylim(0, 2)
    common.finish_axes(axs[1], "t [ms]", "rms speed [mm/s]", "rms speed", 6)
    common.save_figure(fig, figure("validation_laplace_disc.png"), dpi=120)
    return out


# The integrator's Courant numbers of laplace_realisations: a change of the time step alone, whose
# own error is far below 1 %, that sends the square's chaotic settling into another arrangement.
REALISATION_CFL = {40: [0.27, 0.29, 0.30, 0.31, 0.33], 80: [0.27, 0.30, 0.31, 0.33]}


def laplace_realisations(eng, quick):
    """The square drop (cases/laplace_square.toml) at L/40 and L/80, each run at several Courant
    numbers (REALISATION_CFL; --quick: L/20, three): the relaxed drop's particles settle into an
    arrangement that a sub-percent change of the step changes, and its inside pressure with it.
    Reports each run's p_inside / (sigma/R) over 30-60 ms, and their mean, standard deviation
    and the standard error of the mean, the measure for a bound on p_inside."""
    R = R_DROP
    laplace = SIGMA_DROP / R
    cfl = {20: [0.27, 0.30, 0.33]} if quick else REALISATION_CFL
    runs = {f"L/{n}, cfl {c}": ("laplace_square", f"square_pairwise_{n}_cfl{c}",
                                [f"resolution.d0={2e-3 / n:.6g}", f"integrator.cfl={c}"])
            for n in sorted(cfl, reverse=True) for c in cfl[n]}  # the longest first
    done = series_of(eng, runs)
    out = {}
    for n in sorted(cfl):
        values = {}
        for c in cfl[n]:
            s, path = done[f"L/{n}, cfl {c}"]
            if s.get("status") != "finished":
                values[str(c)] = s.get("status")
                continue
            t, p_in, _, _, _ = inside_pressure(path)
            values[str(c)] = float(np.nanmean(p_in[frames_in(t, 0.03, 0.06)]) / laplace)
        p = np.array([v for v in values.values() if isinstance(v, float)])
        res = {"30-60 ms: p_inside / (sigma/R), by cfl": values}
        if len(p) > 1:
            res.update({"mean": float(p.mean()), "std": float(p.std(ddof=1)),
                        "standard error of the mean": float(p.std(ddof=1) / np.sqrt(len(p))),
                        "min, max": [float(p.min()), float(p.max())]})
        out[f"square, pairwise, L/{n}"] = res
    return out


# Exact start-up profiles of the viscous scenes (the references, not the solver): Morris, Fox &
# Zhu 1997 eq. (21) for Poiseuille flow, and the sine series of Couette flow. The same series
# are in tests/test_validation.cpp.
NU, L_CHANNEL = 1e-6, 1e-3


def poiseuille_exact(y, t, F=2e-4):
    L = L_CHANNEL
    v = F / (2 * NU) * y * (L - y)
    for n in range(200):
        k = 2 * n + 1
        v = v - 4 * F * L * L / (NU * np.pi ** 3 * k ** 3) * np.sin(np.pi * y * k / L) * np.exp(-k * k * np.pi ** 2 * NU * t / L ** 2)
    return v


def couette_exact(y, t, U0=2.5e-5):
    L = L_CHANNEL
    v = U0 * y / L
    for n in range(1, 401):
        v = v + 2 * U0 / (n * np.pi) * (-1) ** n * np.sin(n * np.pi * y / L) * np.exp(-n * n * np.pi ** 2 * NU * t / L ** 2)
    return v


def channel(eng, scene, exact, scale, scale_name, quick):
    """A viscous channel flow at L/d0 = 10, 20, 40 (20 in the suite): the error of u against the
    exact start-up at every output time, largest and RMS over the fluid, in units of `scale`;
    for Poiseuille also the paper's stress form (9). One figure: profiles and errors."""
    ns = [20] if quick else [10, 20, 40]
    variants = [(f"L/{n}", [f"resolution.d0={L_CHANNEL / n}"]) for n in ns]
    if scene == "poiseuille":
        variants += [(f"stress form (9), L/{n}", [f"resolution.d0={L_CHANNEL / n}", "physics.viscous_form=stress"])
                     for n in ([20] if quick else [20, 40])]
    out = {}
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    done = series(eng, scene, {label: (scene + "_" + re.sub(r"[^A-Za-z0-9]+", "_", label).strip("_"), sets)
                               for label, sets in variants})
    for label, sets in variants:
        s, path = done[label]
        r = Run(os.path.join(path, "particles.h5"))
        rows = []
        for i in range(1, len(r.times)):
            f = r.frame(i)
            fl = f["kind"] == 0
            e = (f["u"][fl] - exact(f["y"][fl], r.times[i])) / scale
            rows.append({"t [s]": float(r.times[i]), "max": float(np.abs(e).max()), "rms": float(np.sqrt(np.mean(e ** 2)))})
            if label == variants[min(1, len(variants) - 1)][0] or (quick and i == len(r.times) - 1):
                o = np.argsort(f["y"][fl])
                axs[0].plot(f["u"][fl][o] / scale, f["y"][fl][o] / L_CHANNEL, ".", ms=2)
                yy = np.linspace(0, L_CHANNEL, 200)
                axs[0].plot(exact(yy, r.times[i]) / scale, yy / L_CHANNEL, "k-", lw=0.6)
        out[label] = {"status": s["status"], "wall_time_s": s["wall_time_s"], "frames": rows,
                      "max over times": max(x["max"] for x in rows), "rms over times (max)": max(x["rms"] for x in rows)}
        axs[1].semilogy([x["t [s]"] for x in rows], [x["max"] for x in rows], "o-", label=f"{label}: max")
    axs[0].set_xlabel(f"u / {scale_name}")
    axs[0].set_ylabel("y / L")
    axs[0].set_title(f"{scene}: SPH (dots, L/20) and exact (lines)")
    axs[1].axhline(0.01, color="k", ls="--", lw=0.6)
    axs[1].set_xlabel("t [s]")
    axs[1].set_ylabel(f"largest |u - exact| / {scale_name}")
    axs[1].legend(fontsize=7)
    common.save_figure(fig, os.path.join(common.figures_dir(), f"validation_{scene}.png"), dpi=120)
    return out


def poiseuille(eng, quick):
    return channel(eng, "poiseuille", poiseuille_exact, 2e-4 * L_CHANNEL ** 2 / (8 * NU), "v0", quick)


def couette(eng, quick):
    return channel(eng, "couette", couette_exact, 2.5e-5, "U0", quick)


def tgv_l1(f, nu=0.01, U=1.0, L=1.0):
    """The L1 error of a Taylor-Green frame's velocity against the exact decaying field, over its
    amplitude U exp(-8 pi^2 nu t / L^2) (cases/taylor_green.toml's nu, U and L)."""
    fl = f["kind"] == 0
    k, x, y = 2 * np.pi / L, np.mod(f["x"][fl], L), np.mod(f["y"][fl], L)
    e = U * np.exp(-8 * np.pi ** 2 * nu / L ** 2 * f["time"])
    ue, ve = e * np.sin(k * x) * np.cos(k * y), -e * np.cos(k * x) * np.sin(k * y)
    return float(np.mean(np.hypot(f["u"][fl] - ue, f["v"][fl] - ve)) / e)


def taylor_green(eng, quick):
    """The Taylor-Green vortex (cases/taylor_green.toml: shifting on) at 50^2, 100^2 (and 200^2)
    to 2 s, and at 50^2 and 100^2 with shifting off: the velocity amplitude sqrt(E_k / E_k(0))
    against exp(-8 pi^2 nu t / L^2), the energy's decay rate fitted over [0, T], and the L1 error
    of the velocity field against the exact one at 1 s and 2 s, with its observed order."""
    ns = [50, 100] if quick else [50, 100, 200]
    nu, L, out = 0.01, 1.0, {}
    rate = 8 * np.pi ** 2 * nu / L ** 2  # of the velocity
    sets = lambda n: [f"resolution.d0={1.0 / n}", "output.end_time=2.0"]  # noqa: E731
    variants = {(n, "shifting"): (f"taylor_green_{n}", sets(n)) for n in ns}
    variants.update({(n, "no shifting"): (f"taylor_green_{n}_noshift", sets(n) + ["physics.shifting=none"])
                     for n in ns[:2]})
    done = series(eng, "taylor_green", variants)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    l1 = {}
    for (n, label), (s, path) in sorted(done.items()):
        run = Run(path)
        d = run.diagnostics()
        t, ke = d["t [s]"], d["kinetic_energy [J/m]"]
        amp = np.sqrt(ke / ke[0]) / np.exp(-rate * t) - 1
        res = {"status": s["status"], "wall_time_s": s["wall_time_s"], "t_end [s]": float(t[-1]),
               "largest amplitude error over [0, t_end]": float(np.abs(amp).max()),
               "amplitude error at t_end": float(amp[-1])}
        for T in (1.0, 2.0):
            if t[-1] < T - 1e-9:
                continue
            err = tgv_l1(run.frame(time=T))
            res[f"L1 velocity error / amplitude at {T:g} s"] = err
            if label == "shifting":
                l1.setdefault(T, []).append((n, err))
        out[f"{n}x{n} {label}"] = res
        ax[0].plot(t, amp, "-" if label == "shifting" else ":", label=f"{n}$^2$ {label}")
    for T, pts in l1.items():
        pts.sort()
        for (n0, e0), (n1, e1) in zip(pts, pts[1:]):
            out[f"observed order of the L1 error at {T:g} s, {n0}^2 -> {n1}^2"] = float(np.log(e0 / e1) / np.log(n1 / n0))
        ax[1].loglog([1.0 / n for n, _ in pts], [e for _, e in pts], "o-", label=f"t = {T:g} s")
    ax[0].axhspan(-0.02, 0.02, color="0.9", label="issue 46's bound")
    ax[0].set_ylim(-0.2, 0.1)
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("amplitude / exp(-8 pi^2 nu t) - 1")
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel("d0 / L")
    ax[1].set_ylabel("L1 velocity error / amplitude")
    ax[1].legend(fontsize=8)
    fig.suptitle("Taylor-Green vortex, Re = 100")
    common.save_figure(fig, figure("validation_taylor_green.png"), dpi=120)
    return out


GHIA = os.path.join(common.ROOT, "compare", "data", "ghia1982_u_centreline.csv")


def centreline_u(run, t_from):
    """u along x = L/2 averaged over the frames from t_from: the fluid within d0 of the line,
    binned by d0 in y, each bin at its particles' mean y (not its centre: under the lid u
    changes by 0.1 U over half a bin); -> (y, u) [m, m/s]."""
    d0 = float(run.attrs["d0 [m]"])
    edges = np.arange(0.0, 1.0 + d0, d0)
    sum_u, sum_y, counts = (np.zeros(len(edges) - 1) for _ in range(3))
    for i, t in enumerate(run.times):
        if t < t_from - 1e-9:
            continue
        f = run.frame(index=i)
        m = (f["kind"] == 0) & (np.abs(f["x"] - 0.5) < d0)
        b = np.clip(np.digitize(f["y"][m], edges) - 1, 0, len(counts) - 1)
        np.add.at(sum_u, b, f["u"][m])
        np.add.at(sum_y, b, f["y"][m])
        np.add.at(counts, b, 1)
    ok = counts > 0
    return sum_y[ok] / counts[ok], sum_u[ok] / counts[ok]


def cavity(eng, quick):
    """The lid-driven cavity (cases/cavity.toml) at Re = 100 (L/25, L/50 and L/100) and 1000
    (L/50, L/100), to 20 s: u on the vertical centreline over the last 5 s against Ghia, Ghia &
    Shin 1982's Table I, at its points inside the cavity."""
    ref = np.loadtxt(GHIA, delimiter=",", skiprows=4)
    cases = {(100, 25): [], (100, 50): [], (1000, 50): ["fluid.mu=1.0"]}
    if not quick:
        cases.update({(100, 100): [], (1000, 100): ["fluid.mu=1.0"]})
    done = series(eng, "cavity", {k: (f"cavity_re{k[0]}_{k[1]}", [f"resolution.d0={1.0 / k[1]}"] + v)
                                  for k, v in cases.items()})
    out = {}
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.5))
    for (re_, n), (s, path) in sorted(done.items()):
        col = 1 if re_ == 100 else 2
        ax_ = ax[0 if re_ == 100 else 1]
        res = {"status": s["status"], "wall_time_s": s["wall_time_s"]}
        if s["status"] == "finished":
            y, u = centreline_u(Run(path), 15.0)
            inner = (ref[:, 0] > 0) & (ref[:, 0] < 1)
            dev = np.interp(ref[inner, 0], y, u) - ref[inner, col]
            res.update({"largest |u - Ghia| / U": float(np.abs(dev).max()),
                        "at y / L": float(ref[inner, 0][np.argmax(np.abs(dev))]),
                        "RMS (u - Ghia) / U": float(np.sqrt(np.mean(dev ** 2)))})
            ax_.plot(u, y, "-", label=f"L/{n}")
        out[f"Re = {re_}, L/{n}"] = res
    for k, re_ in enumerate((100, 1000)):
        ax[k].plot(ref[:, k + 1], ref[:, 0], "ko", ms=4, mfc="none", label="Ghia et al. 1982")
        ax[k].set_xlabel("u / U on x = L/2")
        ax[k].set_ylabel("y / L")
        ax[k].set_title(f"Re = {re_}")
        ax[k].legend(fontsize=8)
    fig.suptitle("Lid-driven cavity, 15-20 s")
    common.save_figure(fig, figure("validation_cavity.png"), dpi=120)
    return out


BUCHNER = {k: os.path.join(common.ROOT, "compare", "data", f"buchner2002_pressure_{k}.csv") for k in ("P1", "P2")}


def windowed(t, p, lo, hi, w=0.1):
    """Means of p over windows of width w in t from lo to hi, their centres, and the RMS of p
    about its window's mean (the signal's noise)."""
    edges = np.arange(lo, hi + 1e-9, w)
    centres, means, dev2, n = [], [], 0.0, 0
    for a, b in zip(edges[:-1], edges[1:]):
        m = (t >= a) & (t < b)
        if m.sum() < 2:
            continue
        centres.append(0.5 * (a + b))
        means.append(p[m].mean())
        dev2 += float(((p[m] - p[m].mean()) ** 2).sum())
        n += int(m.sum())
    return np.array(centres), np.array(means), float(np.sqrt(dev2 / max(n, 1)))


def dam_break_buchner(eng, quick):
    """The dam break of Buchner 2002 (cases/dam_break_buchner.toml) to t sqrt(g/H) = 7 at H/40
    (and H/80), with the paper's recipe beside it at H/40: the far-wall pressures P1 and P2
    against the experiment, as 0.1-wide window means and the noise about them."""
    H, g = 0.6, 9.81
    ts, ps = np.sqrt(g / H), 1000 * g * H
    paper = ["physics.shifting=none", "physics.wall_model=paper", "physics.density_diffusion=none", "physics.mls=true"]
    variants = {"shifting, adami, H/40": ("buchner_40", []),
                "MLS, paper walls, no shifting, H/40": ("buchner_paper_40", paper)}
    if not quick:
        variants["shifting, adami, H/80"] = ("buchner_80", ["resolution.d0=0.0075"])
    done = series(eng, "dam_break_buchner", variants)
    ref = {k: np.loadtxt(f, delimiter=",", skiprows=5) for k, f in BUCHNER.items()}
    fig, ax = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    out = {}
    for label, (s, path) in done.items():
        pr = crownsph_io.probes(path)
        t = pr["t [s]"] * ts
        res = {"status": s["status"], "wall_time_s": s["wall_time_s"], "t_star_reached": float(t[-1]),
               "max_density_deviation": float(np.nanmax(crownsph_io.diagnostics(path)["max_density_deviation [-]"]))}
        rise = t[np.argmax(pr["P1 [Pa]"] / ps > 0.1)] if (pr["P1 [Pa]"] / ps > 0.1).any() else np.nan
        res["P1 rises past 0.1 rho g H at t*"] = float(rise)
        for i, (k, lo) in enumerate((("P1", 3.0), ("P2", 4.0))):
            p = pr[f"{k} [Pa]"] / ps
            c, m, noise = windowed(t, p, lo, min(7.0, t[-1]))
            dev = m - np.interp(c, ref[k][:, 0], ref[k][:, 1])
            res[k] = {"mean |window mean - Buchner|": float(np.abs(dev).mean()) if len(dev) else None,
                      "max |window mean - Buchner|": float(np.abs(dev).max()) if len(dev) else None,
                      "noise (RMS about the window means)": noise, "from t*": lo}
            line, = ax[i].plot(t, p, "-", lw=0.4, alpha=0.6)
            ax[i].plot(c, m, "-", lw=2, color=line.get_color(), label=f"{label} (0.1 means)")
        out[label] = res
    k = int(np.argmax(ref["P1"][:, 1] > 0.1))  # the first point past 0.1, and the one before
    (t0, p0), (t1, p1) = ref["P1"][k - 1], ref["P1"][k]
    rise_exp = float(t0 + (0.1 - p0) * (t1 - t0) / (p1 - p0))
    out["Buchner's P1 rises past 0.1 rho g H at t*"] = rise_exp
    for i, k in enumerate(("P1", "P2")):
        ax[i].plot(ref[k][:, 0], ref[k][:, 1], "k^", ms=4, label="Buchner 2002 (experiment)")
        ax[i].set_ylabel(f"{k}: p / (rho g H)")
        ax[i].set_ylim(-0.3, 1.5 if k == "P1" else 0.6)
        ax[i].legend(fontsize=7)
    ax[1].set_xlabel(r"$t\sqrt{g/H}$")
    ax[1].set_xlim(2, 7.1)
    fig.suptitle("Dam break: pressure on the far wall (H = 0.6 m, c = 20 sqrt(gH))")
    common.save_figure(fig, figure("validation_dam_break_buchner.png"), dpi=120)
    return out


# Taylor-Culick (cases/taylor_culick.toml): water, sigma = 0.0728 N/m, d0 = 50 um.
SIGMA_TC, RHO_TC, D0_TC = 0.0728, 1000.0, 5e-5


def sheet_block(e):
    """The --set of a sheet e [m] thick (10 mm of half-length, centred on y = 0)."""
    return f"block=[{{corner=[0.0, {-e / 2:.6g}], size=[1.0e-2, {e:.6g}], hydrostatic=false}}]"


TC_FIT_FROM = 3e-3  # [s] the rim's speeds are fitted from here on: its start-up has passed


def taylor_culick_measures(path, e):
    """The measures of docs/validation.md's Taylor-Culick section for the run in `path`, a sheet
    e [m] thick, from its diagnostics.csv (output.measures = ["sheet"]), in units of 2 sigma and of
    V = sqrt(2 sigma / (rho e)):
    - the tension: the half-sheet's x-momentum falls at it (the pull of the other half);
    - the speeds of the sheet's end and of the rim's centre, fitted from TC_FIT_FROM on;
    - the share of the half-sheet's x-momentum in the sheet ahead of the rim at the end (zero in
      Taylor-Culick's picture, where the sheet ahead is at rest);
    - the jumps of the sheet's end by more than 1 mm between frames (the rim or the sheet broke
      off), and the particles with no other within 2h at the end.
    Returns (those numbers, {"t": frame times [s], "centre": the rim's centre [m]})."""
    V = np.sqrt(2 * SIGMA_TC / (RHO_TC * e))
    d = Run(path).diagnostics()
    t, tip, centre, px = d["t [s]"], d["sheet_end [m]"], d["sheet_rim_centre [m]"], d["momentum_x [kg/s]"]
    late = t >= TC_FIT_FROM - 1e-9
    fit = (lambda z: float(-np.polyfit(t[late], z[late], 1)[0] / V)) if late.sum() > 2 else (lambda z: None)
    return {"t_end [s]": float(t[-1]), "V_TC [m/s]": float(V),
            "tension / (2 sigma)": float(-np.polyfit(t, px, 1)[0] / (2 * SIGMA_TC)),
            "rim speed / V_TC": fit(tip), "rim centre speed / V_TC": fit(centre),
            "momentum share ahead of the rim at the end": float(d["sheet_momentum_ahead [-]"][-1]),
            "sheet end jumps over 1 mm": int((np.abs(np.diff(tip)) > 1e-3).sum()),
            "isolated particles at the end (none within 2h)": int(d["isolated_particles"][-1])}, \
        {"t": t, "centre": centre}


TC_CFL = (0.27, 0.3, 0.33)  # the pair tension's realisations (as laplace_realisations')


def taylor_culick(eng, quick):
    """The rim of a free sheet retracting under surface tension, against the Taylor-Culick speed
    sqrt(2 sigma / (rho e)), at e = 4, 6, 10 d0 (the pair tension also at 3), for the stress form (7)
    as written and csf (these at MODEL.md's alpha_pi = 1), and the pair tension (the scene's form,
    at its alpha_pi = 0.1, and at alpha_pi = 1). The pair tension's runs at three Courant numbers
    each (TC_CFL): a realisation moves the rim's speed as it moves the Laplace drop's pressure.
    taylor_culick_measures gives the numbers. The pair tension at e = 300 um also at d0 = 25 um
    (12 rows): a resolution study."""
    T = 4e-3 if quick else 9e-3
    # (7) and csf at MODEL.md's alpha_pi = 1 (docs/validation.md section 9).
    forms = {"(7) as written": ["physics.surface_form=stress", "physics.alpha_pi=1"],
             "csf": ["physics.surface_form=csf", "physics.alpha_pi=1"],
             "pairwise": ["physics.surface_form=pairwise"],
             "pairwise, alpha_pi = 1": ["physics.surface_form=pairwise", "physics.alpha_pi=1"]}
    thick = [6] if quick else [3, 4, 6, 10]
    variants = {}
    for f, sets in forms.items():
        for e in thick:
            if (f == "csf" and e != 6) or (e == 3 and not f.startswith("pairwise")):
                continue
            for cfl in (TC_CFL if f.startswith("pairwise") and not quick else (0.3,)):
                name = f"tc_{re.sub(r'[^A-Za-z0-9]+', '_', f).strip('_')}_e{e}" + (f"_cfl{cfl:g}" if cfl != 0.3 else "")
                variants[(f, e, D0_TC, cfl)] = (name, [sheet_block(e * D0_TC), f"output.end_time={T}",
                                                       f"integrator.cfl={cfl}"] + sets)
    if not quick:  # the same 300 um sheet at half the spacing
        variants[("pairwise", 12, D0_TC / 2, 0.3)] = (
            "tc_pairwise_e12_d0_25um",
            [sheet_block(6 * D0_TC), f"output.end_time={T}", f"resolution.d0={D0_TC / 2}"] + forms["pairwise"])
    done = series(eng, "taylor_culick", variants)
    out, labelled = {}, set()
    fig, axs = plt.subplots(1, 2, figsize=(11, 4))
    for (f, e, d0, cfl), (s, path) in done.items():
        res, t = {"status": s["status"], "message": s["message"], "integrator.cfl": cfl}, None
        if os.path.exists(os.path.join(path, "particles.h5")):
            numbers, track = taylor_culick_measures(path, e * d0)
            res.update(numbers)
            t, centre = track["t"], track["centre"]
        fine = d0 < D0_TC
        key = f"{f}, e = {e} d0" + (f", d0 = {d0 * 1e6:g} um" if fine else "") + (f", cfl {cfl:g}" if cfl != 0.3 else "")
        out[key] = res
        colour = f"C{list(forms).index(f)}"
        if e * d0 == 6 * D0_TC and cfl == 0.3 and t is not None:
            axs[0].plot(t * 1e3, (centre[0] - centre) * 1e3, ls=":" if fine else "-", color=colour,
                        label=f + (f", d0 = {d0 * 1e6:g} um" if fine else ""))
        if not fine and res.get("rim centre speed / V_TC") is not None:  # the pair tension's cfl side by side
            dx = 0.25 * (cfl - 0.3) / 0.03 + 0.08 * (list(forms).index(f) - 3)
            torn = res["sheet end jumps over 1 mm"] > 0  # the sheet tore or the rim broke off: x
            axs[1].plot([e + dx], [res["rim centre speed / V_TC"]], "x" if torn else "o", color=colour,
                        label=None if f in labelled else f)
            labelled.add(f)
    tt = np.linspace(0, T, 50)
    axs[0].plot(tt * 1e3, np.sqrt(2 * SIGMA_TC / (RHO_TC * 6 * D0_TC)) * tt * 1e3, "k--", label="Taylor-Culick")
    common.finish_axes(axs[0], "t [ms]", "travel of the rim's centre [mm]", "Taylor-Culick, e = 300 um", 7)
    axs[1].axhspan(0.9, 1.1, color="0.9")
    axs[1].axhline(1.0, color="k", ls="--")
    axs[1].set_ylim(0, 1.5)
    common.finish_axes(axs[1], "sheet thickness e [d0]", "rim centre speed / sqrt(2 sigma / (rho e))",
                       f"from {TC_FIT_FROM * 1e3:g} to {T * 1e3:g} ms (pair tension: cfl 0.27, 0.3, 0.33; x: torn)", 7)
    common.save_figure(fig, figure("validation_taylor_culick.png"), dpi=120)
    return out


def damped_mode(t, amp, t_fit):
    """The least-squares fit of a(t) = A exp(-g t) sin(w t + phi) + C over [0, t_fit] [s], by a
    grid over w (0.1 to 4 times the 2D mode-2 frequency of the drop below) and g, A, phi and C
    linear at each: (period [s], decay rate g [1/s], amplitude A, RMS residual)."""
    m = t <= t_fit + 1e-12
    t, amp = t[m], amp[m]
    best = None
    for w in np.linspace(0.1, 4, 391) * OSC_W0:
        for g in np.linspace(0, 1.5, 151) * OSC_W0:
            e = np.exp(-g * t)
            M = np.c_[e * np.sin(w * t), e * np.cos(w * t), np.ones_like(t)]
            c = np.linalg.lstsq(M, amp, rcond=None)[0]
            r = float(np.sum((M @ c - amp) ** 2))
            if best is None or r < best[0]:
                best = (r, w, g, c)
    r, w, g, c = best
    return 2 * np.pi / w, g, float(np.hypot(c[0], c[1])), float(np.sqrt(r / len(t)))


# The oscillating drop (cases/oscillating_drop.toml): R = 1.128 mm, mode 2, 2D capillary law.
OSC_R, OSC_SIGMA, OSC_RHO = 2.2568e-3 / 2, 0.0728, 1000.0
OSC_W0 = np.sqrt(6 * OSC_SIGMA / (OSC_RHO * OSC_R ** 3))  # [1/s] n (n^2 - 1) sigma / (rho R^3), n = 2
OSC_STRAIN = 27.6  # [1/s] the scene's velocity_gradient: x stretched by OSC_STRAIN / w0 at the first extremum,
# so that the deformation (<x^2> - <y^2>) / (<x^2> + <y^2>) reaches 2 OSC_STRAIN / w0 there


def oscillating_drop(eng, quick):
    """Issue 47's capillary oscillation: a drop set oscillating in mode 2 by a small straining
    velocity, its deformation (diagnostics.csv drop_deformation) fitted by a damped sine over the
    first 1.5 periods of the capillary law, against w0^2 = 6 sigma / (rho R^3) and Lamb's decay
    4 nu / R^2 for a cylinder of liquid. The pair tension (the scene's) at two viscosities and two
    resolutions, and csf at the square drop's sound speed and the scene's. Monaghan's Pi (alpha_pi = 0.1) adds a
    viscosity of its own, the same at both viscosities: the difference of the two decay rates is
    the physical viscosity's, 4 (nu_2 - nu_1) / R^2."""
    d0s = [5e-5] if quick else [5e-5, 2.5e-5]
    csf = ["physics.surface_form=csf"]
    variants = {}
    for d0 in sorted(d0s):  # the longest first
        for mu in (0.005, 0.02):
            variants[("pair tension", mu, d0)] = (f"osc_pairwise_mu{mu:g}_R{round(OSC_R / d0)}",
                                                  [f"resolution.d0={d0}", f"fluid.mu={mu}", "output.end_time=0.03"])
    for c in (5, 20):  # the square drop's sound speed and the scene's
        variants[(f"csf, c = {c} m/s", 0.005, 5e-5)] = (f"osc_csf_c{c}_mu0.005_R23",
                                                       csf + [f"fluid.c={c}", "output.end_time=0.03"])
    done = series(eng, "oscillating_drop", variants)
    T0 = 2 * np.pi / OSC_W0
    out = {"capillary period T0 [s]": float(T0)}
    fig, ax = plt.subplots(figsize=(8, 4))
    for (form, mu, d0), (s, path) in done.items():
        res = {"status": s["status"], "message": s["message"]}
        if os.path.exists(os.path.join(path, "diagnostics.csv")):
            d = Run(path).diagnostics()
            t, amp = d["t [s]"], d["drop_deformation [-]"]
            nu = mu / OSC_RHO
            g_nu = 4 * nu / OSC_R ** 2
            T, g, A, rms = damped_mode(t, amp, 1.5 * T0)
            k = next(i for i in range(1, len(t) - 1) if abs(amp[i]) >= abs(amp[i + 1]))  # first extremum
            ext = [i for i in range(1, len(t) - 1) if (amp[i] - amp[i - 1]) * (amp[i + 1] - amp[i]) < 0]
            res.update({"first extremum: t [s], deformation [-]": [float(t[k]), float(amp[k])],
                        "extrema within 2.5 T0 [-]": [float(amp[i]) for i in ext if t[i] <= 2.5 * T0][:6],
                        "capillary law's first extremum: t [s], deformation [-]": [float(T0 / 4), float(2 * OSC_STRAIN / OSC_W0)],
"period [s]": T, "period / the capillary law's (damped)": float(T / (2 * np.pi / np.sqrt(OSC_W0 ** 2 - g_nu ** 2))),
                        "decay rate [1/s]": g, "Lamb's viscous decay rate [1/s]": g_nu, "amplitude [-]": A,
                        "fit's RMS residual [-]": rms, "isolated particles, most in a frame": int(d["isolated_particles"].max())})
            ax.plot(t * 1e3, amp, label=f"{form}, mu = {mu:g} Pa s, R/d0 = {OSC_R / d0:.0f}")
        out[f"{form}, mu = {mu:g} Pa s, R/d0 = {OSC_R / d0:.0f}"] = res
    for d0 in d0s:
        a, b = (out.get(f"pair tension, mu = {mu:g} Pa s, R/d0 = {OSC_R / d0:.0f}", {}) for mu in (0.005, 0.02))
        if "decay rate [1/s]" in a and "decay rate [1/s]" in b:
            out[f"pair tension, R/d0 = {OSC_R / d0:.0f}: decay rate difference / Lamb's"] = float(
                (b["decay rate [1/s]"] - a["decay rate [1/s]"]) / (4 * (0.02 - 0.005) / OSC_RHO / OSC_R ** 2))
    tt = np.linspace(0, 0.03, 400)
    g = 4 * 0.005 / OSC_RHO / OSC_R ** 2  # Lamb's decay at mu = 0.005 Pa s
    ax.plot(tt * 1e3, 2 * OSC_STRAIN / OSC_W0 * np.exp(-g * tt) * np.sin(OSC_W0 * tt), "k--",
            label="capillary law, mu = 0.005 Pa s")
    common.finish_axes(ax, "t [ms]", "(<x²> − <y²>) / (<x²> + <y²>)", "Drop oscillating in mode 2", 7)
    common.save_figure(fig, figure("validation_oscillating_drop.png"), dpi=120)
    return out


def capillary_times(eng, quick):
    """Issue 18's flung-particle check: the pairwise form over 100 capillary times, the square drop
    and the disc (t = sqrt(rho R^3 / sigma) = 4.44 ms, to 0.45 s) at L/40 and R/d0 = 23, and the
    6 d0 sheet (t = sqrt(rho e^3 / sigma) = 0.61 ms, to 61 ms). From diagnostics.csv: the frames
    with a particle that has no other fluid particle within 2h (isolated_particles), and for the
    drops the inside pressure over the last 100 ms. --quick: 10 capillary times."""
    R = R_DROP
    n = 10 if quick else 100
    t_drop, t_sheet = np.sqrt(1000 * R ** 3 / SIGMA_DROP), np.sqrt(RHO_TC * (6 * D0_TC) ** 3 / SIGMA_TC)
    end = {"square": n * t_drop, "disc": n * t_drop, "sheet": n * t_sheet}
    variants = {  # the longest first
        "square": ("laplace_square", f"square_pairwise_40_{n}tc",
                   [f"output.end_time={end['square']:.4g}", "output.interval=0.01"]),
        "disc": ("laplace_disc", f"disc_pairwise_23_{n}tc",
                 [f"output.end_time={end['disc']:.4g}", "output.interval=0.01"]),
        # The retracted sheet is a blob of radius 1.4 mm that oscillates. At the scene's alpha_pi =
        # 0.1 its rims meet at the symmetry plane at 13 ms and throw jets up and down that shed
        # droplets at up to 1.9 m/s: they reach 91 mm by 61 ms (a domain 6 mm high lost one at 17 ms).
        "sheet": ("taylor_culick", f"tc_pairwise_e6_{n}tc",
                  ["physics.surface_form=pairwise", f"output.end_time={end['sheet']:.4g}", "output.interval=0.001",
                   "domain.y_min=-0.1", "domain.y_max=0.1"]),
    }
    out = {}
    for label, (s, path) in series_of(eng, variants).items():
        d = Run(path).diagnostics()
        t, iso = d["t [s]"], d["isolated_particles"]
        tc = t_sheet if label == "sheet" else t_drop
        res = {"status": s["status"], "message": s["message"], "capillary time [s]": float(tc),
               "t_end [s]": float(t[-1]), "t_end / capillary time": float(t[-1] / tc),
               "frames": int(len(t)), "frames with an isolated particle": int((iso > 0).sum()),
               "most isolated particles in a frame": int(iso.max()),
               "first frame with one [s]": float(t[iso > 0][0]) if (iso > 0).any() else None}
        if label != "sheet" and os.path.exists(os.path.join(path, "particles.h5")):
            tp, p_in, rms, rmax, _ = inside_pressure(path)
            last = tp >= tp[-1] - 0.1 - 1e-9
            res.update({"last 100 ms: p_inside / (sigma/R)": float(np.nanmean(p_in[last]) / (SIGMA_DROP / R)),
                        "last 100 ms: rms speed max [m/s]": float(rms[last].max()),
                        "last 100 ms: largest radius / R": float(rmax[last].max() / R)})
        out[label] = res
    return out


def axisymmetric(eng, quick):
    """Issue 48's axisymmetric geometry on 3D laws: Poiseuille flow in a pipe, u = F (R^2 - r^2) /
    (4 nu) at 1.5 R^2/nu (R: the wall's R-row, from the frame), at R/d0 = 20.5 and 40.5; and the
    cylindrical tank's hydrostatic pressure at d0 = 10 and 5 mm, with the rings' mass (diagnostics.csv
    mass [kg]) against rho0 pi R^2 H."""
    pipe_d0s = [5e-5] if quick else [5e-5, 2.5e-5]
    tank_d0s = [0.01] if quick else [0.01, 0.005]
    runs = {}
    for d0 in pipe_d0s:
        runs[("pipe", d0)] = ("pipe_poiseuille", f"axi_pipe_{d0:g}", [f"resolution.d0={d0}"])
    for d0 in tank_d0s:
        runs[("tank", d0)] = ("hydrostatic_cylinder", f"axi_tank_{d0:g}", [f"resolution.d0={d0}"])
    done = series_of(eng, runs)
    out = {}
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    for (kind, d0), (s, path) in done.items():
        res = {"status": s["status"], "message": s["message"], "wall_time_s": s.get("wall_time_s")}
        if s["status"] == "finished":
            f = Run(path).frame()
            fl = f["kind"] == 0
            if kind == "pipe":
                R = float(f["x"][f["kind"] == 1].min())  # the wall's R-row
                F, nu = 2e-4, 1e-6
                v0 = F * R ** 2 / (4 * nu)
                r, v = f["x"][fl], f["v"][fl]
                res.update({"R / d0": R / d0, "largest |u - F (R^2 - r^2) / (4 nu)| / v0": float(
                    np.abs(v - F * (R ** 2 - r ** 2) / (4 * nu)).max() / v0)})
                axs[0].plot(r / R, v / v0, ".", ms=2, label=f"R/d0 = {R / d0:.1f}")
            else:
                y, p = f["y"][fl], f["p"][fl]
                d = Run(path).diagnostics()
                mass = d["mass [kg]"]
                res.update({"RMS of p - rho0 g (H - y) / (rho0 g H)": float(
                    np.sqrt(np.mean((p - 1000 * 9.81 * (0.2 - y)) ** 2)) / (1000 * 9.81 * 0.2)),
                            "max speed at the end [m/s]": float(np.hypot(f["u"], f["v"])[fl].max()),
                            "mass [kg]": float(mass[0]), "mass drift [-]": float(abs(mass[-1] / mass[0] - 1))})
                axs[1].plot(p, y, ".", ms=2, label=f"d0 = {d0 * 1e3:g} mm")
        out[f"{kind}, d0 = {d0:g} m"] = res
    rr = np.linspace(0, 1, 50)
    axs[0].plot(rr, 1 - rr ** 2, "k--", label="F (R² − r²) / (4ν)")
    common.finish_axes(axs[0], "r / R", "u / v0", "Poiseuille flow in a pipe at 1.5 R²/ν", 7)
    yy = np.linspace(0, 0.2, 50)
    axs[1].plot(1000 * 9.81 * (0.2 - yy), yy, "k-", label="ρ0 g (H − y)")
    common.finish_axes(axs[1], "p [Pa]", "y [m]", "Cylindrical tank at 1 s", 7)
    common.save_figure(fig, figure("validation_axisymmetric.png"), dpi=120)
    return out


def taylor_green_shift(eng, quick):
    """The Taylor-Green vortex's L1 error at 1 s over the shift's coefficient A (U_s = c/10, the
    scene's) at 50^2, 100^2 and 200^2: where the optimum lies at each resolution (issue 46's
    convergence study)."""
    grid = {50: [4, 8, 16], 100: [2, 4, 8], 200: [1, 2, 4, 8]}
    if quick:
        grid = {50: [4, 8]}
    runs = {(n, A): (f"taylor_green_{n}_A{A:g}", [f"resolution.d0={1.0 / n}", "output.end_time=1.0",
                                                 f"physics.shifting_coefficient={A}"])
            for n, As in grid.items() for A in As}
    done = series(eng, "taylor_green", runs)
    out = {}
    for (n, A), (s, path) in sorted(done.items()):
        res = {"status": s["status"], "message": s["message"], "wall_time_s": s["wall_time_s"]}
        if s["status"] == "finished":
            res["L1 velocity error / amplitude at 1 s"] = tgv_l1(Run(path).frame(time=1.0))
        out[f"{n}x{n}, A = {A:g}"] = res
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    sweep.add_arguments(ap)
    scenes = {"hydrostatic_tank": hydrostatic, "dam_break": dam_break,
              "dam_break_buchner": dam_break_buchner, "elliptical_drop": elliptical,
              "square_drop": square, "poiseuille": poiseuille, "couette": couette,
              "taylor_green": taylor_green, "cavity": cavity, "taylor_culick": taylor_culick, "laplace_disc": laplace_disc,
              "capillary_times": capillary_times, "laplace_realisations": laplace_realisations,
              "oscillating_drop": oscillating_drop, "axisymmetric": axisymmetric,
              "taylor_green_shift": taylor_green_shift}
    ap.add_argument("--only", nargs="+", choices=sorted(scenes))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="an override for every run (repeatable): the results go to validation.json "
                         "as 'SCENE [KEY=VALUE ...]', the runs and figures to runs/validation/")
    a = ap.parse_args()
    global TAG
    EXTRA.extend(a.set)
    TAG = "".join("_" + re.sub(r"[^A-Za-z0-9.]+", "_", kv) for kv in a.set)
    os.makedirs(RUNS, exist_ok=True)
    path = os.path.join(common.figures_dir(), "validation.json")
    new = {}
    with sweep.Engine.from_args(a) as eng:
        for name in a.only or scenes:
            new[name + (f" [{' '.join(a.set)}]" if a.set else "")] = scenes[name](eng, a.quick)
        if eng.failures:
            new["failed_runs"] = eng.failures
    # Read at the end, not the start, so that two studies run side by side keep each other's keys.
    res = json.load(open(path)) if (a.only or a.set) and os.path.exists(path) else {}
    res.update(new)
    txt = json.dumps(res, indent=1, default=str)
    print(txt)
    with open(path, "w") as f:
        f.write(txt + "\n")


if __name__ == "__main__":
    sweep.run_study(main)
