#!/usr/bin/env python3
"""Coupled-flume sweeps (open-boundary issue): runs examples/flume_2d/case.json variants, each with
its own broker on a free port, two at a time with one OpenMP thread each, and writes a table and
a chart: K_D along the domain and RMS elevation error against the buffer layers n_l, the gauge
distance d_WG, active absorption on/off, and speed against accuracy over dp and domain length.

Usage: /usr/bin/python3 scripts/flume_sweep.py build/sweep docs/validation/flume_sweep
           [--table-only | --only NAME,NAME,...]
(after building; about 40 minutes on 2 cores; needs python3-matplotlib)

Metrics over the last 4 periods of each run (t_wg in [t_end - 4 T, t_end]):
  K_D      mean zero-up-crossing wave height measured / target, at each gauge
  K_D spread  min and max of K_D over the gauges between the thresholds
  RMS/H    RMS of (eta - target) at the mid-domain gauge, over H = 0.1 m
"""
import concurrent.futures as cf
import csv
import json
import math
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(ROOT, "build")
T, H = 1.2, 0.1


def variant(name, dp=0.02, length=4.0, layers=8, dwg=8, absorption=True, periods=10):
    with open(os.path.join(ROOT, "examples/flume_2d/case.json")) as f:
        c = json.load(f)
    c["name"] = name
    c["dp"] = dp
    c["time"]["t_end"] = periods * T
    c["geometry"]["fluid"][0]["upper"] = [length, 0.4]
    c["geometry"]["walls"][0]["points"] = [[-0.4, 0], [length + 0.4, 0]]
    k = c["coupling"]
    k["outlet_x"] = length
    k["layers"] = layers
    k.pop("gauge_offset", None)  # the example's offset in metres: the sweep sets it in dp
    k["gauge_offset_dp"] = dwg
    k["gauges_x"] = [length / 4, length / 2, 3 * length / 4]
    if absorption:
        k["absorption"] = {}
    else:
        k.pop("absorption", None)
    c["output"] = {"gauges_every": 0.01, "diagnostics_every": 0.1, "progress_every": 0}
    return {"name": name, "dp": dp, "length": length, "layers": layers, "dwg": dwg,
            "absorption": absorption, "case": c}


def run(v, out_dir, threads=1, log_level="warn"):
    d = os.path.join(out_dir, v["name"])
    os.makedirs(d, exist_ok=True)
    case = os.path.join(d, "case.json")
    with open(case, "w") as f:
        json.dump(v["case"], f, indent=1)
    port_file = os.path.join(d, "port")
    if os.path.exists(port_file):
        os.remove(port_file)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    source = []  # the broker's default wave unless the variant names a source spec
    if v.get("source"):
        with open(os.path.join(d, "source.json"), "w") as f:
            json.dump(v["source"], f, indent=1)
        source = ["--source", "@" + os.path.join(d, "source.json")]
    broker = subprocess.Popen([os.path.join(BUILD, "server/wavebroker"), "--port", "0", "--port-file",
                               port_file, "--record", os.path.join(d, "broker.h5"), "--log-level", "info"]
                              + source,
                              stdout=open(os.path.join(d, "broker.log"), "w"), stderr=subprocess.STDOUT)
    for _ in range(100):
        if os.path.exists(port_file) and open(port_file).read().strip():
            break
        time.sleep(0.1)
    port = open(port_file).read().strip()
    start = time.time()
    rc = subprocess.call([os.path.join(BUILD, "sph_client/sph_client"), "--case", case, "--out", d,
                          "--port", port, "--log-level", log_level], env=env,
                         stdout=open(os.path.join(d, "client.log"), "w"), stderr=subprocess.STDOUT)
    wall = time.time() - start
    broker.terminate()
    broker.wait()
    v = dict(v)
    v.pop("case")
    v.pop("source", None)
    v["rc"], v["wall"] = rc, wall
    if rc == 0 and v.get("metrics", True):
        v.update(metrics(os.path.join(d, "gauges.csv"), None))
    return v


def heights(ts, xs):
    ups = [k for k in range(1, len(xs)) if xs[k - 1] < 0 <= xs[k]]
    hs = []
    for a, b in zip(ups, ups[1:]):
        seg = xs[a:b]
        hs.append(max(seg) - min(seg))
    return hs


def kd_ratio(measured, target):
    """K_D: the mean zero-up-crossing wave height of `measured` over that of `target` (NaN when
    either has no whole wave)."""
    hm, ht = heights(None, measured), heights(None, target)
    return (sum(hm) / len(hm)) / (sum(ht) / len(ht)) if hm and ht else float("nan")


def rms_error(rows, height, gauge="G2"):
    """RMS of measured - target eta at `gauge` over the gauge rows, over `height`."""
    err = [float(r["eta_" + gauge]) - float(r["target_" + gauge]) for r in rows]
    return math.sqrt(sum(e * e for e in err) / len(err)) / height


def metrics(path, _):
    rows = list(csv.DictReader(open(path)))
    t_end = float(rows[-1]["t_wg"])
    rows = [r for r in rows if float(r["t_wg"]) >= t_end - 4 * T]
    out = {}
    kd = {}
    for g in ["WG_in", "G1", "G2", "G3", "WG_out"]:
        m = [float(r["eta_" + g]) for r in rows]
        t = [float(r["target_" + g]) for r in rows]
        if any(math.isnan(x) for x in m):
            kd[g] = float("nan")
            continue
        kd[g] = kd_ratio(m, t)
    out["kd"] = kd
    vals = [x for x in kd.values() if not math.isnan(x)]
    out["kd_min"], out["kd_max"] = (min(vals), max(vals)) if vals else (float("nan"),) * 2
    out["rms_mid"] = rms_error(rows, H)
    return out


def removed_and_particles(run_dir):
    """Fluid particles removed for leaving the domain (last diagnostics row), and the particle
    count at the start (first row: fluid; the log line has the total)."""
    rows = list(csv.DictReader(open(os.path.join(run_dir, "diagnostics.csv"))))
    return int(float(rows[-1]["excluded"])), int(float(rows[0]["fluid"]))


def main():
    out_dir, docs = sys.argv[1], sys.argv[2]
    table_only = len(sys.argv) > 3 and sys.argv[3] == "--table-only"
    only = sys.argv[4].split(",") if len(sys.argv) > 4 and sys.argv[3] == "--only" else None
    runs = [variant("base")]
    runs += [variant("no_absorption", absorption=False)]
    runs += [variant(f"layers_{n}", layers=n) for n in (1, 2, 4, 16)]
    runs += [variant(f"dwg_{n}", dwg=n) for n in (1, 2, 4, 16)]
    runs += [variant(f"dp{dp}_L{L}", dp=dp, length=L) for dp in (0.04, 0.025) for L in (2.0, 4.0)]
    runs += [variant("dp0.02_L2", dp=0.02, length=2.0)]
    if only:  # a subset, e.g. the runs a table is missing: --only layers_1,dwg_1
        runs = [v for v in runs if v["name"] in only]
        missing = set(only) - {v["name"] for v in runs}
        if missing:
            raise SystemExit(f"flume_sweep.py: no run named {sorted(missing)}")
    if table_only:  # the table and chart from the runs already in out_dir (finished ones only;
        # wall time from the files' modification times: case.json written, gauges.csv last row)
        results = []
        for v in runs:
            d = os.path.join(out_dir, v["name"])
            diag = os.path.join(d, "diagnostics.csv")
            if not os.path.exists(diag):
                continue
            rows = list(csv.DictReader(open(diag)))
            if not rows:
                continue
            r = dict(v)
            r.pop("case")
            r["rc"] = 0
            if float(rows[-1]["t"]) < v["case"]["time"]["t_end"] - 1e-6:
                r["rc"] = f"no progress after t = {float(rows[-1]['t']):.2f} s"
            r["wall"] = os.path.getmtime(os.path.join(d, "gauges.csv")) - os.path.getmtime(os.path.join(d, "case.json"))
            r.update(metrics(os.path.join(d, "gauges.csv"), None))
            results.append(r)
    else:
        with cf.ThreadPoolExecutor(max_workers=2) as pool:
            results = list(pool.map(lambda v: run(v, out_dir), runs))
        with open(os.path.join(out_dir, "results.json"), "w") as f:
            json.dump(results, f, indent=1)
    for r in results:
        try:
            r["removed"], r["fluid"] = removed_and_particles(os.path.join(out_dir, r["name"]))
        except (OSError, KeyError, IndexError, ValueError):
            r["removed"], r["fluid"] = -1, -1
    lines = ["| run | dp [m] | domain [m] | n_l | d_WG [dp] | absorption | fluid particles | removed (left the domain) | wall [s] | K_D WG_in | K_D L/4 | K_D L/2 | K_D 3L/4 | K_D WG_out | RMS η error at L/2 / H |",
             "|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        if r["rc"] != 0:
            lines.append(f"| {r['name']} | {r['dp']} | {r['length']} | {r['layers']} | {r['dwg']} | "
                         f"{'on' if r['absorption'] else 'off'} | {r['fluid']} | {r['removed']} | {r['wall']:.0f} | failed ({r['rc']}) | | | | | |")
            continue
        k = r["kd"]
        lines.append(f"| {r['name']} | {r['dp']} | {r['length']} | {r['layers']} | {r['dwg']} | "
                     f"{'on' if r['absorption'] else 'off'} | {r['fluid']} | {r['removed']} | {r['wall']:.0f} | " +
                     " | ".join(f"{k[g]:.3f}" for g in ["WG_in", "G1", "G2", "G3", "WG_out"]) +
                     f" | {r['rms_mid']:.3f} |")
    with open(docs + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5))
    for r in results:
        if r["rc"] == 0 and (r["name"].startswith("dp") or r["name"] == "base"):
            ax.plot(r["wall"] / (10 * T), r["rms_mid"], "o", color="C0")
            ax.annotate(f"dp {r['dp']}, {r['length']:g} m\nK_D {r['kd_min']:.2f}-{r['kd_max']:.2f}",
                        (r["wall"] / (10 * T), r["rms_mid"]), fontsize=7, xytext=(4, 4),
                        textcoords="offset points")
    ax.set_xlabel("wall time per simulated second [s] (1 thread, two runs at once)")
    ax.set_ylabel("RMS η error at mid-domain / H (last 4 periods)")
    ax.set_title("Coupled empty flume: speed against accuracy")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(docs + ".png", dpi=110)


if __name__ == "__main__":
    main()
