#!/usr/bin/env python3
"""Validation runs of the bundled FNPF model (wave_sources/fnpf), results under docs/validation/fnpf/.

  scripts/fnpf_validation.py [streamfunction|shoaling|bar|all] [--out DIR]

streamfunction  examples/fnpf_flume/fnpf.json (H = 0.1 m, T = 1.2 s, d = 0.4 m, 20 m flume): at
                x = 9 m over the last 10 of 30 periods, height, phase, u(z) under the crest, mean
                level and its drift; reflection from three gauges (8.5, 8.75, 9.0 m) and from
                the envelope over 5-13 m.
shoaling        an Airy wave (H = 0.01 m, T = 1.5 s) over a 1:100 slope from 0.4 m to 0.2 m: the
                first-harmonic amplitude along x against the linear shoaling coefficient.
bar             the submerged bar of Beji & Battjes (1993) (H = 0.02 m, T = 2.02 s), the bar
                moved 4 m downstream (it starts at x = 10 m) so the generation zone spans 2 L:
                gauge series at the eight stations and their harmonics.
Each mode prints a table and writes DIR/<mode>.md and DIR/<mode>.png. Needs numpy and
matplotlib (Debian: python3-numpy python3-matplotlib) and a built build/server/wavebroker.
"""
import argparse
import io
import json
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "server", "wavebroker")
G = 9.81


def sample(spec, xs, t, z=(), depth=0.4):
    """Runs wavebroker sample; returns (seconds, {x: structured array})."""
    cmd = [EXE, "sample", "--spec", json.dumps(spec), "--depth", str(depth),
           "--x", ",".join(f"{x:.6g}" for x in xs), "--t", t]
    if z:
        cmd.append("--z=" + ",".join(f"{v:.6g}" for v in z))
    start = time.time()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    wall = time.time() - start
    data = np.genfromtxt(io.StringIO(out), delimiter=",", names=True)
    if len(xs) == 1:
        return wall, {xs[0]: data}
    return wall, {x: data[np.isclose(data["x"], x)] for x in xs}


def harmonic(t, y, omega, n=1):
    return 2.0 * np.mean(y * np.exp(-1j * n * omega * t))


def dispersion(omega, h):
    k = omega * omega / G
    for _ in range(100):
        k -= (G * k * np.tanh(k * h) - omega ** 2) / (G * np.tanh(k * h) + G * k * h / np.cosh(k * h) ** 2)
    return k


def zero_cross_height(y):
    y = y - y.mean()
    ups = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    return np.mean([y[a:b].max() - y[a:b].min() for a, b in zip(ups[:-1], ups[1:])])


def plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as p
    return p


def streamfunction(out):
    spec = json.load(open(os.path.join(ROOT, "examples", "fnpf_flume", "fnpf.json")))
    target = spec["target"]
    T, dt = 1.2, spec["dt"]
    omega = 2 * np.pi / T
    levels = [-0.35, -0.3, -0.25, -0.2, -0.15, -0.1, -0.05, 0.0, 0.03]
    gauges = [8.5, 8.75, 9.0]
    wall, m = sample(spec, gauges, f"0:36:{dt}", levels)
    _, e = sample(target, gauges, f"0:36:{dt}", levels)
    envelope_x = list(np.arange(5.0, 13.01, 0.1))
    wall_env, env = sample(spec, envelope_x, f"24:36:{dt}")
    g, ge = m[9.0], e[9.0]
    w = g["t"] >= 24.0 - 1e-9
    t = g["t"][w]
    a, at = harmonic(t, g["eta"][w], omega), harmonic(t, ge["eta"][w], omega)
    amp = abs(a) / abs(at)
    phase = np.angle(a / at) / (2 * np.pi) * 100
    a2 = abs(harmonic(t, g["eta"][w], omega, 2)) / abs(harmonic(t, ge["eta"][w], omega, 2))
    height = zero_cross_height(g["eta"][w]) / zero_cross_height(ge["eta"][w])
    mean_level = 1e3 * g["eta"][w].mean()
    # Drift: the 10-period mean of periods 21-30 against that of periods 11-20; and the swing of
    # 5-period means inside the window (the start-up's long wave ringing between the zones).
    first = (g["t"] >= 12.0 - 1e-9) & (g["t"] < 24.0 - 1e-9)
    drift = 1e3 * (g["eta"][w].mean() - g["eta"][first].mean())
    fives = [1e3 * g["eta"][(g["t"] >= t0 - 1e-9) & (g["t"] < t0 + 6.0 - 1e-9)].mean() for t0 in (24.0, 30.0)]
    periods = [1e3 * g["eta"][(g["t"] >= p * T - 1e-9) & (g["t"] < (p + 1) * T - 1e-9)].mean() for p in range(30)]
    # u under the crest: per level, the mean over the 10 periods of each period's largest u.
    u_ratio = []
    for z in levels:
        col = f"u{z:g}".replace("-", "").replace(".", "")
        name = [n for n in g.dtype.names if n.startswith("u") and n[1:] == col[1:]]
        key = [n for n in g.dtype.names if n.startswith("u")][levels.index(z)]
        um, ut = g[key][w], ge[key][w]
        peaks, peaks_t = [], []
        for p in range(10):
            s = (t >= 24 + p * T - 1e-9) & (t < 24 + (p + 1) * T - 1e-9)
            peaks.append(np.nanmax(um[s]))
            peaks_t.append(np.nanmax(ut[s]))
        u_ratio.append(np.mean(peaks) / np.mean(peaks_t))
    # Reflection, three gauges (least squares on the first harmonic; k of the target's wavelength).
    k = 2 * np.pi / 1.9895
    A = np.array([harmonic(t, m[x]["eta"][w], omega) for x in gauges])
    M = np.array([[np.exp(-1j * k * x), np.exp(1j * k * x)] for x in gauges])
    inc, ref = np.linalg.lstsq(M, A, rcond=None)[0]
    kr3 = abs(ref) / abs(inc)
    amps = np.array([abs(harmonic(env[x]["t"], env[x]["eta"], omega)) for x in envelope_x])
    kr_env = (amps.max() - amps.min()) / (amps.max() + amps.min())
    rows = [("first-harmonic amplitude / target", f"{amp:.4f}", "within 1 %"),
            ("zero-crossing height / target", f"{height:.4f}", "within 1 %"),
            ("phase error [% of T]", f"{phase:+.2f}", "< 1 %"),
            ("second harmonic / target", f"{a2:.4f}", ""),
            ("u under the crest / target, z = -0.35..0.03 m", f"{min(u_ratio):.4f} .. {max(u_ratio):.4f}", "within 2 %"),
            ("reflection, three gauges", f"{100 * kr3:.2f} %", "< 2 %"),
            ("reflection, envelope 5-13 m", f"{100 * kr_env:.2f} %", "< 2 %"),
            ("mean level over the 10 periods [mm]", f"{mean_level:+.2f}", ""),
            ("mean level drift, periods 21-30 vs 11-20 [mm]", f"{drift:+.3f}", "< 1 mm"),
            ("mean of periods 21-25 and 26-30 [mm]", f"{fives[0]:+.2f}, {fives[1]:+.2f}", ""),
            ("one-period means, periods 11-30: min .. max [mm]", f"{min(periods[10:]):+.2f} .. {max(periods[10:]):+.2f}", ""),
            ("wall time, 30 periods, 3 gauges x 9 levels [s]", f"{wall:.1f}", "")]
    text = ["# FNPF: stream-function wave in the 20 m flume", "",
            f"`scripts/fnpf_validation.py streamfunction` on {time.strftime('%Y-%m-%d')}: `examples/fnpf_flume/fnpf.json` "
            f"(dx = {spec['dx']} m, {spec['levels']} levels, dt = {dt} s), H = 0.1 m, T = 1.2 s, d = 0.4 m, "
            "generation 0-4 m, absorption 14-20 m; analysis at x = 9 m over t = 24-36 s (the last 10 of 30 periods).", "",
            "| quantity | value | issue target |", "|---|---|---|"]
    text += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    text += ["", "OceanWave3D on the same flume (shared notes): height 0.992 (0.998 at dx = 0.025 m, 13 levels, dt = 0.012 s), "
             "phase +1.1 % (0.9 %), u under the crest -1.2..+2.3 %, envelope reflection 1.4-1.7 %, mean level -1.1..-1.3 mm.",
             "", "![](streamfunction.png)", ""]
    open(os.path.join(out, "streamfunction.md"), "w").write("\n".join(text))
    print("\n".join(text))
    p = plt()
    fig, ax = p.subplots(1, 3, figsize=(15, 4))
    s = g["t"] >= 32.4 - 1e-9
    ax[0].plot(g["t"][s], g["eta"][s], label="FNPF")
    ax[0].plot(ge["t"][s], ge["eta"][s], "--", label="stream function")
    ax[0].set(xlabel="t [s]", ylabel="eta at x = 9 m [m]")
    ax[0].legend()
    ax[1].plot(u_ratio, levels, "o-")
    ax[1].axvspan(0.98, 1.02, alpha=0.2)
    ax[1].set(xlabel="u under the crest / target", ylabel="z [m]")
    ax[2].plot(envelope_x, amps / abs(at), ".-")
    ax[2].set(xlabel="x [m]", ylabel="first-harmonic amplitude / target")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "streamfunction.png"), dpi=90)


def shoaling(out):
    T, H = 1.5, 0.01
    omega = 2 * np.pi / T
    h0, h1 = 0.4, 0.2
    spec = {"kind": "fnpf", "length": 40.0, "dx": 0.05, "levels": 9, "dt": T / 60,
            "bathymetry": {"kind": "slope", "x0": 10.0, "x1": 30.0, "h1": h1},
            "generation": {"x_begin": 0.0, "x_end": 6.0},
            "absorption": {"x_begin": 32.0, "x_end": 40.0},
            "target": {"kind": "airy", "H": H, "T": T}}
    xs = list(np.arange(7.0, 31.01, 1.0))
    wall, m = sample(spec, xs, f"40:60:{T / 60:.6g}")
    def cg(h):
        k = dispersion(omega, h)
        return 0.5 * omega / k * (1 + 2 * k * h / np.sinh(2 * k * h))
    depth = lambda x: h0 if x <= 10 else (h1 if x >= 30 else h0 + (h1 - h0) * (x - 10) / 20)
    a0 = np.mean([abs(harmonic(m[x]["t"], m[x]["eta"], omega)) for x in xs if x <= 9.5])
    rows = []
    for x in xs:
        a = abs(harmonic(m[x]["t"], m[x]["eta"], omega))
        ks = np.sqrt(cg(h0) / cg(depth(x)))
        rows.append((x, depth(x), a / a0, ks))
    err = max(abs(r[2] / r[3] - 1) for r in rows)
    text = ["# FNPF: linear shoaling over a 1:100 slope", "",
            f"`scripts/fnpf_validation.py shoaling` on {time.strftime('%Y-%m-%d')}: Airy H = {H} m, T = {T} s; depth 0.4 m, "
            "1:100 slope from x = 10 m to 0.2 m at x = 30 m; dx = 0.05 m, 9 levels, dt = T/60; first-harmonic amplitude over "
            "t = 40-60 s relative to its mean over x = 7-9 m, against the linear shoaling coefficient K_s = sqrt(cg0/cg).", "",
            f"Largest deviation from K_s: {100 * err:.2f} % ({wall:.0f} s wall).", "",
            "| x [m] | h [m] | a/a0 | K_s | ratio |", "|---|---|---|---|---|"]
    text += [f"| {x:.1f} | {h:.3f} | {r:.4f} | {k:.4f} | {r / k:.4f} |" for x, h, r, k in rows]
    text += ["", "![](shoaling.png)", ""]
    open(os.path.join(out, "shoaling.md"), "w").write("\n".join(text))
    print("\n".join(text))
    p = plt()
    fig, ax = p.subplots(figsize=(7, 4))
    ax.plot([r[0] for r in rows], [r[2] for r in rows], "o", label="FNPF")
    ax.plot([r[0] for r in rows], [r[3] for r in rows], "-", label="linear K_s")
    ax.set(xlabel="x [m]", ylabel="a / a0")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "shoaling.png"), dpi=90)


def bar(out):
    T, H = 2.02, 0.02
    omega = 2 * np.pi / T
    shift = 4.0
    spec = {"kind": "fnpf", "length": 40.0, "dx": 0.025, "levels": 9, "dt": T / 80,
            "bathymetry": {"kind": "beji_battjes", "x0": 6.0 + shift},
            "generation": {"x_begin": 0.0, "x_end": 8.0},
            "absorption": {"x_begin": 29.0, "x_end": 40.0},
            "target": {"kind": "streamfunction", "H": H, "T": T, "N": 16}}
    stations = [2.0, 10.5, 12.5, 13.5, 14.5, 15.7, 17.3, 19.0, 21.0]  # Beji & Battjes' x [m]
    xs = [x + shift for x in stations]
    wall, m = sample(spec, xs, f"0:60.6:{T / 80:.6g}")
    text = ["# FNPF: the submerged bar of Beji & Battjes (1993)", "",
            f"`scripts/fnpf_validation.py bar` on {time.strftime('%Y-%m-%d')}: H = {H} m, T = {T} s, depth 0.4 m, bar "
            f"1:20 up to 0.1 m, flat 2 m, 1:10 down (moved {shift:g} m downstream so that the generation zone spans 2 L); "
            "dx = 0.025 m, 9 levels, dt = T/80; harmonic amplitudes over the last 10 of 30 periods at the stations "
            f"(Beji & Battjes' x; model x = station + {shift:g} m). {wall:.0f} s wall. No measurement is in "
            "../shared/data for this case, so the series are committed for comparison, not checked against one.", "",
            "| station x [m] | depth [m] | a1 [mm] | a2 [mm] | a3 [mm] | a4 [mm] | a2/a1 |", "|---|---|---|---|---|---|---|"]
    def depth(xb):
        if xb <= 6 or xb >= 17:
            return 0.4
        if xb <= 12:
            return 0.4 - 0.3 * (xb - 6) / 6
        if xb <= 14:
            return 0.1
        return 0.1 + 0.3 * (xb - 14) / 3
    for xb, x in zip(stations, xs):
        d = m[x]
        w = d["t"] >= 40.4 - 1e-9
        a = [1e3 * abs(harmonic(d["t"][w], d["eta"][w], omega, n)) for n in (1, 2, 3, 4)]
        text.append(f"| {xb:.1f} | {depth(xb):.3f} | {a[0]:.2f} | {a[1]:.2f} | {a[2]:.2f} | {a[3]:.2f} | {a[1] / a[0]:.3f} |")
    text += ["", "![](bar.png)", ""]
    open(os.path.join(out, "bar.md"), "w").write("\n".join(text))
    with open(os.path.join(out, "bar_gauges.csv"), "w") as f:
        f.write("t," + ",".join(f"eta@{x:g}" for x in stations) + "\n")
        t = m[xs[0]]["t"]
        for i in range(len(t)):
            if t[i] >= 40.4 - 1e-9:
                f.write(f"{t[i]:.5f}," + ",".join(f"{m[x]['eta'][i]:.6e}" for x in xs) + "\n")
    print("\n".join(text))
    p = plt()
    fig, ax = p.subplots(len(stations), 1, figsize=(8, 12), sharex=True)
    for axi, xb, x in zip(ax, stations, xs):
        d = m[x]
        s = d["t"] >= 60.6 - 3 * T - 1e-9
        axi.plot(d["t"][s], 100 * d["eta"][s])
        axi.set_ylabel(f"{xb:g} m\n[cm]")
    ax[-1].set_xlabel("t [s]")
    fig.suptitle("Beji & Battjes bar: eta at the stations (last 3 periods)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "bar.png"), dpi=80)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", nargs="?", default="all", choices=["streamfunction", "shoaling", "bar", "all"])
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "validation", "fnpf"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if not os.path.exists(EXE):
        sys.exit(f"{EXE} not found: build first (scripts/setup.sh)")
    for mode in (["streamfunction", "shoaling", "bar"] if a.mode == "all" else [a.mode]):
        globals()[mode](a.out)


if __name__ == "__main__":
    main()
