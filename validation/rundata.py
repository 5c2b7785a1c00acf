"""A finished run directory of sph_client, loaded once: its gauges, diagnostics, case, the wave
source of a coupled run, and the gauges' positions.

Coupled runs: gauges.csv holds t_wg and eta_<g>, target_<g> per gauge (WG_in, WG_out, G1, ...);
the positions come from broker.h5 (the gauge_x the client sent at hello, in the CSV's order),
else from the client log's connect line, else from the case file. The source (period T [s],
height H [m], wavelength [m], ramp) comes from broker.h5's session attribute, else the log.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from validation import io, wave_theory

DEFAULT_GAUGE_OFFSET_DEPTHS = 0.4  # the solver's default WG offset: 0.4 depth from the zones


@dataclass
class Run:
    path: Path
    gauges: io.Table | None
    diagnostics: io.Table | None
    case: dict
    log: io.ClientLog
    session: io.BrokerSession | None = None
    source: dict = field(default_factory=dict)
    positions: dict[str, float] = field(default_factory=dict)
    arrivals: dict[str, float] = field(default_factory=dict)  # the broker's, from broker.log

    @property
    def coupled(self) -> bool:
        return self.gauges is not None and "t_wg" in self.gauges

    @property
    def gauge_names(self) -> list[str]:
        return io.coupled_gauge_names(self.gauges) if self.coupled else []

    @property
    def period(self) -> float | None:
        return self.source.get("T") or self.source.get("Tp")

    @property
    def height(self) -> float | None:
        return self.source.get("H") or self.source.get("Hs")

    @property
    def depth(self) -> float:
        return self.source.get("depth") or self.case.get("coupling", {}).get("depth", math.nan)

    @property
    def dp(self) -> float:
        return float(self.case.get("dp", math.nan))

    @property
    def wavelength(self) -> float | None:
        if "wavelength" in self.source:
            return self.source["wavelength"]
        return 2 * math.pi / wave_theory.wavenumber(self.period, self.depth) if self.period else None

    def arrival(self, gauge: str) -> float:
        """When the source's wave has reached `gauge` [s]: as the broker logged it (broker.log),
        else by the broker's rule for an analytic source (server/wave_arrival.hpp): the end of
        the ramp plus the distance from the inlet at the linear group velocity, plus one period."""
        if gauge in self.arrivals:
            return self.arrivals[gauge]
        ramp = self.source["ramp"] if "ramp" in self.source else self.source.get("ramp_periods", 2.0) * self.period
        inlet = self.case.get("coupling", {}).get("inlet_x", 0.0)
        dist = max(0.0, self.positions[gauge] - inlet)
        return ramp + dist / wave_theory.group_velocity(self.period, self.depth) + self.period

    def series(self, gauge: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """t_wg [s], eta [m] and target [m] of a coupled gauge (rows with a finite t_wg)."""
        t = self.gauges["t_wg"]
        keep = np.isfinite(t)
        return t[keep], self.gauges["eta_" + gauge][keep], self.gauges["target_" + gauge][keep]


def _positions_from_log(text: str) -> list[float]:
    m = re.search(r"gauges at \[([^\]]*)\]", text)
    return [float(v) for v in m.group(1).split(",") if v.strip()] if m else []


def _arrivals_from_log(text: str) -> list[float]:
    m = re.search(r"from the wave's arrival: t = \[([^\]]*)\]", text)
    return [float(v) for v in m.group(1).split(",") if v.strip()] if m else []


def _positions_from_case(case: dict) -> list[float]:
    k = case["coupling"]
    dp = case["dp"]
    if "gauge_offset" in k:
        off = k["gauge_offset"]
    elif "gauge_offset_dp" in k:
        off = k["gauge_offset_dp"] * dp
    else:
        off = DEFAULT_GAUGE_OFFSET_DEPTHS * k["depth"]
    return [k.get("inlet_x", 0.0) + off, k["outlet_x"] - off] + list(k.get("gauges_x", []))


def load(path) -> Run:
    """The run in directory `path` (what of it exists: a stand-alone run has no broker.h5)."""
    d = Path(path)
    run = Run(d, io.gauges(d) if (d / "gauges.csv").exists() else None,
              io.diagnostics(d) if (d / "diagnostics.csv").exists() else None,
              io.case(d) if (d / "case.json").exists() else {},
              io.client_log(d / "client.log") if (d / "client.log").exists() else io.ClientLog())
    if (d / "broker.h5").exists():
        sessions = io.broker_record(d / "broker.h5")
        run.session = sessions[-1] if sessions else None
    if run.session is not None:
        run.source = run.session.json_attr("source")
    elif run.log.source:
        run.source = run.log.source
    if run.coupled:
        xs = []
        if run.session is not None and "gauge_x" in run.session.data:
            xs = list(run.session.data["gauge_x"])
        elif (d / "client.log").exists():
            xs = _positions_from_log((d / "client.log").read_text(errors="replace"))
        if not xs and run.case:
            xs = _positions_from_case(run.case)
        run.positions = dict(zip(run.gauge_names, map(float, xs)))
        if (d / "broker.log").exists():
            run.arrivals = dict(zip(run.gauge_names, _arrivals_from_log((d / "broker.log").read_text(errors="replace"))))
    return run
