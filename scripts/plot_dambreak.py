#!/usr/bin/env python3
"""Dam-break validation: surge front against Koshizuka & Oka (1996) and Martin & Moyce (1952),
and the pressure at the downstream wall, from the gauges.csv of `sph_client --case
examples/dambreak_2d/case.json` runs.

Usage: plot_dambreak.py OUT_MD OUT_PNG RUN_DIR[:LABEL] ...

Dimensionless front Z = x_front / a against T = t sqrt(2 g / a), a = 1 m the column width.
x_front = the largest x of a fluid particle below z = 0.1 m, plus dp/2 (the fluid's edge, so Z
starts at 1). Measured data: Koshizuka & Oka 1996, Nucl. Sci. Eng. 123, fig. (a = 0.146 m) and
Martin & Moyce 1952, Phil. Trans. R. Soc. A 244, fig. 3 (n^2 = 2, a = 2.25 in), as digitised
in PySPH's examples/db_exp_data.py.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

G, A = 9.81, 1.0
KO = [(0.0, 1.000), (0.381, 1.111), (0.769, 1.252), (1.153, 1.505), (1.537, 1.892),
      (1.935, 2.241), (2.323, 2.615), (2.719, 3.003), (3.096, 3.624)]
MM = [(0.832, 1.217), (1.219, 1.474), (1.997, 2.292), (2.547, 2.995), (3.345, 4.134)]


def read(run_dir):
    with open(run_dir + "/gauges.csv") as f:
        rows = list(csv.DictReader(f))
    meta = {}
    try:
        with open(run_dir + "/meta.txt") as f:
            for line in f:
                k, _, v = line.partition("=")
                meta[k.strip()] = v.strip()
    except OSError:
        pass
    return rows, meta


def interp(xs, ys, x):
    for k in range(1, len(xs)):
        if xs[k] >= x:
            w = (x - xs[k - 1]) / (xs[k] - xs[k - 1])
            return ys[k - 1] + w * (ys[k] - ys[k - 1])
    return float("nan")


def main():
    out_md, out_png, runs = sys.argv[1], sys.argv[2], sys.argv[3:]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    ax1.plot(*zip(*KO), "ks", label="Koshizuka & Oka 1996 (experiment)")
    ax1.plot(*zip(*MM), "k^", mfc="none", label="Martin & Moyce 1952 (experiment)")
    lines = ["| run | particles | steps | wall [s] | " +
             " | ".join(f"Z(T={T:.2f})" for T, _ in KO[1:]) + " | RMS vs K&O | max vs K&O |",
             "|---|---:|---:|---:|" + "---:|" * (len(KO) - 1) + "---:|---:|"]
    lines.insert(0, "")
    ref = "| Koshizuka & Oka | | | | " + " | ".join(f"{z:.3f}" for _, z in KO[1:]) + " | | |"
    for spec in runs:
        run_dir, _, label = spec.partition(":")
        rows, meta = read(run_dir)
        dp = float(meta.get("dp", "0.01"))
        T = [float(r["t"]) * math.sqrt(2 * G / A) for r in rows]
        Z = [(float(r["front"]) + dp / 2) / A for r in rows]
        p1 = [float(r["p_wall_0.1"]) / (1000 * G * 2.0) for r in rows]  # NaN before the water arrives
        ax1.plot(T, Z, label=label or run_dir)
        ax2.plot([float(r["t"]) * math.sqrt(G / 2.0) for r in rows], p1, label=label or run_dir)
        zs = [interp(T, Z, t) for t, _ in KO[1:]]
        errs = [z - zk for z, (_, zk) in zip(zs, KO[1:]) if not math.isnan(z)]
        rms = math.sqrt(sum(e * e for e in errs) / len(errs)) if errs else float("nan")
        mx = max((abs(e) for e in errs), default=float("nan"))
        lines.append(f"| {label or run_dir} | {meta.get('particles', '?')} | {meta.get('steps', '?')} | "
                     f"{meta.get('wall', '?')} | " + " | ".join(f"{z:.3f}" for z in zs) +
                     f" | {rms:.3f} | {mx:.3f} |")
    lines.append(ref)
    for spec in runs:  # first impact on the downstream wall, and the peak pressure there
        run_dir, _, label = spec.partition(":")
        rows, _ = read(run_dir)
        pts = [(float(r["t"]), float(r["p_wall_0.1"])) for r in rows if r["p_wall_0.1"] != "nan"]
        if pts:
            t0 = pts[0][0]
            tp, pp = max(pts, key=lambda q: q[1])
            lines.append(f"\n{label or run_dir}: water reaches the wall gauge (x = 3.98 m, z = 0.1 m) at "
                         f"t sqrt(g/H) = {t0 * math.sqrt(G / 2.0):.3f}; peak p/(rho g H) = "
                         f"{pp / (1000 * G * 2.0):.2f} at t sqrt(g/H) = {tp * math.sqrt(G / 2.0):.3f}")
    ax1.set_xlim(0, 3.3)
    ax1.set_ylim(0.9, 4.5)
    ax1.set_xlabel("T = t sqrt(2g/a)")
    ax1.set_ylabel("Z = x_front / a")
    ax1.axhline(4.0, color="0.5", lw=0.8, ls=":")
    ax1.text(0.1, 4.05, "downstream wall (x = 4a)", fontsize=8, color="0.4")
    ax1.set_title("Surge front, a = 1 m, column 2a high")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.set_xlabel("t sqrt(g/H)")
    ax2.set_ylabel("p / (rho g H) at the downstream wall, z = 0.1 m")
    ax2.set_title("Downstream wall, x = 3.98 m (no measurement for this geometry)", fontsize=10)
    ax2.set_xlim(1.2, 4.5)
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    with open(out_md, "w") as f:
        f.write("\n".join(lines[1:]) + "\n")
    print("\n".join(lines[1:]))


if __name__ == "__main__":
    main()
