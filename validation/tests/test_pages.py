"""A page renders from fixture runs: the flume page from a synthetic coupled run."""
from validation import scenario
from validation.pages import common, flume
from validation.tests import signals


def test_flume_page_from_a_synthetic_run(tmp_path):
    s = scenario.load("flume")
    runs, out = tmp_path / "runs", tmp_path / "pages"
    out.mkdir()
    gauges = dict(signals.GAUGES, G4=1.6, G5=1.8, G6=2.1)
    signals.coupled_run(runs / "long", gauges=gauges, t_end=14.4)
    ctx = common.Context(s, runs, out, report_only=True)
    text = "\n".join(flume.render(ctx))
    assert text.startswith("# " + s.title)
    assert "Regenerate: `python3 -m validation regenerate flume`" in text and "Made at commit" in text
    # the target itself: K_D 1 at every gauge, K_R 0, RMS 0, no decay (round-off)
    assert "| 7.2-12.0 | 1.000 | 1.000 | 1.000 | 1.000 | 1.000 | 0.0 | 0.00 | 0.000 | +0.0000 | 0.00 |" in text
    assert "K_D 0.95-1.05 at every gauge in 1 of 1 windows" in text
    assert "## fine_long\n\nnot run" in text
    assert (out / "flume_long.png").stat().st_size > 1000


def test_header_names_the_commits_its_runs_were_made_at(tmp_path):
    s = scenario.load("flume")
    runs = tmp_path / "runs"
    signals.coupled_run(runs / "long", gauges=dict(signals.GAUGES, G4=1.6, G5=1.8, G6=2.1), t_end=14.4)
    ctx = common.Context(s, runs, tmp_path, report_only=True)
    assert common.run_commits(ctx) == []              # a run without a commit names none
    done = runs / "long" / "done.json"
    done.write_text(done.read_text().replace('"threads": 1', '"threads": 1, "commit": "abc1234"'))
    signals.coupled_run(runs / "no_absorption", gauges=signals.GAUGES, t_end=14.4)
    done = runs / "no_absorption" / "done.json"
    done.write_text(done.read_text().replace('"threads": 1', '"threads": 1, "commit": "0123abc"'))
    assert common.run_commits(ctx) == ["0123abc", "abc1234"]
    assert "Its runs were made at commit 0123abc, abc1234." in "\n".join(common.header(ctx))
