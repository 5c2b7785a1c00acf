"""Runs the runs of a scenario: a broker and the SPH client over loopback (the broker on a port
the system picks, `--port 0 --port-file F`; the client with `--port`), or the client alone.

Each run leaves RUNS/<name>/ with case.json, the client's output (gauges.csv, diagnostics.csv,
run.h5, body.csv, ...), client.log, and for a coupled run broker.h5 and broker.log; done.json
last (rc, wall [s], peak memory [MiB], threads). A run directory whose done.json exists and
whose case.json is the case the scenario builds now is reused, not run again (failed runs too:
the solver is deterministic; `force` reruns).
"""
from __future__ import annotations

import concurrent.futures as cf
import json
import os
import re
import shutil
import signal
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from validation import cases, io, paths
from validation.scenario import RunSpec, Scenario, ScenarioError


class RunError(RuntimeError):
    """A run that could not be started (missing executable, broker that did not come up)."""


@dataclass
class Done:
    rc: int
    wall: float          # [s] the client's wall time
    max_rss_mib: float   # peak resident memory of the client [MiB]
    threads: int
    commit: str = ""     # the commit the run was made at (paths.commit() when it ended)

    @classmethod
    def read(cls, run_dir) -> "Done | None":
        p = Path(run_dir) / "done.json"
        if not p.exists():
            return None
        d = json.loads(p.read_text())
        return cls(d["rc"], d["wall"], d.get("max_rss_mib", float("nan")), d.get("threads", 1),
                   d.get("commit", ""))


def _wait(proc: subprocess.Popen) -> tuple[int, float]:
    """Waits for proc; its exit status and peak resident memory [MiB] (os.wait4's rusage)."""
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return proc.returncode, usage.ru_maxrss / 1024.0


def _start_broker(d: Path) -> tuple[subprocess.Popen, int]:
    port_file = d / "port"
    port_file.unlink(missing_ok=True)
    broker = subprocess.Popen(
        [str(paths.broker_exe()), "--port", "0", "--port-file", str(port_file),
         "--record", str(d / "broker.h5"), "--log-level", "info",
         # the run's folder takes what a source records (an fnpf source's "record" file)
         "--output-dir", str(d), "--secret-file", str(d / "control.secret")],
        stdout=open(d / "broker.log", "w"), stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 20.0
    while time.monotonic() < deadline:
        if port_file.exists() and port_file.read_text().strip():
            return broker, int(port_file.read_text())
        if broker.poll() is not None:
            break
        time.sleep(0.05)
    broker.kill()
    broker.wait()
    raise RunError(f"the broker did not start (see {d / 'broker.log'})")


def _stop_broker(broker: subprocess.Popen) -> None:
    broker.send_signal(signal.SIGTERM)
    try:
        broker.wait(timeout=30)
    except subprocess.TimeoutExpired:
        broker.kill()
        broker.wait()


def _check_executables(mode: str) -> None:
    exes = [paths.client_exe()] + ([paths.broker_exe()] if mode == "coupled" else [])
    missing = [str(e) for e in exes if not os.access(e, os.X_OK)]
    if missing:
        raise RunError(f"not built: {', '.join(missing)} (scripts/setup.sh, or set WAVEBROKER_BUILD)")


def is_current(run_dir: Path, case: dict) -> bool:
    """True when run_dir holds a finished run of exactly this case."""
    try:
        return Done.read(run_dir) is not None and json.loads((run_dir / "case.json").read_text()) == case
    except (OSError, json.JSONDecodeError):
        return False


def run(spec: RunSpec, runs_dir, force: bool = False) -> Path:
    """Runs one run (or reuses it, see the module docstring); returns its directory."""
    d = Path(runs_dir).resolve() / spec.name
    case, files = cases.build(spec)
    case = cases.with_run_dir(case, d)
    mode = cases.mode(spec, case)
    if not force and is_current(d, case):
        return d
    _check_executables(mode)
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    (d / "case.json").write_text(json.dumps(case, indent=1) + "\n")
    for name, content in files.items():
        (d / name).write_text(json.dumps(content, indent=1) + "\n")
    cmd = [str(paths.client_exe()), "--case", str(d / "case.json"), "--out", str(d), "--log-level", "info",
           "--threads", str(spec.threads)]
    broker = None
    if mode == "coupled":
        broker, port = _start_broker(d)
        cmd += ["--port", str(port)]
    env = dict(os.environ)
    start = time.monotonic()
    try:
        client = subprocess.Popen(cmd, env=env, stdout=open(d / "client.log", "w"), stderr=subprocess.STDOUT)
        rc, rss = _wait(client)
    finally:
        if broker is not None:
            _stop_broker(broker)
    wall = time.monotonic() - start
    (d / "done.json").write_text(json.dumps({"rc": rc, "wall": wall, "max_rss_mib": rss,
                                             "threads": spec.threads, "commit": paths.commit()}) + "\n")
    print(f"{spec.name}: rc {rc}, {wall:.0f} s", flush=True)
    return d


def run_all(scenario: Scenario, runs_dir, jobs: int | None = None, only=None, force=False) -> None:
    """The scenario's runs (those named in `only`, else all), `jobs` at a time (default: the
    scenario's own, which its wall times were measured with)."""
    todo = [r for r in scenario.runs if only is None or r.name in only]
    if only is not None:
        unknown = set(only) - {r.name for r in scenario.runs}
        if unknown:
            raise ScenarioError(f"{scenario.page}: no runs named {sorted(unknown)}")
    Path(runs_dir).mkdir(parents=True, exist_ok=True)
    with cf.ThreadPoolExecutor(max_workers=max(1, jobs or scenario.jobs)) as pool:
        for f in [pool.submit(run, r, runs_dir, force) for r in todo]:
            f.result()


def sample(spec: dict, xs, t: str, cache: Path, z=(), depth: float = 0.4):
    """`wavebroker sample` of a source spec at positions xs [m], times "t0:t1:dt" [s] and
    levels z [m]: (wall seconds, {x: io.Table with t, eta, u@z..., w@z...} or None, the
    broker's last message or warnings). None when the broker refuses or fails. The CSV is kept
    in `cache` with the command beside it, and reused while the command is the same."""
    cmd = [str(paths.broker_exe()), "--log-level", "error", "sample", "--spec", json.dumps(spec),
           "--depth", str(depth), "--x", ",".join(f"{x:.6g}" for x in xs), "--t", t]
    if len(z):
        cmd.append("--z=" + ",".join(f"{v:.6g}" for v in z))
    meta = cache.with_suffix(".json")
    if not (cache.exists() and meta.exists() and json.loads(meta.read_text())["cmd"] == cmd):
        cache.parent.mkdir(parents=True, exist_ok=True)
        start = time.monotonic()
        p = subprocess.run(cmd, capture_output=True, text=True)
        cache.write_text(p.stdout)
        meta.write_text(json.dumps({"cmd": cmd, "rc": p.returncode, "wall": time.monotonic() - start,
                                    "stderr": p.stderr[-4000:]}))
    info = json.loads(meta.read_text())
    lines = [re.sub(r"^(\[[^]]*\] ){3}", "", ln) for ln in info["stderr"].strip().splitlines()]
    if info["rc"] != 0:
        return info["wall"], None, (lines or ["error"])[-1]
    message = "; ".join(ln for ln in lines if ln.startswith("warning"))
    table = io.read_table(cache)
    if "x" not in table:
        return info["wall"], {xs[0]: table}, message
    return info["wall"], {x: table.select(np.isclose(table["x"], x)) for x in xs}, message


def sampled(cache: Path) -> bool:
    """True when `sample` has left its CSV at `cache` (for --report-only pages)."""
    return cache.exists() and cache.with_suffix(".json").exists()
