"""The figures of `report`: gauges against target, K_D along the domain, body motions, the
fluid count. Each writes one PNG and returns its path."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from validation import io, targets
from validation.rundata import Run


def pyplot():
    """matplotlib.pyplot on the Agg back end (no display needed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    pyplot().close(fig)
    return path


def gauges(run: Run, path: Path) -> Path:
    """One panel per gauge: eta against the target (coupled), or each gauge column (stand-alone)."""
    plt = pyplot()
    if run.coupled:
        names = run.gauge_names
        fig, axes = plt.subplots(len(names), 1, figsize=(9, 1.8 * len(names) + 0.6), sharex=True, squeeze=False)
        for ax, g in zip(axes[:, 0], names):
            t, eta, target = run.series(g)
            ax.plot(t, target, color="0.4", lw=1.0, ls="--", label="target (broker's source)")
            ax.plot(t, eta, color="C0", lw=1.0, label="SPH")
            if run.period:
                ax.axvline(run.arrival(g), color="C3", ls=":", lw=1.0,
                           label="the wave's arrival (the broker's live checks start here)")
            ax.set_ylabel(f"{g}\nx = {run.positions.get(g, float('nan')):.2f} m\nη [m]", fontsize=8)
            ax.grid(alpha=0.3)
        axes[0, 0].legend(fontsize=8, loc="upper left")
    else:
        cols = [c for c in run.gauges.names() if c != "t"]
        fig, axes = plt.subplots(len(cols), 1, figsize=(9, 1.8 * len(cols) + 0.6), sharex=True, squeeze=False)
        for ax, c in zip(axes[:, 0], cols):
            ax.plot(run.gauges["t"], run.gauges[c], lw=1.0)
            unit = run.gauges.units.get(c)
            ax.set_ylabel(c + (f" [{unit}]" if unit else ""), fontsize=8)
            ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    return save(fig, path)


def kd_along_x(run: Run, wins, decays, path: Path) -> Path:
    """K_D against x for each window, the target band, and each window's decay fit."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.2))
    ax.axhspan(targets.K_D.low, targets.K_D.high, color="C2", alpha=0.15, label=f"target {targets.K_D.text}")
    names = sorted(wins[0].k_d, key=run.positions.get)
    x = np.array([run.positions[g] for g in names])
    for j, (w, d) in enumerate(zip(wins, decays)):
        kd = [w.k_d[g] for g in names]
        ax.plot(x, kd, "o-", color=f"C{j % 10}", label=f"{w.t0:.1f}-{w.t1:.1f} s (μ = {d.mu:.3f} 1/m)")
        if np.isfinite(d.mu):
            xf = np.linspace(x.min(), x.max(), 50)
            ax.plot(xf, d.h0 * np.exp(-d.mu * xf), ":", color=f"C{j % 10}", lw=0.8)
    for xi, g in zip(x, names):
        ax.annotate(g, (xi, ax.get_ylim()[0]), fontsize=7, ha="center", va="bottom", color="0.4")
    ax.set_xlabel("x [m] (inlet threshold at the left)")
    ax.set_ylabel("K_D = H measured / H target")
    ax.set_title("Wave height along the domain, per window (dotted: H0 exp(−μx) fit)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return save(fig, path)


def bodies(run_dir: Path, path: Path) -> Path:
    """Surge, heave (from the start) and pitch of every body file of the run."""
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for f in io.body_files(run_dir):
        b = io.read_table(f)
        label = f.stem
        axes[0].plot(b["t"], b["x"] - b["x"][0], label=label)
        axes[1].plot(b["t"], b["z"] - b["z"][0], label=label)
        axes[2].plot(b["t"], b["theta_deg"], label=label)
    for ax, lab in zip(axes, ("surge x − x(0) [m]", "heave z − z(0) [m]", "pitch [°]")):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("t [s]")
    return save(fig, path)


def fluid(run: Run, path: Path) -> Path:
    """The fluid particle count against the start [%], with the ±1 % target band."""
    plt = pyplot()
    d = run.diagnostics
    fig, ax = plt.subplots(figsize=(8, 3))
    ax.axhspan(100 * targets.FLUID_COUNT.low, 100 * targets.FLUID_COUNT.high, color="C2", alpha=0.15,
               label=f"target {targets.FLUID_COUNT.text}")
    ax.plot(d["t"], 100 * (d["fluid"] / d["fluid"][0] - 1), color="C0", label="fluid particles")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("count − start [%]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return save(fig, path)
