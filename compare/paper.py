"""The reference paper's numbers that compare/ draws beside crownsph's (../shared/MODEL.md, the
paper in ../shared/seed/): one place, so that every script quotes the same ones. SI units."""

D = 4.2e-3  # drop diameter of both cases [m]

# Times of the paper's figures [s].
FIG1A = [0, 0.2e-3, 1e-3, 3e-3, 6e-3, 7.5e-3]          # case 1 snapshots
FIG1B = [0, 0.3e-3, 0.5e-3, 1e-3, 3e-3, 5e-3, 7e-3]    # case 2 snapshots
FIG2 = [0.08e-3, 0.13e-3, 0.17e-3, 0.30e-3, 0.80e-3]   # case 2 pressure fields

# The paper's crown half-width law for case 2: x_c = C (t - T0)^(1/2) with x_c in m and t in ms.
C_MS, T0_MS = 0.0075, 0.3
C_SI = C_MS * 1e-3 ** -0.5  # the same law with t in s: x_c = C_SI (t - T0_S)^(1/2) [m / s^0.5]
T0_S = T0_MS * 1e-3


def half_width_law(t):
    """The paper's case-2 half-width [m] at times t [s] (NaN before T0)."""
    import numpy as np
    t = np.asarray(t, dtype=float)
    return np.where(t >= T0_S, C_SI * np.sqrt(np.maximum(t - T0_S, 0.0)), np.nan)

# The output times [s] of the case 2 runs that reproduce and convergence compare: the figures'
# times and every 0.25 ms to 7 ms.
CASE2_TIMES = sorted(set(FIG2 + [0.3e-3] + [k * 0.25e-3 for k in range(1, 29)]))
