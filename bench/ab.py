#!/usr/bin/python3
"""A/B comparison of crownsph_bench binaries on a noisy machine.

    bench/ab.py BASE_BENCH OTHER_BENCH [MORE_BENCH ...] [--rounds 4] [--filter REGEX] [--reps 5]

Runs the binaries in turn, `rounds` times each, every run a median of `reps` repetitions;
prints each run's ns per fluid particle (whole evaluation and per pass) and, per benchmark,
the median over the rounds and its ratio to the first binary's. Taking turns matters: this
machine's speed drifts by more than most changes (docs/performance.md), so only numbers
taken side by side in one sitting are compared.
"""
import argparse
import json
import statistics
import subprocess
import sys


def run(binary, flt, reps, min_time):
    out = subprocess.run(
        [binary, f"--benchmark_filter={flt}", f"--benchmark_repetitions={reps}",
         "--benchmark_report_aggregates_only=true", f"--benchmark_min_time={min_time}",
         "--benchmark_format=json"],
        check=True, capture_output=True, text=True).stdout
    rows = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"].replace("/manual_time", "")
        rows[name] = {k.split(":")[-1] if ":" in k else "total": v for k, v in b.items()
                      if k.startswith("ns/particle")}
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("binaries", nargs="+")
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--min-time", type=float, default=0.3)
    ap.add_argument("--filter", default="^rhs/dam_break_d0.01/threads:2/")
    a = ap.parse_args()
    tags = [f"#{k}" for k in range(len(a.binaries))]
    for tag, binary in zip(tags, a.binaries):
        print(f"{tag} = {binary}")
    runs = {tag: [] for tag in tags}
    for r in range(a.rounds):
        for tag, binary in zip(tags, a.binaries):
            rows = run(binary, a.filter, a.reps, a.min_time)
            runs[tag].append(rows)
            for name, v in rows.items():
                passes = " ".join(f"{k} {x:.0f}" for k, x in sorted(v.items()) if k != "total")
                print(f"round {r + 1} {tag}: {name}: {v['total']:.1f} ns/particle ({passes})",
                      flush=True)
    print("\nmedian over rounds [ns per fluid particle], and its ratio to #0's")
    for name in runs[tags[0]][0]:
        # Passes that every binary reports (pass names may differ between versions).
        fields = [f for f in runs[tags[0]][0][name]
                  if all(f in x.get(name, {}) for t in tags for x in runs[t])]
        for field in fields:
            med = [statistics.median(x[name][field] for x in runs[t]) for t in tags]
            cols = "  ".join(f"{t} {m:7.1f} ({m / med[0]:.3f})" for t, m in zip(tags, med))
            print(f"{name:40s} {field:11s} {cols}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
