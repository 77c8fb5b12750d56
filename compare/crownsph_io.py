"""Reading crownsph output (particles.h5) from Python. Run with Debian's /usr/bin/python3."""
import csv
import os

import h5py
import numpy as np


class Run:
    """All complete frames of one run. `path`: the output folder or its particles.h5.

    particles.h5 holds the run's attributes and links to frames/NNNNNN.h5, one file per frame
    (docs/running.md); frames are read from their files."""

    def __init__(self, path):
        self.dir = path if os.path.isdir(path) else os.path.dirname(path)
        with h5py.File(os.path.join(self.dir, "particles.h5"), "r") as f:
            self.attrs = {k: f.attrs[k] for k in f.attrs}
        self.files = []
        names = sorted(n for n in os.listdir(os.path.join(self.dir, "frames")) if n.endswith(".h5"))
        times = []
        for n in names:
            p = os.path.join(self.dir, "frames", n)
            with h5py.File(p, "r") as g:
                if "complete" not in g.attrs:
                    break
                times.append(g.attrs["time"])
            self.files.append(p)
        self.times = np.array(times)

    @property
    def symmetric(self):
        return bool(self.attrs.get("symmetry_plane", 0.0))

    def diagnostics(self):
        """diagnostics.csv as a list of dicts, one per frame, keyed by the column names of
        docs/running.md (with their units, e.g. "kinetic_energy [J/m]")."""
        with open(os.path.join(self.dir, "diagnostics.csv")) as f:
            return list(csv.DictReader(f))

    def frame(self, index=None, time=None):
        """A frame as a dict of arrays; by index, or the one nearest to `time` [s]."""
        if time is not None:
            index = int(np.argmin(np.abs(self.times - time)))
        if index is None:
            index = len(self.files) - 1
        with h5py.File(self.files[index], "r") as g:
            out = {k: g[k][()] for k in g.keys()}
            out.update({k: g.attrs[k] for k in g.attrs})
        return out


def mirrored(frame, symmetric):
    """The frame with its mirror image across x = 0 appended when the run used a symmetry plane."""
    if not symmetric:
        return frame
    out = dict(frame)
    for k in ("x", "u"):
        out[k] = np.concatenate([frame[k], -frame[k]])
    for k in ("y", "v", "rho", "p", "kind", "id"):
        out[k] = np.concatenate([frame[k], frame[k]])
    return out
