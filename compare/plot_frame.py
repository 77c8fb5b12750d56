#!/usr/bin/python3
"""Draws one frame of a crownsph run: particles coloured by a field.

usage: /usr/bin/python3 compare/plot_frame.py RUN_DIR [--time T] [--field p|rho|speed|v] [--out FILE.png]
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from crownsph_io import Run, mirrored

UNITS = {"p": "Pa", "rho": "kg/m$^3$", "speed": "m/s", "u": "m/s", "v": "m/s"}


def field_values(fr, name):
    if name == "speed":
        return np.hypot(fr["u"], fr["v"])
    return fr[name]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--time", type=float, default=None, help="time [s]; default: last frame")
    ap.add_argument("--field", default="p", choices=sorted(UNITS))
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    run = Run(os.path.join(a.run, "particles.h5"))
    fr = mirrored(run.frame(time=a.time), run.symmetric)
    fluid = fr["kind"] == 0
    wall = ~fluid
    fig, ax = plt.subplots(figsize=(10, 4.5))
    scale = 1e3  # plot in mm
    d0 = float(run.attrs.get("d0 [m]", 1e-4))
    xf, yf = fr["x"][fluid] * scale, fr["y"][fluid] * scale
    pad = 1.0
    xlim = (xf.min() - pad, xf.max() + pad)
    # Marker diameter = d0 on the page: axis width [in] * 72 pt/in per data range.
    size = max(0.2, (0.75 * 8.5 * 72 * d0 * scale / (xlim[1] - xlim[0])) ** 2)
    ax.scatter(fr["x"][wall] * scale, fr["y"][wall] * scale, s=size, c="0.6", marker="s", linewidths=0)
    vals = field_values(fr, a.field)[fluid]
    lo, hi = np.percentile(vals, [1, 99])  # a few impact outliers would wash out the scale
    sc = ax.scatter(fr["x"][fluid] * scale, fr["y"][fluid] * scale, s=size, c=vals, cmap="viridis", linewidths=0,
                    vmin=lo, vmax=hi)
    fig.colorbar(sc, ax=ax, label=f"{a.field} [{UNITS[a.field]}] (1-99 percentile)", extend="both")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"{os.path.basename(os.path.normpath(a.run))}: t = {fr['time'] * 1e3:.3f} ms, step {fr['step']}")
    ax.set_xlim(*xlim)
    ax.set_ylim(min(yf.min(), 0) - pad, yf.max() + pad)
    out = a.out or os.path.join(a.run, "final.png")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(f"picture    {out}")


if __name__ == "__main__":
    main()
