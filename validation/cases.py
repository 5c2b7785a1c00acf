"""Case files for the runs of a scenario: an example case with a scenario's overrides, or a case
built here (a standing wave in a closed tank, what `wavebroker plan` proposes).

Keys follow docs/case_files.md; physics keys are left to the example and the solver's defaults
unless the builder's subject is that key (the standing wave's viscosity and shifting)."""
from __future__ import annotations

import copy
import json
import math
import subprocess

from validation import paths, wave_theory
from validation.scenario import RunSpec, ScenarioError


def _walk(case: dict, path: str, create: bool = False):
    """The container holding the last key of a dotted path, and that key (int for a list);
    with create, missing objects on the way are made (a case that leaves its physics to the
    defaults has no "physics" to set a key in)."""
    keys = [int(k) if k.isdigit() else k for k in path.split(".")]
    node = case
    for k in keys[:-1]:
        if create and isinstance(node, dict) and isinstance(k, str) and k not in node:
            node[k] = {}
        try:
            node = node[k]
        except (KeyError, IndexError, TypeError):
            raise ScenarioError(f"set/unset {path!r}: no {k!r} in the case") from None
    return node, keys[-1]


def resolve(value):
    """A scenario value: {"@file": PATH} stands for the JSON in PATH (relative to the
    repository), anything else for itself."""
    if isinstance(value, dict) and set(value) == {"@file"}:
        with open(paths.ROOT / value["@file"]) as f:
            return json.load(f)
    return copy.deepcopy(value)


def set_path(case: dict, path: str, value) -> None:
    """case[a][b][0][c] = value for "a.b.0.c" (value through `resolve`); a list index equal to
    its length appends."""
    value = resolve(value)
    node, key = _walk(case, path, create=True)
    if isinstance(node, list):
        if not isinstance(key, int) or key > len(node):
            raise ScenarioError(f"set {path!r}: index {key} outside a list of {len(node)}")
        if key == len(node):
            node.append(value)
            return
    if not isinstance(node, (dict, list)):
        raise ScenarioError(f"set {path!r}: {type(node).__name__} has no keys")
    node[key] = value


def unset_path(case: dict, path: str) -> None:
    node, key = _walk(case, path)
    try:
        del node[key]
    except (KeyError, IndexError, TypeError):
        raise ScenarioError(f"unset {path!r}: not in the case") from None


def flume_length(case: dict, length: float) -> None:
    """A coupled flume of `length` [m] from the inlet at x = 0: the fluid box's right end, the
    bed line (0.4 m beyond both thresholds, under the buffers, as examples/flume_2d) and the
    outlet threshold."""
    depth = case["coupling"]["depth"]
    case["geometry"]["fluid"][0]["upper"] = [length, depth]
    case["geometry"]["walls"][0]["points"] = [[-0.4, 0.0], [length + 0.4, 0.0]]
    case["coupling"]["outlet_x"] = length


def standing_wave(name: str, dp: float, length: float, alpha: float, a: float = 0.02,
                  shifting: float = 0.0, depth: float = 0.4, t_end: float = 12.0) -> dict:
    """A closed tank of `length` [m] and still-water depth `depth` [m] holding eta = a cos(pi x)
    at rest (wavelength 2 m), gauges at x = 0.1 and 0.9 m: the linear standing wave of
    sph_bulk_damping. Sets the artificial viscosity alpha and the shifting coefficient (the
    page's subjects); every other physics key is the solver's default."""
    n = 400
    top = [[length * (1 - i / n), depth + a * math.cos(math.pi * length * (1 - i / n))]
           for i in range(n + 1)]
    return {"name": name, "dimension": 2, "dp": dp,
            "description": f"standing wave a cos(pi x), a = {a} m, d = {depth} m (validation sph_bulk_damping)",
            "physics": {"h_swl": depth, "viscosity_alpha": alpha, "shifting": shifting},
            "time": {"t_end": t_end, "scheme": "symplectic"},
            "geometry": {"fluid": [{"shape": "polygon", "points": [[0, 0], [length, 0]] + top}],
                         "walls": [{"shape": "tank", "lower": [0, 0], "upper": [length, 0.6], "layers": 4}]},
            "gauges": [{"name": "a", "type": "elevation", "x": 0.1},
                       {"name": "b", "type": "elevation", "x": 0.9}],
            "output": {"gauges_every": 0.01, "diagnostics_every": 0.1, "progress_every": 0}}


def plan(spec: dict) -> dict:
    """What `wavebroker plan --spec SPEC` proposes (its JSON)."""
    out = subprocess.run([str(paths.broker_exe()), "plan", "--spec", json.dumps(spec)],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def case_for_plan(name: str, base: dict, p: dict, periods: int) -> dict:
    """The plan's proposal `p` as a coupled case: its dp, SPH domain, buffer layers, gauge
    offset, wave theory and coupling step on `base` (examples/flume_2d/case.json), gauges at a
    quarter, half and three quarters of the domain, `periods` wave periods long."""
    c = copy.deepcopy(base)
    s, w = p["sph"], p["wave"]
    dp, d, x0, x1 = s["dp"], w["depth"], s["inlet_x"], s["outlet_x"]
    reach = (s["layers"] + 6) * dp  # the bed runs under the buffers and a little beyond
    c["name"] = name
    c["description"] = f"wavebroker plan's proposal for H = {w['H']} m, T = {w['T']} s, d = {d} m"
    c["dp"] = dp
    c["time"]["t_end"] = periods * w["T"]
    c["geometry"]["fluid"][0] = {"shape": "box", "lower": [x0, 0.0], "upper": [x1, d]}
    c["geometry"]["walls"][0]["points"] = [[x0 - reach, 0.0], [x1 + reach, 0.0]]
    k = c["coupling"]
    offset = s["gauge_offset"] if "gauge_offset" in s else s["gauge_offset_dp"] * dp
    k.update({"depth": d, "inlet_x": x0, "outlet_x": x1, "layers": s["layers"],
              "gauge_offset": offset, "dt": p["coupling"]["dt"],
              "gauges_x": [round(x0 + q * (x1 - x0), 6) for q in (0.25, 0.5, 0.75)],
              "source": {"kind": p["theory"]["kind"], "H": w["H"], "T": w["T"]}})
    k.pop("gauge_offset_dp", None)
    c["output"] = {"gauges_every": 0.01, "diagnostics_every": 0.1, "progress_every": 30}
    return c


def _plan_case(name: str, spec: dict, base: str = "examples/flume_2d/case.json", periods: int = 10):
    """(the proposal's case, {"plan.json": the plan}): the page compares the run with the plan."""
    with open(paths.ROOT / base) as f:
        p = plan(spec)
        return case_for_plan(name, json.load(f), p, periods), {"plan.json": p}


def _stability_point(name: str, kd: float, steepness: float, depth: float = 0.4) -> dict:
    """The plan's screening proposal for the regular wave of relative depth kd and height
    steepness x H_max (wave_theory.h_max of the linear wavelength): a coupled SPH point of the
    stability map."""
    period = wave_theory.period_for_kd(kd, depth)
    height = steepness * wave_theory.h_max(2.0 * math.pi * depth / kd, depth)
    return _plan_case(name, {"wave": {"H": height, "T": period, "depth": depth}, "accuracy": "screening"})


BUILDERS = {"standing_wave": standing_wave, "plan": _plan_case, "stability_point": _stability_point}


def build(run: RunSpec) -> tuple[dict, dict]:
    """The case file of a run: the example (or builder's case) with flume_length, set and unset
    applied, named after the run; and the files a builder leaves beside it ({name: JSON})."""
    files = {}
    if isinstance(run.case, str):
        with open(paths.ROOT / run.case) as f:
            case = json.load(f)
    else:
        builder = BUILDERS.get(run.case.get("builder"))
        if builder is None:
            raise ScenarioError(f"run {run.name}: unknown builder {run.case.get('builder')!r} "
                                f"(known: {', '.join(BUILDERS)})")
        case = builder(run.name, **run.case.get("args", {}))
        if isinstance(case, tuple):
            case, files = case
    case["name"] = run.name
    if run.flume_length is not None:
        flume_length(case, run.flume_length)
    for path, value in run.set.items():
        set_path(case, path, value)
    for path in run.unset:
        unset_path(case, path)
    return case, files


def with_run_dir(value, run_dir) -> object:
    """value with "{run_dir}" in every string replaced by the run's directory (a source that
    names a file of the run's folder)."""
    if isinstance(value, dict):
        return {k: with_run_dir(v, run_dir) for k, v in value.items()}
    if isinstance(value, list):
        return [with_run_dir(v, run_dir) for v in value]
    return value.replace("{run_dir}", str(run_dir)) if isinstance(value, str) else value


def mode(run: RunSpec, case: dict) -> str:
    """"coupled" or "standalone": the run's own, else coupled when the case has a coupling."""
    return run.mode or ("coupled" if "coupling" in case else "standalone")
