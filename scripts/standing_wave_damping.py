#!/usr/bin/env python3
"""Numerical damping and dispersion of the SPH solver, measured on a linear standing wave in a
closed tank (no broker, no open boundaries): how much wave height the bulk scheme itself loses,
to set against the height the coupled flume loses along its domain (open-boundary issue).

Scene: still-water depth d = 0.4 m (the flume's), initial surface eta = a cos(k x) with
k = pi (wavelength 2 m, the flume's 1.99 m) and a = 0.02 m, fluid at rest, hydrostatic
density; a tank of length l = 1, 2 or 4 m (mode 1, 2 or 4) with plain DBC walls and no
viscosity against them (visco_bound_factor 0, as the flume's bed); the example's other physics
(Wendland kernel h = 2 dp, coefsound 20, Fourtakas delta-SPH 0.1, Symplectic), 12 s; without
particle shifting, and in the 4 m tank also with the flume's shifting (A = 2) and a = 0.05 m.

Measured: s(t) = (eta(0.1) - eta(0.9)) / (2 cos 0.1 pi), the mode's amplitude (the mean level
and the second harmonic cancel), fitted with A exp(-gamma t) cos(omega t + phi) + c over t > 0.5 s.
Theory (linear, inviscid): omega^2 = g k tanh(k d) -> omega = 5.119 1/s. A kinematic viscosity
nu damps the amplitude at gamma = 2 nu k^2 whatever the depth, with a free-slip bed; Monaghan's
artificial viscosity acts like nu = alpha h c0 / 8 in 2-D.

Usage: /usr/bin/python3 scripts/standing_wave_damping.py OUT_DIR docs/validation/standing_wave_damping
(after building; about 55 minutes on 2 cores, two runs at a time with one thread each; a run whose
gauges.csv is already in OUT_DIR is not run again; needs python3-numpy and python3-scipy)
"""
import concurrent.futures as cf
import csv
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
from scipy.optimize import curve_fit

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLIENT = os.path.join(ROOT, "build/sph_client/sph_client")
D, A, K, G = 0.4, 0.02, math.pi, 9.81
COEFSOUND = 20.0
C0 = COEFSOUND * math.sqrt(G * D)
OMEGA_LINEAR = math.sqrt(G * K * math.tanh(K * D))
# name: (dp, tank length, alpha, amplitude a, particle shifting A)
RUNS = {"dp0.02_l1": (0.02, 1.0, 0.005, A, 0),
        "dp0.02_l2": (0.02, 2.0, 0.005, A, 0),
        "dp0.02_l4": (0.02, 4.0, 0.005, A, 0),
        "dp0.02_l2_a0": (0.02, 2.0, 0.0, A, 0),
        "dp0.02_l2_a0.01": (0.02, 2.0, 0.01, A, 0),
        "dp0.01_l1": (0.01, 1.0, 0.005, A, 0),
        "dp0.01_l2": (0.01, 2.0, 0.005, A, 0),
        # the coupled flume's wave is larger (H = 0.1 m) and its particles are shifted: the same
        # tank with shifting (A = 2, as examples/flume_2d) and with a = 0.05 m
        "dp0.02_l4_shift": (0.02, 4.0, 0.005, A, 2),
        "dp0.02_l4_a0.05": (0.02, 4.0, 0.005, 0.05, 0),
        "dp0.02_l4_a0.05_shift": (0.02, 4.0, 0.005, 0.05, 2)}


def case(name, dp, length, alpha, a=A, shifting=0):
    n = 400
    top = [[length * (1 - i / n), D + a * math.cos(K * length * (1 - i / n))] for i in range(n + 1)]
    return {"name": name, "dimension": 2, "dp": dp,
            "description": "standing wave a cos(pi x), d = 0.4 m, scripts/standing_wave_damping.py",
            "physics": {"coefsound": COEFSOUND, "h_swl": D, "viscosity_alpha": alpha,
                        "visco_bound_factor": 0, "delta_sph": 0.1, "delta_sph_form": "fourtakas",
                        "shifting": shifting},
            "time": {"t_end": 12.0, "scheme": "symplectic"},
            "geometry": {"fluid": [{"shape": "polygon", "points": [[0, 0], [length, 0]] + top}],
                         "walls": [{"shape": "tank", "lower": [0, 0], "upper": [length, 0.6],
                                    "layers": 4}]},
            "gauges": [{"name": "a", "type": "elevation", "x": 0.1},
                       {"name": "b", "type": "elevation", "x": 0.9}],
            "output": {"gauges_every": 0.01, "diagnostics_every": 0.1, "progress_every": 0}}


def run(out_dir, name):
    d = os.path.join(out_dir, name)
    if os.path.exists(os.path.join(d, "gauges.csv")) and os.path.exists(os.path.join(d, "wall")):
        return
    os.makedirs(d, exist_ok=True)
    path = os.path.join(d, "case.json")
    with open(path, "w") as f:
        json.dump(case(name, *RUNS[name]), f, indent=1)
    start = time.time()
    rc = subprocess.call([CLIENT, "--case", path, "--out", d, "--log-level", "warn"],
                         env=dict(os.environ, OMP_NUM_THREADS="1"),
                         stdout=open(os.path.join(d, "client.log"), "w"), stderr=subprocess.STDOUT)
    if rc != 0:
        raise SystemExit(f"standing_wave_damping.py: {name} failed (rc {rc}, {d}/client.log)")
    with open(os.path.join(d, "wall"), "w") as f:
        f.write(f"{time.time() - start:.1f}\n")


def fit(out_dir, name):
    rows = list(csv.DictReader(open(os.path.join(out_dir, name, "gauges.csv"))))
    t = np.array([float(r["t"]) for r in rows])
    s = np.array([(float(r["a"]) - float(r["b"])) / (2 * math.cos(0.1 * math.pi)) for r in rows])
    keep = t > 0.5
    model = lambda t, amp, gamma, omega, phi, c: amp * np.exp(-gamma * t) * np.cos(omega * t + phi) + c
    p, cov = curve_fit(model, t[keep], s[keep], p0=[RUNS[name][3], 0.02, OMEGA_LINEAR, 0.0, 0.0])
    resid = s[keep] - model(t[keep], *p)
    wall = float(open(os.path.join(out_dir, name, "wall")).read())
    return {"amp": p[0], "gamma": p[1], "gamma_err": math.sqrt(cov[1, 1]), "omega": p[2],
            "resid": float(np.sqrt(np.mean(resid ** 2))) / RUNS[name][3], "wall": wall}


def viscous_gamma(alpha, dp):
    return 2 * (alpha * 2 * dp * C0 / 8) * K * K


def report(out_dir, docs):
    f = {name: fit(out_dir, name) for name in RUNS}
    lines = ["# Numerical damping and dispersion: a standing wave in a closed tank", "",
             "Generated by `scripts/standing_wave_damping.py OUT_DIR " + docs + "` (no broker, no open "
             "boundaries). d = 0.4 m, η = a cos(πx) at rest, a = 0.02 m (wavelength 2 m, as the "
             "flume's 1.99 m), tank length l with plain DBC walls, no viscosity against walls; "
             "h = 2 dp, coefsound 20 (c0 = %.2f m/s), Fourtakas δ-SPH 0.1, Symplectic, 12 s. "
             "Fit of the mode amplitude A e^(−γt) cos(ωt + φ) + c over t > 0.5 s. Linear theory: "
             "ω = %.4f 1/s; a viscosity ν damps at γ = 2νk², and Monaghan's α acts as ν = α h c0 / 8 "
             "(2-D), so γ_α = %.4f 1/s per 0.001 of α at dp = 0.02 m. Wall times: one thread per run, "
             "two runs at a time, other work sharing the cores; not a speed measurement." % (C0, OMEGA_LINEAR,
                                                                        viscous_gamma(0.001, 0.02)),
             "", "| run | dp [m] | l [m] | α | a [m] | shifting A | particles | wall [s] | A [m] | γ [1/s] | "
             "ω [1/s] | ω / linear theory | RMS fit residual / a |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, (dp, length, alpha, a, shifting) in RUNS.items():
        r = f[name]
        n = round(length / dp) * round(D / dp)
        lines.append(f"| {name} | {dp} | {length:g} | {alpha} | {a} | {shifting} | {n} | {r['wall']:.0f} | "
                     f"{r['amp']:.4f} | {r['gamma']:.4f} ± {r['gamma_err']:.4f} | {r['omega']:.4f} | "
                     f"{r['omega'] / OMEGA_LINEAR:.4f} | {r['resid']:.3f} |")
    # walls: gamma = gamma_bulk + W / l and omega = omega_bulk + F / l from l = 2 and 4 m
    g2, g4 = f["dp0.02_l2"], f["dp0.02_l4"]
    w_g = (g2["gamma"] - g4["gamma"]) * 4.0
    gb = g4["gamma"] - w_g / 4.0
    w_o = (g2["omega"] - g4["omega"]) * 4.0
    ob = g4["omega"] - w_o / 4.0
    slope = (f["dp0.02_l2_a0.01"]["gamma"] - f["dp0.02_l2_a0"]["gamma"]) / 0.01
    g1, g1f = f["dp0.02_l1"], f["dp0.01_l1"]
    g2f = f["dp0.01_l2"]
    gb12 = 2 * g2["gamma"] - g1["gamma"]   # the same W/l extrapolation from l = 1 and 2 m
    gbf = 2 * g2f["gamma"] - g1f["gamma"]
    ob12 = 2 * g2["omega"] - g1["omega"]
    t_flume = 3.68 / 1.17  # the flume's WG_in (0.16 m) -> WG_out (3.84 m) at the group velocity
    keep = lambda gamma: math.exp(-gamma * t_flume)
    lines += ["", "## Findings", "",
              f"- **Dispersion.** ω falls with the tank length as ω_bulk + F/l (the walls' gap of "
              f"about h shortens the tank): from l = 2 and 4 m, ω_bulk = {ob:.4f} 1/s, "
              f"{100 * (ob / OMEGA_LINEAR - 1):+.2f} % of linear theory ({OMEGA_LINEAR:.4f}); from "
              f"l = 1 and 2 m {ob12:.4f} ({100 * (ob12 / OMEGA_LINEAR - 1):+.2f} %). At l = 1 m the "
              f"walls' shift is {100 * (g1f['omega'] / OMEGA_LINEAR - 1):+.1f} % at dp = 0.01 m "
              f"against {100 * (g1['omega'] / OMEGA_LINEAR - 1):+.1f} % at dp = 0.02 m (it scales "
              f"with h).",
              f"- **Artificial viscosity.** γ rises with α by {slope:.2f} 1/s per unit α (l = 2 m, "
              f"α = 0 to 0.01); a viscosity ν = α h c0 / 8 acting on every pair would give "
              f"{viscous_gamma(1.0, 0.02):.2f}, acting on approaching pairs only (as eq. 6) about "
              f"half that: α acts as ν = {slope / viscous_gamma(1.0, 0.02):.2f} α h c0 / 8.",
              f"- **Damping.** The walls add to γ, more in a shorter tank and less at a finer dp "
              f"(l = 1 m: {g1['gamma']:.4f} at dp = 0.02 m, {g1f['gamma']:.4f} at 0.01 m; l = 2 m: "
              f"{g2['gamma']:.4f} and {g2f['gamma']:.4f}). Taking their share as W/l gives the "
              f"bulk γ at dp = 0.02 m as {gb:.4f} 1/s from l = 2 and 4 m but {gb12:.4f} from "
              f"l = 1 and 2 m, so the walls' share is not exactly W/l and the bulk figure is "
              f"uncertain by about a factor 2; at dp = 0.01 m (l = 1 and 2 m only, the l = 4 m run "
              f"would take 35 min) {gbf:.4f} 1/s, at most the l = 2 m run's {g2f['gamma']:.4f}. "
              f"α = 0.005's measured share is {0.005 * slope:.4f} 1/s at dp = 0.02 m and, "
              f"scaling with h, {0.0025 * slope:.4f} at dp = 0.01 m.",
              f"- **What the flume can expect from the bulk scheme.** A wave needs {t_flume:.2f} s "
              f"from the flume's WG_in to WG_out (3.68 m at c_g = 1.17 m/s); the bulk damping "
              f"keeps {keep(gb):.3f} of its height over that at dp = 0.02 m ({keep(gb12):.3f} with "
              f"the other extrapolation) and {keep(gbf):.3f} at dp = 0.01 m (at least "
              f"{keep(g2f['gamma']):.3f}, the l = 2 m tank with its walls): a few per cent, the "
              f"size of the decay the coupled flume shows when its gauges sit 0.16 m from the "
              f"zones over periods 7–10 (docs/validation/open_boundaries.md).",
              f"- **Amplitude and particle shifting** (l = 4 m, dp = 0.02 m, α = 0.005; the "
              f"flume's wave is H = 0.1 m and its particles are shifted): γ = "
              f"{f['dp0.02_l4']['gamma']:.4f} 1/s at a = 0.02 m, {f['dp0.02_l4_shift']['gamma']:.4f} "
              f"with shifting; {f['dp0.02_l4_a0.05']['gamma']:.4f} at a = 0.05 m, "
              f"{f['dp0.02_l4_a0.05_shift']['gamma']:.4f} with shifting. Over the flume's "
              f"{t_flume:.2f} s these keep {keep(f['dp0.02_l4']['gamma']):.3f}, "
              f"{keep(f['dp0.02_l4_shift']['gamma']):.3f}, {keep(f['dp0.02_l4_a0.05']['gamma']):.3f} "
              f"and {keep(f['dp0.02_l4_a0.05_shift']['gamma']):.3f} of the height (walls "
              f"included). The coupled flume's incident wave decays at μ ≈ 0.040 1/m, γ = μ c_g ≈ "
              f"0.047 1/s once the wave has run for 10 periods (a line of 18 gauges, periods 11–14, "
              f"dp = 0.02 and 0.01 m; docs/validation/open_boundaries.md), "
              f"{0.047 / f['dp0.02_l4_shift']['gamma']:.1f} × this tank's with its walls and "
              f"shifting: the amplitude does not explain it, shifting adds "
              f"{f['dp0.02_l4_shift']['gamma'] - f['dp0.02_l4']['gamma']:.4f} 1/s at a = 0.02 m."]
    with open(docs + ".md", "w") as out:
        out.write("\n".join(lines) + "\n")
    print("\n".join(lines))


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    out_dir, docs = sys.argv[1], sys.argv[2]
    os.makedirs(out_dir, exist_ok=True)
    order = sorted(RUNS, key=lambda n: -RUNS[n][1] / RUNS[n][0] ** 2)  # longest first
    with cf.ThreadPoolExecutor(2) as pool:
        list(pool.map(lambda n: run(out_dir, n), order))
    report(out_dir, docs)


if __name__ == "__main__":
    main()
