#!/usr/bin/env python3
"""A scene where two-way coupling matters: the floating box of section 5 held in surge and pitch,
heaving against a linear damper (a power take-off, 200 N s/m per m) that takes energy out of the
wave. One-way, the FNPF far field never learns of it; two-way, the wave that leaves the SPH
domain goes on in the FNPF model; the full SPH flume (piston, damping zone) is the reference.

Usage: /usr/bin/python3 scripts/pto_scene.py RUN_DIR [--only NAME[,NAME]] [--report-only]
Runs four variants of scripts/speed_vs_accuracy.py's floating-box configurations (one-way,
two-way nudged (the default), two-way overwriting (the paper's eq. 17), full SPH flume; same
domains, dp = 0.02 m, 15 s, 2 threads, one at a time: about 35 minutes) and prints the mean
zero-up-crossing wave height over t = 10.5-14.5 s along the flume: in the SPH domain (gauges), and
beyond it in the FNPF model (coupled) or the SPH flume itself (full).
"""
import copy
import csv
import json
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import speed_vs_accuracy as sva  # noqa: E402
from run_selection import selected  # noqa: E402

RUNS = [("pto_one_way", "box_fnpf_one_way_dp0.02"), ("pto_two_way", "box_fnpf_two_way_nudged_dp0.02"),
        ("pto_two_way_overwrite", "box_fnpf_two_way_dp0.02"),
        ("pto_full", "box_full_dp0.02")]
WINDOW = (10.5, 14.5)  # the overwriting two-way run stopped at 14.76 s (see the doc)


def case_for(name, base, d):
    c = copy.deepcopy({v["name"]: v for v in sva.configurations()}[base]["case"])
    b = c["bodies"][0]
    b["fixed"] = ["x", "theta"]
    b["damping"] = {"z": 200.0}
    c["time"]["t_end"] = 15.0
    c["output"]["vtk_every"] = 0.0
    if "coupling" in c:
        c["coupling"]["source"] = dict(c["coupling"]["source"], record={"file": os.path.join(d, "fnpf_eta.h5"), "every": 5})
        if "two_way" in c["coupling"]:
            c["coupling"]["two_way"]["mask"] = [1.0, 2.1]  # the box does not drift here
    else:
        c["gauges"] = [{"name": f"G{x:g}", "type": "elevation", "x": x} for x in (0.0, 0.9, 3.0, 5.5, 6.5)]
    return c


def height(t, y):
    y = np.asarray(y)[(t >= WINDOW[0]) & (t <= WINDOW[1])]
    y = y - y.mean()
    ups = [k for k in range(1, len(y)) if y[k - 1] < 0 <= y[k]]
    return float(np.mean([y[a:b].max() - y[a:b].min() for a, b in zip(ups, ups[1:])]))


def report(out):
    import h5py
    for name, _ in RUNS:
        d = os.path.join(out, name)
        if not os.path.exists(os.path.join(d, "gauges.csv")):
            print(f"{name}: not run")
            continue
        rows = list(csv.DictReader(open(os.path.join(d, "gauges.csv"))))
        line = [name]
        if name == "pto_full":
            t = np.array([float(r["t"]) for r in rows])
            for g in ("G0.9", "G3", "G5.5", "G6.5"):
                line.append(f"{g[1:]} m: {height(t, [float(r[g]) for r in rows]):.4f}")
        else:
            t = np.array([float(r["t_wg"]) for r in rows])
            for g, x in (("G1", 0.9), ("G2", 3.0), ("G4", 5.5)):
                line.append(f"{x:g} m: {height(t, [float(r['eta_' + g]) for r in rows]):.4f}")
            with h5py.File(os.path.join(d, "fnpf_eta.h5"), "r") as f:
                xs, ts, eta = f["x"][:], f["t"][:], f["eta"][:]
            for x in (6.5, 8.0, -1.0):
                line.append(f"FNPF {x:g} m: {height(ts, eta[:, int(np.argmin(np.abs(xs - x)))]):.4f}")
        body = list(csv.DictReader(open(os.path.join(d, "body.csv"))))
        tb = np.array([float(r["t"]) for r in body])
        w = np.array([float(r["w"]) for r in body])
        sel = (tb >= WINDOW[0]) & (tb <= WINDOW[1])
        line.append(f"heave {height(tb, [float(r['z']) for r in body]) / 2:.4f} m amplitude, "
                    f"PTO power {200.0 * np.mean(w[sel] ** 2):.2f} W/m")
        print(" | ".join(line))


def main():
    todo = selected([name for name, _ in RUNS])
    out = sys.argv[1]
    for name, base in RUNS:
        if name in todo:
            d = os.path.join(out, name)
            os.makedirs(d, exist_ok=True)
            case = os.path.join(d, "case.json")
            json.dump(case_for(name, base, d), open(case, "w"), indent=1)
            cmd = ([os.path.join(ROOT, "scripts/run_coupled.sh"), "--case", case, "--out", d] if "full" not in name
                   else [os.path.join(sva.BUILD, "sph_client/sph_client"), "--case", case, "--out", d])
            with open(os.path.join(d, "client.log"), "w") as log:
                subprocess.call(cmd, env=dict(os.environ, OMP_NUM_THREADS="2"), stdout=log, stderr=subprocess.STDOUT)
    report(out)


if __name__ == "__main__":
    main()
