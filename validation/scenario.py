"""Scenarios as data: validation/scenarios/<page>.json describes every run behind a page.

A scenario file:

  {"page": "flume", "title": "...", "jobs": 1,
   "defaults": {<run fields every run starts from>},
   "runs": [{"name": "fine_long", <run fields>}, ...]}

Run fields (all optional but `name` and `case`):
  case          an example case file relative to the repository ("examples/flume_2d/case.json"),
                or {"builder": NAME, "args": {...}} for a case made by validation/cases.py
  mode          "coupled" (a broker and the client; default when the case has a coupling
                section) or "standalone" (the client alone)
  flume_length  [m] the coupled domain's length: fluid box, bed and outlet (cases.flume_length)
  set           {"dotted.path": value}: keys set in the case ("time.t_end", "coupling.gauges_x",
                "geometry.fluid.0.upper"; list items by index); applied after flume_length
  unset         ["dotted.path", ...]: keys removed from the case
  threads       SPH threads (sph_client --threads) of the client (default 1)
  measure       what the page measures (windows, gauges; the page module documents its keys)
  quick         run fields merged over the run's own for `--quick` (a short smoke version)
  note          one line the page may quote

Physics is not set here: the examples and the solver's defaults carry the validated physics;
a scenario sets a physics key only where that key is the thing its page measures.
"""
from __future__ import annotations

import copy
import json
from dataclasses import dataclass, field
from pathlib import Path

from validation import paths

SCENARIO_DIR = Path(__file__).resolve().parent / "scenarios"
RUN_KEYS = {"name", "case", "mode", "flume_length", "set", "unset", "threads", "measure", "quick", "note"}


class ScenarioError(ValueError):
    """A scenario file that does not say what a run needs (names the file and the key)."""


@dataclass
class RunSpec:
    name: str
    case: str | dict
    mode: str | None = None
    flume_length: float | None = None
    set: dict = field(default_factory=dict)
    unset: list = field(default_factory=list)
    threads: int = 1
    measure: dict = field(default_factory=dict)
    note: str = ""


@dataclass
class Scenario:
    page: str
    title: str
    jobs: int
    runs: list[RunSpec]
    extra: dict          # the file's other top-level keys (page parameters)
    path: Path

    def run(self, name: str) -> RunSpec:
        for r in self.runs:
            if r.name == name:
                return r
        raise KeyError(f"{self.path.name}: no run named {name!r}")


def _merge(base: dict, over: dict) -> dict:
    """base with over's keys; the dicts under "set" and "measure" are merged key by key, and
    "quick" the same way."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        if k == "quick" and isinstance(v, dict):
            out[k] = _merge(out.get(k, {}), v)
        elif k in ("set", "measure") and isinstance(v, dict):
            out[k] = {**out.get(k, {}), **copy.deepcopy(v)}
        else:
            out[k] = copy.deepcopy(v)
    return out


def _run_spec(raw: dict, where: str, quick: bool) -> RunSpec:
    unknown = set(raw) - RUN_KEYS
    if unknown:
        raise ScenarioError(f"{where}: unknown keys {sorted(unknown)} (known: {sorted(RUN_KEYS)})")
    if quick and "quick" in raw:
        raw = _merge(raw, raw["quick"])
    raw = {k: v for k, v in raw.items() if k != "quick"}
    for key in ("name", "case"):
        if key not in raw:
            raise ScenarioError(f"{where}: '{key}' missing")
    if raw.get("mode") not in (None, "coupled", "standalone"):
        raise ScenarioError(f"{where}.mode: 'coupled' or 'standalone', not {raw['mode']!r}")
    return RunSpec(**raw)


def load(page: str, quick: bool = False) -> Scenario:
    """validation/scenarios/<page>.json; quick: each run with its "quick" fields applied."""
    path = SCENARIO_DIR / f"{page}.json"
    if not path.exists():
        raise ScenarioError(f"no scenario file {path} (known: {', '.join(pages())})")
    try:
        raw = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise ScenarioError(f"{path}: {e}") from None
    defaults = raw.get("defaults", {})
    runs = [_run_spec(_merge(defaults, r), f"{path.name}: runs[{i}]", quick)
            for i, r in enumerate(raw.get("runs", []))]
    names = [r.name for r in runs]
    if len(set(names)) != len(names):
        raise ScenarioError(f"{path.name}: run names repeat")
    extra = {k: v for k, v in raw.items() if k not in ("page", "title", "jobs", "defaults", "runs")}
    return Scenario(raw.get("page", page), raw.get("title", page), int(raw.get("jobs", 1)), runs,
                    extra, path)


def pages() -> list[str]:
    """The pages that have a scenario file, sorted."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.json"))


def example_path(run: RunSpec) -> Path | None:
    """The example case file a run starts from (None for a built case)."""
    return paths.ROOT / run.case if isinstance(run.case, str) else None
