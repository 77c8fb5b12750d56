"""The sweep engine (compare/sweep.py): the same numbers as sequential runs, a worker killed
mid-run, Ctrl-C and resume, failures recorded, and a cache that a changed binary invalidates.

Run by scripts/test.sh (and so by .ci/run) after the GoogleTest suite:
    /usr/bin/python3 -m pytest -q tests/python
The runs are the elliptical drop at coarse resolutions (a few seconds each on one thread); pc's
runs are bit-identical when resumed, so every comparison below is exact."""
import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "compare"))
import sweep  # noqa: E402
from crownsph_io import Run as Output  # noqa: E402

BINARY = os.environ.get("CROWNSPH_BINARY", os.path.join(ROOT, "build", "crownsph"))
SCENE = "elliptical_drop"


def tiny(k, d0=0.1):
    """Four different short runs: the end time is the parameter of the sweep."""
    return (f"resolution.d0={d0}", f"output.end_time={0.002 * (k + 1)}", "output.interval=0.001")


def longer(d0=0.025):
    """A run of a few seconds with a frame every 0.5 ms, to be stopped half-way."""
    return (f"resolution.d0={d0}", "output.interval=0.0005")


def wait_for_frames(out, n, timeout=60):
    """Until a run has written n frames (of the 16 of longer()): it is under way."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        frames = os.path.join(out, "frames")
        if os.path.isdir(frames) and len([f for f in os.listdir(frames) if f.endswith(".h5")]) >= n:
            return
        time.sleep(0.05)
    pytest.fail(f"{out} never wrote {n} frames")


def sequential(sets, out):
    """The reference: crownsph run, as a user types it."""
    cmd = [BINARY, "run", os.path.join(ROOT, "cases", SCENE + ".toml"), "--out", out, "--overwrite"]
    cmd += [x for s in sets for x in ("--set", s)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS="1"))
    return out


def last_frame(out):
    """The time and the particle arrays of a run's last frame."""
    f = Output(out).frame()
    return f["time"], {k: v for k, v in f.items() if isinstance(v, np.ndarray)}


def assert_same_state(a, b):
    ta, fa = last_frame(a)
    tb, fb = last_frame(b)
    assert ta == tb
    for k in fa:
        assert np.array_equal(fa[k], fb[k]), k  # bit for bit: same binary, same inputs


@pytest.fixture(scope="module")
def engine():
    with sweep.Engine(workers=2, binary=BINARY, progress=False) as eng:
        yield eng


def test_a_sweep_gives_the_numbers_of_sequential_runs(tmp_path, engine):
    runs = {f"r{k}": sweep.Run(SCENE, tiny(k), str(tmp_path / f"sweep{k}")) for k in range(4)}
    res = engine.map(runs)
    assert len(engine.client.scheduler_info()["workers"]) == 2
    for k in range(4):
        assert res[f"r{k}"]["status"] == "finished" and res[f"r{k}"]["cache"] == "run"
        ref = sequential(tiny(k), str(tmp_path / f"seq{k}"))
        assert_same_state(runs[f"r{k}"].out, ref)
    # The same sweep again is all cache, and no run is repeated.
    again = engine.map(runs)
    assert all(s["cache"] == "hit" for s in again.values())
    assert [again[n]["steps"] for n in runs] == [res[n]["steps"] for n in runs]


def test_a_failed_run_is_recorded_and_the_others_carry_on(tmp_path, engine):
    before = len(engine.failures)
    runs = {"good": sweep.Run(SCENE, tiny(0), str(tmp_path / "good")),
            # Loads (the cache key is taken), then refuses to run: exit 2 naming the key.
            "too big": sweep.Run(SCENE, tiny(0) + ("limits.max_memory_gb=1e-9",), str(tmp_path / "big")),
            "bad key": sweep.Run(SCENE, tiny(0) + ("physics.no_such_key=1",), str(tmp_path / "bad"))}
    res = engine.map(runs)
    assert res["good"]["status"] == "finished"
    assert res["too big"]["status"] == "failed" and res["too big"]["exit_code"] == 2
    assert "limits.max_memory_gb" in res["too big"]["message"]
    assert res["bad key"]["status"] == "failed" and "physics.no_such_key" in res["bad key"]["message"]
    assert {f["name"] for f in engine.failures[before:]} == {"too big", "bad key"}


def test_a_worker_killed_mid_run_is_resumed_elsewhere(tmp_path, engine):
    run = sweep.Run(SCENE, longer(), str(tmp_path / "killed"))
    fut = engine.submit("killed", run)
    wait_for_frames(run.out, 4)
    where = [w for w, keys in engine.client.processing().items() if keys]
    assert len(where) == 1
    pid = engine.client.run(os.getpid, workers=where)[where[0]]
    os.kill(pid, signal.SIGKILL)
    s = fut.result(timeout=120)
    assert s["status"] == "finished"
    assert s["cache"] == "resumed" and s["resumed_from"] > 0  # from the killed run's last frame
    assert_same_state(run.out, sequential(longer(), str(tmp_path / "ref")))


def test_a_changed_binary_invalidates_the_cache(tmp_path):
    binary = str(tmp_path / "crownsph")
    shutil.copy2(BINARY, binary)
    run = sweep.Run(SCENE, tiny(0), str(tmp_path / "run"))
    with sweep.Engine(workers=1, binary=binary, progress=False) as eng:
        assert eng.run("a", run)["cache"] == "run"
        assert eng.run("a", run)["cache"] == "hit"
        # The same scene written differently (a comment, another key order) is the same run.
        text = open(run.scene_path()).read()
        other = tmp_path / "same_scene.toml"
        other.write_text("# the same scene, with a comment\n" + text)
        assert eng.run("b", sweep.Run(str(other), run.sets, run.out))["cache"] == "hit"
    with open(binary, "ab") as f:  # one byte more: a different binary, though it runs the same
        f.write(b"\0")
    with sweep.Engine(workers=1, binary=binary, progress=False) as eng:
        assert eng.run("a", run)["cache"] == "run"


def test_ctrl_c_leaves_runs_resumable_and_the_next_call_resumes(tmp_path):
    """A study's process group gets SIGINT as from a terminal; the next call resumes."""
    script = tmp_path / "study.py"
    script.write_text(textwrap.dedent(f"""
        import signal, sys
        # As under an interactive shell: a shell without job control starts it with INT ignored.
        signal.signal(signal.SIGINT, signal.default_int_handler)
        sys.path.insert(0, {os.path.join(ROOT, "compare")!r})
        import sweep

        def main():
            with sweep.Engine(workers=2, binary={BINARY!r}) as eng:
                res = eng.map({{"a": sweep.Run({SCENE!r}, {longer()!r}, {str(tmp_path / "a")!r}),
                               "b": sweep.Run({SCENE!r}, {longer(0.03)!r}, {str(tmp_path / "b")!r})}})
            print("RESULT", sorted((k, v["status"], v.get("cache")) for k, v in res.items()))

        if __name__ == "__main__":
            sweep.run_study(main)
    """))
    study = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True, start_new_session=True)
    wait_for_frames(str(tmp_path / "a"), 4)
    os.killpg(study.pid, signal.SIGINT)  # what Ctrl-C sends: the study and its workers
    out, _ = study.communicate(timeout=120)
    assert study.returncode == 130, out
    assert "a: interrupted, resumable" in out and "FAILED" not in out, out
    summary = sweep._summary(str(tmp_path / "a"))
    assert summary["status"] == "interrupted" and summary["exit_code"] == 130  # by one INT: a clean stop
    second = subprocess.run([sys.executable, str(script)], stdout=subprocess.PIPE, text=True, timeout=300).stdout
    assert "('a', 'finished', 'resumed')" in second, second
    assert_same_state(str(tmp_path / "a"), sequential(longer(), str(tmp_path / "ref")))


def test_runs_on_a_separate_scheduler_and_workers(tmp_path):
    """`--scheduler tcp://...`: a `dask scheduler` and a `dask worker` started as a user would on
    other nodes, in another folder and without compare/ on their path (the engine ships its code
    by value); the shared file system is this machine's."""
    info = tmp_path / "scheduler.json"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    procs = [subprocess.Popen(["dask", "scheduler", "--scheduler-file", str(info), "--port", "0",
                               "--dashboard-address", ":0"], cwd=tmp_path, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.time() + 60
        while not info.exists() and time.time() < deadline:
            time.sleep(0.1)
        address = json.loads(info.read_text())["address"]
        procs.append(subprocess.Popen(["dask", "worker", address, "--nthreads", "1", "--nworkers", "2"],
                                      cwd="/", env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        runs = {f"r{k}": sweep.Run(SCENE, tiny(k), str(tmp_path / f"remote{k}")) for k in (1, 2)}
        with sweep.Engine(scheduler=address, binary=BINARY, progress=False) as eng:
            res = eng.map(runs)
        for k in (1, 2):
            assert res[f"r{k}"]["status"] == "finished" and res[f"r{k}"]["cache"] == "run"
            assert_same_state(runs[f"r{k}"].out, sequential(tiny(k), str(tmp_path / f"seq{k}")))
    finally:
        for p in reversed(procs):
            p.terminate()
            p.wait(timeout=30)
