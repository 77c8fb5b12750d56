"""Drawing particles of one frame: shared by plot_frame.py, animate.py and reproduce.py."""
import numpy as np

UNITS = {"p": "Pa", "rho": "kg/m$^3$", "speed": "m/s", "u": "m/s", "v": "m/s"}
MM = 1e3  # figures are in mm


def field_values(fr, name):
    if name == "speed":
        return np.hypot(fr["u"], fr["v"])
    return fr[name]


def marker_size(ax, d0, xlim):
    """Scatter marker area [pt^2] whose diameter is about d0 on the page."""
    width_in = ax.get_position().width * ax.figure.get_figwidth()
    return max(0.05, (1.2 * width_in * 72 * d0 * MM / (xlim[1] - xlim[0])) ** 2)


def draw(ax, fr, field, d0, xlim, ylim, vmin=None, vmax=None, cmap="viridis"):
    """Walls in grey, fluid coloured by `field` (limits: the given ones, else 1-99 percentile).
    Limits in mm. Returns the fluid scatter (for a colour bar)."""
    fluid = fr["kind"] == 0
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")
    ax.figure.canvas.draw()  # settle the layout: the marker size depends on the axes' size
    size = marker_size(ax, d0, xlim)
    wall = ~fluid
    ax.scatter(fr["x"][wall] * MM, fr["y"][wall] * MM, s=size, c="0.6", marker="s", linewidths=0)
    vals = field_values(fr, field)[fluid]
    if vmin is None or vmax is None:
        lo, hi = np.percentile(vals, [1, 99])  # a few impact outliers would wash out the scale
        vmin, vmax = (lo if vmin is None else vmin), (hi if vmax is None else vmax)
    return ax.scatter(fr["x"][fluid] * MM, fr["y"][fluid] * MM, s=size, c=vals, cmap=cmap, linewidths=0,
                      vmin=vmin, vmax=vmax)
