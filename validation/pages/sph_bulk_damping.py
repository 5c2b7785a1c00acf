"""docs/results/sph_bulk_damping.md: numerical damping and dispersion of the SPH scheme, from a
linear standing wave in a closed tank (validation/scenarios/sph_bulk_damping.json; the case:
cases.standing_wave; no broker, no open boundaries).

Measured: s(t) = (eta(0.1) - eta(0.9)) / (2 cos 0.1 pi), the mode's amplitude (the mean level and
the second harmonic cancel), fitted by least squares (scipy.optimize.curve_fit) to
A exp(-gamma t) cos(omega t + phi) + c over t > `fit_from`. Linear inviscid theory:
omega^2 = g k tanh(k d). A kinematic viscosity nu damps the amplitude at gamma = 2 nu k^2 with a
free-slip bed (Lamb 1932, art. 348); Monaghan's artificial viscosity acts like nu = alpha h c0 / 8
in 2-D (Monaghan 2005, Rep. Prog. Phys. 68). The walls' share of gamma and omega is taken as W / l
(l the tank length) from pairs of tank lengths."""
from __future__ import annotations

import math
import re

import numpy as np

from validation.pages.common import Context, header, table

G = 9.81


def fit(run, a0: float, fit_from: float, omega0: float) -> dict:
    from scipy.optimize import curve_fit
    g = run.gauges
    t = g["t"]
    s = (g["a"] - g["b"]) / (2 * math.cos(0.1 * math.pi))
    keep = t > fit_from

    def model(t, amp, gamma, omega, phi, c):
        return amp * np.exp(-gamma * t) * np.cos(omega * t + phi) + c
    p, cov = curve_fit(model, t[keep], s[keep], p0=[a0, 0.02, omega0, 0.0, 0.0])
    resid = s[keep] - model(t[keep], *p)
    return {"amp": p[0], "gamma": p[1], "gamma_err": math.sqrt(cov[1, 1]), "omega": p[2],
            "resid": float(np.sqrt(np.mean(resid ** 2))) / a0}


def findings(f: dict, omega0: float, c0: float, k: float, transit: dict) -> list[str]:
    """What the fits say (module docstring's extrapolations), in lines."""
    def nu_gamma(alpha, dp):
        return 2 * (alpha * 2 * dp * c0 / 8) * k * k
    g1, g2, g4 = f["dp0.02_l1"], f["dp0.02_l2"], f["dp0.02_l4"]
    g1f, g2f = f["dp0.01_l1"], f["dp0.01_l2"]
    gb24 = g4["gamma"] - (g2["gamma"] - g4["gamma"])        # W/l from l = 2 and 4 m
    ob24 = g4["omega"] - (g2["omega"] - g4["omega"])
    gb12, ob12, gbf = 2 * g2["gamma"] - g1["gamma"], 2 * g2["omega"] - g1["omega"], 2 * g2f["gamma"] - g1f["gamma"]
    slope = (f["dp0.02_l2_a0.01"]["gamma"] - f["dp0.02_l2_a0"]["gamma"]) / 0.01
    t_flume = transit["distance"] / transit["group_velocity"]
    keep = lambda gamma: math.exp(-gamma * t_flume)  # noqa: E731
    return [
        f"- **Dispersion.** ω_bulk from l = 2 and 4 m: {ob24:.4f} 1/s ({100 * (ob24 / omega0 - 1):+.2f} % of linear theory, "
        f"{omega0:.4f}); from l = 1 and 2 m: {ob12:.4f} ({100 * (ob12 / omega0 - 1):+.2f} %). At l = 1 m the walls shift ω "
        f"by {100 * (g1f['omega'] / omega0 - 1):+.1f} % at dp = 0.01 m and {100 * (g1['omega'] / omega0 - 1):+.1f} % at 0.02 m.",
        f"- **Artificial viscosity.** γ rises by {slope:.2f} 1/s per unit α (l = 2 m, α = 0 to 0.01); ν = α h c0 / 8 on every "
        f"pair would give {nu_gamma(1.0, 0.02):.2f}: α acts as ν = {slope / nu_gamma(1.0, 0.02):.2f} α h c0 / 8.",
        f"- **Bulk damping at dp = 0.02 m:** {gb24:.4f} 1/s from l = 2 and 4 m, {gb12:.4f} from l = 1 and 2 m (the walls' share "
        f"is not exactly W / l: the bulk figure is uncertain by the difference); at dp = 0.01 m {gbf:.4f} 1/s (l = 1 and 2 m). "
        f"α's share: {0.005 * slope:.4f} 1/s at α = 0.005.",
        f"- **Over the coupled flume's transit** ({transit['note']}: {t_flume:.2f} s) the bulk damping keeps "
        f"{keep(gb24):.3f} ({keep(gb12):.3f}) of the height at dp = 0.02 m and {keep(gbf):.3f} at dp = 0.01 m.",
        f"- **Amplitude and shifting** (l = 4 m, dp = 0.02 m): γ = {g4['gamma']:.4f} 1/s at a = 0.02 m, "
        f"{f['dp0.02_l4_shift']['gamma']:.4f} with shifting; {f['dp0.02_l4_a0.05']['gamma']:.4f} at a = 0.05 m, "
        f"{f['dp0.02_l4_a0.05_shift']['gamma']:.4f} with shifting."]


def render(ctx: Context) -> list[str]:
    s = ctx.scenario.extra
    d, k = s["depth"], s["wavenumber"]
    omega0 = math.sqrt(G * k * math.tanh(k * d))
    rows, fits, c0 = [], {}, None
    for spec in ctx.scenario.runs:
        a = spec.case["args"]
        run, done = ctx.load(spec.name), ctx.done(spec.name)
        cells = [spec.name, f"{a['dp']}", f"{a['length']:g}", f"{a['alpha']}", f"{a['a']}", f"{a['shifting']:g}"]
        if run is None:
            rows.append(cells + [ctx.state(spec.name)] + [""] * 6)
            continue
        try:
            r = fits[spec.name] = fit(run, a["a"], s["fit_from"], omega0)
        except (RuntimeError, ValueError) as why:  # curve_fit found no optimum
            rows.append(cells + [str(run.log.fluid), f"{done.wall:.0f}", f"fit failed: {why}"] + [""] * 4)
            continue
        c0 = c0 or _sound_speed(run)
        rows.append(cells + [str(run.log.fluid), f"{done.wall:.0f}", f"{r['amp']:.4f}",
                             f"{r['gamma']:.4f} ± {r['gamma_err']:.4f}", f"{r['omega']:.4f}",
                             f"{r['omega'] / omega0:.4f}", f"{r['resid']:.3f}"])
    head = ["run", "dp [m]", "l [m]", "α", "a [m]", "shifting", "fluid particles", "wall [s]", "A [m]", "γ [1/s]",
            "ω [1/s]", "ω / linear theory", "RMS fit residual / a"]
    lines = header(ctx) + [__doc__.split("\n\n", 1)[1].replace("\n", " "), "",
                           f"Linear theory: ω = {omega0:.4f} 1/s (k = {k:.4f} 1/m, d = {d} m). Wall times: one thread per run, "
                           f"{ctx.scenario.jobs} runs at a time: not a speed measurement.", ""]
    lines += table(head, rows)
    if len(fits) == len(ctx.scenario.runs) and c0:
        lines += ["", "## Findings", ""] + findings(fits, omega0, c0, k, s["flume_transit"])
    return lines


def _sound_speed(run) -> float | None:
    """c0 [m/s] from the client's case line ("c0 = 39.62 m/s")."""
    m = re.search(r"c0 = ([0-9.]+) m/s", (run.path / "client.log").read_text(errors="replace"))
    return float(m.group(1)) if m else None
