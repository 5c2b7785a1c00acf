"""Readers for what a run leaves and for the measured data in ../shared/data.

Run outputs (docs/case_files.md, docs/recording.md):
  gauges.csv, diagnostics.csv, body.csv   CSV tables; a header may carry a unit suffix
                                          "name [unit]" (or "name (unit)"): `Table` keeps the
                                          bare name as the column key and the unit beside it
  run.h5                                  /gauges, /diagnostics, /body_<name>: 2-D datasets whose
                                          "columns" attribute names the columns (comma-separated)
  broker.h5                               one group per session (`BrokerSession`)
  client.log                              the client's log: the connect line with the source's
                                          description, the done line, the particle counts
Measured data (read where it lives, never copied; DESIGN.md "Validation data"):
  ren2015_floatingbox/ren2015_box_motion_exp.csv, ciemito_wavemaker2d/*.
"""
from __future__ import annotations

import csv
import json
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from validation import paths

_UNIT = re.compile(r"^\s*(.*?)\s*[\[(]\s*([^\])]*?)\s*[\])]\s*$")


def split_unit(header: str) -> tuple[str, str | None]:
    """'eta_G1 [m]' -> ('eta_G1', 'm'); 'time (s)' -> ('time', 's'); 't' -> ('t', None)."""
    m = _UNIT.match(header)
    if m and m.group(1):
        return m.group(1), m.group(2) or None
    return header.strip(), None


@dataclass
class Table:
    """Columns of floats by bare name, with each column's unit (None when the header had none)."""
    columns: dict[str, np.ndarray]
    units: dict[str, str | None] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.columns

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def names(self) -> list[str]:
        return list(self.columns)

    def select(self, mask: np.ndarray) -> "Table":
        """The rows where mask is true."""
        return Table({k: v[mask] for k, v in self.columns.items()}, dict(self.units))


def table_from_rows(header: list[str], rows: list[list[float]]) -> Table:
    names, units = zip(*(split_unit(h) for h in header)) if header else ((), ())
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return Table({n: data[:, j] for j, n in enumerate(names)}, dict(zip(names, units)))


def read_table(path: str | os.PathLike, delimiter: str = ",") -> Table:
    """A CSV (or other delimited) table with one header line; "nan" and empty cells read as
    NaN (`wavebroker sample` leaves a level above the surface empty)."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f, delimiter=delimiter) if r]
    if not rows:
        raise ValueError(f"{path}: empty table")
    header, body = rows[0], rows[1:]
    try:
        values = [[float(c) if c.strip() else math.nan for c in r] for r in body]
    except ValueError as e:
        raise ValueError(f"{path}: a cell is not a number ({e})") from None
    bad = [i + 2 for i, r in enumerate(values) if len(r) != len(header)]
    if bad:
        raise ValueError(f"{path}: line {bad[0]} has not {len(header)} cells")
    return table_from_rows(header, values)


def read_h5_table(path: str | os.PathLike, dataset: str) -> Table:
    """A 2-D dataset of run.h5 whose "columns" attribute names its columns."""
    import h5py
    with h5py.File(path, "r") as f:
        d = f[dataset]
        header = _text(d.attrs["columns"]).split(",")
        return table_from_rows(header, d[:].tolist())


def _text(value) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


def coupled_gauge_names(table: Table) -> list[str]:
    """The gauges of a coupled run's gauges.csv: each name with both eta_<g> and target_<g>."""
    return [n[4:] for n in table.names() if n.startswith("eta_") and "target_" + n[4:] in table]


def gauges(run_dir) -> Table:
    return read_table(Path(run_dir) / "gauges.csv")


def diagnostics(run_dir) -> Table:
    return read_table(Path(run_dir) / "diagnostics.csv")


def body(run_dir, name: str | None = None) -> Table:
    """body.csv (the first body) or body_<name>.csv."""
    return read_table(Path(run_dir) / ("body.csv" if name is None else f"body_{name}.csv"))


def body_files(run_dir) -> list[Path]:
    d = Path(run_dir)
    return sorted(p for p in d.glob("body*.csv"))


def case(run_dir) -> dict:
    """The case file the run used (runner.py writes it as case.json)."""
    with open(Path(run_dir) / "case.json") as f:
        return json.load(f)


@dataclass
class BrokerSession:
    """One /session_NNNNNN group of broker.h5 (docs/recording.md), read into memory."""
    name: str
    attrs: dict
    data: dict[str, np.ndarray]
    checks: dict[str, np.ndarray]
    checks_attrs: dict
    events: list[str]

    def json_attr(self, key: str) -> dict:
        """A JSON attribute (scene, source, absorption) as a dict; {} when absent."""
        return json.loads(self.attrs[key]) if key in self.attrs else {}


def broker_record(path) -> list[BrokerSession]:
    """Every session of a broker record, in session order."""
    import h5py
    out = []
    with h5py.File(path, "r") as f:
        for name in sorted(k for k in f if k.startswith("session_")):
            g = f[name]
            # The per-step columns and fixed vectors; "events" and the hello's JSON text are text.
            data = {k: g[k][:] for k in g
                    if isinstance(g[k], h5py.Dataset) and k not in ("events", "hello")}
            checks, checks_attrs = {}, {}
            if "checks" in g:
                checks = {k: g["checks"][k][:] for k in g["checks"]}
                checks_attrs = {k: _plain(v) for k, v in g["checks"].attrs.items()}
            events = [_text(e) for e in g["events"][:]] if "events" in g else []
            attrs = {k: _plain(v) for k, v in g.attrs.items()}
            if "hello" in g:
                attrs["hello"] = _text(g["hello"][()])
            out.append(BrokerSession(name, attrs, data, checks, checks_attrs, events))
    return out


def _plain(value):
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.generic):
        return value.item()
    return value


@dataclass
class ClientLog:
    """Figures from the client's log (sph_client's info lines)."""
    source: dict | None = None      # the source description of the coupled session
    t_end: float | None = None      # [s] reached ("done:" line)
    steps: int | None = None
    wall: float | None = None       # [s] the client's own wall time
    fluid: int | None = None        # particles at the start ("case" line)
    walls: int | None = None
    bodies: int | None = None
    buffer: int | None = None       # open-boundary buffer particles at the start
    largest_count: int | None = None  # largest particle count of the progress lines

    @property
    def particles(self) -> int | None:
        """All particles at the start (fluid, walls, bodies, buffers)."""
        if self.fluid is None:
            return None
        return self.fluid + (self.walls or 0) + (self.bodies or 0) + (self.buffer or 0)


def client_log(path) -> ClientLog:
    text = Path(path).read_text(errors="replace")
    log = ClientLog()
    m = re.search(r"coupled: session .*? source (\{)", text)
    if m:
        log.source = json.JSONDecoder().raw_decode(text, m.start(1))[0]
    m = re.search(r"done: t = ([0-9.]+) s in (\d+) steps, ([0-9.]+) s wall", text)
    if m:
        log.t_end, log.steps, log.wall = float(m.group(1)), int(m.group(2)), float(m.group(3))
    m = re.search(r"(\d+) fluid \+ (\d+) wall(?: \+ (\d+) body)?", text)
    if m:
        log.fluid, log.walls = int(m.group(1)), int(m.group(2))
        log.bodies = int(m.group(3)) if m.group(3) else 0
    m = re.search(r"open boundaries: (\d+) inlet \+ outlet buffer particles", text)
    if m:
        log.buffer = int(m.group(1))
    counts = [int(c) for c in re.findall(r"M particle-steps/s, (\d+) particles", text)]
    if counts:
        log.largest_count = max(counts)
    return log


@dataclass
class BoxMotion:
    """Ren et al. (2015)'s measured floating-box motion: t [s], surge and heave [m], pitch
    [deg, anticlockwise in the x-z plane seen from +y, as body.csv's theta_deg]."""
    t: np.ndarray
    surge: np.ndarray
    heave: np.ndarray
    pitch: np.ndarray


def ren2015(data_dir=None) -> BoxMotion:
    """ren2015_floatingbox/ren2015_box_motion_exp.csv (header "time (s),surge_exp,heave_exp,
    roll_exp"; its "roll" is the pitch about y of the 2-D box)."""
    path = Path(data_dir or paths.data()) / "ren2015_floatingbox" / "ren2015_box_motion_exp.csv"
    t = read_table(path)
    return BoxMotion(t["time"], t["surge_exp"], t["heave_exp"], t["roll_exp"])


def ciemito(data_dir=None) -> Table:
    """ciemito_wavemaker2d/EXP_CaseWavemaker2D_CIEMito.txt: time_EXP [s], PISTON_MOTION [m],
    WG1_EXP, WG2_EXP, WG3_EXP [m] (gauges at x = 1.38, 2.83, 4.12 m; piston at x = 1.0 m;
    still water 0.31 m). Whitespace-separated, one header line."""
    path = Path(data_dir or paths.data()) / "ciemito_wavemaker2d" / "EXP_CaseWavemaker2D_CIEMito.txt"
    lines = [ln.split() for ln in path.read_text().splitlines() if ln.strip()]
    return table_from_rows(lines[0], [[float(c) for c in r] for r in lines[1:]])


def ciemito_piston(data_dir=None) -> Table:
    """ciemito_wavemaker2d/CaseWavemaker2D_Piston_Movement.dat: t [s], paddle x [m], and a
    third column DualSPHysics reads as a factor (1 throughout); no header."""
    path = Path(data_dir or paths.data()) / "ciemito_wavemaker2d" / "CaseWavemaker2D_Piston_Movement.dat"
    rows = [[float(c) for c in ln.split()] for ln in path.read_text().splitlines() if ln.strip()]
    return table_from_rows(["t [s]", "x [m]", "factor"], rows)


def fnpf_record(path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """An FNPF source's surface record ("record" in its spec): x [m] (n_x), t [s] (n_t) and
    eta [m] (n_t x n_x)."""
    import h5py
    with h5py.File(path, "r") as f:
        return f["x"][:], f["t"][:], f["eta"][:]


_VTK_TYPES = {"Float64": "<f8", "Float32": "<f4", "UInt8": "u1", "Int64": "<i8", "Int32": "<i4", "UInt64": "<u8"}


def read_vtu(path) -> tuple[float, dict[str, np.ndarray]]:
    """Time [s] and point arrays of one of the client's VTK files (raw appended data, each
    block a UInt64 byte count then the values; multi-component arrays as n x components)."""
    blob = Path(path).read_bytes()
    head = blob[:blob.index(b"<AppendedData")].decode()
    start = blob.index(b"_", blob.index(b"<AppendedData")) + 1
    out = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="(\w+)"(?: NumberOfComponents="(\d+)")?[^>]*'
                         r'format="appended" offset="(\d+)"', head):
        typ, name, nc, off = m.group(1), m.group(2), int(m.group(3) or 1), int(m.group(4))
        n = int.from_bytes(blob[start + off:start + off + 8], "little")
        a = np.frombuffer(blob[start + off + 8:start + off + 8 + n], dtype=_VTK_TYPES[typ])
        out[name] = a.reshape(-1, nc) if nc > 1 else a
    t = float(re.search(r'Name="TimeValue"[^>]*>([^<]+)<', head).group(1))
    return t, out


def snapshot_near(run_dir, t: float) -> tuple[float, dict[str, np.ndarray]] | None:
    """The run's particle snapshot (particles_*.vtu) nearest to time t, or None without any."""
    best = None
    for p in sorted(Path(run_dir).glob("particles_*.vtu")):
        snap = read_vtu(p)
        if best is None or abs(snap[0] - t) < abs(best[0] - t):
            best = snap
    return best
