#!/usr/bin/env python3
"""Instantaneous free-surface profiles of FNPF and SPH, one-way against two-way (the paper's
figure 10), from two runs of scripts/speed_vs_accuracy.py (or any coupled runs whose fnpf source
recorded its surface: spec key "record").

Usage: /usr/bin/python3 scripts/two_way_profiles.py ONE_WAY_DIR TWO_WAY_DIR [--t 15] [--out PNG]
  each DIR holds fnpf_eta.h5 (the FNPF surface, /t and /eta), case.json and particles_*.vtu
  (a VTK snapshot at the time asked for; the runs write one every 5 s)
The SPH surface is the top of the highest fluid particle (its z + dp/2) in bins of 2 dp along x;
the mask of the two-way case is shaded. Prints the RMS difference between the two-way FNPF and SPH
surfaces outside the mask, and between the one-way and two-way FNPF surfaces downstream of the SPH
domain. Needs python3-numpy, python3-matplotlib, python3-h5py.
"""
import argparse
import json
import os
import re
import struct

import h5py
import numpy as np


def fnpf_at(run_dir, t):
    with h5py.File(os.path.join(run_dir, "fnpf_eta.h5"), "r") as f:
        times = f["t"][:]
        k = int(np.argmin(np.abs(times - t)))
        return f["x"][:], f["eta"][k, :], float(times[k])


def vtu_arrays(path, names):
    raw = open(path, "rb").read()
    start = raw.index(b"<AppendedData")
    base = raw.index(b"_", start) + 1
    out = {}
    for name in names:
        m = re.search(rb'<DataArray type="(\w+)" Name="' + name.encode() + rb'"[^>]*offset="(\d+)"', raw)
        dtype = {b"Float64": "<f8", b"UInt8": "u1"}[m.group(1)]
        off = base + int(m.group(2))
        (nbytes,) = struct.unpack("<Q", raw[off:off + 8])
        out[name] = np.frombuffer(raw[off + 8:off + 8 + nbytes], dtype=dtype)
    t = float(re.search(rb'Name="TimeValue"[^>]*>([^<]+)<', raw).group(1))
    return out, t


def sph_surface(run_dir, t, dp, depth):
    snaps = sorted(f for f in os.listdir(run_dir) if f.startswith("particles_") and f.endswith(".vtu"))
    best = None
    for s in snaps:
        arrays, ts = vtu_arrays(os.path.join(run_dir, s), ["Points", "kind"])
        if best is None or abs(ts - t) < abs(best[1] - t):
            best = (arrays, ts)
    arrays, ts = best
    p = arrays["Points"].reshape(-1, 3)
    fluid = arrays["kind"] == 0
    x, z = p[fluid, 0], p[fluid, 2]
    edges = np.arange(x.min(), x.max() + 2 * dp, 2 * dp)
    idx = np.digitize(x, edges)
    xs, eta = [], []
    for k in range(1, len(edges)):
        sel = idx == k
        if sel.any():
            xs.append(0.5 * (edges[k - 1] + edges[k]))
            eta.append(z[sel].max() + 0.5 * dp - depth)
    return np.array(xs), np.array(eta), ts


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("one_way")
    ap.add_argument("two_way")
    ap.add_argument("--t", type=float, default=15.0)
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                                  "docs", "validation", "two_way_profiles.png"))
    a = ap.parse_args()
    case = json.load(open(os.path.join(a.two_way, "case.json")))
    dp, depth = case["dp"], case["coupling"]["depth"]
    mask = case["coupling"]["two_way"].get("mask")
    x1, e1, t1 = fnpf_at(a.one_way, a.t)
    x2, e2, t2 = fnpf_at(a.two_way, a.t)
    xs, es, ts = sph_surface(a.two_way, a.t, dp, depth)
    x_in, x_out = case["coupling"]["inlet_x"], case["coupling"]["outlet_x"]
    inside = (xs > x_in + 0.5) & (xs < x_out - 0.5)
    if mask:
        inside &= ~((xs >= mask[0]) & (xs <= mask[1]))
    diff_in = np.interp(xs[inside], x2, e2) - es[inside]
    down = (x1 > x_out) & (x1 < x_out + 4.0)
    print(f"t = {t2:.3f} s (FNPF), {ts:.3f} s (SPH snapshot)")
    print(f"two-way FNPF - SPH, inside the SPH domain outside the mask and the relaxation ends: "
          f"RMS {np.sqrt(np.mean(diff_in ** 2)):.4f} m, max {np.max(np.abs(diff_in)):.4f} m")
    print(f"two-way - one-way FNPF over {x_out:g}-{x_out + 4:g} m (downstream of the SPH domain): "
          f"RMS {np.sqrt(np.mean((e2[down] - e1[down]) ** 2)):.4f} m")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(11, 3.8))
    ax.plot(x1, e1, color="C0", lw=1.2, label="FNPF, one-way")
    ax.plot(x2, e2, color="C3", lw=1.2, label="FNPF, two-way")
    ax.plot(xs, es, ".", color="k", ms=2, label="SPH, two-way (top fluid particle)")
    if mask:
        ax.axvspan(mask[0], mask[1], color="0.85", label="mask (not coupled back)")
    ax.axvline(x_in, color="0.5", ls=":")
    ax.axvline(x_out, color="0.5", ls=":")
    ax.set_xlim(x1[0], x1[-1])
    ax.set_ylim(-0.09, 0.09)  # the SPH points under the box (its draft, -0.1 m and below) are cut off
    ax.set_xlabel("x [m] (SPH domain between the dotted lines)")
    ax.set_ylabel("η [m]")
    ax.set_title(f"Free surface at t = {t2:.2f} s: the floating box, FNPF and SPH, one-way against two-way")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=4, loc="lower left")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
