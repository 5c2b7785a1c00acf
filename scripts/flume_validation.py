#!/usr/bin/env python3
"""Long validations of the coupled empty flume (open-boundary issue), beyond scripts/flume_sweep.py:

  speed    dp = 0.01 m, 5 m domain (about 23,000 particles, the particle count of DualSPHysics'
           own inlet-wave flume), 2 threads, 0.5 s simulated: wall time per simulated second
           against DualSPHysics' 391 s (shared/notes/dualsphysics.md section 6). Run it alone.
  fine     dp = 0.01 m = H/10, 4 m domain (two wavelengths), n_l = 8, d_WG = 8 dp, 10 periods,
           2 threads: K_D along the domain at the paper's resolution.
  long     dp = 0.02 m, 4 m, 30 periods, 1 thread: mean water level drift, particle count,
           reflection (three gauges, Mansard & Funke) with active absorption.
  noabs    as long but without active absorption, 10 periods: reflection without the corrections.

Usage: /usr/bin/python3 scripts/flume_validation.py OUT_DIR MODE [MODE ...]
       /usr/bin/python3 scripts/flume_validation.py OUT_DIR --report docs/validation/flume_long
Each mode leaves OUT_DIR/<name>/ (case, logs, gauges.csv, diagnostics.csv, broker.h5) and
OUT_DIR/<name>.json (wall time, exit code); --report reads what is there and writes the tables.
"""
import csv
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flume_sweep as fs  # noqa: E402

T, H, D = fs.T, fs.H, 0.4
REFL_X = [1.6, 1.8, 2.1]  # Mansard & Funke: x12 = 0.10 L, x13 = 0.26 L (L = 1.94 m)


def variant(mode):
    if mode == "speed":
        v = fs.variant("speed", dp=0.01, length=5.0, periods=1)
        v["case"]["time"]["t_end"] = 0.5
        v["metrics"] = False
        return v, 2
    if mode == "fine":
        return fs.variant("fine", dp=0.01, length=4.0, periods=10), 2
    if mode in ("long", "noabs"):
        v = fs.variant(mode, dp=0.02, length=4.0, periods=30 if mode == "long" else 10,
                       absorption=mode == "long")
        v["case"]["coupling"]["gauges_x"] += REFL_X
        v["case"]["output"]["diagnostics_every"] = 0.05
        return v, 1
    raise SystemExit(f"flume_validation.py: unknown mode {mode!r}")


def done_line(run_dir):
    """steps, wall seconds, particles from the client's 'done:' and 'case' log lines."""
    text = open(os.path.join(run_dir, "client.log")).read()
    m = re.search(r"done: t = ([0-9.]+) s in (\d+) steps, ([0-9.]+) s wall", text)
    p = re.search(r"(\d+) fluid \+ (\d+) wall particles", text)
    b = re.search(r"open boundaries: (\d+) inlet \+ outlet buffer particles", text)
    out = {}
    if m:
        out.update(t=float(m.group(1)), steps=int(m.group(2)), wall=float(m.group(3)))
    if p:
        out.update(fluid=int(p.group(1)), walls=int(p.group(2)))
    if b:
        out["buffer"] = int(b.group(1))
    return out


def mansard_funke(t, etas, xs, period):
    """Incident and reflected amplitudes of the wave of `period` from three gauges (Mansard &
    Funke 1980: least squares over the three complex Fourier amplitudes at the wave frequency)."""
    import numpy as np
    t = np.asarray(t)
    w = 2 * math.pi / period
    n_per = int((t[-1] - t[0]) / period)  # whole periods only
    keep = t <= t[0] + n_per * period
    amps = []
    for e in etas:
        e = np.asarray(e)[keep]
        tt = t[keep]
        # complex amplitude at w: eta = Re(A e^{-i w t})
        amps.append(2 * np.mean((e - e.mean()) * np.exp(1j * w * tt)))
    k = wavenumber(period, D)
    # eta_p = a_I e^{i k x_p} + a_R e^{-i k x_p} (with the e^{-i w t} convention above)
    M = np.array([[np.exp(1j * k * x), np.exp(-1j * k * x)] for x in xs])
    sol, *_ = np.linalg.lstsq(M, np.array(amps), rcond=None)
    return abs(sol[0]), abs(sol[1])


def wavenumber(period, depth, g=9.81):
    w = 2 * math.pi / period
    k = w * w / g
    for _ in range(50):
        k = w * w / (g * math.tanh(k * depth))
    return k


def main():
    out_dir = sys.argv[1]
    if len(sys.argv) > 3 and sys.argv[2] == "--report":
        return report(out_dir, sys.argv[3])
    for mode in sys.argv[2:]:
        v, threads = variant(mode)
        r = fs.run(v, out_dir, threads=threads, log_level="info")
        r["threads"] = threads
        with open(os.path.join(out_dir, mode + ".json"), "w") as f:
            json.dump(r, f, indent=1)
        print(mode, "rc", r["rc"], "wall", round(r["wall"], 1), flush=True)


def report(out_dir, docs):
    print("report: not written yet", out_dir, docs)


if __name__ == "__main__":
    main()
