#!/usr/bin/env python3
"""Speed against accuracy over every configuration (issue 8): the coupled short SPH domain (dp,
domain length, wave source, one-way or two-way) against the full SPH flume (piston wavemaker and
damping zone), for the empty flume and the floating box of the paper's section 5.

Usage: /usr/bin/python3 scripts/speed_vs_accuracy.py RUN_DIR [--only NAME,...] [--report-only] [--print-only]
  RUN_DIR  where the runs go (one folder per configuration; a finished one is kept and reused)
Writes docs/speed_vs_accuracy.png and docs/speed_vs_accuracy.md (the tables behind the chart).
The runs go one at a time with 2 OpenMP threads each, nothing else should run meanwhile (the
wall times are the claim); about 50 minutes on 2 cores.

Empty flume: d = 0.4 m, H = 0.1 m, T = 1.2 s, 10 periods; gauges at x = 1, 2, 3 m (the coupled
domain is x = 0..L; the full flume's paddle stands 2 m before x = 0, its damping zone starts at
5 m). Over the last 4 periods:
  K_D        mean zero-up-crossing height measured / target, at each gauge
  RMS/H      RMS of eta - target at x = 2 m over H, the target shifted in time (within half a
             period) to the best correlation: the full flume's phase is the paddle's, not the
             target's; the shift is reported, and for the coupled runs also the unshifted RMS.
  target     coupled: the broker's own source at the gauge (gauges.csv); two-way: the one-way
             run's (its own is the SPH surface blended back); full flume: Stokes 5th with zero
             mass transport (closed flume), `wavebroker sample`.
Floating box: Ren et al. (2015) through scripts/floating_box_validation.py (heave and pitch
errors after its alignment on the heave).
Speed: wall time [s] per simulated second, particles (largest count during the run), SPH steps,
peak memory (GNU time's maximum resident set size of the largest process).
"""
import csv
import json
import math
import os
import re
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("WAVEBROKER_BUILD", os.path.join(ROOT, "build"))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
T, H, D = 1.2, 0.1, 0.4
# The paper's far field (OceanWave3D 20 m, SPH from 4.0 m: here x = -4 .. 16 m around the SPH
# domain at 0 .. 6.12 m) with the generation zone of the validated FNPF flume, 2 L (4 m): one of
# 1 L (-4 .. -2 m) gave only 0.78-0.81 H at the SPH inlet. So the far field starts 2 m earlier,
# at x = -6 m: 22 m in all.
FNPF_FAR_FIELD = {"kind": "fnpf", "x0": -6.0, "length": 22.0, "dx": 0.05, "levels": 9, "dt": 0.012,
                  "generation": {"x_begin": -6.0, "x_end": -2.0}, "absorption": {"x_begin": 10.0, "x_end": 16.0},
                  "ramp": 2.4, "target": {"kind": "streamfunction", "H": 0.1, "T": 1.2, "N": 32},
                  # OceanWave3D's usual Savitzky-Golay filter: two-way needs it (the blended SPH
                  # surface carries particle noise at the grid scale; without it both two-way runs
                  # broke the model at t = 7.7 s), and the one-way runs get it too, to compare alike
                  "smoothing": {"points": 13, "order": 10, "every": 1}}


def load(path):
    with open(os.path.join(ROOT, path)) as f:
        return json.load(f)


def flume_coupled(name, dp, length, source=None, two_way=False, relax_time=None):
    c = load("examples/flume_2d/case.json")
    c["name"] = name
    c["dp"] = dp
    c["time"]["t_end"] = 10 * T
    c["geometry"]["fluid"][0]["upper"] = [length, D]
    c["geometry"]["walls"][0]["points"] = [[-0.4, 0], [length + 0.4, 0]]
    k = c["coupling"]
    k["outlet_x"] = length
    k["gauges_x"] = [x for x in (1.0, 2.0, 3.0) if x < length]
    if source:
        k["source"] = source
    if two_way:
        k["two_way"] = {"relax_width": 0.5, "filter_width": 0.1, "x_begin": 8 * dp, "x_end": length - 8 * dp}
        if relax_time is not None:
            k["two_way"]["relax_time"] = relax_time
    c["output"] = {"gauges_every": 0.01, "diagnostics_every": 0.1, "progress_every": 30}
    v = {"name": name, "scene": "flume", "mode": "coupled", "dp": dp, "length": length,
         "source": (source or {"kind": "stokes5"})["kind"], "two_way": two_way, "case": c}
    if two_way:  # its own target is the SPH surface blended back: compare with the one-way run's
        v["reference"] = name.replace("_two_way", "").replace("_nudged", "")
    return v


def flume_full(name, dp):
    c = load("examples/full_flume_2d/case.json")
    c["name"] = name
    c["dp"] = dp
    c["output"] = {"gauges_every": 0.01, "diagnostics_every": 0.1, "progress_every": 30}
    return {"name": name, "scene": "flume", "mode": "full", "dp": dp, "length": 10.0,
            "source": "piston", "two_way": False, "case": c}


def box_coupled(name, dp, two_way, relax_time=None):
    c = load("examples/floating_box_2d/case.json")
    c["name"] = name
    c["dp"] = dp
    c["time"]["t_end"] = 15.5  # to t = 15 s for the profiles of the paper's figure 10
    c["coupling"]["source"] = FNPF_FAR_FIELD
    if two_way:  # the box drifts about 1.2 m in 14 s: the mask covers it and its near field
        c["coupling"]["two_way"] = {"relax_width": 0.5, "mask": [1.0, 3.3], "filter_width": 0.1,
                                    "x_begin": 8 * dp, "x_end": 6.12 - 8 * dp}
        if relax_time is not None:
            c["coupling"]["two_way"]["relax_time"] = relax_time
    c["output"] = {"vtk_every": 5.0, "gauges_every": 0.01, "diagnostics_every": 0.1, "progress_every": 30}
    return {"name": name, "scene": "box", "mode": "coupled", "dp": dp, "length": 6.12,
            "source": "fnpf", "two_way": two_way, "case": c}


def box_full(name, dp):
    """The floating box in one SPH flume: paddle 4 m before the box (the paper's SPH domain
    starts 1.5 m before it, its OceanWave3D domain 5.5 m), damping over the last 3 m."""
    c = load("examples/floating_box_2d/case.json")
    c["name"] = name
    c["dp"] = dp
    c["time"]["t_end"] = 15.5
    c.pop("coupling")
    c["physics"]["wall_correction"] = "bodies"
    c["geometry"]["fluid"] = [{"shape": "box", "lower": [-2.5, 0], "upper": [10.0, D]}]
    c["geometry"]["walls"] = [{"shape": "line", "points": [[-3.1, 0], [10.0, 0]], "layers": 4, "side": "right"},
                              {"shape": "line", "points": [[10.0, 0], [10.0, 0.8]], "layers": 4, "side": "right"}]
    c["bodies"].append({"name": "paddle", "shape": "box", "lower": [-2.58, 0], "upper": [-2.5, 0.8],
                        "motion": {"kind": "piston", "H": H, "T": T, "depth": D, "order": 2, "ramp_periods": 2}})
    c["damping"] = [{"x_begin": 7.0, "x_end": 10.0, "beta": 10}]
    c["gauges"] = [{"name": f"G{x:g}", "type": "elevation", "x": x} for x in (0.0, 0.9, 3.0, 4.0, 5.5)]
    c["output"] = {"vtk_every": 5.0, "gauges_every": 0.01, "diagnostics_every": 0.1, "progress_every": 30}
    return {"name": name, "scene": "box", "mode": "full", "dp": dp, "length": 12.5,
            "source": "piston", "two_way": False, "case": c}


def configurations():
    return [
        box_coupled("box_fnpf_one_way_dp0.02", 0.02, False),
        # relax_time 0: the paper's overwrite, as these two were measured (before nudging became
        # the default); the *_nudged ones take the default (PROTOCOL.md 5.1.4)
        box_coupled("box_fnpf_two_way_dp0.02", 0.02, True, relax_time=0.0),
        box_coupled("box_fnpf_two_way_nudged_dp0.02", 0.02, True),
        box_full("box_full_dp0.02", 0.02),
        flume_full("flume_full_dp0.02", 0.02),
        flume_coupled("flume_stokes5_dp0.02_L4", 0.02, 4.0),
        flume_coupled("flume_stokes5_dp0.04_L4", 0.04, 4.0),
        flume_full("flume_full_dp0.04", 0.04),
        flume_coupled("flume_stokes5_dp0.02_L2", 0.02, 2.0),
        flume_coupled("flume_fnpf_dp0.02_L4", 0.02, 4.0, FNPF_FAR_FIELD),
        flume_coupled("flume_fnpf_two_way_dp0.02_L4", 0.02, 4.0, FNPF_FAR_FIELD, two_way=True, relax_time=0.0),
        flume_coupled("flume_fnpf_two_way_nudged_dp0.02_L4", 0.02, 4.0, FNPF_FAR_FIELD, two_way=True),
    ]


def run(v, out_dir):
    d = os.path.join(out_dir, v["name"])
    if os.path.exists(os.path.join(d, "done.json")):
        return
    os.makedirs(d, exist_ok=True)
    src = v["case"].get("coupling", {}).get("source")
    if src and src["kind"] == "fnpf":  # the FNPF surface along its whole domain, every 5 steps
        v["case"]["coupling"]["source"] = dict(src, record={"file": os.path.join(d, "fnpf_eta.h5"), "every": 5})
    case = os.path.join(d, "case.json")
    with open(case, "w") as f:
        json.dump(v["case"], f, indent=1)
    env = dict(os.environ, OMP_NUM_THREADS="2")
    timing = os.path.join(d, "time.txt")
    if v["mode"] == "coupled":
        cmd = [os.path.join(ROOT, "scripts/run_coupled.sh"), "--case", case, "--out", d]
    else:
        cmd = [os.path.join(BUILD, "sph_client/sph_client"), "--case", case, "--out", d]
    start = time.time()
    with open(os.path.join(d, "client.log"), "w") as log:
        rc = subprocess.call(["/usr/bin/time", "-f", "%e %M", "-o", timing] + cmd, env=env,
                             stdout=log, stderr=subprocess.STDOUT)
    wall = time.time() - start
    elapsed, rss_kb = open(timing).read().split()[-2:]
    with open(os.path.join(d, "done.json"), "w") as f:
        json.dump({"rc": rc, "wall": wall, "max_rss_mib": int(rss_kb) / 1024.0}, f)
    print(f"{v['name']}: rc {rc}, {wall:.0f} s", flush=True)


def log_figures(d):
    text = open(os.path.join(d, "client.log")).read()
    steps = re.findall(r"done: t = [0-9.]+ s in (\d+) steps", text)
    counts = [int(n) for n in re.findall(r"step \d+, [0-9.]+ steps/s, [0-9.]+ M particle-steps/s, (\d+) particles", text)]
    start = re.search(r"(\d+) fluid \+ (\d+) wall \+ (\d+) body particles", text)
    first = sum(int(x) for x in start.groups()) if start else 0
    return (int(steps[-1]) if steps else -1), max(counts + [first])


def heights(x):
    x = np.asarray(x) - np.mean(x)
    ups = [k for k in range(1, len(x)) if x[k - 1] < 0 <= x[k]]
    return [float(x[a:b].max() - x[a:b].min()) for a, b in zip(ups, ups[1:])]


def aligned_rms(t, eta, t_target, target):
    """RMS of eta - target(t + s) over the best shift s in [-T/2, T/2], and s."""
    best = (math.inf, 0.0)
    for s in np.arange(-T / 2, T / 2 + 1e-9, 0.005):
        e = eta - np.interp(t + s, t_target, target)
        best = min(best, (float(np.sqrt(np.mean(e ** 2))), float(s)))
    return best


def full_flume_target(x):
    spec = {"kind": "stokes5", "H": H, "T": T, "ramp_periods": 2, "current": "mass_transport"}
    out = subprocess.run([os.path.join(BUILD, "server/wavebroker"), "sample", "--spec", json.dumps(spec),
                          "--depth", str(D), "--x", str(x), "--t", "0:14:0.005"],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    rows = [r.split(",") for r in out[1:] if r]
    return np.array([float(r[0]) for r in rows]), np.array([float(r[1]) for r in rows])


def flume_metrics(v, d):
    rows = list(csv.DictReader(open(os.path.join(d, "gauges.csv"))))
    out = {"kd": {}}
    if v.get("reference"):
        # Two-way: the broker's target at a gauge is the FNPF surface the SPH surface was blended
        # into, i.e. the measurement itself a step late. The undisturbed wave is the one-way run's
        # target (same source, same times).
        ref = list(csv.DictReader(open(os.path.join(os.path.dirname(d), v["reference"], "gauges.csv"))))
        n = min(len(rows), len(ref))
        rows = [dict(r, **{k: q[k] for k in q if k.startswith("target_")}) for r, q in zip(rows[:n], ref[:n])]
    if v["mode"] == "coupled":
        t = np.array([float(r["t_wg"]) for r in rows])
        cols = {1.0: "G1", 2.0: "G2", 3.0: "G3"}
        names = {x: g for x, g in cols.items() if x < v["length"]}
        sel = t >= t[-1] - 4 * T
        for x, g in names.items():
            m = np.array([float(r["eta_" + g]) for r in rows])
            tg = np.array([float(r["target_" + g]) for r in rows])
            out["kd"][x] = np.mean(heights(m[sel])) / np.mean(heights(tg[sel]))
        mid = names.get(2.0, names.get(1.0))
        m = np.array([float(r["eta_" + mid]) for r in rows])
        tg = np.array([float(r["target_" + mid]) for r in rows])
        out["rms_raw"] = float(np.sqrt(np.mean((m[sel] - tg[sel]) ** 2))) / H
        out["rms"], out["shift"] = aligned_rms(t[sel], m[sel], t, tg)
        out["rms"] /= H
        out["mid"] = 2.0 if 2.0 in names else 1.0
    else:
        t = np.array([float(r["t"]) for r in rows])
        sel = t >= t[-1] - 4 * T
        for x, g in ((1.0, "G1"), (2.0, "G2"), (3.0, "G3")):
            z = np.array([float(r[g]) for r in rows])
            m = z - z[0]  # the gauge's reading of still water at t = 0
            tt, tg = full_flume_target(x)
            out["kd"][x] = np.mean(heights(m[sel])) / np.mean(heights(tg[tt >= 7.2]))
            if x == 2.0:
                out["rms"], out["shift"] = aligned_rms(t[sel], m[sel], tt, tg)
                out["rms"] /= H
                out["rms_raw"] = float("nan")
        out["mid"] = 2.0
    vals = list(out["kd"].values())
    out["kd_min"], out["kd_max"] = min(vals), max(vals)
    return out


def box_metrics(d):
    import floating_box_validation as fbv
    r = fbv.analyse(d, os.path.basename(d))
    return {"heave_rms": r["heave_rms"], "heave_max": r["heave_max"], "pitch_rms": r["pitch_rms"],
            "pitch_max": r["pitch_max"], "heave_amp": r["heave_amp"], "pitch_amp": r["pitch_amp"],
            "drift": r["drift"]}


def report(out_dir, configs, write=True):
    results = []
    for v in configs:
        d = os.path.join(out_dir, v["name"])
        done = os.path.join(d, "done.json")
        if not os.path.exists(done):
            continue
        r = {k: v[k] for k in ("name", "scene", "mode", "dp", "length", "source", "two_way")}
        r.update(json.load(open(done)))
        r["steps"], r["particles"] = log_figures(d)
        r["t_end"] = v["case"]["time"]["t_end"]
        r["s_per_s"] = r["wall"] / r["t_end"]
        if r["rc"] == 0:
            r.update(flume_metrics(v, d) if v["scene"] == "flume" else box_metrics(d))
        results.append(r)
    lines = ["## Empty flume (10 periods; K_D and errors over the last 4)", "",
             "| configuration | mode | source | dp [m] | SPH length [m] | particles | steps | wall [s] | wall per simulated s | peak memory [MiB] | K_D x=1 | x=2 | x=3 | RMS η error / H (aligned; shift [s]) | unaligned |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        if r["scene"] != "flume":
            continue
        if r["rc"] != 0:
            lines.append(f"| {r['name']} | failed (rc {r['rc']}) |" + " |" * 13)
            continue
        kd = " | ".join(f"{r['kd'][x]:.3f}" if x in r["kd"] else "–" for x in (1.0, 2.0, 3.0))
        mode = r["mode"] + (", two-way" if r["two_way"] else "")
        lines.append(f"| {r['name']} | {mode} | {r['source']} | {r['dp']} | {r['length']:g} | {r['particles']} | {r['steps']} | "
                     f"{r['wall']:.0f} | {r['s_per_s']:.1f} | {r['max_rss_mib']:.0f} | {kd} | "
                     f"{r['rms']:.3f} (at x={r['mid']:g}; {r['shift']:+.3f}) | {r['rms_raw']:.3f} |")
    lines += ["", "## Floating box (Ren et al. 2015; 15.5 s runs, errors over the measured 7.07 s after the heave alignment)", "",
              "| configuration | mode | source | dp [m] | SPH length [m] | particles | steps | wall [s] | wall per simulated s | peak memory [MiB] | heave amp num/exp [m] | heave err RMS / max [m] | pitch amp num/exp [°] | pitch err RMS / max [°] | drift num/exp [m/s] |",
              "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        if r["scene"] != "box":
            continue
        if r["rc"] != 0:
            lines.append(f"| {r['name']} | failed (rc {r['rc']}) |" + " |" * 13)
            continue
        mode = r["mode"] + (", two-way" if r["two_way"] else "")
        lines.append(f"| {r['name']} | {mode} | {r['source']} | {r['dp']} | {r['length']:g} | {r['particles']} | {r['steps']} | "
                     f"{r['wall']:.0f} | {r['s_per_s']:.1f} | {r['max_rss_mib']:.0f} | "
                     f"{r['heave_amp'][1]:.4f} / {r['heave_amp'][0]:.4f} | {r['heave_rms']:.4f} / {r['heave_max']:.4f} | "
                     f"{r['pitch_amp'][1]:.1f} / {r['pitch_amp'][0]:.1f} | {r['pitch_rms']:.1f} / {r['pitch_max']:.1f} | "
                     f"{r['drift'][1]:.3f} / {r['drift'][0]:.3f} |")
    text = "\n".join(lines) + "\n"
    if write is False:  # --print-only: the runs of RUN_DIR alone, docs/ untouched
        print(text)
        return
    with open(os.path.join(ROOT, "docs", "speed_vs_accuracy.md"), "w") as f:
        f.write("# Speed against accuracy: the tables behind docs/speed_vs_accuracy.png\n\n"
                "Regenerated by `scripts/speed_vs_accuracy.py RUN_DIR` (runs one at a time, 2 threads "
                "each, on the project's 2-core machine). See docs/validation/two_way_and_full_flume.md "
                "for what the numbers mean.\n\n" + text)
    print(text)
    chart(results)


def pareto(points):
    """Indices of the points no other point beats in both coordinates (smaller is better)."""
    keep = []
    for i, (x, y) in enumerate(points):
        if not any((x2 <= x and y2 <= y) and (x2 < x or y2 < y) for j, (x2, y2) in enumerate(points) if j != i):
            keep.append(i)
    return sorted(keep, key=lambda i: points[i][0])


def chart(results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    panels = [("flume", "rms", "RMS η error / H at x = 2 m (1 m in the 2 m domain), last 4 periods", "Empty flume"),
              ("box", "heave_rms", "heave error RMS [m] (against Ren et al. 2015)", "Floating box (section 5)")]
    style = {("coupled", False): ("o", "C0", "coupled, one-way"), ("coupled", True): ("s", "C2", "coupled, two-way"),
             ("full", False): ("^", "C3", "full SPH flume")}
    for ax, (scene, key, ylabel, title) in zip(axes, panels):
        rs = [r for r in results if r["scene"] == scene and r["rc"] == 0]
        seen = set()
        for r in rs:
            m, c, lab = style[(r["mode"], r["two_way"])]
            ax.plot(r["s_per_s"], r[key], m, color=c, label=None if lab in seen else lab)
            seen.add(lab)
            blend = (", nudged" if "nudged" in r["name"] else ", overwrite") if r["two_way"] else ""
            ax.annotate(f"{r['source']}{blend}, dp {r['dp']}, {r['length']:g} m\n{r['particles']} particles",
                        (r["s_per_s"], r[key]), fontsize=7, xytext=(4, 4), textcoords="offset points")
        if rs:
            front = pareto([(r["s_per_s"], r[key]) for r in rs])
            ax.plot([rs[i]["s_per_s"] for i in front], [rs[i][key] for i in front], "--", color="0.5",
                    label="Pareto front")
        ax.set_xscale("log")
        ax.set_xlabel("wall time per simulated second [s] (2 threads, 2-core machine)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "docs", "speed_vs_accuracy.png"), dpi=110)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out_dir = sys.argv[1]
    configs = configurations()
    if "--only" in sys.argv:
        names = sys.argv[sys.argv.index("--only") + 1].split(",")
        unknown = set(names) - {c["name"] for c in configs}
        if unknown:
            sys.exit(f"speed_vs_accuracy.py: no configuration named {sorted(unknown)}")
        todo = [c for c in configs if c["name"] in names]
    else:
        todo = configs
    if "--report-only" not in sys.argv:
        os.makedirs(out_dir, exist_ok=True)
        for v in todo:
            run(v, out_dir)
    report(out_dir, configs, write="--print-only" not in sys.argv)


if __name__ == "__main__":
    main()
