"""Reading crownsph output (particles.h5) from Python. Run with Debian's /usr/bin/python3."""
import h5py
import numpy as np


class Run:
    """All frames of one particles.h5, with the file's root attributes."""

    def __init__(self, path):
        self.path = path
        with h5py.File(path, "r") as f:
            self.attrs = {k: f.attrs[k] for k in f.attrs}
            names = sorted(f["frames"].keys())
            # A frame without the 'complete' attribute was torn by a kill: skip it.
            self.names = [n for n in names if "complete" in f["frames"][n].attrs]
            self.times = np.array([f["frames"][n].attrs["time"] for n in self.names])

    @property
    def symmetric(self):
        return bool(self.attrs.get("symmetry_plane", 0.0))

    def frame(self, index=None, time=None):
        """A frame as a dict of arrays; by index, or the one nearest to `time` [s]."""
        if time is not None:
            index = int(np.argmin(np.abs(self.times - time)))
        if index is None:
            index = len(self.names) - 1
        with h5py.File(self.path, "r") as f:
            g = f["frames"][self.names[index]]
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
