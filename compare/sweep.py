"""The sweep engine of compare/: every study's crownsph runs are tasks on Dask distributed.

    with sweep.Engine.from_args(args) as eng:          # --scheduler, --workers, --force
        summaries = eng.map({name: sweep.Run(scene, sets, out)})   # all at once
        summary = eng.run(name, sweep.Run(...))       # one, waiting for it (a bisection's step)

Where the runs go (docs/running.md, "Studies on several machines"):
- by default a LocalCluster on this machine, one worker per usable core;
- with `--scheduler tcp://HOST:PORT`, any running Dask scheduler and its workers.
Workers must share the file system with the client: the binary, cases/ and the run folders lie at
the same paths on every worker (one machine, NFS, a cluster's shared home). A run writes its
folder in place; nothing is sent back but the summary.

The cache is keyed by content (`cache_key`): the scene's canonical form with its overrides
(`crownsph info --canonical`), the SHA-256 of the binary and its version line (version and
commit, `-dirty` for a build of uncommitted changes). A rebuilt binary that differs in one byte
reruns everything; a run is reused only by the very binary that made it, which is the proof that
its results would be the same (runs are deterministic and independent of the thread count:
tests/test_threads.cpp).

Failures and interruptions: a run that exits with an error is reported with its exit status and
the end of its log, recorded in `Engine.failures` (each study writes them into its JSON), and the
others carry on. Ctrl-C stops every run in flight at the end of its step (crownsph writes a frame
and exits 130); finished runs stay cached and the next call of the study resumes the interrupted
ones with `crownsph run --resume`. A worker that dies takes its run with it (the run gets TERM,
writes a frame, exits 143); Dask reruns the task elsewhere, which resumes the folder."""
import concurrent.futures as cf
import dataclasses
import fcntl
import hashlib
import importlib.util
import json
import logging
import os
import signal
import subprocess
import sys
import threading
import time
import uuid

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BINARY = os.path.join(ROOT, "build", "crownsph")
CACHEABLE = ("finished", "unstable")  # a run's result: an unstable run is cached too
RESUMABLE = ("running", "interrupted")  # a folder a killed or stopped run left behind


@dataclasses.dataclass(frozen=True)
class Run:
    """One `crownsph run`: a scene of cases/ (its name) or a path, overrides, the output folder,
    and OMP_NUM_THREADS, a maximum (crownsph gives threads up to processes that keep cores
    busy, docs/performance.md)."""
    scene: str
    sets: tuple = ()
    out: str = ""
    threads: int = 1

    def scene_path(self):
        return self.scene if self.scene.endswith(".toml") else os.path.join(ROOT, "cases", self.scene + ".toml")


def add_arguments(ap):
    """The engine's options, the same in every study."""
    ap.add_argument("--scheduler", help="a running Dask scheduler, tcp://HOST:PORT (default: a LocalCluster here)")
    ap.add_argument("--workers", type=int, default=None,
                    help="workers of the LocalCluster (default: one per usable core)")
    ap.add_argument("--force", action="store_true", help="rerun even what the cache holds")


# ---------------------------------------------------------------------------- the cache key

_identities = {}


def binary_identity(binary):
    """The binary's SHA-256 and version line, hashed once per (size, mtime) of the file."""
    st = os.stat(binary)
    stamp = (binary, st.st_size, st.st_mtime_ns)
    if stamp not in _identities:
        with open(binary, "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()
        version = subprocess.run([binary, "--version"], stdout=subprocess.PIPE, text=True, check=True).stdout.strip()
        _identities[stamp] = (digest, version)
    return _identities[stamp]


def canonical_scene(run, binary):
    """`crownsph info SCENE --set ... --canonical`: None and the error if the scene is bad."""
    cmd = [binary, "info", run.scene_path(), "--canonical"] + [x for s in run.sets for x in ("--set", s)]
    res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return (res.stdout, None) if res.returncode == 0 else (None, (res.returncode, res.stderr.strip()))


def cache_key(run, binary):
    """SHA-256 of the canonical scene, the binary's digest and its version: what determines the
    result. Raises ValueError with crownsph's message if the scene does not load."""
    text, err = canonical_scene(run, binary)
    if err:
        raise ValueError(f"exit {err[0]}: {err[1]}")
    digest, version = binary_identity(binary)
    return hashlib.sha256("\n".join(["crownsph-sweep 1", text, digest, version]).encode()).hexdigest()


def _summary(out):
    try:
        with open(os.path.join(out, "summary.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _stamp(out):
    try:
        with open(os.path.join(out, "cache_key")) as f:
            return f.read().strip()
    except OSError:
        return None


def folder_state(out, key):
    """'cached' (a finished or unstable run of this key), 'resumable' (one of this key that was
    stopped or killed), or None (nothing of this key: run afresh)."""
    if _stamp(out) != key:
        return None
    s = _summary(out)
    if s is None:
        return None
    if s.get("status") in CACHEABLE:
        return "cached"
    if s.get("status") in RESUMABLE and os.path.exists(os.path.join(out, "scene.toml")):
        return "resumable"
    return None


# ------------------------------------------------------------------ one run, on a worker

def _stop_event(name):
    """The sweep's stop flag, a Dask Event, when this runs inside a worker; else None."""
    try:
        import distributed

        distributed.get_worker()
        return distributed.Event(name)
    except (ImportError, ValueError):
        return None


def _launch(run, binary, resume, log, lock_fd):
    # TERM when the worker that started it dies (setpriv, util-linux: Linux's parent-death
    # signal), so that a killed worker leaves no run writing into a folder another worker is
    # about to resume; it writes a frame and exits 143.
    cmd = ["setpriv", "--pdeathsig", "TERM", binary, "run"]
    if resume:
        cmd += ["--resume", run.out]
    else:
        cmd += [run.scene_path(), "--out", run.out, "--overwrite"] + [x for s in run.sets for x in ("--set", s)]
    env = dict(os.environ, OMP_NUM_THREADS=str(max(1, run.threads)))
    # Its own session: the terminal's Ctrl-C reaches it only through the stop event, once.
    # The lock's descriptor is inherited: the folder stays locked while the run lives.
    return subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                            pass_fds=(lock_fd,))


def _wait(proc, stop):
    while True:
        try:
            return proc.wait(timeout=1.0)
        except subprocess.TimeoutExpired:
            pass
        if stop is not None and stop.is_set():
            proc.send_signal(signal.SIGINT)  # finishes the step, writes a frame, exits 130
            return proc.wait()


def _log_tail(path, lines=12):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-lines:]).strip()
    except OSError:
        return ""


def execute(run, key, binary, stop_name=None, force=False):
    """Runs one Run (or its fields as a dict, as a task gets them) to its end, on a worker or
    here: resumes a folder of the same key that a stopped or killed run left (afresh if that
    resume fails), else runs afresh. Returns its summary with 'cache' = 'hit', 'resumed' or
    'run', or a record with status 'failed' / 'interrupted' and the exit code."""
    if isinstance(run, dict):
        run = Run(**run)
    os.makedirs(run.out, exist_ok=True)
    log_path = run.out + ".log"
    with open(run.out + ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # waits while an older run of this folder still lives
        state = None if force else folder_state(run.out, key)
        if state == "cached":
            return dict(_summary(run.out), cache="hit")
        if state is None:  # afresh: nothing of an older key may pass for this one's
            for f in ("summary.json", "cache_key"):
                if os.path.exists(os.path.join(run.out, f)):
                    os.remove(os.path.join(run.out, f))
            with open(os.path.join(run.out, "cache_key"), "w") as f:
                f.write(key)
        stop = _stop_event(stop_name)
        with open(log_path, "a" if state == "resumable" else "w") as log:
            rc = _wait(_launch(run, binary, state == "resumable", log, lock.fileno()), stop)
            if state == "resumable" and rc in (1, 2, 4):  # an unreadable last frame, say
                log.write(f"sweep: the resume exited {rc}; running afresh\n")
                log.flush()
                state = None
                rc = _wait(_launch(run, binary, False, log, lock.fileno()), stop)
    s = _summary(run.out)
    if rc in (0, 3) and s is not None:
        return dict(s, cache="resumed" if state == "resumable" else "run")
    return failure("interrupted" if rc in (130, 143) else "failed", rc, _log_tail(log_path))


def failure(status, exit_code, message):
    """The record of a run that has no result: its status ('failed' or 'interrupted'), exit code
    and message, with a summary's counters at 0 so that a study's tables take it as they take an
    unstable run (not finished, no error measured)."""
    return {"status": status, "exit_code": exit_code, "message": message, "steps": 0, "rhs_evals": 0,
            "wall_time_s": 0.0, "error_test_failures": 0, "stability_limited_steps": 0, "mls_applications": 0}


# --------------------------------------------------------------------------- the engine

# Dask's own bookkeeping, idle, took 11 % of a core here (client, scheduler, two workers): its
# statistical profiler samples every thread each 10 ms and its event loops check their health
# each 20 ms. A task here only waits for a crownsph process, so neither tells anything; both
# are slowed (LocalCluster workers inherit this; remote workers keep their own settings).
QUIET_DASK = {"distributed.worker.profile.enabled": False, "distributed.admin.tick.interval": "1s",
              "distributed.admin.system-monitor.interval": "2s"}


class _IgnoreCtrlC:
    """A Dask worker plugin: the local workers ignore SIGINT (set in the worker's main thread,
    where its event loop runs; workers a nanny restarts get it too)."""
    name = "crownsph-ignore-ctrl-c"

    def setup(self, worker):
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)


class Engine:
    """A Dask client with the studies' conventions: cache by content, progress, failures recorded,
    Ctrl-C that leaves everything resumable. Use as a context manager."""

    def __init__(self, scheduler=None, workers=None, force=False, binary=BINARY, progress=True):
        if not os.access(binary, os.X_OK):
            raise SystemExit(f"{binary}: no crownsph binary there (build it: scripts/build.sh)")
        self.scheduler, self.workers, self.force, self.binary = scheduler, workers, force, binary
        self.show_progress = progress
        self.failures, self._tracked, self._lock = [], {}, threading.Lock()
        self._counts = {"submitted": 0, "done": 0, "cached": 0}
        self.client = self.cluster = None

    @classmethod
    def from_args(cls, a, **kw):
        return cls(scheduler=a.scheduler, workers=a.workers, force=a.force, **kw)

    def __enter__(self):
        self._done = threading.Event()
        self._monitor = threading.Thread(target=self._report, daemon=True)
        self._monitor.start()
        return self

    def _connect(self):
        """Starts the cluster (or connects) at the first run the cache does not hold: a study
        whose runs are all cached needs no workers."""
        if self.client is not None:
            return
        import cloudpickle
        import dask
        import distributed

        # Workers get this module by value: they need Dask and the shared file system, not compare/.
        cloudpickle.register_pickle_by_value(sys.modules[__name__])
        dask.config.set(QUIET_DASK)
        logging.getLogger("distributed").setLevel(logging.ERROR)
        if self.scheduler:
            self.client = distributed.Client(self.scheduler)
        else:
            n = self.workers or len(os.sched_getaffinity(0))
            self.cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                                    dashboard_address=":0", silence_logs=logging.ERROR)
            self.client = distributed.Client(self.cluster)
            # The workers share the terminal's process group: Ctrl-C must stop the runs through
            # the stop event (one INT each, a frame written), not kill the workers under them.
            self.client.register_worker_plugin(_IgnoreCtrlC())
        self.stop = distributed.Event(f"crownsph-stop-{uuid.uuid4().hex}", client=self.client)
        self._print_once()

    def __exit__(self, kind, exc, tb):
        self._done.set()
        self._monitor.join()
        if kind is KeyboardInterrupt and self.client is not None:
            self._interrupt()
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        return False

    def _print_once(self):
        workers = self.client.scheduler_info()["workers"]
        where = self.scheduler or "a LocalCluster here"
        print(f"sweep: {len(workers)} Dask workers ({where})", flush=True)
        if importlib.util.find_spec("bokeh"):  # the dashboard needs it; Debian 12 does not package it
            print(f"sweep: Dask dashboard at {self.client.dashboard_link}", flush=True)
        else:
            print("sweep: no Dask dashboard (it needs bokeh, not packaged in Debian 12)", flush=True)

    # ---- submitting

    def submit(self, name, run):
        """Schedules one run; returns a concurrent.futures-like future of its summary (see
        execute). A run the cache holds completes at once without reaching a worker."""
        try:
            key = cache_key(run, self.binary)
        except ValueError as e:
            return self._finished(name, run, failure("failed", 2, str(e)))
        if not self.force and folder_state(run.out, key) == "cached":
            return self._finished(name, run, dict(_summary(run.out), cache="hit"))
        with self._lock:
            self._connect()
        # The Run as plain data: Dask pickles arguments by reference, and remote workers have no
        # compare/ to import it from (the function itself travels by value).
        fut = self.client.submit(execute, dataclasses.asdict(run), key, self.binary, self.stop.name, self.force,
                                 key=f"crownsph-{key[:16]}-{hashlib.sha1(run.out.encode()).hexdigest()[:8]}")
        result = cf.Future()
        with self._lock:
            self._tracked[name] = (run, result, time.time())
            self._counts["submitted"] += 1
        fut.add_done_callback(lambda f: self._settle(name, run, f, result))
        return result

    def run(self, name, run):
        """One run, waiting for its summary."""
        return self.submit(name, run).result()

    def map(self, runs):
        """{name: Run} -> {name: summary}, all submitted at once."""
        futs = {name: self.submit(name, r) for name, r in runs.items()}
        return {name: f.result() for name, f in futs.items()}

    def _finished(self, name, run, summary):
        with self._lock:
            self._counts["submitted"] += 1
        f = cf.Future()
        self._record(name, run, summary)
        f.set_result(summary)
        return f

    def _settle(self, name, run, dask_future, result):
        try:
            summary = dask_future.result()
        except Exception as e:  # the task itself failed (a worker lost it too often, ...)
            stopped = self.stop.is_set() if self.client is not None else False
            summary = failure("interrupted" if stopped else "failed", None, f"{type(e).__name__}: {e}")
        with self._lock:
            self._tracked.pop(name, None)
        self._record(name, run, summary)
        result.set_result(summary)

    def _record(self, name, run, s):
        with self._lock:
            self._counts["done"] += 1
            self._counts["cached"] += s.get("cache") == "hit"
        if s["status"] == "failed":
            self.failures.append({"name": name, "scene": run.scene, "sets": list(run.sets), "out": run.out,
                                  "exit_code": s["exit_code"], "message": s["message"]})
            print(f"FAILED {name}: exit {s['exit_code']}\n{s['message']}", file=sys.stderr, flush=True)
        elif s["status"] == "interrupted":
            print(f"{name}: interrupted, resumable ({run.out})", flush=True)
        elif self.show_progress:
            how = {"hit": "cached", "resumed": "resumed", "run": "ran"}.get(s.get("cache"), "")
            print(f"{name}: {s['status']} ({how}), {s.get('wall_time_s', 0):.0f} s, {s.get('steps', 0)} steps", flush=True)

    # ---- progress and interruption

    def bar(self, width=30):
        """The sweep's progress as a line: a bar of the runs done, how many came from the cache,
        failed, and are still to go."""
        with self._lock:
            c, failed = dict(self._counts), len(self.failures)
        filled = int(width * c["done"] / max(c["submitted"], 1))
        return (f"sweep [{'#' * filled}{'.' * (width - filled)}] {c['done']} of {c['submitted']} runs done "
                f"({c['cached']} cached, {failed} failed)")

    def _report(self):
        """Every 30 s (10 s on a terminal): the bar and each started run's latest progress line
        (read from its log, which the shared file system makes visible here)."""
        period = 10 if sys.stdout.isatty() else 30
        while not self._done.wait(period):
            with self._lock:
                tracked = dict(self._tracked)
            if not tracked or not self.show_progress:
                continue
            lines = []
            for name, (run, _, since) in sorted(tracked.items()):
                p = latest_progress(run.out + ".log", since)
                if p:
                    lines.append(f"  {name}: {p}")
            print(f"{self.bar()}, {len(lines)} under way", flush=True)
            for ln in lines:
                print(ln, flush=True)

    def _interrupt(self):
        """Ctrl-C: every run in flight ends its step, writes a frame and exits; wait for that."""
        print("\nsweep: interrupted; stopping the runs in flight at the end of their step", flush=True)
        self.stop.set()
        with self._lock:
            futs = [f for _, f, _ in self._tracked.values()]
        cf.wait(futs, timeout=120)  # each settles when its run has exited and its summary is here
        print("sweep: finished runs are cached; run the same command again to resume the others", flush=True)


def run_study(main):
    """Runs a study's main(): Ctrl-C ends it with exit status 130 and the engine's note, without
    a traceback."""
    try:
        main()
    except KeyboardInterrupt:
        sys.exit(130)


def latest_progress(log, since=0.0):
    """The last `progress:` line of a run's log written after `since`, without its prefix."""
    try:
        if os.path.getmtime(log) < since:
            return None
        with open(log, errors="replace") as f:
            lines = [ln for ln in f if ln.startswith("progress:")]
    except OSError:
        return None
    return lines[-1][9:].strip() if lines else None
