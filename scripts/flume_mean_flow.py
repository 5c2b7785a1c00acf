#!/usr/bin/env python3
"""The mean flow in the coupled flume, from its particle snapshots: does a current or a
circulation build up between the open boundaries while the wave decays along the domain?
(open-boundary issue; docs/validation/flume_decomposition.md)

Per wave period n (the snapshots in [nT, (n+1)T), 24 of them with flume_validation.py's *_vtk
modes), from the fluid particles between the inlet and outlet thresholds (x = 0 ... L):
  Q(x)      time-mean volume flux per unit width [m^2/s] in bins 0.25 m wide:
            sum of u_i V_i over the bin's particles / bin width, V_i = m_i / rho_0,
            against the source's Q = ubar2 d (Fenton's depth-mean mass-transport velocity);
  u_E(x, z) Eulerian mean horizontal velocity in cells 0.25 m x 0.04 m below the trough
            (z < d - trough), the mean over snapshots of the cell's particle mean,
            against the source's ubar1 (irrotational theory: the same at every depth);
  level     the period-mean water level from the bin's volume (mass check);
and over periods 9-11, near the inlet (x = -0.1 ... 0.5 m, the buffer included), the mean u and
w of the fluid and buffer particles in cells 0.05 m x 0.04 m (inlet_table).

Usage: /usr/bin/python3 scripts/flume_mean_flow.py REPORT RUN_DIR [RUN_DIR ...]
  e.g. after FLUME_PERIODS=16 FLUME_THREADS=1 scripts/flume_validation.py OUT long_delay_out_line_vtk
  (about 9 min) and FLUME_PERIODS=14 scripts/flume_validation.py OUT fine_dwg16_line_vtk (44 min,
  2 threads): flume_mean_flow.py docs/validation/flume_mean_flow OUT/long_delay_out_line_vtk
  OUT/fine_dwg16_line_vtk
  writes REPORT.md (one table per run) and REPORT.png (u_E profiles at x = 1, 2, 3 m)
  RUN_DIR: a flume_validation.py run with particles_*.vtu (e.g. long_delay_out_line_vtk);
  its client.log gives the source's ubar1, ubar2 and trough. Needs python3-numpy, -matplotlib.
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from flume_validation import read_vtu, snapshots, source_description  # noqa: E402

T, RHO0 = 1.2, 1000.0
DX, DZ = 0.25, 0.04
PROFILE_X = (1.0, 2.0, 3.0)  # left edges of the bins whose u_E profiles are drawn


def source_of(run_dir):
    """ubar1, ubar2, trough, depth [m/s, m/s, m, m] of the run's wave source."""
    s = source_description(run_dir)
    return s["ubar1"], s["ubar2"], -s["trough"], s["depth"]


def period_means(run_dir):
    """{period n: (Q per x bin, u_E per (x bin, z bin), level per x bin)} and the bin edges."""
    case = json.load(open(os.path.join(run_dir, "case.json")))
    length = case["coupling"]["outlet_x"] - case["coupling"]["inlet_x"]
    x0 = case["coupling"]["inlet_x"]
    _, _, trough, depth = source_of(run_dir)
    nx = int(round(length / DX))
    nz = int((depth - trough) // DZ)
    sums = {}
    for t, path in snapshots(run_dir):
        _, a = read_vtu(path)
        n = int(np.floor(t / T + 1e-9))
        fluid = a["kind"] == 0
        x, z = a["Points"][fluid, 0] - x0, a["Points"][fluid, 2]
        u, vol = a["velocity"][fluid, 0], a["mass"][fluid] / RHO0
        inside = (x >= 0) & (x < length)
        ix = (x[inside] // DX).astype(int)
        q = np.bincount(ix, weights=u[inside] * vol[inside], minlength=nx) / DX
        lev = np.bincount(ix, weights=vol[inside], minlength=nx) / DX - depth
        low = inside & (z >= 0) & (z < nz * DZ)
        cell = (x[low] // DX).astype(int) * nz + (z[low] // DZ).astype(int)
        cnt = np.bincount(cell, minlength=nx * nz)
        usum = np.bincount(cell, weights=u[low], minlength=nx * nz)
        ue = np.where(cnt > 0, usum / np.maximum(cnt, 1), np.nan).reshape(nx, nz)
        s = sums.setdefault(n, [0, np.zeros(nx), np.zeros((nx, nz)), np.zeros(nx)])
        s[0] += 1
        s[1] += q
        s[2] += ue
        s[3] += lev
    out = {n: (s[1] / s[0], s[2] / s[0], s[3] / s[0]) for n, s in sums.items() if s[0] >= 12}
    return out, nx, nz


def inlet_field(run_dir, t0, t1, dx=0.05, x_lo=-0.1, x_hi=0.5, dz=DZ, z_hi=0.44):
    """Mean u and w [m/s] over t0 <= t < t1 of the fluid and inlet-buffer particles in cells
    dx x dz from x_lo to x_hi (the threshold at 0): the sum over snapshots of the cell's
    particles' velocities over their count (particle-weighted, so a cell the surface leaves
    counts only while it is wet), and the number of snapshots."""
    nx, nz = int(round((x_hi - x_lo) / dx)), int(round(z_hi / dz))
    u, w, cnt, snaps = np.zeros((nx, nz)), np.zeros((nx, nz)), np.zeros((nx, nz)), 0
    for t, path in snapshots(run_dir):
        if not t0 - 1e-9 <= t < t1 - 1e-9:
            continue  # not read: the window is a few periods of the run
        _, a = read_vtu(path)
        snaps += 1
        x, z, k = a["Points"][:, 0], a["Points"][:, 2], a["kind"]
        m = ((k == 0) | (k == 2)) & (x >= x_lo) & (x < x_hi) & (z >= 0) & (z < z_hi)
        cell = (((x[m] - x_lo) // dx).astype(int), (z[m] // dz).astype(int))
        np.add.at(u, cell, a["velocity"][m, 0])
        np.add.at(w, cell, a["velocity"][m, 2])
        np.add.at(cnt, cell, 1)
    return u / np.maximum(cnt, 1), w / np.maximum(cnt, 1), snaps, (nx, nz, dx, x_lo, dz)


def inlet_table(run_dir, t0, t1):
    u, w, snaps, (nx, nz, dx, x_lo, dz) = inlet_field(run_dir, t0, t1)
    xs = [x_lo + (i + 0.5) * dx for i in range(nx)]
    head = " | ".join(f"{x:+.3f}" for x in xs)
    rows = [f"Mean u / w [mm/s] of fluid and inlet-buffer particles near the inlet, t = {t0:.1f} … "
            f"{t1:.1f} s ({snaps} snapshots), cells {dx} m × {dz} m (particle-weighted: a cell above "
            "the trough counts while wet); columns: cell centres x [m], the threshold at 0 "
            "(buffer x < 0).", "", f"| z [m] | {head} |", "|---:|" + "---:|" * nx]
    for j in range(nz - 1, -1, -1):
        rows.append(f"| {(j + 0.5) * dz:.2f} | " + " | ".join(
            f"{1e3 * u[i, j]:.0f} / {1e3 * w[i, j]:.0f}" for i in range(nx)) + " |")
    return rows + [""]


def report(prefix, run_dirs):
    parts = ["# The mean flow in the coupled flume", "",
             f"Generated by `scripts/flume_mean_flow.py {prefix} " + " ".join(
                 os.path.basename(d.rstrip("/")) for d in run_dirs) + "` from particle snapshots "
             "every T/24 (flume_validation.py `*_vtk` modes). Per wave period n (t = (n−1)T … nT): "
             f"Q, the time-mean volume flux per unit width in {DX} m bins of the fluid between the "
             "thresholds, as a fraction of the source's Q = ū₂ d; u_E, the Eulerian mean horizontal "
             f"velocity in {DX} m × {DZ} m cells below the trough (period mean of the cell's particle "
             "mean), at the bed (z 0–0.04 m), mid-depth (0.16–0.20 m) and the highest cell under the "
             "trough, in mm/s, against the source's ū₁ (irrotational: the same at every depth); "
             "level, the period-mean water level from the bins' volume [mm], mean over the domain. "
             "Each section is one run, named by its flume_validation.py mode (run with "
             "FLUME_PERIODS set to the table's last period).", ""]
    fig_data = {}
    for d in run_dirs:
        name = os.path.basename(d.rstrip("/"))
        ubar1, ubar2, trough, depth = source_of(d)
        q_theory = ubar2 * depth
        means, nx, nz = period_means(d)
        xc = (np.arange(nx) + 0.5) * DX
        cols = [k for k in range(nx)
                if min(abs(xc[k] - c) for c in (0.375, 1.125, 2.125, 3.125, 3.625)) < 1e-9]
        mid = int(np.argmin(abs(xc - 2.125)))
        parts += [f"## {name}", "",
                  f"Source: ū₁ = {1e3 * ubar1:.1f} mm/s, ū₂ = {1e3 * ubar2:.1f} mm/s, "
                  f"Q = ū₂ d = {1e3 * q_theory:.2f} l/s per m, trough {1e3 * trough:.1f} mm below "
                  "the still level.", ""]
        qname = "Q [l/s/m]" if abs(q_theory) < 1e-9 else "Q / ū₂d"
        qhead = " | ".join(f"{qname} at {xc[k]:.3f} m" for k in cols)
        parts += [f"| period | {qhead} | u_E bed | u_E mid | u_E top | level [mm] |",
                  "|---:|" + "---:|" * (len(cols) + 4)]
        for n in sorted(means):
            q, ue, lev = means[n]
            qs = [q[k] / q_theory if abs(q_theory) > 1e-9 else 1e3 * q[k] for k in cols]
            prof = ue[mid]
            parts.append(f"| {n + 1} | " + " | ".join(f"{v:.2f}" for v in qs) +
                         f" | {1e3 * prof[0]:.1f} | {1e3 * prof[4]:.1f} | {1e3 * prof[nz - 1]:.1f} | "
                         f"{1e3 * lev.mean():.1f} |")
        parts.append("")
        if max(means) >= 10:  # periods 9-11: the circulation forming at the inlet
            parts += inlet_table(d, 8 * T, 11 * T)
        fig_data[name] = (means, xc, nz, ubar1)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(fig_data), len(PROFILE_X), figsize=(4 * len(PROFILE_X), 3.4 * len(fig_data)),
                             squeeze=False, sharey=True)
    for row, (name, (means, xc, nz, ubar1)) in enumerate(fig_data.items()):
        zc = (np.arange(nz) + 0.5) * DZ
        periods = sorted(means)
        shown = [n for n in periods if (n + 1) % 4 == 0] or periods
        for col, x in enumerate(PROFILE_X):
            ax = axes[row][col]
            k = int(np.argmin(abs(xc - (x + DX / 2))))
            for n in shown:
                ax.plot(1e3 * means[n][1][k], zc, marker="o", ms=3, label=f"period {n + 1}")
            ax.axvline(1e3 * ubar1, color="k", lw=0.8, ls="--", label="source ū₁")
            ax.set_title(f"{name}: x = {xc[k] - DX / 2:.2f}–{xc[k] + DX / 2:.2f} m", fontsize=9)
            ax.set_xlabel("Eulerian mean u [mm/s]")
            if col == 0:
                ax.set_ylabel("z [m]")
            ax.grid(alpha=0.3)
        axes[row][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=110)
    with open(prefix + ".md", "w") as f:
        f.write("\n".join(parts) + "\n")
    print("\n".join(parts))


if __name__ == "__main__":
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    report(sys.argv[1], sys.argv[2:])
