#!/usr/bin/python3
"""What each integrator and MLS mode costs on one scene: steps, evaluations, wall time per
step, time inside the right-hand side vs outside (integrator overhead), and the difference of
the final state from a tight reference. Median wall time of several repeats.

usage: /usr/bin/python3 compare/integrator_cost.py [--scene paper_case2_coarse] [--end 1e-3] [--repeats 3]
"""
import argparse
import os
import statistics

import numpy as np

import common
import sweep
from crownsph_io import Run

CONFIGS = [
    ("pc", ["integrator.method=pc"]),
    ("pc, MLS off", ["integrator.method=pc", "physics.mls=false"]),
    ("arkode-erk DP5, hook", ["integrator.method=arkode-erk", "integrator.mls_mode=hook"]),
    ("arkode-erk DP5, reset", ["integrator.method=arkode-erk", "integrator.mls_mode=reset"]),
    ("arkode-erk DP5, MLS off", ["integrator.method=arkode-erk", "physics.mls=false"]),
    ("cvode-adams", ["integrator.method=cvode-adams"]),
    ("cvode-adams, MLS off", ["integrator.method=cvode-adams", "physics.mls=false"]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="paper_case2_coarse")
    ap.add_argument("--end", type=float, default=1e-3)
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    # One worker: the runs are timed, so they run one at a time.
    with sweep.Engine(workers=1, progress=False) as eng:
        measure(a, eng)


def measure(a, eng):
    base = [f"output.end_time={a.end}", f"output.interval={a.end}"]
    runs = os.path.join(common.ROOT, "runs", "integrator_cost")
    refs = {}
    for mls in ("true", "false"):
        ref_dir = os.path.join(runs, "reference" if mls == "true" else "reference_mls_off")
        eng.run(ref_dir, sweep.Run(a.scene, tuple(base + ["integrator.method=pc", "integrator.dt=1e-8",
                                                          f"physics.mls={mls}"]), ref_dir, threads=common.usable_cores()))
        refs[mls] = Run(os.path.join(ref_dir, "particles.h5")).frame()
    d0 = float(Run(os.path.join(ref_dir, "particles.h5")).attrs["d0 [m]"])
    fl = refs["true"]["kind"] == 0
    print(f"scene {a.scene} to t = {a.end} s; reference: pc at dt = 1e-8 s with the same MLS switch; "
          f"median wall time of {a.repeats} runs\n")
    print("| integrator | steps | rhs evals | evals/step | wall/step [ms] | rhs share | RMS / max position diff [d0] |")
    print("|---|---|---|---|---|---|---|")
    for name, sets in CONFIGS:
        walls, s = [], None
        for k in range(a.repeats):
            out = os.path.join(runs, name.replace(" ", "_").replace(",", "") + f"_{k}")
            s = eng.run(out, sweep.Run(a.scene, tuple(base + sets), out, threads=common.usable_cores()))  # each runs once
            walls.append(s["wall_time_s"])
        f = Run(os.path.join(out, "particles.h5")).frame()
        ref = refs["false" if "physics.mls=false" in sets else "true"]
        dist = np.hypot(f["x"][fl] - ref["x"][fl], f["y"][fl] - ref["y"][fl]) / d0
        w = statistics.median(walls)
        print(f"| {name} | {s['steps']} | {s['rhs_evals']} | {s['rhs_evals'] / s['steps']:.2f} | "
              f"{1e3 * w / s['steps']:.3f} | {s['rhs_time_s'] / s['wall_time_s']:.2f} | "
              f"{np.sqrt(np.mean(dist ** 2)):.2e} / {dist.max():.2e} |")


if __name__ == "__main__":
    sweep.run_study(main)
