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
        """diagnostics.csv as columns (see `diagnostics`)."""
        return diagnostics(self.dir)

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


class Columns(dict):
    """A CSV file of a run by column: name (as docs/running.md lists them, with units, e.g.
    "kinetic_energy [J/m]") -> numpy array over the rows, NaN where a field is blank (crown
    metrics before the crown rises); "droplet_sizes [particles]" -> a list of int arrays."""

    def __init__(self, file="diagnostics.csv"):
        super().__init__()
        self.file = file

    def __missing__(self, key):
        raise KeyError(f"{self.file} has no column {key!r} (docs/running.md lists them; "
                       f"this run has: {', '.join(self)})")


def diagnostics(run_dir):
    """The diagnostics.csv of a run folder, read by column name (the C++ writes it; the names
    and units are the contract of docs/running.md)."""
    with open(os.path.join(run_dir, "diagnostics.csv")) as f:
        rows = list(csv.DictReader(f))
    out = Columns()
    for k in (rows[0] if rows else []):
        if k == "droplet_sizes [particles]":
            out[k] = [np.array(r[k].split(), dtype=int) for r in rows]
        else:
            out[k] = np.array([float(r[k]) if r[k] != "" else np.nan for r in rows])
    return out


def mirrored(frame, symmetric):
    """The frame with its mirror image across x = 0 appended when the run used a symmetry plane.
    Which fields change sign comes from the frame itself (its "mirror_odd" attribute)."""
    if not symmetric:
        return frame
    if "mirror_odd" not in frame:
        raise ValueError("this frame predates the mirror_odd attribute: rerun it with this crownsph")
    odd = frame["mirror_odd"]
    odd = (odd.decode() if isinstance(odd, bytes) else str(odd)).split()
    out = dict(frame)
    for k, v in frame.items():
        if isinstance(v, np.ndarray) and v.ndim == 1 and len(v) == len(frame["x"]):
            out[k] = np.concatenate([v, -v if k in odd else v])
    return out


def probes(run_dir):
    """The probes.csv of a run folder by column name: "t [s]" and each [[probe]]'s "NAME [Pa]"
    (docs/running.md), as numpy arrays over its rows."""
    with open(os.path.join(run_dir, "probes.csv")) as f:
        rows = list(csv.DictReader(f))
    out = Columns("probes.csv")
    for k in (rows[0] if rows else []):
        out[k] = np.array([float(r[k]) for r in rows])
    return out
