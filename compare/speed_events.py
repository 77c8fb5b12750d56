#!/usr/bin/python3
"""Where a drop's residual motion sits: per frame of a run (a single drop, no walls), the rms
speed of all fluid particles and without the K fastest, and the K fastest particles' speeds,
depths below the surface (R - r about the centroid, in d0, R the area-equivalent radius) and
angles about the centroid. A rearrangement of a few particles shows as the fastest at one angle
and one depth; a drop that rings as a whole does not. docs/validation.md section 10.

usage: /usr/bin/python3 compare/speed_events.py RUN_DIR [--from T0] [--to T1] [--k K] [--json FILE]
  T0, T1 [s]: the frames' window (default: all); K: how many fastest particles (default 10)
"""
import argparse
import json
import math

import numpy as np

from crownsph_io import Run


def frame_events(fr, d0, k):
    """The numbers of one frame (a dict of crownsph_io.Run.frame) as a dict, SI units."""
    fluid = fr["kind"] == 0
    x, y, u, v = (fr[q][fluid] for q in ("x", "y", "u", "v"))
    speed = np.hypot(u, v)
    radius = math.sqrt(x.size * d0 * d0 / math.pi)  # area-equivalent: each particle holds d0^2
    xc, yc = x.mean(), y.mean()
    order = np.argsort(speed)
    fastest, rest = order[::-1][:k], order[:speed.size - k]
    angles = np.arctan2(y[fastest] - yc, x[fastest] - xc)
    mean = math.atan2(np.sin(angles).sum(), np.cos(angles).sum())  # circular mean
    off = np.angle(np.exp(1j * (angles - mean)))  # each one's offset from it, in (-pi, pi]
    return {"t [s]": float(fr["time"]),
            "rms speed [m/s]": float(np.sqrt(np.mean(speed ** 2))),
            f"rms speed without the {k} fastest [m/s]": float(np.sqrt(np.sum(speed[rest] ** 2) / speed.size)),
            "fastest speeds [m/s]": [float(s) for s in speed[fastest]],
            "fastest depths [d0]": [float((radius - math.hypot(x[i] - xc, y[i] - yc)) / d0) for i in fastest],
            "fastest angles [deg]": [float(math.degrees(a)) for a in angles],
            "fastest angular spread [deg]": float(math.degrees(np.abs(off).max()))}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--from", dest="t0", type=float, default=-math.inf)
    ap.add_argument("--to", dest="t1", type=float, default=math.inf)
    ap.add_argument("--k", type=int, default=10)
    ap.add_argument("--json")
    a = ap.parse_args()
    run = Run(a.run)
    d0 = float(run.attrs["d0 [m]"])
    rows = [frame_events(run.frame(index=i), d0, a.k) for i, t in enumerate(run.times) if a.t0 <= t <= a.t1]
    for r in rows:
        print(f"t {r['t [s]'] * 1e3:7.2f} ms  rms {r['rms speed [m/s]'] * 1e3:6.2f} mm/s  without the {a.k} fastest "
              f"{r[f'rms speed without the {a.k} fastest [m/s]'] * 1e3:6.2f} mm/s  fastest {r['fastest speeds [m/s]'][0] * 1e3:6.1f} mm/s  "
              f"depths {min(r['fastest depths [d0]']):.1f}-{max(r['fastest depths [d0]']):.1f} d0  "
              f"angles within {r['fastest angular spread [deg]']:.0f} deg of their mean")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
