"""docs/results/flume_sweep.md + flume_sweep.png: the coupled flume at dp = 0.02 m, 10 periods,
one setting changed per run (validation/scenarios/flume_sweep.json): buffer layers n_l, gauge
distance d_WG, absorption off, the paper's viscosity, dp and domain length. Over the last
`last_periods` periods: K_D at the `kd_gauges` and the RMS eta error at `rms_gauge` over H.
The figures: K_D along the domain against n_l and against d_WG (the paper's figures 3, 4), and
speed against accuracy over dp and domain length."""
from __future__ import annotations

from validation import plots, targets
from validation.pages.common import Context, cell, header, last_periods, note_lines, table
from validation.pages.speed_vs_accuracy import pareto


def settings(run) -> list[str]:
    """dp, domain length, n_l, d_WG, absorption and alpha of a run, as cells."""
    c, k = run.case, run.case["coupling"]
    absorption = k.get("absorption", True)
    return [f"{c['dp']:g}", f"{k['outlet_x'] - k.get('inlet_x', 0.0):g}", str(k.get("layers", 8)),
            f"{run.positions['WG_in'] - k.get('inlet_x', 0.0):.2f}", "off" if absorption is False else "on",
            f"{c.get('physics', {}).get('viscosity_alpha', '(default)')}"]


def row(ctx: Context, spec) -> list[str]:
    run, done = ctx.load(spec.name), ctx.done(spec.name)
    m = spec.measure
    if run is None:
        return [spec.name, ctx.state(spec.name)] + [""] * (8 + len(m["kd_gauges"]))
    w = last_periods(run, m["last_periods"], m["kd_gauges"])
    lost = int(run.diagnostics["excluded"][-1])
    return [spec.name] + settings(run) + [str(run.log.fluid), str(lost), f"{done.wall:.0f}"] + \
        [cell(w.k_d[g]) for g in m["kd_gauges"]] + [cell(w.rms[m["rms_gauge"]])]


def figure(ctx: Context, path) -> bool:
    """K_D along x: n_l = 1 ... 16 (left), d_WG = 1 ... 16 dp (right). False when nothing ran."""
    groups = [("n_l", ["layers_1", "layers_2", "layers_4", "base", "layers_16"]),
              ("d_WG", ["dwg_1", "dwg_2", "dwg_4", "base", "dwg_16"])]
    plt = plots.pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    drawn = False
    for ax, (what, names) in zip(axes, groups):
        ax.axhspan(targets.K_D.low, targets.K_D.high, color="C2", alpha=0.15, label=f"target {targets.K_D.text}")
        for j, name in enumerate(names):
            run = ctx.load(name)
            if run is None:
                continue
            spec = ctx.scenario.run(name)
            w = last_periods(run, spec.measure["last_periods"], spec.measure["kd_gauges"])
            gs = sorted(w.k_d, key=run.positions.get)
            label = f"n_l = {run.case['coupling'].get('layers', 8)}" if what == "n_l" else \
                f"d_WG = {run.positions['WG_in'] / run.dp:g} dp"
            ax.plot([run.positions[g] for g in gs], [w.k_d[g] for g in gs], "o-", color=f"C{j}", label=label)
            drawn = True
        ax.set_xlabel("x [m]")
        ax.set_title(f"K_D along the domain against {what} (last 4 of 10 periods)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("K_D")
    if drawn:
        plots.save(fig, path)
    else:
        plt.close(fig)
    return drawn


def speed_chart(ctx: Context, path) -> bool:
    """Wall time per simulated second against the RMS error at L/2, for the dp x domain-length
    runs (and base), each labelled with its K_D spread; the Pareto front dashed. The issue-5
    chart: three or more dp, two domain lengths. False when none ran."""
    pts = []
    for spec in ctx.scenario.runs:
        run = ctx.load(spec.name)
        if run is None or not (spec.name.startswith("dp") or spec.name == "base"):
            continue
        m = spec.measure
        w = last_periods(run, m["last_periods"], m["kd_gauges"])
        kd = [w.k_d[g] for g in m["kd_gauges"]]
        length = run.case["coupling"]["outlet_x"] - run.case["coupling"].get("inlet_x", 0.0)
        pts.append((ctx.done(spec.name).wall / float(run.diagnostics["t"][-1]), w.rms[m["rms_gauge"]],
                    f"dp {run.dp:g}, {length:g} m\nK_D {min(kd):.2f}-{max(kd):.2f}"))
    if not pts:
        return False
    plt = plots.pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for x, y, label in pts:
        ax.plot(x, y, "o", color="C0")
        ax.annotate(label, (x, y), fontsize=7, xytext=(4, 4), textcoords="offset points")
    front = pareto([(x, y) for x, y, _ in pts])
    ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], "--", color="0.5", label="Pareto front")
    ax.set(xscale="log", xlabel=f"wall time per simulated second [s] (1 thread, {ctx.scenario.jobs} runs at a time)",
           ylabel="RMS η error at L/2 / H (last 4 periods)", title="Coupled empty flume: speed against accuracy")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    plots.save(fig, path)
    return True


def render(ctx: Context) -> list[str]:
    s = ctx.scenario
    m = s.runs[0].measure
    head = ["run", "dp [m]", "domain [m]", "n_l", "d_WG [m]", "absorption", "α", "fluid particles",
            "removed (left the domain)", "wall [s]"] + [f"K_D {g}" for g in m["kd_gauges"]] + \
        [f"RMS η {m['rms_gauge']} / H"]
    lines = header(ctx) + [f"K_D and RMS over the last {m['last_periods']} periods; wall times of single-thread runs, "
                           f"{s.jobs} at a time (comparable within the table only).", ""]
    lines += table(head, [row(ctx, r) for r in s.runs]) + [""] + note_lines(ctx)
    if figure(ctx, ctx.out / "flume_sweep.png"):
        lines += ["", "![K_D along the domain against n_l and d_WG](flume_sweep.png)"]
    if speed_chart(ctx, ctx.out / "flume_sweep_speed_accuracy.png"):
        lines += ["", "![Speed against accuracy over dp and domain length](flume_sweep_speed_accuracy.png)"]
    return lines
