#!/usr/bin/env python3
"""Runs what `wavebroker plan` proposes and checks it against what the plan promises.

For each scene below (empty flumes: waves other than the paper's, and the paper's), asks
`wavebroker plan` for a proposal, turns it into a case file (the proposal's dp, SPH domain,
buffer layers, gauge offset, wave theory and coupling step; physics as examples/flume_2d),
runs the coupled pair for 10 periods and measures, over the last 4, K_D at WG_in, L/4, L/2,
3L/4 and WG_out and the RMS eta error at L/2 over H (as scripts/flume_sweep.py), and the wall
time per simulated second against the plan's estimate. Writes docs/validation/plan_check.md.

Usage: python3 scripts/plan_check.py RUN_DIR [--only NAME,...] [--report-only] [--print-only]
Standard library only. One run at a time on 2 threads (about 15 minutes for all three).
"""
import csv
import json
import math
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from flume_sweep import kd_ratio, rms_error  # noqa: E402
from run_selection import selected  # noqa: E402

BUILD = os.environ.get("WAVEBROKER_BUILD", os.path.join(ROOT, "build"))
SCENES = [
    ("long_wave_screening", {"wave": {"H": 0.2, "T": 2.0, "depth": 0.6}, "accuracy": "screening"}),
    ("paper_wave_screening", {"wave": {"H": 0.1, "T": 1.2, "depth": 0.4}, "accuracy": "screening"}),
    ("short_wave_screening", {"wave": {"H": 0.06, "T": 1.0, "depth": 0.3}, "accuracy": "screening"}),
]
PERIODS, WINDOW = 10, 4


def plan(spec):
    out = subprocess.run([os.path.join(BUILD, "server/wavebroker"), "plan", "--spec", json.dumps(spec)],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def case_for(name, p):
    """The proposal as a case file of the SPH client (docs/case_files.md)."""
    with open(os.path.join(ROOT, "examples/flume_2d/case.json")) as f:
        c = json.load(f)
    s, w = p["sph"], p["wave"]
    dp, d, x0, x1 = s["dp"], w["depth"], s["inlet_x"], s["outlet_x"]
    reach = (s["layers"] + 6) * dp  # the bed runs under the buffers and a little beyond
    c["name"] = name
    c["description"] = f"wavebroker plan's proposal for H = {w['H']} m, T = {w['T']} s, d = {d} m (scripts/plan_check.py)"
    c["dp"] = dp
    c["time"]["t_end"] = PERIODS * w["T"]
    c["geometry"]["fluid"][0] = {"shape": "box", "lower": [x0, 0.0], "upper": [x1, d]}
    c["geometry"]["walls"][0]["points"] = [[x0 - reach, 0.0], [x1 + reach, 0.0]]
    k = c["coupling"]
    k.pop("gauge_offset", None)  # the plan gives the offset in dp
    k.update({"depth": d, "inlet_x": x0, "outlet_x": x1, "layers": s["layers"],
              "gauge_offset_dp": s["gauge_offset_dp"], "dt": p["coupling"]["dt"],
              "gauges_x": [round(x0 + q * (x1 - x0), 6) for q in (0.25, 0.5, 0.75)],
              "source": {"kind": p["theory"]["kind"], "H": w["H"], "T": w["T"]}})
    c["output"] = {"gauges_every": 0.01, "diagnostics_every": 0.1, "progress_every": 30}
    return c


def measure(d, T, H):
    rows = list(csv.DictReader(open(os.path.join(d, "gauges.csv"))))
    t_end = float(rows[-1]["t_wg"])
    rows = [r for r in rows if float(r["t_wg"]) >= t_end - WINDOW * T]
    kd = {}
    for g in ("WG_in", "G1", "G2", "G3", "WG_out"):
        m = [float(r["eta_" + g]) for r in rows]
        t = [float(r["target_" + g]) for r in rows]
        kd[g] = math.nan if any(map(math.isnan, m)) else kd_ratio(m, t)
    return {"t_end": t_end, "kd": kd, "rms_mid": rms_error(rows, H)}


def particles(d):
    text = open(os.path.join(d, "client.log")).read()
    counts = re.findall(r"M particle-steps/s, (\d+) particles", text)
    return int(counts[-1]) if counts else -1


def fluid_change(d):
    """Relative change of the fluid particle count over the run (diagnostics.csv)."""
    rows = list(csv.DictReader(open(os.path.join(d, "diagnostics.csv"))))
    first, last = float(rows[0]["fluid"]), float(rows[-1]["fluid"])
    return (last - first) / first


def run_scene(out, name, spec):
    """Plans `spec`, runs the proposal in OUT/NAME and writes OUT/NAME/result.json (kept: a
    finished scene is not run again)."""
    d = os.path.join(out, name)
    if os.path.exists(os.path.join(d, "result.json")):
        return
    os.makedirs(d, exist_ok=True)
    p = plan(spec)
    case = os.path.join(d, "case.json")
    json.dump(case_for(name, p), open(case, "w"), indent=1)
    start = time.time()
    with open(os.path.join(d, "client.log"), "w") as log:
        subprocess.call([os.path.join(ROOT, "scripts/run_coupled.sh"), "--case", case, "--out", d],
                        env=dict(os.environ, OMP_NUM_THREADS="2"), stdout=log, stderr=subprocess.STDOUT)
    try:
        measured = measure(d, p["wave"]["T"], p["wave"]["H"])
    except (OSError, ValueError, ZeroDivisionError, IndexError, KeyError):  # stopped before a window
        measured = {"t_end": 0.0, "kd": {g: math.nan for g in ("WG_in", "G1", "G2", "G3", "WG_out")},
                    "rms_mid": math.nan}
    try:
        change = fluid_change(d)
    except (OSError, ValueError, ZeroDivisionError, IndexError, KeyError):
        change = math.nan
    result = {"plan": p, "wall_s": time.time() - start, "particles": particles(d),
              "fluid_change": change, "measured": measured}
    json.dump(result, open(os.path.join(d, "result.json"), "w"), indent=1)


def report(out):
    lines = ["| scene | theory | dp [m] | SPH domain [m] | particles (plan / run) | wall s per simulated s (plan / run) "
             "| K_D WG_in, L/4, L/2, 3L/4, WG_out | RMS η error at L/2 / H | promise | met |",
             "|---|---|---:|---|---:|---:|---|---:|---|---|"]
    for name, spec in SCENES:
        d = os.path.join(out, name)
        if not os.path.exists(os.path.join(d, "result.json")):
            continue
        r = json.load(open(os.path.join(d, "result.json")))
        p, m = r["plan"], r["measured"]
        e = p["accuracy"]["expected"]
        kds = [m["kd"][g] for g in ("WG_in", "G1", "G2", "G3", "WG_out")]
        finished = m["t_end"] >= PERIODS * p["wave"]["T"] - 0.05
        if e is None:
            promise, verdict = "none", "–"
        else:
            promise = f"K_D {e['K_D'][0]}-{e['K_D'][1]}, RMS <= {e['eta_rms_over_H']} H"
            met = finished and all(e["K_D"][0] <= k <= e["K_D"][1] for k in kds) and m["rms_mid"] <= e["eta_rms_over_H"]
            verdict = "yes" if met else "NO" if finished else f"NO (stopped at t = {m['t_end']:.2f} s)"
        lines.append(
            f"| {name} (H {p['wave']['H']} m, T {p['wave']['T']} s, d {p['wave']['depth']} m) | {p['theory']['kind']} "
            f"| {p['sph']['dp']:.4g} | {p['sph']['inlet_x']:.3g} .. {p['sph']['outlet_x']:.3g} "
            f"| {p['estimate']['particles']} / {r['particles']} "
            f"| {p['estimate']['wall_s_per_simulated_second']:.1f} / {r['wall_s'] / m['t_end']:.1f} "
            f"| {', '.join(f'{k:.3f}' for k in kds)} | {m['rms_mid']:.3f} "
            f"| {promise} | {verdict} |")
    text = "\n".join(lines)
    print(text)
    if "--print-only" not in sys.argv:
        with open(os.path.join(ROOT, "docs", "validation", "plan_check.md"), "w") as f:
            f.write("# Running what `wavebroker plan` proposes\n\n"
                    "Regenerated by `scripts/plan_check.py RUN_DIR` (one run at a time, 2 threads, the "
                    "project's 2-core machine): each scene's proposal run for 10 periods as a case file, "
                    "K_D and the RMS η error over the last 4, against what the plan promises "
                    "(its `accuracy.expected`). See ../planning.md.\n\n" + text + "\n")
    return text


def main():
    todo = selected([name for name, _ in SCENES])
    out = sys.argv[1]
    for name, spec in SCENES:
        if name in todo:
            run_scene(out, name, spec)
    report(out)


if __name__ == "__main__":
    main()
