#!/usr/bin/python3
"""Draws one frame of a crownsph run: particles coloured by a field.

usage: /usr/bin/python3 compare/plot_frame.py RUN_DIR [--time T] [--field p|rho|speed|v] [--out FILE.png]
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from crownsph_io import Run, mirrored
from drawing import MM, UNITS, draw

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
    fig, ax = plt.subplots(figsize=(10, 4.5))
    d0 = float(run.attrs.get("d0 [m]", 1e-4))
    xf, yf = fr["x"][fluid] * MM, fr["y"][fluid] * MM
    pad = 1.0
    xlim = (xf.min() - pad, xf.max() + pad)
    ylim = (min(yf.min(), 0) - pad, yf.max() + pad)
    sc = draw(ax, fr, a.field, d0, xlim, ylim)
    fig.colorbar(sc, ax=ax, label=f"{a.field} [{UNITS[a.field]}] (1-99 percentile)", extend="both")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"{os.path.basename(os.path.normpath(a.run))}: t = {fr['time'] * 1e3:.3f} ms, step {fr['step']}")
    out = a.out or os.path.join(a.run, "final.png")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(f"picture    {out}")


if __name__ == "__main__":
    main()
