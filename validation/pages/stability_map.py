"""docs/results/stability_map.md + stability_map.png: where the wave sources hold, degrade or
fail over relative depth kd and steepness H / H_max in d = 0.4 m (validation/scenarios/
stability_map.json), and the coupled SPH domain at the points the scenario runs.

analytic   eta(t) at x = 0 over one period (`wavebroker sample`) against the stream function
           (N = 32, the reference): e = RMS(eta - eta_SF) / H
fnpf       a flume of 10 L (generation 2 L, absorption 3 L, dx = L/40, dt = T/100, 9 levels,
           smoothing), eta at x = 4.5 L over periods 10-14 against the stream function after
           the best time shift within a period, each about its own mean level (the model's mean
           level rings by a few mm between its zones): e as above, and the height ratio
coupled    what `wavebroker plan` proposes at "screening" (cases.py builder stability_point), run
SPH        for 10 periods; over the last 4: K_D at the five gauges and the RMS eta error at L/2
           over H against the broker's own source (the scenario's "states" say how they are
           classified)
"""
from __future__ import annotations

import math

import numpy as np

from validation import plots, runner, targets, wave_theory
from validation.pages.common import Context, header, last_periods, missing_line, table

DESCRIPTION = [
    "- analytic sources (Stokes 3rd and 5th): η(t) at x = 0 over one period (`wavebroker sample`) against the "
    "stream function (N = 32, the reference): e = RMS(η − η_SF) / H;",
    "- fnpf: a flume of 10 L (generation 2 L, absorption 3 L, dx = L/40, dt = T/100, 9 levels, smoothing), η at "
    "x = 4.5 L over periods 10-14 against the stream function after the best time shift within a period, each about "
    "its own mean level (the model's mean level rings by a few mm between its zones): e as above, and the height ratio;",
    "- coupled SPH: what `wavebroker plan` proposes at \"screening\" for the point, run for 10 periods; over the last "
    "4, K_D at the five gauges and the RMS η error at L/2 over H against the broker's own source."]
COLOUR = {"ok": "C2", "degrades": "C1", "fails": "C3", "refused": "0.6", "no reference": "0.85"}


def classify(e) -> str:
    if e is None or not math.isfinite(e):
        return "fails"
    return "ok" if e <= targets.MAP_OK else ("degrades" if e <= targets.MAP_DEGRADES else "fails")


def point(s: dict, kd: float, steep: float) -> tuple[float, float, float]:
    """(T [s], L [m], H [m]) of a grid point: the linear wavelength places H_max."""
    T, L = wave_theory.period_for_kd(kd, s["depth"]), 2 * math.pi * s["depth"] / kd
    return T, L, steep * wave_theory.h_max(L, s["depth"])


def fnpf_spec(s: dict, T: float, L: float, H: float) -> dict:
    f = s["fnpf"]
    return {"kind": "fnpf", "length": f["length_L"] * L, "dx": L / f["dx_per_L"], "levels": f["levels"],
            "dt": T / f["dt_per_T"], "generation": {"x_begin": 0.0, "x_end": f["generation_L"] * L},
            "absorption": {"x_begin": (f["length_L"] - f["absorption_L"]) * L, "x_end": f["length_L"] * L},
            "ramp": 2 * T, "smoothing": f["smoothing"],
            "target": {"kind": "streamfunction", "H": H, "T": T, "N": 32}}


def fnpf_error(got, ref, T: float) -> tuple[float, float]:
    """e after the best time shift within a period, and the height ratio (module docstring)."""
    tt, eta = got["t"], got["eta"]
    eta = eta - eta.mean() + ref["eta"].mean()
    best = min(float(np.sqrt(np.mean((eta - np.interp((tt + shift) % T, ref["t"], ref["eta"])) ** 2)))
               for shift in np.linspace(0, T, 201))
    return best, float(np.ptp(eta) / np.ptp(ref["eta"]))


def source_point(ctx: Context, src: str, kd: float, steep: float, ref) -> dict:
    s = ctx.scenario.extra
    T, L, H = point(s, kd, steep)
    r = {"kd": kd, "steep": steep, "H": H, "T": T, "source": src}
    tag = f"kd{kd}_s{steep}_{src}"
    if src == "streamfunction":
        return dict(r, state="refused" if ref[0] is None else "ok", e=None if ref[0] is None else 0.0,
                    note=ref[1] if ref[0] is None else "the reference")
    if src == "fnpf":
        f = s["fnpf"]
        _, got, note = runner.sample(fnpf_spec(s, T, L, H), [f["gauge_L"] * L],
                                     f"{f['window_periods'][0] * T}:{f['window_periods'][1] * T}:{T / 100}",
                                     ctx.runs / f"{tag}.csv", depth=s["depth"])
    else:
        _, got, note = runner.sample({"kind": src, "H": H, "T": T}, [0.0], f"0:{T}:{T / 200}",
                                     ctx.runs / f"{tag}.csv", depth=s["depth"])
    if got is None:
        state = "fails" if src == "fnpf" and "exceeds" not in note and "refused" not in note else "refused"
        return dict(r, state=state, e=None, note=note)
    if ref[0] is None:
        return dict(r, state="no reference", e=None, note=ref[1])
    tab = next(iter(got.values()))
    if src == "fnpf":
        e, height = fnpf_error(tab, ref[0], T)
        return dict(r, state=classify(e / H), e=e / H, note="; ".join(filter(None, [f"height {height:.3f} of the target", note])))
    e = float(np.sqrt(np.mean((tab["eta"] - ref[0]["eta"]) ** 2)) / H)
    return dict(r, state=classify(e), e=e, note=note)


def source_results(ctx: Context) -> list[dict]:
    s = ctx.scenario.extra
    grid = s.get("quick_grid", s) if ctx.quick else s  # --quick: a smaller grid of the same sources
    out = []
    for kd in grid["kd"]:
        for steep in grid["steepness"]:
            T, _, H = point(s, kd, steep)
            cache = ctx.runs / f"kd{kd}_s{steep}_sf.csv"
            if ctx.report_only and not runner.sampled(cache):
                continue
            _, got, why = runner.sample({"kind": "streamfunction", "H": H, "T": T, "N": 32}, [0.0],
                                        f"0:{T}:{T / 200}", cache, depth=s["depth"])
            ref = (next(iter(got.values())), "") if got else (None, why)
            out += [source_point(ctx, src, kd, steep, ref) for src in s["sources"]]
    return out


def sph_results(ctx: Context) -> list[dict]:
    s = ctx.scenario.extra
    promise = s["sph_promise"]
    out = []
    for spec in ctx.scenario.runs:
        kd, steep = spec.case["args"]["kd"], spec.case["args"]["steepness"]
        T, _, H = point(s, kd, steep)
        r = {"kd": kd, "steep": steep, "H": H, "T": T, "source": "coupled SPH"}
        done, run = ctx.done(spec.name), ctx.load(spec.name)
        if done is None:
            continue
        if run is None or run.gauges is None or len(run.gauges) < 2:
            out.append(dict(r, state="fails", e=None, note=f"stopped (rc {done.rc})"))
            continue
        w = last_periods(run, spec.measure["last_periods"], spec.measure["kd_gauges"])
        kds = [w.k_d[g] for g in spec.measure["kd_gauges"]]
        fluid = run.diagnostics["fluid"]
        change = float(fluid[-1] / fluid[0] - 1)
        e = w.rms[spec.measure["rms_gauge"]]
        if abs(change) > promise["fluid_change"] or not all(map(math.isfinite, kds)):
            state = "fails"
        elif all(promise["k_d"][0] <= k <= promise["k_d"][1] for k in kds) and e <= promise["rms"]:
            state = "ok"
        else:
            state = "degrades"
        finite = [k for k in kds if math.isfinite(k)]
        spread = f"K_D {min(finite):.2f}-{max(finite):.2f}" if finite else "K_D –"
        if len(finite) < len(kds):
            spread += f" ({len(kds) - len(finite)} gauge(s) with no whole wave)"
        note = f"{run.source.get('kind')}, dp {run.dp:.4g} m, {run.log.particles} particles; {spread}; " \
               f"fluid {100 * change:+.1f} %"
        out.append(dict(r, state=state, e=e, note=note))
    return out


def figure(ctx: Context, results, path) -> None:
    s = ctx.scenario.extra
    panels = s["sources"] + (["coupled SPH"] if any(r["source"] == "coupled SPH" for r in results) else [])
    plt = plots.pyplot()
    fig, axes = plt.subplots(1, len(panels), figsize=(4 * len(panels), 3.8), sharey=True, squeeze=False)
    for ax, src in zip(axes[0], panels):
        for r in (r for r in results if r["source"] == src):
            ax.scatter(r["kd"], r["steep"], s=260, marker="s", color=COLOUR[r["state"]])
            if r["e"] is not None and src != "streamfunction":
                ax.annotate(f"{r['e']:.3f}", (r["kd"], r["steep"]), fontsize=6, ha="center", va="center")
        ax.set_xscale("log")
        ax.set_xticks(s["kd"], [str(k) for k in s["kd"]])
        ax.minorticks_off()
        ax.set(title=src, xlabel="kd (shallow → deep)")
    axes[0][0].set_ylabel("H / H_max (→ breaking)")
    fig.legend(handles=[plt.Line2D([], [], marker="s", ls="", color=c, label=k) for k, c in COLOUR.items()],
               loc="lower center", ncol=5, fontsize=8)
    fig.suptitle(f"Wave sources against the stream function, and the coupled SPH domain against its source "
                 f"(numbers: RMS η error / H); d = {s['depth']} m")
    fig.tight_layout(rect=(0, 0.08, 1, 0.95))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def render(ctx: Context) -> list[str]:
    ctx.runs.mkdir(parents=True, exist_ok=True)
    results = source_results(ctx) + sph_results(ctx)
    rows = [[str(r["kd"]), str(r["steep"]), f"{r['H']:.4f}", f"{r['T']:.3f}", r["source"], r["state"],
             "–" if r["e"] is None else f"{r['e']:.4f}", (r.get("note") or "").replace("|", "/")[:160]]
            for r in results]
    lines = header(ctx) + DESCRIPTION + ["", f"States: {ctx.scenario.extra['states']}.", ""]
    lines += table(["kd", "H/H_max", "H [m]", "T [s]", "source", "state", "e", "note"], rows, align="rrrrllrl")
    lines += missing_line(ctx)
    if results:
        figure(ctx, results, ctx.out / "stability_map.png")
        lines += ["", "![Stability map](stability_map.png)"]
    return lines
