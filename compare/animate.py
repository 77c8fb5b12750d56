#!/usr/bin/python3
"""Turns a run's frames into an animation and a strip of snapshots, coloured by one field, with
the time on every frame. MP4 when Debian's ffmpeg is installed (`apt install ffmpeg`), GIF
otherwise (Pillow, which matplotlib depends on). The run's particles.xdmf opens the same
frames in ParaView.

usage: /usr/bin/python3 compare/animate.py RUN_DIR [--field speed|p|rho|u|v] [--out FILE]
       [--fps 8] [--strip 6] [--zoom XMIN,XMAX,YMIN,YMAX (mm)] [--vmin V] [--vmax V]

Writes FILE (default RUN_DIR/animation.mp4 or .gif) and RUN_DIR/strip.png.
"""
import argparse
import os
import shutil

import matplotlib

matplotlib.use("Agg")
import matplotlib.animation as animation  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from crownsph_io import Run, mirrored  # noqa: E402
from drawing import MM, UNITS, draw, field_values  # noqa: E402


def limits(frames, zoom):
    if zoom:
        x0, x1, y0, y1 = zoom
        return (x0, x1), (y0, y1)
    xs = np.concatenate([f["x"] for f in frames]) * MM
    ys = np.concatenate([f["y"] for f in frames]) * MM
    return (xs.min() - 0.5, xs.max() + 0.5), (min(ys.min(), 0) - 0.5, np.percentile(ys, 99.9) + 0.5)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--field", default="speed", choices=sorted(UNITS))
    ap.add_argument("--out", default=None)
    ap.add_argument("--fps", type=float, default=8)
    ap.add_argument("--strip", type=int, default=6, help="snapshots in the strip (evenly spaced frames)")
    ap.add_argument("--zoom", default=None, help="xmin,xmax,ymin,ymax in mm")
    ap.add_argument("--vmin", type=float, default=None)
    ap.add_argument("--vmax", type=float, default=None)
    a = ap.parse_args()
    run = Run(a.run)
    if len(run.times) == 0:
        raise SystemExit(f"{a.run}: no complete frame to draw")
    d0 = float(run.attrs["d0 [m]"])
    frames = [mirrored(run.frame(k), run.symmetric) for k in range(len(run.times))]
    xlim, ylim = limits(frames, [float(v) for v in a.zoom.split(",")] if a.zoom else None)
    # One colour scale for the whole run: the 1-99 percentile over all frames unless given.
    vals = np.concatenate([field_values(f, a.field)[f["kind"] == 0] for f in frames])
    vmin = np.percentile(vals, 1) if a.vmin is None else a.vmin
    vmax = np.percentile(vals, 99) if a.vmax is None else a.vmax
    label = f"{a.field} [{UNITS[a.field]}]"
    name = os.path.basename(os.path.normpath(a.run))

    aspect = (ylim[1] - ylim[0]) / (xlim[1] - xlim[0])
    fig, ax = plt.subplots(figsize=(9, max(2.5, 9 * aspect) + 0.8), layout="constrained")

    def frame(k):
        ax.clear()
        sc = draw(ax, frames[k], a.field, d0, xlim, ylim, vmin=vmin, vmax=vmax)
        ax.set_title(f"{name}: t = {frames[k]['time'] * 1e3:.3f} ms", loc="left", fontsize=10)
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        return sc

    fig.colorbar(frame(0), ax=ax, label=label, shrink=0.8)
    use_mp4 = shutil.which("ffmpeg") is not None
    out = a.out or os.path.join(a.run, "animation." + ("mp4" if use_mp4 else "gif"))
    writer = animation.FFMpegWriter(fps=a.fps) if out.endswith(".mp4") else animation.PillowWriter(fps=a.fps)
    animation.FuncAnimation(fig, frame, frames=len(frames)).save(out, writer=writer, dpi=100)
    plt.close(fig)
    print(f"animation  {out} ({len(frames)} frames)")

    picks = np.unique(np.linspace(0, len(frames) - 1, min(a.strip, len(frames))).round().astype(int))
    fig, axes = plt.subplots(len(picks), 1, figsize=(9, (max(1.6, 9 * aspect) + 0.4) * len(picks)), squeeze=False,
                             layout="constrained")
    for ax_k, k in zip(axes[:, 0], picks):
        sc = draw(ax_k, frames[k], a.field, d0, xlim, ylim, vmin=vmin, vmax=vmax)
        ax_k.set_title(f"t = {frames[k]['time'] * 1e3:.3f} ms", loc="left", fontsize=9)
        ax_k.set_ylabel("y [mm]")
    axes[-1, 0].set_xlabel("x [mm]")
    fig.colorbar(sc, ax=axes[:, 0], label=label, shrink=0.5)
    strip_path = os.path.join(a.run, "strip.png")
    fig.savefig(strip_path, dpi=110)
    print(f"strip      {strip_path}")


if __name__ == "__main__":
    main()
