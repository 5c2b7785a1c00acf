#!/usr/bin/env python3
"""Long validations of the coupled empty flume (open-boundary issue), beyond scripts/flume_sweep.py:

  speed    dp = 0.01 m, 5 m domain (about 23,000 particles, the particle count of DualSPHysics'
           own inlet-wave flume), 2 threads, 0.5 s simulated: wall time per simulated second
           against DualSPHysics' 391 s (shared/notes/dualsphysics.md section 6). Run it alone.
  fine     dp = 0.01 m = H/10, 4 m domain (two wavelengths), n_l = 8, d_WG = 8 dp, 10 periods,
           2 threads: K_D along the domain at the paper's resolution (the example's physics:
           alpha = 0.005, plain DBC bed).
  fine_mdbc  as fine with the bed's wall correction (mDBC, paper section 3.2).
  fine_dwg16  as fine with d_WG = 16 dp = 0.16 m, the base run's gauge distance in metres, and
           the reflection gauges (K_R over t = 7.2-12 s).
  long     dp = 0.02 m, 4 m, 30 periods, 1 thread: mean water level drift, particle count,
           reflection (three gauges, Mansard & Funke) with active absorption.
  long_mdbc  as long with the bed's wall correction.
  noabs    as long but without active absorption, 10 periods: reflection without the corrections.
  *_line   any mode with a line of gauges every 0.25 m added (for --report-decomposition and
           --report-windows; fine_line: d_WG = 8 dp at dp = 0.01 m, 14 periods with FLUME_PERIODS).
  *_vtk    any mode with a particle snapshot every T/24 (scripts/flume_mean_flow.py).
  *_mt     any mode with the broker's Stokes-5 wave at zero mass transport (a return current
           -M/d) instead of its default zero Eulerian current.
  *_halfH  any mode with the broker's Stokes-5 wave at H / 2 = 0.05 m.
  *_noinabs  any mode with absorption without the inlet's correction (eq. 15; the outlet's kept).
  *_ramp6  any mode with the broker's Stokes-5 wave ramped up over 6 periods (not 2).
  *_abs0, *_abs6T  any mode with the absorption's corrections from t = 0 (during the ramp) or
           from t = 6 T, not from the ramp's end: is the decay's hump the corrections' start-up?
  *_lingain  any mode with the absorption's "linear" gain: G(z) = omega cosh k(z + d) / sinh kd
           at each level (server/active_absorption.hpp) instead of the paper's sqrt(g/d).
  *_noshift  speed, fine, long without particle shifting (the example's physics before
           2026-12-21), the baselines of the shifting report.
  coarse, coarse_noshift  dp = 0.04 m, 4 m, 30 periods, 1 thread, with and without shifting:
           the particle spacing (nearest neighbour, particles per dp^2) from the VTK snapshots.
  coarse_tfs1.5  as coarse for 10 periods with DualSPHysics' free-surface threshold 1.5.
  delay    as long for 10 periods with the absorption's error delayed by the gauge-to-zone
           travel time (coupling.absorption.delay = "travel_time"); K_R against long's first window.
  delay_out  the same with the delay at the outlet only ({"outlet": "travel_time"}).
  long_delay_out  as long (30 periods) with the outlet delay: K_R in every 4-period window.
  long_delay_out_a0.0025  the same with alpha = 0.0025 (the example's 0.005 halved).
  long_delay_out_lenL  long_delay_out in a domain L m long (e.g. len2, len6) with gauges every
           0.25 m: does the decay's hump move with the domain's length?
  long_delay_out_sponge  long_delay_out in a 7 m domain with a damping zone over 4.2-6.6 m
           (beta = 10 1/s) and gauges every 0.25 m: the first 4 m without an open outlet near.
  fine_dwg16_delay_out  as fine_dwg16 with the outlet delay.
  fine_dwg16_long  as fine_dwg16 over 30 periods (74 min on 2 threads, run it alone): does
           the K_D met over 10 periods hold, and the count, drift and reflection targets?
  visc_*   dp = 0.02 m, 4 m, 10 periods, 1 thread (run two at a time): the artificial viscosity
           alpha, the sound speed (coefsound) and the absorption gain (eqs. 15-16's sqrt(g/d) or
           the piston gain of server/active_absorption.hpp), with the reflection gauges:
           visc_a0.01 (the paper's alpha), visc_a0.01_piston, visc_a0.005,
           visc_a0.01_cs10, visc_a0.005_cs10, visc_a0.002_cs10 (all with the bed's wall
           correction, as the example had then), visc_a0.005_dbc (the example now).

Usage: /usr/bin/python3 scripts/flume_validation.py OUT_DIR MODE [MODE ...]
       /usr/bin/python3 scripts/flume_validation.py OUT_DIR --report-decomposition docs/validation/flume_decomposition
       /usr/bin/python3 scripts/flume_validation.py OUT_DIR --report docs/validation/flume_long
       /usr/bin/python3 scripts/flume_validation.py OUT_DIR --report-shifting docs/validation/flume_shifting
       /usr/bin/python3 scripts/flume_validation.py OUT_DIR --report-windows DOCS_STEM NAME [NAME ...]
           (per 4-period window of the runs OUT_DIR/NAME: K_D, K_R, RMS, the decay mu; any mode)
       /usr/bin/python3 scripts/flume_validation.py OUT_DIR --report-ranges DOCS_STEM NAME [NAME ...]
           (the decay mu over fixed stretches of the first 4 m, e.g. against long_delay_out_sponge)
FLUME_THREADS=N overrides a mode's thread count, FLUME_PERIODS=N its length. Each mode leaves OUT_DIR/<name>/ (case, logs,
gauges.csv, diagnostics.csv, broker.h5) and
OUT_DIR/<name>.json (wall time, exit code); --report reads what is there and writes the tables.
"""
import csv
import glob
import json
import math
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flume_sweep as fs  # noqa: E402

T, H = fs.T, fs.H
REFL_X = [1.6, 1.8, 2.1]  # Mansard & Funke: x12 = 0.10 L, x13 = 0.26 L (L = 1.94 m)
LINE_X = [0.25, 0.5, 0.75, 1.25, 1.5, 2.25, 2.5, 2.75, 3.25, 3.5, 3.75]  # with G1-G3: every 0.25 m
# visc_* modes: alpha, coefsound, absorption gain, bed wall correction (mDBC)
VISC = {"visc_a0.01": (0.01, 20, "shallow_water", True),
        "visc_a0.01_piston": (0.01, 20, "piston", True),
        "visc_a0.005": (0.005, 20, "shallow_water", True),
        "visc_a0.01_cs10": (0.01, 10, "shallow_water", True),
        "visc_a0.005_cs10": (0.005, 10, "shallow_water", True),
        "visc_a0.002_cs10": (0.002, 10, "shallow_water", True),
        "visc_a0.005_dbc": (0.005, 20, "shallow_water", False)}


def stokes5(**changes):
    """The broker's default wave (Stokes 5th, H = 0.1 m, T = 1.2 s, two-period ramp) as a source
    spec, with some of its keys changed."""
    return dict({"kind": "stokes5", "H": H, "T": T, "ramp_periods": 2}, **changes)


def add_line(v):  # a line of gauges every 0.25 m (after the others)
    v["case"]["coupling"]["gauges_x"] += [x for x in LINE_X if x not in v["case"]["coupling"]["gauges_x"]]


def add_vtk(v):  # a particle snapshot 24 times a period (for scripts/flume_mean_flow.py)
    v["case"]["output"]["vtk_every"] = T / 24


def zero_mass_transport(v):  # a return current instead of zero Eulerian current
    v["source"] = stokes5(current="mass_transport")


def half_height(v):  # does the inlet's mean flow scale with H or with H^2?
    v["source"] = stokes5(H=H / 2)


def no_shifting(v):
    v["case"]["physics"]["shifting"] = 0


def no_inlet_absorption(v):  # the outlet's correction (eq. 16) only: does eq. 15 drive the cell?
    v["case"]["coupling"]["absorption"]["inlet"] = False


def ramp6(v):  # a 6-period ramp (not 2): is the decay's hump a start-up transient?
    v["source"] = stokes5(ramp_periods=6)


def absorption_from(t0):  # the corrections from t0 [s] rather than from the ramp's end
    def change(v):
        v["case"]["coupling"]["absorption"]["start_time"] = t0
    return change


def linear_gain(v):  # eqs. 15-16 with the linear wave's depth profile G(z), not sqrt(g/d)
    v["case"]["coupling"]["absorption"]["gain"] = "linear"


# "<mode><suffix>": the mode's run with one change (suffixes stack, the last applied last)
SUFFIXES = {"_line": add_line, "_vtk": add_vtk, "_mt": zero_mass_transport, "_halfH": half_height,
            "_noshift": no_shifting, "_noinabs": no_inlet_absorption, "_ramp6": ramp6,
            "_abs0": absorption_from(0.0), "_abs6T": absorption_from(6 * T), "_lingain": linear_gain}


def variant(mode):
    for suffix, change in SUFFIXES.items():
        if mode.endswith(suffix):
            v, threads = variant(mode[:-len(suffix)])
            v["name"] = v["case"]["name"] = mode
            change(v)
            return v, threads
    if mode in ("coarse", "coarse_tfs1.5"):
        v = fs.variant(mode, dp=0.04, length=4.0, periods=30 if mode == "coarse" else 10)
        v["case"]["output"].update(vtk_every=2.0, diagnostics_every=0.05)
        if mode == "coarse_tfs1.5":  # DualSPHysics' 2-D free-surface threshold: the fluid shrinks
            v["case"]["physics"]["shifting_free_surface"] = 1.5
        return v, 1
    if mode == "speed":
        v = fs.variant("speed", dp=0.01, length=5.0, periods=1)
        v["case"]["time"]["t_end"] = 0.5
        v["metrics"] = False
        return v, 2
    if mode == "fine":
        return fs.variant("fine", dp=0.01, length=4.0, periods=10), 2
    if mode == "fine_dwg16":  # the gauges at 0.16 m from the thresholds, as the base run's 8 dp,
        v = fs.variant("fine_dwg16", dp=0.01, length=4.0, dwg=16, periods=10)  # and the
        v["case"]["coupling"]["gauges_x"] += REFL_X                             # reflection gauges
        return v, 2
    if mode == "fine_dwg16_delay_out":  # as fine_dwg16 with the outlet's absorption delay
        v, threads = variant("fine_dwg16")
        v["name"] = v["case"]["name"] = mode
        v["case"]["coupling"]["absorption"]["delay"] = {"outlet": "travel_time"}
        return v, threads
    if mode == "fine_dwg16_long":  # as fine_dwg16 over 30 periods, the long run's diagnostics
        v, threads = variant("fine_dwg16")
        v["name"] = v["case"]["name"] = mode
        v["case"]["time"]["t_end"] = 30 * T
        v["case"]["output"]["diagnostics_every"] = 0.05
        return v, threads
    if mode == "fine_mdbc":  # as fine with the bed's wall correction (mDBC)
        v = fs.variant(mode, dp=0.01, length=4.0, periods=10)
        v["case"]["physics"]["wall_correction"] = True
        return v, 2
    if mode in ("delay", "delay_out"):  # as long for 10 periods, the absorption's error delayed
        v, threads = variant("long")      # by the gauge-to-zone travel time (both or the outlet)
        v["name"] = v["case"]["name"] = mode
        v["case"]["time"]["t_end"] = 10 * T
        v["case"]["coupling"]["absorption"]["delay"] = (
            "travel_time" if mode == "delay" else {"outlet": "travel_time"})
        return v, threads
    if mode == "long_delay_out_a0.0025":  # as long_delay_out with half the artificial viscosity
        v, threads = variant("long_delay_out")
        v["name"] = v["case"]["name"] = mode
        v["case"]["physics"]["viscosity_alpha"] = 0.0025
        return v, threads
    if mode == "long_delay_out":  # as long (30 periods) with the outlet's error delayed
        v, threads = variant("long")
        v["name"] = v["case"]["name"] = mode
        v["case"]["coupling"]["absorption"]["delay"] = {"outlet": "travel_time"}
        return v, threads
    m = re.fullmatch(r"long_delay_out_len([0-9.]+)", mode)
    if m:  # long_delay_out in a domain of another length [m], gauges every 0.25 m
        length = float(m.group(1))
        v = fs.variant(mode, dp=0.02, length=length, periods=30)
        k = v["case"]["coupling"]
        k["absorption"]["delay"] = {"outlet": "travel_time"}
        k["gauges_x"] += [x for x in REFL_X if x < length - 0.3]
        k["gauges_x"] += [0.25 * j for j in range(1, int(length / 0.25)) if 0.25 * j not in k["gauges_x"]]
        v["case"]["output"]["diagnostics_every"] = 0.05
        return v, 1
    if mode == "long_delay_out_sponge":  # the outlet 3 m further on behind a damping zone
        v = fs.variant(mode, dp=0.02, length=7.0, periods=30)
        k = v["case"]["coupling"]
        k["absorption"]["delay"] = {"outlet": "travel_time"}
        k["gauges_x"] = [0.25 * j for j in range(1, 28) if 0.25 * j < 6.7]
        v["case"]["damping"] = [{"x_begin": 4.2, "x_end": 6.6, "beta": 10}]
        v["case"]["output"]["diagnostics_every"] = 0.05
        return v, 1
    if mode in ("long", "noabs", "long_mdbc"):
        v = fs.variant(mode, dp=0.02, length=4.0, periods=10 if mode == "noabs" else 30,
                       absorption=mode != "noabs")
        if mode == "long_mdbc":
            v["case"]["physics"]["wall_correction"] = True
        v["case"]["coupling"]["gauges_x"] += REFL_X
        v["case"]["output"]["diagnostics_every"] = 0.05
        return v, 1
    if mode in VISC:
        alpha, coefsound, gain, wall_correction = VISC[mode]
        v = fs.variant(mode, dp=0.02, length=4.0, periods=10)
        v["case"]["physics"].update(viscosity_alpha=alpha, coefsound=coefsound,
                                    wall_correction=wall_correction)
        v["case"]["coupling"]["absorption"]["gain"] = gain
        v["case"]["coupling"]["gauges_x"] += REFL_X
        return v, 1
    raise SystemExit(f"flume_validation.py: unknown mode {mode!r}")


def done_line(run_dir):
    """steps, wall seconds, particles from the client's 'done:' and 'case' log lines."""
    text = open(os.path.join(run_dir, "client.log")).read()
    m = re.search(r"done: t = ([0-9.]+) s in (\d+) steps, ([0-9.]+) s wall", text)
    p = re.search(r"(\d+) fluid \+ (\d+) wall( particles| \+)", text)
    b = re.search(r"open boundaries: (\d+) inlet \+ outlet buffer particles", text)
    out = {}
    if m:
        out.update(t=float(m.group(1)), steps=int(m.group(2)), wall=float(m.group(3)))
    if p:
        out.update(fluid=int(p.group(1)), walls=int(p.group(2)))
    if b:
        out["buffer"] = int(b.group(1))
    return out


def mansard_funke(t, etas, xs, period, wavelength):
    """Incident and reflected amplitudes of the wave of `period` from three gauges (Mansard &
    Funke 1980: least squares over the three complex Fourier amplitudes at the wave frequency)."""
    import numpy as np
    t = np.asarray(t)
    w = 2 * math.pi / period
    dt = t[1] - t[0]
    n_per = int((t[-1] + dt - t[0]) / period + 1e-6)  # whole periods only, each sample once: a
    keep = t < t[0] + n_per * period - 0.5 * dt      # window's last sample is dt before its end
    amps = []
    for e in etas:
        e = np.asarray(e)[keep]
        tt = t[keep]
        # complex amplitude at w: eta = Re(A e^{-i w t})
        amps.append(2 * np.mean((e - e.mean()) * np.exp(1j * w * tt)))
    k = 2 * math.pi / wavelength  # the source's own (Stokes 5th: 1.99 m, linear theory 1.95)
    # eta_p = a_I e^{i k x_p} + a_R e^{-i k x_p} (with the e^{-i w t} convention above)
    M = np.array([[np.exp(1j * k * x), np.exp(-1j * k * x)] for x in xs])
    sol, *_ = np.linalg.lstsq(M, np.array(amps), rcond=None)
    return abs(sol[0]), abs(sol[1])


def main():
    out_dir = sys.argv[1]
    if len(sys.argv) > 3 and sys.argv[2] == "--report":
        return report(out_dir, sys.argv[3])
    if len(sys.argv) > 3 and sys.argv[2] == "--report-shifting":
        return report_shifting(out_dir, sys.argv[3])
    if len(sys.argv) > 3 and sys.argv[2] == "--report-decomposition":
        return report_decomposition(out_dir, sys.argv[3])
    if len(sys.argv) > 3 and sys.argv[2] == "--report-gauge-distance":
        return report_gauge_distance(out_dir, sys.argv[3])
    if len(sys.argv) > 4 and sys.argv[2] == "--report-windows":
        return report_windows(out_dir, sys.argv[3], sys.argv[4:])
    if len(sys.argv) > 4 and sys.argv[2] == "--report-ranges":
        return report_ranges(out_dir, sys.argv[3], sys.argv[4:])
    for mode in sys.argv[2:]:
        v, threads = variant(mode)
        threads = int(os.environ.get("FLUME_THREADS", threads))  # e.g. 1 to run two modes side by side
        if "FLUME_PERIODS" in os.environ:  # a shorter (or longer) run of the same mode
            v["case"]["time"]["t_end"] = int(os.environ["FLUME_PERIODS"]) * T
        r = fs.run(v, out_dir, threads=threads, log_level="info")
        r["threads"] = threads
        with open(os.path.join(out_dir, mode + ".json"), "w") as f:
            json.dump(r, f, indent=1)
        print(mode, "rc", r["rc"], "wall", round(r["wall"], 1), flush=True)


def rows_of(path):
    return list(csv.DictReader(open(path)))


def column(rows, name):
    return [float(r[name]) for r in rows]


def speed_section(out_dir):
    d = done_line(os.path.join(out_dir, "speed"))
    if "wall" not in d:
        return ["speed run: not finished"]
    n = d["fluid"] + d["walls"] + d.get("buffer", 0)
    per_s = d["wall"] / d["t"]
    return [
        "| run | particles | scheme | threads | simulated [s] | steps | wall [s] | steps/s | wall per simulated second [s] |",
        "|---|---:|---|---:|---:|---:|---:|---:|---:|",
        f"| wavebroker sph_client, coupled flume dp 0.01 m, 5 m | {n} | Symplectic | 2 | {d['t']:.2f} | {d['steps']} | {d['wall']:.1f} | {d['steps'] / d['wall']:.1f} | {per_s:.0f} |",
        "| DualSPHysics 5.4 Waves2D inlet flume (shared/notes/dualsphysics.md, same machine type) | 23,597-23,877 | Symplectic | 2 | 0.50 | 5,766 | 174.3 | 33.1 | 349 (the issue quotes 391) |",
        "",
        f"Ratio: DualSPHysics / ours = {349 / per_s:.2f} (against 349 s) and {391 / per_s:.2f} "
        f"(against the issue's 391 s); the target was 2 (half the wall time).",
    ]


def kd_section(out_dir, name):
    path = os.path.join(out_dir, name, "gauges.csv")
    if not os.path.exists(path):
        return [f"{name}: not run"]
    rows = rows_of(path)
    m = fs.metrics(path, None)
    k = m["kd"]
    t_end = float(rows[-1]["t_wg"])
    return [
        f"{name}: t = {t_end:.2f} s; K_D over the last 4 periods (zero-up-crossing heights, "
        "measured / target):",
        "",
        "| gauge | WG_in | L/4 | L/2 | 3L/4 | WG_out | K_D spread | RMS η error at L/2 / H |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
        "| K_D | " + " | ".join(f"{k[g]:.3f}" for g in ["WG_in", "G1", "G2", "G3", "WG_out"]) +
        f" | {m['kd_min']:.3f}-{m['kd_max']:.3f} | {m['rms_mid']:.3f} |",
    ]


def windows(rows, t0, length):
    """Consecutive windows [t0 + j length, t0 + (j+1) length) that lie inside the record."""
    t_end = float(rows[-1]["t_wg"])
    out = []
    j = 0
    while t0 + (j + 1) * length <= t_end + 0.02:  # the last sample is a gauge interval before the end
        a = t0 + j * length  # (not a sum of lengths: its rounding dropped a window's first sample)
        out.append([r for r in rows if a - 1e-6 <= float(r["t_wg"]) < a + length - 1e-6])
        j += 1
    return out


def source_description(run_dir):
    """The broker's description of the session's wave source (JSON: wavelength, trough, ubar1,
    ubar2, depth, ...), as the client logs it when it connects."""
    text = open(os.path.join(run_dir, "client.log")).read()
    m = re.search(r"coupled: session .*? source (\{)", text)
    if not m:
        raise SystemExit(f"{run_dir}/client.log: no line with the session's source")
    return json.JSONDecoder().raw_decode(text, m.start(1))[0]


def source_wavelength(run_dir):
    return source_description(run_dir)["wavelength"]


def snapshots(run_dir):
    """(t, path) of every particle snapshot, in time order, from the run's particles.pvd (so
    a caller can skip files by time without reading them)."""
    text = open(os.path.join(run_dir, "particles.pvd")).read()
    return [(float(t), os.path.join(run_dir, f))
            for t, f in re.findall(r'<DataSet timestep="([^"]+)"[^>]* file="([^"]+)"', text)]


def reflection(rows, t0, wavelength, span=4, gauges=("G4", "G5", "G6")):
    """K_R = a_R / a_I from the three reflection gauges (at REFL_X, by default G4..G6) over
    windows of `span` periods from t0, for the SPH surface and, as the method's own floor, for
    the source's target."""
    out = []
    for w in windows(rows, t0, span * T):
        t = column(w, "t_wg")
        res = {"t0": t[0]}
        for what in ("eta", "target"):
            etas = [column(w, f"{what}_{g}") for g in gauges]
            a_i, a_r = mansard_funke(t, etas, REFL_X, T, wavelength)
            res[what] = (a_i, a_r, a_r / a_i)
        out.append(res)
    return out


def balance_lines(run_dir):
    """The fluid count and mass for t >= 10 s against the start, the fluid removed for leaving
    the domain box, and the client's zone totals, as markdown list lines."""
    diag = rows_of(os.path.join(run_dir, "diagnostics.csv"))
    fluid = column(diag, "fluid")
    mass = column(diag, "fluid_mass")
    t = column(diag, "t")
    late = [k for k in range(len(t)) if t[k] >= 10.0]  # after the wave has filled the domain
    lines = []
    if late:
        f_dev = max(abs(fluid[k] / fluid[0] - 1) for k in late)
        m_dev = max(abs(mass[k] / mass[0] - 1) for k in late)
        lines.append(f"- fluid particles: {int(fluid[0])} at t = 0, {int(min(fluid[k] for k in late))}-"
                     f"{int(max(fluid[k] for k in late))} for t >= 10 s: largest deviation "
                     f"{100 * f_dev:.2f} % (target 1 %); fluid mass {100 * m_dev:.2f} %.")
    lines.append(f"- removed for leaving the domain box (not through the outlet): "
                 f"{int(float(diag[-1]['excluded']))}.")
    m = re.search(r"open boundaries: inflow .*", open(os.path.join(run_dir, "client.log")).read())
    if m:
        lines.append(f"- zone totals (client log): {m.group(0)}")
    return lines


def drift_rows(rows):
    """Per period from 4 T: the mean of measured - target eta [mm] at WG_in, L/4, L/2, 3L/4,
    WG_out, as (t0, values); and the largest |value|."""
    out, worst = [], 0.0
    for w in windows(rows, 4 * T, T):
        if not w:
            continue
        vals = []
        for g_name in ["WG_in", "G1", "G2", "G3", "WG_out"]:
            e = [float(r["eta_" + g_name]) - float(r["target_" + g_name]) for r in w]
            e = [x for x in e if not math.isnan(x)]
            vals.append(1e3 * sum(e) / len(e) if e else float("nan"))
        worst = max([worst] + [abs(v) for v in vals if not math.isnan(v)])
        out.append((float(w[0]["t_wg"]), vals))
    return out, worst


def worst_drift_line(worst, dp):
    return f"Largest |drift| of a period mean: {worst:.2f} mm (target under dp/2 = {500 * dp:g} mm)."


def long_section(out_dir, name="long"):
    d = os.path.join(out_dir, name)
    if not os.path.exists(os.path.join(d, "diagnostics.csv")):
        return [f"{name}: not run"]
    diag = rows_of(os.path.join(d, "diagnostics.csv"))
    with open(os.path.join(d, "case.json")) as f:
        case = json.load(f)
    cpl = case["coupling"]
    lines = [f"{name}: dp = {case['dp']:g} m, {cpl['outlet_x'] - cpl.get('inlet_x', 0.0):g} m, "
             f"{case['time']['t_end'] / T:.0f} periods asked, t = {float(diag[-1]['t']):.2f} s reached.", ""]
    lines += balance_lines(d)
    # Mean water level per period at each gauge, against the target's mean.
    lines += ["", f"Mean water level drift per period, measured - target mean [mm] (dp/2 = {500 * case['dp']:g} mm):", "",
              "| period from t [s] | WG_in | L/4 | L/2 | 3L/4 | WG_out |", "|---:|---:|---:|---:|---:|---:|"]
    drift, worst = drift_rows(rows_of(os.path.join(d, "gauges.csv")))
    lines += [f"| {t0:.1f} | " + " | ".join(f"{v:+.2f}" for v in vals) + " |" for t0, vals in drift]
    lines += ["", worst_drift_line(worst, case["dp"]), ""]
    lines += kd_section(out_dir, name)
    return lines


def reflection_section(out_dir):
    lines = ["Reflection coefficient K_R = a_R / a_I (first harmonic, Mansard & Funke three-gauge "
             f"method, gauges at x = {REFL_X} m, windows of 4 periods); the same analysis of the "
             "source's own target η at those gauges is the method's floor (a progressive wave, "
             "K_R = 0 exactly in theory).", "",
             "| run | window from t [s] | a_I [mm] | a_R [mm] | K_R SPH | K_R of the target |",
             "|---|---:|---:|---:|---:|---:|"]
    for name, t0 in (("long", 7.2), ("long_mdbc", 7.2), ("noabs", 7.2)):
        path = os.path.join(out_dir, name, "gauges.csv")
        if not os.path.exists(path):
            lines.append(f"| {name} | not run | | | | |")
            continue
        for r in reflection(rows_of(path), t0, source_wavelength(os.path.join(out_dir, name))):
            a_i, a_r, k_r = r["eta"]
            lines.append(f"| {name} ({'without' if name == 'noabs' else 'with'} absorption) | "
                         f"{r['t0']:.1f} | {1e3 * a_i:.1f} | {1e3 * a_r:.1f} | {k_r:.3f} | "
                         f"{r['target'][2]:.4f} |")
    return lines


def visc_section(out_dir):
    """The visc_* runs side by side: K_D, RMS eta error at L/2, reflection, fluid balance."""
    lines = ["dp = 0.02 m, 4 m, 10 periods, 1 thread each, two runs at a time (wall times are "
             "per core and comparable within the table); K_D and RMS over the last 4 periods, "
             "K_R over t = 7.2-12 s; fluid: the last balance line (t = 10.8 s) against the start.", "",
             "| run | α | coefsound | absorption gain | bed | wall [s] | K_D WG_in | L/4 | L/2 | 3L/4 | WG_out "
             "| RMS η error at L/2 / H | K_R | fluid at 10.8 s | removed for leaving the domain box |",
             "|---|---:|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, (alpha, coefsound, gain, wall_correction) in VISC.items():
        d = os.path.join(out_dir, name)
        bed = "mDBC" if wall_correction else "DBC"
        if not os.path.exists(os.path.join(d, "gauges.csv")):
            lines.append(f"| {name} | {alpha} | {coefsound} | {gain} | {bed} | not run | | | | | | | | | |")
            continue
        log = open(os.path.join(d, "client.log")).read()
        done = done_line(d)
        if "wall" not in done:
            lines.append(f"| {name} | {alpha} | {coefsound} | {gain} | {bed} | not finished | | | | | | | | | |")
            continue
        m = fs.metrics(os.path.join(d, "gauges.csv"), None)
        k_r = reflection(rows_of(os.path.join(d, "gauges.csv")), 7.2, source_wavelength(d))[0]["eta"][2]
        balance = re.findall(r"balance at t = [0-9.]+ s: \d+ fluid particles \(([^)]*) of the start\)", log)
        removed = re.search(r"(\d+) removed for leaving the domain", log)
        lines.append(f"| {name} | {alpha} | {coefsound} | {gain} | {bed} | {done.get('wall', float('nan')):.0f} | " +
                     " | ".join(f"{m['kd'][g]:.3f}" for g in ["WG_in", "G1", "G2", "G3", "WG_out"]) +
                     f" | {m['rms_mid']:.3f} | {100 * k_r:.1f} % | {balance[-1] if balance else '?'} | "
                     f"{removed.group(1) if removed else '?'} |")
    return lines


def sweep_rows(path):
    """Rows of a table written by flume_sweep.py (ours, committed): name -> dict."""
    out = {}
    if not os.path.exists(path):
        return out
    for line in open(path):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 15 or cells[0] in ("run", "---") or cells[0].startswith("---"):
            continue
        try:
            out[cells[0]] = {"dp": float(cells[1]), "length": float(cells[2]), "wall": float(cells[8]),
                             "kd": [float(c) for c in cells[9:14]], "rms": float(cells[14])}
        except ValueError:  # a failed or unfinished run
            continue
    return out


def chart(out_dir, docs):
    """Speed against accuracy over dp and domain length: core-seconds per simulated second
    (1-thread runs two at a time: wall; the 2-thread run alone: 2 x wall) against the RMS eta
    error at mid-domain, K_D spread in the labels; the Pareto front marked."""
    pts = []
    here = os.path.dirname(docs)
    rows = sweep_rows(os.path.join(here, "flume_sweep.md"))
    rows.update(sweep_rows(os.path.join(here, "flume_sweep_additions.md")))
    for name, r in rows.items():
        if name.startswith("dp") or name == "base":
            pts.append((r["wall"] / (10 * T), r["rms"], r["dp"], r["length"], min(r["kd"]), max(r["kd"]), "1 thread"))
    fine = os.path.join(out_dir, "fine.json")
    if os.path.exists(fine):
        j = json.load(open(fine))
        if j.get("rc") == 0:
            threads = j.get("threads", 2)
            pts.append((threads * j["wall"] / (10 * T), j["rms_mid"], 0.01, 4.0, j["kd_min"], j["kd_max"],
                        "1 thread" if threads == 1 else "2 threads"))
    if not pts:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 5))
    front = sorted(pts)
    pareto, best = [], float("inf")
    for p in front:
        if p[1] < best:
            pareto.append(p)
            best = p[1]
    for i, p in enumerate(sorted(pts)):
        ax.plot(p[0], p[1], "o" if p[3] == 4.0 else "s", color="C0" if p[6] == "1 thread" else "C1")
        alpha = "α 0.005" if p[2] == 0.01 else "α 0.01"  # the sweeps ran before alpha was halved
        ax.annotate(f"dp {p[2]:g}, {p[3]:g} m, {alpha}\nK_D {p[4]:.2f}-{p[5]:.2f}", (p[0], p[1]), fontsize=7,
                    xytext=(4, 4 if i % 2 == 0 else -20), textcoords="offset points")
    ax.plot([], [], "o", color="C0", label="1 thread, runs sharing the cores")
    ax.plot([], [], "o", color="C1", label="2 threads alone (2 x wall)")
    ax.plot([p[0] for p in pareto], [p[1] for p in pareto], "--", color="grey", label="Pareto front")
    ax.set_xscale("log")
    ax.set_xlabel("core-seconds per simulated second (log)")
    ax.set_ylabel("RMS η error at mid-domain / H (last 4 of 10 periods)")
    ax.set_title("Coupled empty flume: speed against accuracy (circles 4 m, squares 2 m)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(here, "flume_speed_accuracy.png"), dpi=110)


def report(out_dir, docs):
    chart(out_dir, docs)
    parts = ["# Coupled empty flume: long validations", "",
             "Generated by `scripts/flume_validation.py` (see its docstring for the runs); "
             "discussion in docs/validation/open_boundaries.md.", "",
             "## Speed against DualSPHysics' own inlet flume", ""] + speed_section(out_dir)
    parts += ["", "## Artificial viscosity, sound speed and absorption gain at dp = 0.02 m", ""]
    parts += visc_section(out_dir)
    parts += ["", "## K_D at dp = H/10 (0.01 m), two wavelengths, α = 0.005, plain DBC bed", ""]
    parts += kd_section(out_dir, "fine")
    parts += ["", "## The same with the bed's wall correction (mDBC)", ""] + kd_section(out_dir, "fine_mdbc")
    parts += ["", "## 30 periods at dp = 0.02 m, α = 0.005, plain DBC bed", ""]
    parts += long_section(out_dir, "long")
    parts += ["", "## 30 periods with the bed's wall correction (mDBC)", ""]
    parts += long_section(out_dir, "long_mdbc")
    parts += ["", "## Reflection with and without active absorption", ""] + reflection_section(out_dir)
    text = "\n".join(parts) + "\n"
    with open(docs + ".md", "w") as f:
        f.write(text)
    print(text)


def read_vtu(path):
    """Time and point arrays of one of the client's VTK files (raw appended data, UInt64 sizes)."""
    import numpy as np
    blob = open(path, "rb").read()
    head = blob[:blob.index(b"<AppendedData")].decode()
    start = blob.index(b"_", blob.index(b"<AppendedData")) + 1
    types = {"Float64": "<f8", "UInt8": "u1", "Int64": "<i8"}
    out = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="(\w+)" NumberOfComponents="(\d+)" '
                         r'format="appended" offset="(\d+)"', head):
        typ, name, nc, off = m.group(1), m.group(2), int(m.group(3)), int(m.group(4))
        n = int.from_bytes(blob[start + off:start + off + 8], "little")
        a = np.frombuffer(blob[start + off + 8:start + off + 8 + n], dtype=types[typ])
        out[name] = a.reshape(-1, nc) if nc > 1 else a
    t = float(re.search(r'Name="TimeValue"[^>]*>([^<]+)<', head).group(1))
    return t, out


def spacing_rows(run_dir, dp, every=4.0):
    """Per snapshot: fluid count, particles per dp^2 in mid-domain (x 0.5-3.5 m, z < 0.28 m),
    mean and least nearest-neighbour distance of the fluid there [dp], and their density."""
    from scipy.spatial import cKDTree
    rows = []
    for t_file, path in snapshots(run_dir):
        if rows and t_file < rows[-1][0] + every - 1e-6:
            continue
        t, a = read_vtu(path)
        xz = a["Points"][:, [0, 2]]
        fluid = xz[a["kind"] == 0]
        mid = (fluid[:, 0] > 0.5) & (fluid[:, 0] < 3.5) & (fluid[:, 1] < 0.28)
        d, _ = cKDTree(fluid).query(fluid[mid], k=2)
        rho = a["density"][a["kind"] == 0][mid]
        rows.append((t, len(fluid), mid.sum() * dp * dp / (3.0 * 0.28), d[:, 1].mean() / dp,
                     d[:, 1].min() / dp, rho.mean()))
    return rows


def shifting_row(out_dir, name):
    """One line of the shifting table: fluid count, drift, K_D, RMS, K_R, wall time."""
    d = os.path.join(out_dir, name)
    if not os.path.exists(os.path.join(d, "gauges.csv")):
        return None
    diag = rows_of(os.path.join(d, "diagnostics.csv"))
    g = rows_of(os.path.join(d, "gauges.csv"))
    fluid, t = column(diag, "fluid"), column(diag, "t")
    late = [k for k in range(len(t)) if t[k] >= 10.0] or list(range(len(t)))
    dev = [100 * (fluid[k] / fluid[0] - 1) for k in late]
    worst = 0.0
    for w in windows(g, 4 * T, T):
        for g_name in ["WG_in", "G1", "G2", "G3", "WG_out"]:
            e = [float(r["eta_" + g_name]) - float(r["target_" + g_name]) for r in w]
            e = [x for x in e if not math.isnan(x)]
            if e:
                worst = max(worst, abs(1e3 * sum(e) / len(e)))
    m = fs.metrics(os.path.join(d, "gauges.csv"), None)
    k_r = ""
    if "eta_G4" in g[0]:
        k_r = ", ".join(f"{100 * r['eta'][2]:.1f}" for r in reflection(g, 7.2, source_wavelength(d)))
    done = done_line(d)
    return (f"| {name} | {float(diag[-1]['t']):.1f} | {done.get('wall', float('nan')):.0f} | "
            f"{min(dev):+.2f} … {max(dev):+.2f} | {dev[-1]:+.2f} | {worst:.1f} | " +
            " | ".join(f"{m['kd'][x]:.3f}" for x in ["WG_in", "G1", "G2", "G3", "WG_out"]) +
            f" | {m['rms_mid']:.3f} | {k_r or '-'} |")


def run_table(out_dir, names, k_r="K_R per window [%]"):
    """The header and one shifting_row per run ("not run" where its files are missing)."""
    lines = ["| run | t reached [s] | wall [s] | fluid for t ≥ 10 s [%] | fluid at the end [%] | "
             f"drift [mm] | K_D WG_in | L/4 | L/2 | 3L/4 | WG_out | RMS / H | {k_r} |",
             "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for name in names:
        lines.append(shifting_row(out_dir, name) or f"| {name} | not run | | | | | | | | | | | |")
    return lines


def report_shifting(out_dir, docs):
    """With and without particle shifting: fluid count, drift, K_D, reflection, spacing, cost."""
    parts = ["# Coupled empty flume with and without particle shifting", "",
             "Generated by `scripts/flume_validation.py OUT --report-shifting` from the modes "
             "coarse, long, fine, speed and their `_noshift` twins (the example's physics, "
             "examples/flume_2d/case.json: α = 0.005, plain DBC bed, Fourtakas δ-SPH; shifting "
             "A = 2 with free-surface threshold ∇·r ≥ 1.95); discussion in "
             "docs/validation/open_boundaries.md.", "",
             "Fluid: the fluid particle count against the start, over t ≥ 10 s (range) and at the "
             "end; drift: the largest |period mean of η − target| at any gauge [mm]; K_D and RMS "
             "η error at L/2 over the last 4 periods; K_R [%]: Mansard & Funke three-gauge "
             "reflection in consecutive 4-period windows from t = 7.2 s (long runs only).", ""]
    parts += run_table(out_dir, ("coarse_noshift", "coarse", "long_noshift", "long", "delay",
                                 "delay_out", "fine_noshift", "fine"))
    parts += ["", "## Particle spacing at dp = 0.04 m (VTK snapshots every 4 s)", "",
              "Mid-domain fluid (x = 0.5-3.5 m, z < 0.28 m): particles per dp², mean and least "
              "nearest-neighbour distance in dp, mean (continuity) density.", "",
              "| run | t [s] | fluid | per dp² | mean nn [dp] | least nn [dp] | ρ [kg/m³] |",
              "|---|---:|---:|---:|---:|---:|---:|"]
    for name in ("coarse_noshift", "coarse"):
        d = os.path.join(out_dir, name)
        if not glob.glob(os.path.join(d, "particles_*.vtu")):
            parts.append(f"| {name} | not run | | | | | |")
            continue
        for r in spacing_rows(d, 0.04):
            parts.append(f"| {name} | {r[0]:.0f} | {r[1]} | {r[2]:.3f} | {r[3]:.3f} | {r[4]:.3f} | {r[5]:.1f} |")
    parts += ["", "## Cost (speed mode: dp = 0.01 m, 5 m, 0.5 s, 2 threads, run alone)", "",
              "| run | particles | steps | wall [s] | wall per simulated second [s] |",
              "|---|---:|---:|---:|---:|"]
    per_s = {}
    for name in ("speed_noshift", "speed"):
        dd = done_line(os.path.join(out_dir, name)) if os.path.exists(os.path.join(out_dir, name, "client.log")) else {}
        if "wall" not in dd:
            parts.append(f"| {name} | not run | | | |")
            continue
        per_s[name] = dd["wall"] / dd["t"]
        parts.append(f"| {name} | {dd['fluid'] + dd['walls'] + dd.get('buffer', 0)} | {dd['steps']} | "
                     f"{dd['wall']:.1f} | {per_s[name]:.0f} |")
    if len(per_s) == 2:
        parts += ["", f"Shifting costs {100 * (per_s['speed'] / per_s['speed_noshift'] - 1):+.1f} % "
                  "wall time (both runs on the same machine, one after the other). DualSPHysics' "
                  f"349 s per simulated second (issue: 391 s), measured on another machine, is "
                  f"{349 / per_s['speed']:.2f}x ({391 / per_s['speed']:.2f}x) this run with "
                  "shifting; machines here differ by up to 2x (docs/validation/open_boundaries.md)."]
    text = "\n".join(parts) + "\n"
    with open(docs + ".md", "w") as f:
        f.write(text)
    print(text)


def wave_by_wave(path, gauges=("WG_in", "G1", "G2", "G3", "WG_out"), t_from=4 * T):
    """Each zero-up-crossing wave's height over the target's mean height, per gauge."""
    rows = rows_of(path)
    t = column(rows, "t_wg")
    out = {}
    for g in gauges:
        m, tg = column(rows, "eta_" + g), column(rows, "target_" + g)
        ups = [k for k in range(1, len(m)) if m[k - 1] < 0 <= m[k] and t[k] >= t_from]
        ht = fs.heights(None, [x for x, tt in zip(tg, t) if tt >= t_from])
        if not ht:  # no whole target wave after t_from: nothing to compare against
            out[g] = []
            continue
        h_t = sum(ht) / len(ht)
        out[g] = [(t[a], (max(m[a:b]) - min(m[a:b])) / h_t) for a, b in zip(ups, ups[1:])]
    return out


def report_gauge_distance(out_dir, docs):
    """dp = 0.01 m with WG_in / WG_out at 16 dp = 0.16 m: K_D, reflection, wave by wave."""
    parts = ["# Coupled empty flume at dp = H/10 with the gauges WG_in / WG_out at 0.16 m; the "
             "outlet delay over 30 periods; dp = H/10 over 30 periods", "",
             "Generated by `scripts/flume_validation.py OUT --report-gauge-distance` from the mode "
             "fine_dwg16 (dp = 0.01 m, 4 m, n_l = 8, 10 periods, 2 threads; the example's physics: "
             "α = 0.005, plain DBC bed, Fourtakas δ-SPH, shifting A = 2) with WG_in / WG_out at "
             "d_WG = 16 dp = 0.16 m from the thresholds, the distance the example's 8 dp is at its "
             "dp = 0.02 m. The same run with d_WG = 8 dp = 0.08 m (mode fine) is in "
             "[flume_shifting.md](flume_shifting.md): K_D 1.031, 0.986, 0.943, 0.949, 0.924, "
             "RMS 0.032 H. fine_dwg16_delay_out: the same with the outlet's absorption delay "
             "(`{\"outlet\": \"travel_time\"}`). Discussion in "
             "docs/validation/open_boundaries.md.", ""]
    parts += run_table(out_dir, ("fine_dwg16", "fine_dwg16_delay_out"), "K_R 7.2–12 s [%]")
    path = os.path.join(out_dir, "fine_dwg16", "gauges.csv")
    if os.path.exists(path):
        t_end = float(rows_of(path)[-1]["t_wg"])
        parts += ["", "Wave by wave (zero-up-crossing height over the target's mean height, waves "
                  "starting after t = 4.8 s); the last columns: mean, standard deviation and "
                  "standard error of the mean of the waves starting in the last 4 periods (the "
                  "window of K_D above).", "",
                  "| gauge | waves (start time [s]: height / target) | mean | std | s.e. |",
                  "|---|---|---:|---:|---:|"]
        for g, waves in wave_by_wave(path).items():
            last = [h for a, h in waves if a >= t_end - 4 * T]
            if not last:
                parts.append(f"| {g} | no whole wave | | | |")
                continue
            mean = sum(last) / len(last)
            std = math.sqrt(sum((h - mean) ** 2 for h in last) / (len(last) - 1)) if len(last) > 1 else float("nan")
            parts.append(f"| {g} | " + ", ".join(f"{a:.1f}: {h:.3f}" for a, h in waves) +
                         f" | {mean:.3f} | {std:.3f} | {std / math.sqrt(len(last)):.3f} |")
    parts += ["", "## The outlet's absorption delay over 30 periods (dp = 0.02 m)", "",
              "Mode long_delay_out: as long (dp = 0.02 m, 4 m, 30 periods, 1 thread) with "
              "`coupling.absorption.delay = {\"outlet\": \"travel_time\"}`; K_R in consecutive "
              "4-period windows from t = 7.2 s. The same run without the delay (long, "
              "[flume_shifting.md](flume_shifting.md)): K_R 4.8, 6.9, 6.7, 5.2, 7.0, 6.2 %, K_D "
              "0.968, 0.954, 0.932, 0.896, 0.906, RMS 0.038 H, fluid −0.58 … +0.48 %. Those K_R "
              "were computed before 2026-12-22's fix of `mansard_funke` (it used the first 3 of "
              "each window's 4 periods, and `windows` dropped a window's first sample from "
              "t ≈ 26 s on); on the runs still at hand the fix moved K_R by −0.7 … +0.2 % "
              "(this table: before 2.6, 4.7, 2.9, 2.8, 2.9, 3.6; fine_dwg16 3.0 → 3.2, "
              "fine_dwg16_delay_out 5.0 → 4.3); that run's files are gone, so its figures stay "
              "as computed.", ""]
    parts += run_table(out_dir, ("long_delay_out",))
    parts += ["", "## dp = H/10 with the gauges at 0.16 m over 30 periods", "",
              "Mode fine_dwg16_long: fine_dwg16 run on to 30 periods (2 threads, alone on the "
              "machine). The first table's columns (K_D, RMS over the last 4 periods; K_R in every "
              "4-period window from t = 7.2 s), then K_D (zero-up-crossing heights, measured / "
              "target) in every 4-period window.", ""]
    parts += run_table(out_dir, ("fine_dwg16_long",))
    path = os.path.join(out_dir, "fine_dwg16_long", "gauges.csv")
    if os.path.exists(path):
        parts += ["", "| window from t [s] | K_D WG_in | L/4 | L/2 | 3L/4 | WG_out |",
                  "|---:|---:|---:|---:|---:|---:|"]
        for w in windows(rows_of(path), 7.2, 4 * T):
            parts.append(f"| {float(w[0]['t_wg']):.1f} | " + kd_cells(w) + " |")
    text = "\n".join(parts) + "\n"
    with open(docs + ".md", "w") as f:
        f.write(text)
    print(text)


def gauge_positions(run_dir):
    """Gauge name -> x [m] from the run's case file (WG_in / WG_out from the gauge offset)."""
    with open(os.path.join(run_dir, "case.json")) as f:
        c = json.load(f)
    k = c["coupling"]
    off = k["gauge_offset"] if "gauge_offset" in k else k.get("gauge_offset_dp", 8) * c["dp"]
    xs = {"WG_in": k.get("inlet_x", 0.0) + off, "WG_out": k["outlet_x"] - off}
    xs.update({f"G{j + 1}": x for j, x in enumerate(k.get("gauges_x", []))})
    return xs


def wave_fit(rows, xs, t0, span, wavelength, skip=("WG_in",)):
    """The first harmonic at every gauge but `skip` (WG_in sits in the inlet's near field) fitted
    to an incident wave that decays along x and a reflected one (least squares, Zelt & Skjelbreia
    1992 with a decay rate mu: A(x) = a_I e^{ikx - mu x} + a_R e^{-ikx}, mu by a scan).
    Returns a_I(x = 0) over the target's incident amplitude, mu [1/m], K_R = |a_R| / |a_I|, the
    relative residual, and every gauge's first-harmonic amplitude over the target's there."""
    import numpy as np
    w = [r for r in rows if r["t_wg"] != "nan" and t0 - 1e-6 <= float(r["t_wg"]) < t0 + span - 1e-6]
    t = np.array(column(w, "t_wg"))
    dt = t[1] - t[0]  # whole periods, each sample once (as mansard_funke)
    keep = t < t[0] + int((t[-1] + dt - t[0]) / T + 1e-6) * T - 0.5 * dt
    om, k = 2 * math.pi / T, 2 * math.pi / wavelength

    def amp(col):
        e = np.array(column(w, col))[keep]
        return 2 * np.mean((e - e.mean()) * np.exp(1j * om * t[keep]))
    names = sorted((n for n in xs if "eta_" + n in w[0]), key=xs.get)
    single = {n: abs(amp("eta_" + n)) / abs(amp("target_" + n)) for n in names}
    use = [n for n in names if n not in skip]
    x = np.array([xs[n] for n in use])
    a = np.array([amp("eta_" + n) for n in use])
    a_t = np.array([amp("target_" + n) for n in use])
    target_i = abs(np.linalg.lstsq(np.exp(1j * k * x)[:, None], a_t, rcond=None)[0][0])
    best = None
    for mu in np.linspace(-0.2, 0.2, 801):
        m = np.stack([np.exp(1j * k * x - mu * x), np.exp(-1j * k * x)], axis=1)
        sol = np.linalg.lstsq(m, a, rcond=None)[0]
        res = np.linalg.norm(m @ sol - a) / np.linalg.norm(a)
        if best is None or res < best[0]:
            best = (res, mu, sol)
    res, mu, sol = best
    return {"a_i": abs(sol[0]) / target_i, "mu": mu, "k_r": abs(sol[1]) / abs(sol[0]),
            "residual": res, "single": single, "n": len(use)}


def wave_fit_check(xs, wavelength):
    """wave_fit on synthetic gauges at the run's positions (0.01 s samples, a second harmonic of
    0.2 a): the largest error of a_I, mu and K_R over three known waves."""
    k, om = 2 * math.pi / wavelength, 2 * math.pi / T
    worst = [0.0, 0.0, 0.0]
    for a_i, mu, a_r, ph in ((0.05, 0.0, 0.0, 0.0), (0.048, 0.03, 0.0015, 1.0), (0.052, -0.01, 0.003, 2.5)):
        rows = []
        for j in range(481):
            t = 7.2 + 0.01 * j
            r = {"t_wg": str(t)}
            for n, x in xs.items():
                ph_i = k * x - om * t
                r["eta_" + n] = str(a_i * math.exp(-mu * x) * math.cos(ph_i) + a_r * math.cos(-k * x - om * t + ph)
                                    + 0.2 * a_i * math.cos(2 * ph_i))
                r["target_" + n] = str(0.05 * math.cos(ph_i) + 0.01 * math.cos(2 * ph_i))
            rows.append(r)
        f = wave_fit(rows, xs, 7.2, 4 * T, wavelength)
        worst = [max(worst[0], abs(f["a_i"] - a_i / 0.05)), max(worst[1], abs(f["mu"] - mu)),
                 max(worst[2], abs(f["k_r"] - a_r / a_i))]
    return worst


def report_decomposition(out_dir, docs):
    """Incident wave, its decay and the reflection fitted to all gauges, per run and window."""
    runs = [("fine_dwg16", "dp = 0.01 m, d_WG = 0.16 m, 10 periods"),
            ("fine_dwg16_delay_out", "as fine_dwg16 with the outlet delay"),
            ("fine_dwg16_long", "as fine_dwg16 over 30 periods"),
            ("long_delay_out", "dp = 0.02 m, d_WG = 8 dp = 0.16 m, 30 periods, outlet delay"),
            ("long_delay_out_noshift", "as long_delay_out without particle shifting, 16 periods "
             "(FLUME_PERIODS=16)"),
            ("fine_dwg16_line", "as fine_dwg16 with gauges every 0.25 m, 14 periods"),
            ("long_delay_out_line", "as long_delay_out with gauges every 0.25 m, 16 periods"),
            ("long_delay_out_a0.0025", "as long_delay_out with α = 0.0025, 16 periods")]
    parts = ["# The coupled flume's wave split into incident, decay and reflection", "",
             "Generated by `scripts/flume_validation.py OUT --report-decomposition` (function "
             "`wave_fit`): in each 4-period window the first harmonic (the wave's frequency) at every "
             "gauge but WG_in is fitted by least squares to A(x) = a_I e^(ikx − μx) + a_R e^(−ikx), "
             "an incident wave that decays at a rate μ along the domain and a reflected one (k the "
             "source's wavenumber, μ by a scan of −0.2 … 0.2 1/m). a_I is given at the inlet's "
             "threshold x = 0 over the target's incident amplitude, e^(−3.68 μ) is what the decay "
             "leaves between the gauges WG_in and WG_out (3.68 m apart at d_WG = 0.16 m), K_R = "
             "|a_R| / |a_I|; the residual is the misfit over |A|; ± the standard error from the spread "
             "of the four single periods' fits (their standard deviation / 2). Unlike the zero-crossing K_D of "
             "single gauges (which mixes the incident wave, the reflected one and the higher "
             "harmonics), this says where the height goes. The last columns: each gauge's own "
             "first-harmonic amplitude over the target's there, WG_in first. The example's physics "
             "(α = 0.005, plain DBC bed, shifting), 4 m domain, n_l = 8.", "",
             "| run | what | window from t [s] | gauges fitted | a_I(0) / target | μ [1/m] | "
             "e^(−3.68 μ) | K_R | residual | single gauges (x: amplitude / target) |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---|"]
    checks = []
    for name, what in runs:
        d = os.path.join(out_dir, name)
        path = os.path.join(d, "gauges.csv")
        if not os.path.exists(path):
            parts.append(f"| {name} | {what} | not run | | | | | | | |")
            continue
        rows = rows_of(path)
        xs = gauge_positions(d)
        wl = source_wavelength(d)
        checks.append((name, wave_fit_check(xs, wl)))
        t_end = float(rows[-1]["t_wg"])
        for t0 in [7.2 + 4 * T * j for j in range(10) if 7.2 + 4 * T * (j + 1) <= t_end + 0.05]:
            f = wave_fit(rows, xs, t0, 4 * T, wl)
            # the spread of the four single periods' fits: standard errors of the window's values
            per = [wave_fit(rows, xs, t0 + j * T, T, wl) for j in range(4)]
            se = {q: statistics.stdev(p[q] for p in per) / 2 for q in ("a_i", "mu", "k_r")}
            single = ", ".join(f"{xs[n]:.2f}: {v:.3f}" for n, v in f["single"].items())
            parts.append(f"| {name} | {what} | {t0:.1f} | {f['n']} | {f['a_i']:.3f} ± {se['a_i']:.3f} | "
                         f"{f['mu']:+.4f} ± {se['mu']:.4f} | {math.exp(-3.68 * f['mu']):.3f} | "
                         f"{100 * f['k_r']:.1f} ± {100 * se['k_r']:.1f} % | {f['residual']:.3f} | {single} |")
    cmp = []
    for line in ("long_delay_out_line", "fine_dwg16_line"):
        path = os.path.join(out_dir, line, "gauges.csv")
        if not os.path.exists(path):
            continue
        # the same run as without the line (the gauges only measure): seven gauges against all
        rows_l = rows_of(path)
        xs_l, wl = gauge_positions(os.path.join(out_dir, line)), source_wavelength(os.path.join(out_dir, line))
        xs_7 = {n: x for n, x in xs_l.items() if n in ("WG_in", "WG_out") or x in (1.0, 2.0, 3.0, *REFL_X)}
        for t0 in (7.2, 12.0):
            f7, fl = wave_fit(rows_l, xs_7, t0, 4 * T, wl), wave_fit(rows_l, xs_l, t0, 4 * T, wl)
            cmp.append(f"{line} from t = {t0:.1f} s: μ {f7['mu']:+.4f} with 7 gauges against "
                       f"{fl['mu']:+.4f} with {fl['n']} (a_I(0) {f7['a_i']:.3f} / {fl['a_i']:.3f}, K_R "
                       f"{100 * f7['k_r']:.1f} / {100 * fl['k_r']:.1f} %, residual {f7['residual']:.3f} / "
                       f"{fl['residual']:.3f})")
    if cmp:
        parts += ["", "**How well seven gauges determine the fit**: the *_line runs are their runs "
                  "with a line of gauges every 0.25 m (the same run to the last digit at the shared "
                  "gauges), fitted to the seven standard gauges and to all of them: " + "; ".join(cmp) +
                  ". The ± of the table (the single periods' spread) does not include this: with "
                  "seven gauges μ is uncertain by about ±0.02 1/m, and the misfit of 4–5 % of the "
                  "amplitude that stays with 18 gauges says the two-wave model is not the whole "
                  "field."]
    parts += ["", "The fit on synthetic gauges at each run's positions (three known waves with a second "
              "harmonic of 0.2 a; `wave_fit_check`), largest errors of a_I / target, μ [1/m] and "
              "K_R: " + "; ".join(f"{n} {c[0]:.4f}, {c[1]:.4f}, {c[2]:.4f}" for n, c in checks) + "."]
    text = "\n".join(parts) + "\n"
    with open(docs + ".md", "w") as f:
        f.write(text)
    print(text)


def kd_cells(w):
    """K_D at WG_in, L/4, L/2, 3L/4, WG_out (the sweep's G1..G3) over the gauge rows w, as
    table cells ("-" where a gauge has no whole wave)."""
    kd = [fs.kd_ratio(column(w, "eta_" + g), column(w, "target_" + g))
          for g in ("WG_in", "G1", "G2", "G3", "WG_out")]
    return " | ".join("-" if math.isnan(k) else f"{k:.3f}" for k in kd)


def fit_starts(rows):
    """The starts [s] of the decay fits' 4-period windows: every 2 periods from 4.8 s."""
    t_end = float(rows[-1]["t_wg"])
    starts = []
    while 4.8 + 2 * T * len(starts) + 4 * T <= t_end + 0.02:
        starts.append(4.8 + 2 * T * len(starts))
    return starts


RANGES = ((0.2, 4.0), (0.5, 2.0), (2.0, 4.0), (0.5, 3.5))  # [m], the first 4 m of any domain
AMPLITUDE_X = (0.75, 1.75, 2.75, 3.75)


def range_lines(run_dir):
    """The decay μ fitted over fixed stretches of the first 4 m (wave_fit over the gauges in
    each, WG_in left out by the bounds), whatever the domain's length: per 4-period window every
    2 periods from 4.8 s, with K_R of the 0.2-4 m fit and the first harmonic over the target's
    at AMPLITUDE_X."""
    rows = rows_of(os.path.join(run_dir, "gauges.csv"))
    xs, wl = gauge_positions(run_dir), source_wavelength(run_dir)
    starts = fit_starts(rows)
    head = "| over x [m] | gauges | " + " | ".join(f"{t:.1f}" for t in starts) + " |"
    lines = [head, "|---|---:|" + "---:|" * len(starts)]
    for a, b in RANGES:
        g = {n: x for n, x in xs.items() if a - 0.01 <= x <= b + 0.01}
        fits = [wave_fit(rows, g, t, 4 * T, wl, skip=()) for t in starts]
        lines.append(f"| μ [1/m], {a:g}-{b:g} | {len(g)} | " +
                     " | ".join(f"{f['mu']:.3f}" for f in fits) + " |")
        if (a, b) == RANGES[0]:
            k_r = " | ".join(f"{100 * f['k_r']:.1f}" for f in fits)
            singles = [f["single"] for f in fits]
    lines.append(f"| K_R [%], {RANGES[0][0]:g}-{RANGES[0][1]:g} | | {k_r} |")
    for x in AMPLITUDE_X:
        n = next((n for n, xn in xs.items() if abs(xn - x) < 0.01), None)
        cells = " | ".join("-" if n is None else f"{s[n]:.3f}" for s in singles)
        lines.append(f"| first harmonic / target at {x:g} | | {cells} |")
    return lines


def write_run_report(out_dir, docs, head, names, section):
    """docs.md: the lines `head`, then for each named run of out_dir a section "## name" with
    section(run_dir)'s lines ("not run" where the run left no gauges.csv); printed too."""
    parts = list(head)
    for name in names:
        d = os.path.join(out_dir, name)
        parts += ["", f"## {name}", ""]
        parts += section(d) if os.path.exists(os.path.join(d, "gauges.csv")) else ["not run"]
    text = "\n".join(parts) + "\n"
    with open(docs + ".md", "w") as f:
        f.write(text)
    print(text)


def report_ranges(out_dir, docs, names):
    """range_lines for each named run of out_dir, written to docs.md."""
    head = [f"# Coupled empty flume: the decay over fixed stretches, {', '.join(names)}", "",
            "Generated by `scripts/flume_validation.py OUT --report-ranges " +
            f"{os.path.basename(docs)} {' '.join(names)}`. μ: the incident wave's decay rate "
            "(`wave_fit`: an incident wave decaying along x and a reflected one) over the gauges "
            "in each stretch of the first 4 m, in 4-period windows (columns: their start [s]); "
            "K_R the reflected over the incident amplitude of the first row's fit; the first "
            "harmonic's amplitude over the target's at single gauges. Each section is one run, "
            "named by its mode (the script's docstring)."]

    def section(d):
        with open(os.path.join(d, "case.json")) as f:
            c = json.load(f)
        extra = "".join(f", damping zone {z['x_begin']:g}-{z['x_end']:g} m (beta {z['beta']:g} 1/s)"
                        for z in c.get("damping", []))
        return [f"dp = {c['dp']:g} m, thresholds at {c['coupling']['inlet_x']:g} and "
                f"{c['coupling']['outlet_x']:g} m{extra}.", ""] + range_lines(d)
    write_run_report(out_dir, docs, head, names, section)


def window_lines(run_dir, t0=7.2, span=4):
    """A markdown table of consecutive `span`-period windows from t0: K_D at WG_in, L/4, L/2,
    3L/4, WG_out (the sweep's G1..G3), K_R from the three reflection gauges where the run has
    them (REFL_X), the RMS η error at L/2 over H; then the decay μ (wave_fit over every gauge)
    in 4-period windows every 2 periods from t = 4.8 s."""
    rows = rows_of(os.path.join(run_dir, "gauges.csv"))
    xs, wl = gauge_positions(run_dir), source_wavelength(run_dir)
    by_x = {round(x, 6): n for n, x in xs.items()}
    refl = [by_x.get(round(x, 6)) for x in REFL_X]
    k_r = {}
    if all(refl):
        k_r = {round(r["t0"], 2): 100 * r["eta"][2] for r in reflection(rows, t0, wl, span, refl)}
    lines = ["| window from t [s] | K_D WG_in | L/4 | L/2 | 3L/4 | WG_out | K_R [%] | RMS η at L/2 / H |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for w in windows(rows, t0, span * T):
        a = float(w[0]["t_wg"])
        rms = fs.rms_error(w, H)
        kr = f"{k_r[round(a, 2)]:.1f}" if round(a, 2) in k_r else "-"
        lines.append(f"| {a:.1f} | " + kd_cells(w) + f" | {kr} | {rms:.3f} |")
    starts = fit_starts(rows)

    def mu_series(gauges):
        fits = [wave_fit(rows, gauges, t, 4 * T, wl) for t in starts]
        return ", ".join(f"{f['mu']:.3f}" for f in fits) or "no window", fits[0]["n"] if fits else 0
    mus, n = mu_series(xs)
    few = " (with seven gauges uncertain by about ±0.02 1/m; flume_decomposition.md)" if n <= 7 else ""
    text = f"μ [1/m], 4-period windows every 2 periods from t = 4.8 s, {n} gauges{few}: {mus}"
    if n >= 10:  # with a line of gauges: each half of the domain on its own (noisier)
        mid = 0.5 * (xs["WG_in"] + xs["WG_out"])
        for name, half in (("inlet", {g: x for g, x in xs.items() if x <= mid + 0.01}),
                           ("outlet", {g: x for g, x in xs.items() if x >= mid - 0.01})):
            mus_h, n_h = mu_series(half)
            text += f"; {name} half ({n_h} gauges): {mus_h}"
    return lines + ["", text]


def report_windows(out_dir, docs, names):
    """window_lines for each named run of out_dir, written to docs.md."""
    head = [f"# Coupled empty flume per 4-period window: {', '.join(names)}", "",
            "Generated by `scripts/flume_validation.py OUT --report-windows " +
            f"{os.path.basename(docs)} {' '.join(names)}`. K_D = mean measured / mean target "
            "zero-up-crossing wave height in the window; K_R by Mansard & Funke from the gauges "
            f"at {', '.join(f'{x:g}' for x in REFL_X)} m where the run has them; μ the incident "
            "wave's decay rate fitted to every gauge but WG_in (`wave_fit`). Each section is one "
            "run, named by its mode (the modes and suffixes: the script's docstring), run for the "
            "time it reached (FLUME_PERIODS) or stopped there."]

    def section(d):
        done = done_line(d)
        reached = f"t = {done['t']:.2f} s in {done['wall']:.0f} s wall" if "wall" in done else \
            f"unfinished, gauges to t = {float(rows_of(os.path.join(d, 'gauges.csv'))[-1]['t_wg']):.2f} s"
        lines = [f"{reached}; source: {source_description(d)['kind']}.", ""] + window_lines(d)
        if os.path.exists(os.path.join(d, "diagnostics.csv")):  # count, loss, drift
            with open(os.path.join(d, "case.json")) as f:
                dp = json.load(f)["dp"]
            lines += [""] + balance_lines(d) + [
                worst_drift_line(drift_rows(rows_of(os.path.join(d, "gauges.csv")))[1], dp)]
        return lines
    write_run_report(out_dir, docs, head, names, section)


if __name__ == "__main__":
    main()
