#!/usr/bin/python3
"""Wall time of a run on a busy machine: 1 and 2 threads, with 0, 1 and 2 other busy processes.

    /usr/bin/python3 bench/busy.py [--reps 5] [--busy 0 1 2] [--fixed] [--passive] [--json FILE]

The run is issue 15's test case, the coarse case 2 to 0.5 ms with default settings
(`crownsph run cases/paper_case2_coarse.toml --set output.end_time=5e-4`). Each busy process
is a shell loop that never sleeps. For each load it runs the 1- and 2-thread runs in turn
(`reps` times each, so that drifts of the machine hit both alike) and prints the medians and
the ratio 2 threads / 1 thread. --fixed passes --fixed-threads (the run keeps OMP_NUM_THREADS
whatever the load: what crownsph did before the thread governor); --passive sets
OMP_WAIT_POLICY=passive (threads sleep at barriers instead of spinning).
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BINARY = os.path.join(ROOT, "build", "crownsph")
SCENE = os.path.join(ROOT, "cases", "paper_case2_coarse.toml")


def timed_run(threads, fixed, passive, out):
    cmd = [BINARY, "run", SCENE, "--set", "output.end_time=5e-4", "--out", out, "--overwrite"]
    if fixed:
        cmd.append("--fixed-threads")
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    if passive:
        env["OMP_WAIT_POLICY"] = "passive"
    t0 = time.perf_counter()
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    summary = json.load(open(os.path.join(out, "summary.json")))
    return wall, summary["seconds_on_threads"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--busy", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--fixed", action="store_true")
    ap.add_argument("--passive", action="store_true")
    ap.add_argument("--json")
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for busy in a.busy:
            loops = [subprocess.Popen(["sh", "-c", "while :; do :; done"]) for _ in range(busy)]
            try:
                times = {1: [], 2: []}
                used = []
                for _ in range(a.reps):
                    for th in (1, 2):
                        wall, on = timed_run(th, a.fixed, a.passive, os.path.join(tmp, f"b{busy}t{th}"))
                        times[th].append(wall)
                        if th == 2:
                            used.append(on)
            finally:
                for p in loops:
                    p.kill()
                    p.wait()
            m1, m2 = statistics.median(times[1]), statistics.median(times[2])
            share2 = statistics.median(u.get("2", 0.0) / max(1e-9, sum(u.values())) for u in used)
            rows.append({"busy": busy, "t1": times[1], "t2": times[2], "median_1": m1,
                         "median_2": m2, "ratio": m2 / m1, "share_on_2_threads": share2})
            print(f"busy {busy}: 1 thread {m1:6.2f} s, 2 threads {m2:6.2f} s, ratio {m2 / m1:5.2f}"
                  f"  (2-thread runs spent {100 * share2:3.0f} % of their time on 2 threads)",
                  flush=True)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"fixed_threads": a.fixed, "passive": a.passive, "reps": a.reps, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
