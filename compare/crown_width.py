#!/usr/bin/python3
"""Crown width against time from a run's diagnostics.csv, with a least-squares fit of
x_c = c (t - t0)^(1/2), beside the paper's x_c = 0.0075 (t - 0.3)^(1/2) (x_c in m, t in ms),
the geometric law sqrt(D U t) and Yarin & Weiss' R = D (2/(3H*))^(1/4) (tU/D - T0)^(1/2).

usage: /usr/bin/python3 compare/crown_width.py RUN_DIR [--out FILE.png] [--tmin 0.5e-3]
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from common import fit_sqrt
from crownsph_io import diagnostics
from paper import D, half_width_law


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--out", default=None)
    ap.add_argument("--tmin", type=float, default=0.5e-3, help="fit from this time on [s]")
    a = ap.parse_args()
    summary = json.load(open(os.path.join(a.run, "summary.json")))
    U = summary["derived"]["U [m/s]"]
    Hs = summary["derived"]["H_star"]
    d = diagnostics(a.run)
    t, half, full = d["t [s]"], d["crown_half_width [m]"], d["crown_full_width [m]"]
    m = (t >= a.tmin) & np.isfinite(half)
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for name, x, style in (("half-width", half, "o"), ("full width", full, "s")):
        c, t0, r = fit_sqrt(t[m], x[m])
        # c in m/s^0.5 -> the paper's units (x in m, t in ms): c_ms = c * sqrt(1e-3)
        print(f"{name}: x_c = {c * np.sqrt(1e-3):.5f} (t - {t0 * 1e3:.3f})^1/2  [m, ms], RMS residual {r * 1e3:.3f} mm")
        ax.plot(t * 1e3, x * 1e3, style, ms=4, label=f"crownsph {name}")
        tt = np.linspace(max(t0, 0) + 1e-7, t.max(), 200)
        ax.plot(tt * 1e3, c * np.sqrt(tt - t0) * 1e3, "-", lw=1,
                label=f"fit {c * np.sqrt(1e-3):.4f}(t - {t0 * 1e3:.2f})$^{{1/2}}$")
    tt = np.linspace(0.3e-3, t.max(), 200)
    ax.plot(tt * 1e3, half_width_law(tt) * 1e3, "k--", label="paper 0.0075(t - 0.3)$^{1/2}$")
    ax.plot(tt * 1e3, np.sqrt(D * U * tt) * 1e3, "k:", label=r"$\sqrt{DUt}$")
    T0 = 0.0
    yw = D * (2 / (3 * Hs)) ** 0.25 * np.sqrt(np.maximum(tt * U / D - T0, 0))
    ax.plot(tt * 1e3, yw * 1e3, "k-.", label="Yarin & Weiss (T0 = 0)")
    ax.set_xlabel("t [ms]")
    ax.set_ylabel("x_c [mm]")
    ax.set_title(os.path.basename(os.path.normpath(a.run)), fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    out = a.out or os.path.join(a.run, "crown_width.png")
    fig.savefig(out, dpi=130)
    print("picture   ", out)


if __name__ == "__main__":
    main()
