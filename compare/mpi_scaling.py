"""Runs over processes (MPI), measured and modelled (docs/performance.md, "Over processes").

  /usr/bin/python3 compare/mpi_scaling.py [--repeats 3] [--window 3e-4] [--quick]

1. Strong scaling on this machine: case 2 at D/60 over a window of time from the start, as one
   process on 1 and on 2 OpenMP threads and as 2 processes of 1 thread, interleaved, `repeats`
   times; medians of the wall times.
2. The halo: for case 2 at D/60, D/120 and D/240 split into 2, 4 and 8 slabs (oversubscribed
   here: only the counts matter), the halo particles and the bytes and messages exchanged per
   evaluation of f, from a few steps' summary.json.
3. A model of strong and weak scaling to 64 processes on a cluster network, from the measured
   cost per particle of f and the measured halo per slab boundary (the assumed latency and
   bandwidth are stated in the output).

Writes docs/figures/mpi_scaling.json and docs/figures/mpi_scaling.md. The binary must be built
with CROWNSPH_MPI=ON (scripts/test.sh builds build/ so).
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import tempfile
import time

from common import BINARY, ROOT, figures_dir

SCENE = os.path.join(ROOT, "cases", "paper_case2.toml")
D = 4.2e-3  # case 2's drop diameter [m]
# An InfiniBand EDR-class network (100 Gb/s): latency per message and per stage of a reduction
# tree, and the bandwidth of one link.
LATENCY_S = 2e-6
BANDWIDTH_B_PER_S = 12.5e9
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def run(processes, threads, sets, out):
    """One run of case 2 with overrides; its summary.json and the wall time [s] around it."""
    cmd = [BINARY, "run", SCENE, "--out", out, "--overwrite", "--fixed-threads"]
    for s in sets:
        cmd += ["--set", s]
    if processes > 1:
        cmd = ["mpirun", "--oversubscribe", "-np", str(processes)] + cmd
    env = dict(ENV, OMP_NUM_THREADS=str(threads))
    t0 = time.monotonic()
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f), wall


def strong_scaling(tmp, window, repeats):
    configs = [(1, 1), (1, 2), (2, 1)]
    sets = ["resolution.d0=7.0e-5", f"output.end_time={window}", f"output.interval={window}"]
    walls = {c: [] for c in configs}
    summaries = {}
    for _ in range(repeats):  # interleaved: a drift of the machine's load hits every config
        for c in configs:
            s, w = run(*c, sets, os.path.join(tmp, "strong"))
            walls[c].append(w)
            summaries[c] = s
    rows = []
    base = statistics.median(walls[(1, 1)])
    for c in configs:
        s = summaries[c]
        med = statistics.median(walls[c])
        rows.append({"processes": c[0], "threads": c[1], "wall_s": walls[c], "median_s": med,
                     "speedup": base / med, "steps": s["steps"], "rhs_evals": s["rhs_evals"],
                     "rhs_time_s": s["rhs_time_s"], "halo_fraction": s.get("halo_fraction"),
                     "gather_time_s": s.get("gather_time_s"), "migrations": s.get("migrations"),
                     "collectives_per_evaluation": s.get("collectives_per_evaluation")})
    return rows


def halo(tmp, resolutions, counts):
    rows = []
    for per_d in resolutions:
        d0 = D / per_d
        for n in counts:
            # Five pc steps of the acoustic bound at t = 0 (dt ~ 0.3 h / c).
            end = 5 * 0.3 * 1.5 * d0 / 102.0
            s, _ = run(n, 1, [f"resolution.d0={d0}", f"output.end_time={end}",
                              f"output.interval={end}"], os.path.join(tmp, f"halo{per_d}_{n}"))
            nf = s["particles"]["fluid"]
            rows.append({"per_d": per_d, "processes": n, "fluid": nf,
                         "halo_fraction": s["halo_fraction"],
                         "halo_particles": s["halo_fraction"] * nf,
                         "bytes_per_evaluation": s["halo_bytes_per_evaluation"],
                         "messages_per_evaluation": s["halo_messages_per_evaluation"],
                         "collectives_per_evaluation": s["collectives_per_evaluation"],
                         "rhs_per_evaluation_s": s["rhs_time_s"] / max(1, s["rhs_evals"])})
            shutil.rmtree(os.path.join(tmp, f"halo{per_d}_{n}"), ignore_errors=True)
    return rows


def model(strong, halos):
    """Time per evaluation of f on N processes: the own particles' share of the one-process
    time, plus each process's messages (latency) and bytes (bandwidth) to its two neighbouring
    slabs, plus the reductions (latency times log2 N). The halo of a slab boundary is measured,
    and does not change with N (it is the film's depth times the halo width: the table of halos
    shows it). Not in the model: the halo's share of the list building, and the imbalance of
    equal counts (the drop's particles cost more than the film's)."""
    one = next(r for r in strong if r["processes"] == 1 and r["threads"] == 1)
    two = next(r for r in strong if r["processes"] == 2)
    per_particle = one["rhs_time_s"] / one["rhs_evals"] / 20674  # D/60 fluid count
    out = []
    for per_d in sorted({h["per_d"] for h in halos}):
        at = [h for h in halos if h["per_d"] == per_d]
        h2 = next(h for h in at if h["processes"] == 2)  # one boundary, two sides
        nf = h2["fluid"]
        bytes_per_boundary = h2["bytes_per_evaluation"]  # both directions
        messages_per_boundary = h2["messages_per_evaluation"]
        # Per evaluation over a long run (a few steps' count includes the start's).
        collectives = two["collectives_per_evaluation"]
        t1 = per_particle * nf
        for n in (1, 2, 4, 8, 16, 32, 64):
            # An interior slab exchanges with two neighbours: twice a boundary's share, one way.
            comm = 0.0 if n == 1 else (messages_per_boundary * LATENCY_S
                                       + bytes_per_boundary / BANDWIDTH_B_PER_S
                                       + collectives * LATENCY_S * math.log2(n))
            tn = t1 / n + comm
            # Weak: D/60 per process at N = 1, so d0 shrinks as 1/sqrt(N) and the halo per
            # boundary (film depth in particles) grows as sqrt(N).
            tw1 = per_particle * 20674
            d_scale = math.sqrt(n * 60 * 60 / (per_d * per_d))
            weak_comm = 0.0 if n == 1 else d_scale * (messages_per_boundary * LATENCY_S
                                                      + bytes_per_boundary / BANDWIDTH_B_PER_S) \
                + collectives * LATENCY_S * math.log2(n)
            out.append({"per_d": per_d, "processes": n, "t_eval_s": tn,
                        "strong_efficiency": t1 / (n * tn),
                        "weak_efficiency": tw1 / (tw1 + weak_comm) if per_d == 60 else None})
    return {"latency_s": LATENCY_S, "bandwidth_B_per_s": BANDWIDTH_B_PER_S,
            "f_per_particle_s": per_particle, "rows": out}


def markdown(result):
    L = ["# Runs over processes (MPI): measured and modelled", "",
         "`/usr/bin/python3 compare/mpi_scaling.py` (this machine: 2 cores).", "",
         "## Strong scaling, case 2 at D/60, first %g ms" % (1e3 * result["window"]), "",
         "| processes | threads | wall [s], median of %d | speed-up | halo fraction |"
         " gather [s] |" % result["repeats"], "|---|---|---|---|---|---|"]
    for r in result["strong"]:
        L.append("| %d | %d | %.1f (%s) | %.2f | %s | %s |" % (
            r["processes"], r["threads"], r["median_s"], ", ".join("%.1f" % w for w in r["wall_s"]),
            r["speedup"], "%.3f" % r["halo_fraction"] if r["processes"] > 1 else "-",
            "%.3f" % r["gather_time_s"] if r["processes"] > 1 else "-"))
    L += ["", "## The halo of x slabs at t = 0 (summed over processes)", "",
          "| resolution | fluid | processes | halo / fluid | halo particles | bytes / evaluation |"
          " messages / evaluation | collectives / evaluation (each) |", "|---|---|---|---|---|---|---|---|"]
    for h in result["halo"]:
        L.append("| D/%d | %d | %d | %.4f | %.0f | %.0f | %.1f | %.1f |" % (
            h["per_d"], h["fluid"], h["processes"], h["halo_fraction"], h["halo_particles"],
            h["bytes_per_evaluation"], h["messages_per_evaluation"],
            h["collectives_per_evaluation"]))
    m = result["model"]
    L += ["", "## Model to 64 processes", "",
          "Network assumed: latency %.1f µs per message and per reduction stage, %.1f GB/s per "
          "link. f costs %.0f ns per fluid particle (measured above, 1 process, 1 thread)." % (
              1e6 * m["latency_s"], m["bandwidth_B_per_s"] / 1e9, 1e9 * m["f_per_particle_s"]), "",
          "| resolution | processes | f per evaluation [ms] | strong efficiency | weak efficiency"
          " (D/60 per process) |", "|---|---|---|---|---|"]
    for r in m["rows"]:
        L.append("| D/%d | %d | %.3f | %.2f | %s |" % (
            r["per_d"], r["processes"], 1e3 * r["t_eval_s"], r["strong_efficiency"],
            "%.2f" % r["weak_efficiency"] if r["weak_efficiency"] is not None else "-"))
    return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--window", type=float, default=3e-4, help="[s] of case 2 per timed run")
    ap.add_argument("--quick", action="store_true", help="D/60 and D/120 halos only, 1 repeat")
    a = ap.parse_args()
    resolutions = (60, 120) if a.quick else (60, 120, 240)
    repeats = 1 if a.quick else a.repeats
    tmp = tempfile.mkdtemp(prefix="crownsph_mpi_")
    try:
        result = {"window": a.window, "repeats": repeats,
                  "strong": strong_scaling(tmp, a.window, repeats),
                  "halo": halo(tmp, resolutions, (2, 4, 8))}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    result["model"] = model(result["strong"], result["halo"])
    d = figures_dir()
    with open(os.path.join(d, "mpi_scaling.json"), "w") as f:
        json.dump(result, f, indent=1)
    md = markdown(result)
    with open(os.path.join(d, "mpi_scaling.md"), "w") as f:
        f.write(md)
    print(md)


if __name__ == "__main__":
    main()
