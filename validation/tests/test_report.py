"""`report` on synthetic run directories: the figures are written, and the verdict lines say
PASS and FAIL where the synthetic run was made to."""
import pytest

from validation import report
from validation.tests import signals


def statuses(text: str) -> dict:
    out = {}
    for line in text.splitlines():
        for name in ("K_D at every gauge", "RMS eta error / H", "reflection K_R", "mean-level drift",
                     "fluid particle count", "fluid lost from the domain"):
            if line.startswith(name):
                out[name] = line.split()[-1]
    return out


@pytest.mark.parametrize("units", [False, True], ids=["plain headers", "headers with units"])
def test_a_run_that_follows_its_target_passes(tmp_path, units):
    d = signals.coupled_run(tmp_path / "run", units=units)
    status, text = report.report(d)
    assert status == "PASS", text
    assert set(statuses(text).values()) == {"PASS"} and len(statuses(text)) == 6
    assert (d / "verdict.txt").read_text() == text
    for png in ("gauges.png", "kd_along_x.png", "fluid.png"):
        assert (d / png).stat().st_size > 1000
    # no ramp: the wave is at WG_out (3.84 m) after 3.84 m / c_g + T = 4.6 s; windows start at
    # whole periods, so the first at 4 T = 4.8 s, and two fit in the 14.4 s run
    assert "2 windows of 4 periods from 4.8 s" in text


def test_a_run_that_loses_height_reflects_and_leaks_fails(tmp_path):
    T, L, a = signals.SOURCE["T"], signals.SOURCE["wavelength"], signals.SOURCE["H"] / 2

    def eta(x, t, target):  # 20 % low, and a reflected wave of 0.1 a: K_R = 0.1 / 0.8
        return 0.8 * target + signals.progressive(-x, t, 0.1 * a, T, L)
    d = signals.coupled_run(tmp_path / "run", eta_of=eta, fluid_change=0.02, lost=3)
    status, text = report.report(d)
    s = statuses(text)
    assert status == "FAIL"
    assert s["K_D at every gauge"] == "FAIL" and s["reflection K_R"] == "FAIL"
    assert "12.5 %" in text  # 0.1 a / 0.8 a, round-off
    assert s["fluid particle count"] == "FAIL" and s["fluid lost from the domain"] == "FAIL"
    # the error -0.2 a cos(kx - wt) + 0.1 a cos(kx + wt) has mean square (0.025 - 0.01 cos 2kx) a^2:
    # at the gauges (cos 2kx >= 0.53) RMS <= 0.070 H, within the 0.10 H target
    assert s["RMS eta error / H"] == "PASS" and s["mean-level drift"] == "PASS"


def test_a_run_too_short_for_a_window_is_not_judged_on_its_waves(tmp_path):
    d = signals.coupled_run(tmp_path / "run", t_end=4.8)
    status, text = report.report(d)
    s = statuses(text)
    assert s["K_D at every gauge"] == "N/A" and s["fluid particle count"] == "PASS"
    assert status == "INCOMPLETE"


def test_a_run_with_a_body_gets_its_motion_plotted(tmp_path):
    d = signals.coupled_run(tmp_path / "run", body=True)
    report.report(d)
    assert (d / "body.png").stat().st_size > 1000


def test_a_stand_alone_run(tmp_path):
    d = tmp_path / "db"
    d.mkdir()
    signals.write_csv(d / "gauges.csv", {"t": [0, 0.1, 0.2], "front": [0.5, 0.6, 0.7]}, {"t": "s", "front": "m"})
    signals.write_csv(d / "diagnostics.csv", {"t": [0, 0.1, 0.2], "fluid": [100, 100, 100], "excluded": [0, 0, 0]})
    status, text = report.report(d)
    assert status == "PASS" and "stand-alone run" in text
    assert (d / "gauges.png").stat().st_size > 1000


def test_not_a_run_directory(tmp_path):
    with pytest.raises(FileNotFoundError):
        report.report(tmp_path)


def test_the_brokers_logged_arrival_times_are_used(tmp_path):
    d = signals.coupled_run(tmp_path / "run")
    (d / "broker.log").write_text("[session] [info] session 1: accuracy checks every 1.2 s, each gauge from "
                                  "the wave's arrival: t = [3.7,8.9,4.5,5.4,6.3] s (ramp, group velocity, one window)\n")
    _, text = report.report(d)
    # WG_out from 8.9 s: the first whole period after it is 9.6 s, and one 4-period window fits
    assert "1 window of 4 periods from 9.6 s" in text and "last gauge at 8.90 s" in text
