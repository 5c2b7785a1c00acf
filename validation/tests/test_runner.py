"""The runner against stand-in executables (validation/tests/fake_programs.py): a coupled run
gets a broker and the port it picked, a stand-alone run none, finished runs are reused, a
changed case reruns, failures are recorded."""
import json
from pathlib import Path

import pytest

from validation import runner
from validation.scenario import RunSpec, Scenario
from validation.tests import fake_programs


@pytest.fixture
def build(tmp_path, monkeypatch):
    monkeypatch.setenv("WAVEBROKER_BUILD", str(fake_programs.install(tmp_path / "build")))


def scenario_of(*runs):
    return Scenario("t", "test", 2, list(runs), {}, Path("t.json"))


def calls(runs_dir):
    p = runs_dir / "calls.txt"
    return p.read_text().splitlines() if p.exists() else []


def test_coupled_and_standalone_runs(tmp_path, build):
    runs = tmp_path / "runs"
    s = scenario_of(RunSpec("c", "examples/flume_2d/case.json", set={"dp": 0.04}, threads=2),
                    RunSpec("s", "examples/dambreak_2d/case.json"))
    runner.run_all(s, runs)
    c = calls(runs)
    assert len(c) == 2
    coupled = next(x for x in c if "/c/case.json" in x)
    assert "--port 12345" in coupled and "--threads 2" in coupled
    assert "--port" not in next(x for x in c if "/s/case.json" in x)
    assert json.loads((runs / "c" / "case.json").read_text())["dp"] == 0.04
    assert runner.Done.read(runs / "c").rc == 0 and (runs / "c" / "broker.log").exists()
    assert not (runs / "s" / "broker.log").exists()


def test_finished_runs_are_reused_and_changed_ones_rerun(tmp_path, build):
    runs = tmp_path / "runs"
    spec = RunSpec("s", "examples/dambreak_2d/case.json")
    runner.run_all(scenario_of(spec), runs)
    runner.run_all(scenario_of(spec), runs)
    assert len(calls(runs)) == 1
    runner.run_all(scenario_of(RunSpec("s", "examples/dambreak_2d/case.json", set={"dp": 0.04})), runs)
    assert len(calls(runs)) == 2
    runner.run_all(scenario_of(spec), runs, force=True)
    assert len(calls(runs)) == 3


def test_a_failed_run_is_recorded(tmp_path, build):
    runs = tmp_path / "runs"
    runner.run_all(scenario_of(RunSpec("fail_me", "examples/dambreak_2d/case.json")), runs)
    assert runner.Done.read(runs / "fail_me").rc == 3


def test_missing_executables_are_named(tmp_path, monkeypatch):
    monkeypatch.setenv("WAVEBROKER_BUILD", str(tmp_path / "nowhere"))
    with pytest.raises(runner.RunError, match="not built"):
        runner.run(RunSpec("s", "examples/dambreak_2d/case.json"), tmp_path / "runs")


def test_unknown_run_names_are_refused(tmp_path, build):
    with pytest.raises(Exception, match="no runs named"):
        runner.run_all(scenario_of(RunSpec("s", "examples/dambreak_2d/case.json")), tmp_path, only=["x"])
