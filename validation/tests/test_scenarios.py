"""Every scenario file parses, names existing example cases or builders, applies to its case,
and sets no physics but the keys its page measures (the defaults are the validated physics)."""
import json

import pytest

from validation import cases, paths, scenario
from validation.pages import PAGES, module

# Switches removed from the product (issue 23 item 2): no scenario may set them. And
# gauge_offset_dp: scenarios give the gauge offset in metres, so that it does not move with dp.
REMOVED = {"gain", "delay", "start_time", "filter_time", "filter_width", "relax_time", "wall_correction",
           "viscosity_sound_speed", "delta_sph_near_boundary", "clamp_wall_density", "shifting_free_surface"}
AVOIDED = {"gauge_offset_dp"}
# The physics the examples set today become the defaults: a scenario sets only what it measures.
PHYSICS_MEASURED = {"viscosity_alpha", "shifting"}


def keys_anywhere(value):
    if isinstance(value, dict):
        for k, v in value.items():
            yield k
            yield from keys_anywhere(v)
    elif isinstance(value, list):
        for v in value:
            yield from keys_anywhere(v)


def all_runs():
    for page in scenario.pages():
        for quick in (False, True):
            for r in scenario.load(page, quick).runs:
                yield page, quick, r


def test_every_page_has_a_scenario_and_a_builder():
    assert sorted(PAGES) == scenario.pages()
    for page in PAGES:
        assert callable(module(page).render)


@pytest.mark.parametrize("page", scenario.pages())
def test_scenario_parses(page):
    s = scenario.load(page)
    assert s.page == page and s.title and s.extra.get("estimate")
    assert scenario.load(page, quick=True).page == page


def test_cases_exist_and_builders_are_known():
    for page, quick, r in all_runs():
        if isinstance(r.case, str):
            assert (paths.ROOT / r.case).is_file(), f"{page}/{r.name}: no {r.case}"
        else:
            assert r.case["builder"] in cases.BUILDERS, f"{page}/{r.name}"


def test_overrides_apply_to_their_cases():
    """Every run's case builds (plan builders need the broker: their base and overrides only)."""
    for page, quick, r in all_runs():
        if isinstance(r.case, dict) and r.case["builder"] != "standing_wave":
            continue
        case, _ = cases.build(r)
        assert case["name"] == r.name
        for path, value in r.set.items():
            if any(other.startswith(path + ".") for other in r.set):
                continue  # a later, deeper key changes part of it
            node, key = cases._walk(case, path)
            assert node[key] == cases.resolve(value), f"{page}/{r.name}: {path}"


def test_no_removed_switch_and_no_default_physics():
    for page in scenario.pages():
        raw = json.loads((scenario.SCENARIO_DIR / f"{page}.json").read_text())
        found = (REMOVED | AVOIDED) & set(keys_anywhere(raw))
        assert not found, f"{page}.json sets removed switches {found}"
    for page, quick, r in all_runs():
        physics = {p.split(".")[1] for p in r.set if p.startswith("physics.")}
        assert physics <= PHYSICS_MEASURED, f"{page}/{r.name} sets physics {physics}"


def test_unknown_run_key_is_refused(tmp_path, monkeypatch):
    (tmp_path / "x.json").write_text(json.dumps({"runs": [{"name": "a", "case": "c", "sett": {}}]}))
    monkeypatch.setattr(scenario, "SCENARIO_DIR", tmp_path)
    with pytest.raises(scenario.ScenarioError, match="unknown keys"):
        scenario.load("x")


def test_set_path_appends_and_refuses_holes():
    c = {"a": {"b": [1]}}
    cases.set_path(c, "a.b.1", 2)
    assert c == {"a": {"b": [1, 2]}}
    with pytest.raises(scenario.ScenarioError):
        cases.set_path(c, "a.b.5", 3)
    cases.set_path(c, "a.x.y", 3)  # a missing object on the way is made (no "physics" yet)
    assert c["a"]["x"] == {"y": 3}
    with pytest.raises(scenario.ScenarioError):
        cases.set_path(c, "a.b.0.z", 3)  # not through a number


def test_flume_length_and_run_dir():
    with open(paths.ROOT / "examples/flume_2d/case.json") as f:
        c = json.load(f)
    cases.flume_length(c, 2.0)
    assert c["coupling"]["outlet_x"] == 2.0 and c["geometry"]["walls"][0]["points"][1] == [2.4, 0.0]
    assert cases.with_run_dir({"r": {"file": "{run_dir}/a.h5"}}, "/x") == {"r": {"file": "/x/a.h5"}}


def test_plan_proposal_becomes_a_case():
    with open(paths.ROOT / "examples/flume_2d/case.json") as f:
        base = json.load(f)
    plan = {"sph": {"dp": 0.02, "inlet_x": 0.0, "outlet_x": 4.0, "layers": 8, "gauge_offset_dp": 8},
            "wave": {"H": 0.1, "T": 1.2, "depth": 0.4}, "coupling": {"dt": 0.01}, "theory": {"kind": "stokes2"}}
    c = cases.case_for_plan("p", base, plan, 10)
    k = c["coupling"]
    assert k["gauge_offset"] == pytest.approx(0.16) and "gauge_offset_dp" not in k
    assert k["gauges_x"] == [1.0, 2.0, 3.0] and k["source"]["kind"] == "stokes2"
    assert c["time"]["t_end"] == pytest.approx(12.0)
