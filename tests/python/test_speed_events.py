"""compare/speed_events.py on a synthetic frame: a lattice disc at rest but for a cluster of
fast particles at a known angle and depth, which it must find; and a disc in rigid rotation,
whose fastest particles lie all round its edge."""
import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "compare"))
from speed_events import frame_events  # noqa: E402

D0 = 1e-4


def lattice_disc(radius_d0=20):
    i = np.arange(-radius_d0, radius_d0) + 0.5
    x, y = (a.ravel() * D0 for a in np.meshgrid(i, i))
    keep = np.hypot(x, y) < radius_d0 * D0
    x, y = x[keep], y[keep]
    return {"x": x, "y": y, "u": np.zeros_like(x), "v": np.zeros_like(x), "kind": np.zeros(x.size, int), "time": 0.03}


def test_finds_a_cluster_of_fast_particles_by_angle_and_depth():
    fr = lattice_disc()
    radius = math.sqrt(fr["x"].size * D0 * D0 / math.pi)
    # Ten particles about 2.5 d0 below the surface at 135 degrees move at 50 mm/s, the rest at 0.5.
    spot = (radius - 2.5 * D0) * np.array([math.cos(math.radians(135)), math.sin(math.radians(135))])
    near = np.argsort(np.hypot(fr["x"] - spot[0], fr["y"] - spot[1]))[:10]
    fr["u"][:] = 5e-4
    fr["u"][near] = 0.05
    e = frame_events(fr, D0, 10)
    n = fr["x"].size
    assert math.isclose(e["rms speed [m/s]"], math.sqrt((10 * 0.05 ** 2 + (n - 10) * 5e-4 ** 2) / n), rel_tol=1e-12)
    assert math.isclose(e["rms speed without the 10 fastest [m/s]"], 5e-4 * math.sqrt((n - 10) / n), rel_tol=1e-12)
    assert e["fastest speeds [m/s]"] == [0.05] * 10
    # The ten nearest lattice points to the spot lie within ~2 d0 of it: depth 2.5 +- 2 d0, and
    # within asin(2 d0 / 17.5 d0) = 7 degrees of 135.
    assert all(0.5 < d < 4.5 for d in e["fastest depths [d0]"])
    assert all(abs(a - 135) < 8 for a in e["fastest angles [deg]"])
    assert e["fastest angular spread [deg]"] < 8


def test_a_rigid_rotation_has_its_fastest_all_round_the_edge():
    fr = lattice_disc()
    omega = 1.0  # [rad/s]: speed omega r, largest at the edge
    fr["u"], fr["v"] = -omega * fr["y"], omega * fr["x"]
    e = frame_events(fr, D0, 40)
    assert all(d < 1.5 for d in e["fastest depths [d0]"])
    assert e["fastest angular spread [deg]"] > 150  # spread round the disc, not one place
