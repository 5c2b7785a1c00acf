"""Synthetic signals and run directories for the tests (no solver runs)."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

DATA = Path(__file__).resolve().parent / "data"


def wave_cases() -> list[dict]:
    return json.loads((DATA / "wave_analysis_cases.json").read_text())["cases"]


def signal(s: dict) -> tuple[np.ndarray, np.ndarray]:
    """The signal of a wave_analysis_cases.json entry (its description says the formula)."""
    t = s["t0"] + s["dt"] * np.arange(s["n"])
    env = np.ones_like(t)
    if "amplitude_by_period" in s:
        idx = np.clip(np.floor((t - s["t0"]) / s["T"] + 1e-9).astype(int), 0, len(s["amplitude_by_period"]) - 1)
        env = np.asarray(s["amplitude_by_period"])[idx]
    eta = np.full_like(t, s["mean"])
    for c in s["components"]:
        eta += c["A"] * env * np.cos(2 * math.pi * c["n"] * t / s["T"] + c["phase"])
    return t, eta


def progressive(x: float, t, a: float, period: float, wavelength: float, phase: float = 0.0):
    """a cos(k x - omega t + phase): a wave travelling towards +x [m]."""
    return a * np.cos(2 * math.pi / wavelength * x - 2 * math.pi / period * t + phase)


SOURCE = {"kind": "stokes5", "H": 0.1, "T": 1.2, "depth": 0.4, "wavelength": 1.99, "ramp_periods": 0.0}
GAUGES = {"WG_in": 0.16, "WG_out": 3.84, "G1": 1.0, "G2": 2.0, "G3": 3.0}


def write_csv(path: Path, columns: dict, units: dict | None = None) -> None:
    units = units or {}
    names = list(columns)
    head = [f"{n} [{units[n]}]" if n in units else n for n in names]
    rows = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    with open(path, "w") as f:
        f.write(",".join(head) + "\n")
        for r in rows:
            f.write(",".join("nan" if not math.isfinite(v) else repr(float(v)) for v in r) + "\n")


def coupled_run(d: Path, eta_of=None, fluid_change: float = 0.0, lost: int = 0, t_end: float = 14.4,
                units: bool = False, body: bool = False, gauges: dict = GAUGES) -> Path:
    """A coupled run directory as sph_client + the broker leave it (gauges.csv, diagnostics.csv,
    client.log, case.json, done.json), the wave a progressive sine of the SOURCE's H and T.
    eta_of(x, t, target) gives the measured surface (default: the target)."""
    d.mkdir(parents=True, exist_ok=True)
    dt = 0.01
    t = dt * np.arange(round(t_end / dt) + 1)
    cols = {"t": t + dt, "t_wg": t}
    for g, x in gauges.items():
        target = progressive(x, t, SOURCE["H"] / 2, SOURCE["T"], SOURCE["wavelength"])
        cols["eta_" + g] = target if eta_of is None else eta_of(x, t, target)
        cols["target_" + g] = target
    u = {k: "m" for k in cols if k.startswith(("eta_", "target_"))} | {"t": "s", "t_wg": "s"} if units else None
    write_csv(d / "gauges.csv", cols, u)
    td = 0.05 * np.arange(round(t_end / 0.05) + 1)
    fluid = 1000 * (1 + fluid_change * td / td[-1])
    write_csv(d / "diagnostics.csv", {"t": td, "step": 10 * td, "fluid": np.round(fluid),
                                     "excluded": np.where(td >= td[-1], lost, 0)})
    (d / "client.log").write_text(
        "[00:00:00.000] [sph] [info] open boundaries: 160 inlet + outlet buffer particles (8 layers)\n"
        "[00:00:00.000] [sph] [info] case flume: 1000 fluid + 480 wall + 0 body particles, dp = 0.04 m\n"
        f"[00:00:00.001] [client] [info] coupled: session 1 with wavebroker 0.1.0, source {json.dumps(SOURCE)}; "
        f"inlet x = 0, outlet x = 4, 15 levels, gauges at [{','.join(str(x) for x in gauges.values())}], dt_c = 0.01 s\n"
        f"[00:00:09.000] [sph] [info] t = 1.0 / {t_end} s, step 5804, 580.2 steps/s, 0.95 M particle-steps/s, 1640 particles, ETA 0:00:11\n"
        f"[00:00:10.000] [sph] [info] done: t = {t_end:.4f} s in 12332 steps, 21.2 s wall (582.5 steps/s)\n")
    case = {"name": "flume", "dp": 0.04, "coupling": {"depth": 0.4, "inlet_x": 0.0, "outlet_x": 4.0,
                                                     "gauge_offset": 0.16, "gauges_x": [1.0, 2.0, 3.0]}}
    (d / "case.json").write_text(json.dumps(case))
    (d / "done.json").write_text(json.dumps({"rc": 0, "wall": 21.2, "max_rss_mib": 50.0, "threads": 1}))
    if body:
        write_csv(d / "body.csv", {"t": t, "x": 1.5 + 0.01 * t, "z": 0.4 + 0.02 * np.sin(5 * t),
                                   "theta_deg": 3 * np.sin(5 * t)})
    return d
