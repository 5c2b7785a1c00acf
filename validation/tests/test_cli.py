"""The command line: list, report's exit status, refusals; --help starts nothing."""
import subprocess
import sys

from validation import __main__ as cli
from validation import paths
from validation.tests import signals


def test_help_runs_nothing():
    p = subprocess.run([sys.executable, "-m", "validation", "regenerate", "--help"], cwd=paths.ROOT,
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and "--report-only" in p.stdout


def test_list_names_every_page(capsys):
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    assert "flume:" in out and "sph_bulk_damping:" in out and "- fine_long" in out


def test_report_exit_status(tmp_path, capsys):
    assert cli.main(["report", str(signals.coupled_run(tmp_path / "ok"))]) == 0
    assert cli.main(["report", str(signals.coupled_run(tmp_path / "bad", lost=2))]) == 1
    assert "verdict: FAIL" in capsys.readouterr().out


def test_unknown_page_and_misused_only_are_refused(capsys):
    assert cli.main(["regenerate", "no_such_page", "--report-only"]) == 2
    assert cli.main(["regenerate", "flume", "fnpf", "--only", "", "--report-only"]) == 2
    err = capsys.readouterr().err
    assert "no page 'no_such_page'" in err and "--only goes with one PAGE" in err
