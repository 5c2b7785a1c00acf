#!/usr/bin/env python3
"""Where the wave sources hold, degrade or fail (issue 8's stability map, sources part): regular
waves in d = 0.4 m over relative depth kd (shallow to deep) and steepness H/H_max (up to
breaking), for Stokes 3rd, Stokes 5th, the stream function (N = 32, the exact steady wave and the
reference) and the bundled FNPF model.

Usage: /usr/bin/python3 scripts/stability_map.py OUT_DIR [--sph | --sph-only] [--report-only]
Writes docs/stability_map.png and docs/stability_map.md (the table behind it); OUT_DIR keeps each
point's sampled CSV. About 5 minutes on 2 cores; --sph adds the coupled SPH runs (below, about
10-20 minutes more; --sph-only: those alone, the sources' results read from OUT_DIR). --report-only
redraws both parts from OUT_DIR's results; finished SPH runs are kept and not run again.

Per point and source:
  analytic   eta(t) at x = 0 over one period (`wavebroker sample`), against the stream function:
             e = RMS(eta - eta_SF) / H
  fnpf       a flume of 10 L (generation 2 L, absorption 3 L, dx = L/40, dt = T/100, 9 levels,
             Savitzky-Golay smoothing), eta at x = 4.5 L over periods 10-14 against the stream
             function after the best time shift, each about its own mean level (the model's mean
             level rings by a few mm between its zones): e as above (and the height ratio)
  state      ok: e <= 0.02; degrades: 0.02 < e <= 0.10; fails: e > 0.10, a non-finite value, or
             the source stops with an error (the FNPF model breaking or stalling); refused: the
             broker refuses the spec (breaking limits); with the broker's validity advice noted.
  coupled    (--sph, at kd 0.8, 1.3, 2.0 and H/H_max 0.6, 0.8, 0.95) what `wavebroker plan`
  SPH        proposes at "screening" (dp = H/5, 2 L, its wave theory), run for 10 periods as
             scripts/plan_check.py does; over the last 4: K_D at the five gauges and the RMS eta
             error at L/2 over H against the broker's own source. ok: the plan's promise (K_D
             0.90-1.10 everywhere, RMS <= 0.06 H); degrades: the run went through but outside
             that (its K_D range and RMS are in the table); fails: the run stopped, a gauge read
             no finite wave, or the fluid count changed by more than 5 %.
"""
import json
import math
import os
import re
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BROKER = os.path.join(os.environ.get("WAVEBROKER_BUILD", os.path.join(ROOT, "build")), "server/wavebroker")
D, G = 0.4, 9.81
KD = [0.5, 0.8, 1.3, 2.0, 3.0]
STEEP = [0.2, 0.4, 0.6, 0.8, 0.95]
SOURCES = ["stokes3", "stokes5", "streamfunction", "fnpf"]


def period_for(kd):
    k = kd / D
    return 2 * math.pi / math.sqrt(G * k * math.tanh(kd))


def h_max(L):
    Lp = L / D  # Fenton (1990) eq. 32, as wave_sources/validity.hpp
    return D * (0.141063 * Lp + 0.0095721 * Lp ** 2 + 0.0077829 * Lp ** 3) / (
        1 + 0.078834 * Lp + 0.0317567 * Lp ** 2 + 0.0093407 * Lp ** 3)


def sample(spec, x, t0, t1, dt, out):
    p = subprocess.run([BROKER, "--log-level", "error", "sample", "--spec", json.dumps(spec), "--depth", str(D), "--x", str(x),
                        "--t", f"{t0}:{t1}:{dt}"], capture_output=True, text=True)
    with open(out, "w") as f:
        f.write(p.stdout)
    if p.returncode != 0:  # the broker's last message, without its log prefix
        return None, re.sub(r"^\[[^]]*\] \[[^]]*\] \[[^]]*\] ", "", (p.stderr.strip().splitlines() or ["error"])[-1])
    rows = [r.split(",") for r in p.stdout.splitlines()[1:] if r]
    warn = [l for l in p.stderr.splitlines() if l.startswith("warning")]
    return (np.array([float(r[0]) for r in rows]), np.array([float(r[1]) for r in rows])), "; ".join(warn)


SPH_KD = [0.8, 1.3, 2.0]
SPH_STEEP = [0.6, 0.8, 0.95]  # 0.4 and below cost 3-8x more per point (finer dp): not run yet


def sph_runs(out, report_only):
    """The coupled SPH part: one plan_check run per point (results in OUT_DIR/sph/NAME)."""
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import plan_check as pc
    results = []
    for kd in SPH_KD:
        T, L = period_for(kd), 2 * math.pi / (kd / D)
        for s in SPH_STEEP:
            H = s * h_max(L)
            name = f"kd{kd}_s{s}"
            spec = {"wave": {"H": H, "T": T, "depth": D}, "accuracy": "screening"}
            if not report_only:
                pc.run_scene(os.path.join(out, "sph"), name, spec)
            path = os.path.join(out, "sph", name, "result.json")
            if not os.path.exists(path):
                continue
            r = json.load(open(path))
            m, p = r["measured"], r["plan"]
            kds = [m["kd"][g] for g in ("WG_in", "G1", "G2", "G3", "WG_out")]
            finished = m["t_end"] >= pc.PERIODS * T - 0.05
            change = r.get("fluid_change", 0.0)
            if not finished or not abs(change) <= 0.05 or not all(map(math.isfinite, kds)):
                state = "fails"
            elif all(0.90 <= k <= 1.10 for k in kds) and m["rms_mid"] <= 0.06:
                state = "ok"
            else:
                state = "degrades"
            note = (f"{p['theory']['kind']}, dp {p['sph']['dp']:.4g} m, {r['particles']} particles; "
                    f"K_D {min(kds):.2f}-{max(kds):.2f}; "
                    f"fluid {100 * change:+.1f} %" + ("" if finished else f"; stopped at t = {m['t_end']:.2f} s"))
            results.append({"kd": kd, "steep": s, "H": H, "T": T, "source": "coupled SPH", "state": state,
                            "e": m["rms_mid"], "note": note})
    return results


def classify(e):
    if e is None or not math.isfinite(e):
        return "fails"
    return "ok" if e <= 0.02 else ("degrades" if e <= 0.10 else "fails")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    if "--report-only" in sys.argv or "--sph-only" in sys.argv:  # the sources from OUT_DIR/results.json
        with open(os.path.join(out, "results.json")) as f:
            report(json.load(f) + sph_runs(out, "--report-only" in sys.argv))
        return
    os.makedirs(out, exist_ok=True)
    results = []
    for kd in KD:
        T = period_for(kd)
        # The nonlinear wavelength depends on H; H_max from the linear one is close enough to
        # place the grid (the stream function itself refuses beyond its limit).
        L = 2 * math.pi / (kd / D)
        for s in STEEP:
            H = s * h_max(L)
            tag = f"kd{kd}_s{s}"
            ref, why = sample({"kind": "streamfunction", "H": H, "T": T, "N": 32}, 0.0, 0.0, T, T / 200,
                              os.path.join(out, tag + "_sf.csv"))
            for src in SOURCES:
                r = {"kd": kd, "steep": s, "H": H, "T": T, "source": src}
                if src in ("stokes3", "stokes5"):
                    got, note = sample({"kind": src, "H": H, "T": T}, 0.0, 0.0, T, T / 200,
                                       os.path.join(out, f"{tag}_{src}.csv"))
                    if got is None:
                        r.update(state="refused", e=None, note=note)
                    elif ref is None:
                        r.update(state="no reference", e=None, note=why)
                    else:
                        e = float(np.sqrt(np.mean((got[1] - ref[1]) ** 2)) / H)
                        r.update(state=classify(e), e=e, note=note)
                elif src == "streamfunction":
                    r.update(state="refused" if ref is None else "ok", e=0.0 if ref else None,
                             note=why if ref is None else "the reference")
                else:
                    spec = {"kind": "fnpf", "length": 10 * L, "dx": L / 40, "levels": 9, "dt": T / 100,
                            "generation": {"x_begin": 0.0, "x_end": 2 * L},
                            "absorption": {"x_begin": 7 * L, "x_end": 10 * L}, "ramp": 2 * T,
                            "smoothing": {"points": 13, "order": 10, "every": 1},
                            "target": {"kind": "streamfunction", "H": H, "T": T, "N": 32}}
                    got, note = sample(spec, 4.5 * L, 10 * T, 14 * T, T / 100, os.path.join(out, f"{tag}_fnpf.csv"))
                    if got is None:
                        r.update(state="refused" if "exceeds" in note or "refused" in note else "fails",
                                 e=None, note=note)
                    elif ref is None:
                        r.update(state="no reference", e=None, note=why)
                    else:
                        # the reference at x = 4.5 L: the steady wave shifted by 4.5 wavelengths,
                        # compared after the best time shift within one period
                        tt, eta = got
                        eta = eta - eta.mean() + ref[1].mean()  # the model's mean level rings
                        best = math.inf
                        for shift in np.linspace(0, T, 201):
                            refv = np.interp((tt + shift) % T, ref[0], ref[1])
                            best = min(best, float(np.sqrt(np.mean((eta - refv) ** 2))))
                        e = best / H
                        r.update(state=classify(e), e=e, note=note,
                                 height=float((eta.max() - eta.min()) / (ref[1].max() - ref[1].min())))
                results.append(r)
                print(f"kd {kd} H/Hmax {s} {src}: {r['state']} e={r['e']}", flush=True)
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    report(results + sph_runs(out, "--sph" not in sys.argv))


def report(results):
    lines = ["# Stability map of the wave sources: the table behind docs/stability_map.png", "",
             "Regenerated by `scripts/stability_map.py OUT_DIR` (d = 0.4 m). e = RMS(η − η_streamfunction) / H; "
             "ok ≤ 0.02 < degrades ≤ 0.10 < fails; refused: the broker's breaking limits. "
             "Coupled SPH (`--sph`): e = RMS η error at L/2 / H against the broker's source, with the "
             "plan's promise as ok (see the script's header).", "",
             "| kd | H/H_max | H [m] | T [s] | source | state | e | note |", "|---:|---:|---:|---:|---|---|---:|---|"]
    for r in results:
        e = "–" if r["e"] is None else f"{r['e']:.4f}"
        note = (r.get("note") or "").replace("|", "/")[:160]
        if "height" in r:
            note = f"height {r['height']:.3f} of the target; " + note
        lines.append(f"| {r['kd']} | {r['steep']} | {r['H']:.4f} | {r['T']:.3f} | {r['source']} | {r['state']} | {e} | {note} |")
    with open(os.path.join(ROOT, "docs", "stability_map.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    colour = {"ok": "C2", "degrades": "C1", "fails": "C3", "refused": "0.6", "no reference": "0.85"}
    panels = SOURCES + (["coupled SPH"] if any(r["source"] == "coupled SPH" for r in results) else [])
    fig, axes = plt.subplots(1, len(panels), figsize=(4 * len(panels), 3.8), sharey=True)
    for ax, src in zip(axes, panels):
        for r in results:
            if r["source"] != src:
                continue
            ax.scatter(r["kd"], r["steep"], s=260, marker="s", color=colour[r["state"]])
            if r["e"] is not None and r["source"] != "streamfunction":
                ax.annotate(f"{r['e']:.3f}", (r["kd"], r["steep"]), fontsize=6, ha="center", va="center")
        ax.set_xscale("log")
        ax.set_xticks(KD)
        ax.set_xticklabels([str(k) for k in KD])
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_title(src)
        ax.set_xlabel("kd (shallow → deep)")
    axes[0].set_ylabel("H / H_max (→ breaking)")
    handles = [plt.Line2D([], [], marker="s", ls="", color=c, label=k) for k, c in colour.items()]
    fig.legend(handles=handles, loc="lower center", ncol=5, fontsize=8)
    fig.suptitle("Wave sources against the stream function, and the coupled SPH domain against its "
                 "source (numbers: RMS η error / H); d = 0.4 m")
    fig.tight_layout(rect=(0, 0.08, 1, 0.95))
    fig.savefig(os.path.join(ROOT, "docs", "stability_map.png"), dpi=110)


if __name__ == "__main__":
    main()
