"""validation/io.py on small fixtures written here."""
import json
import math

import numpy as np
import pytest

from validation import io, paths


def test_split_unit():
    assert io.split_unit("eta_G1 [m]") == ("eta_G1", "m")
    assert io.split_unit("time (s)") == ("time", "s")
    assert io.split_unit(" t ") == ("t", None)
    assert io.split_unit("u [m/s]") == ("u", "m/s")


@pytest.mark.parametrize("with_units", [False, True])
def test_gauges_csv_with_and_without_units(tmp_path, with_units):
    head = ["t [s]", "t_wg [s]", "eta_WG_in [m]", "target_WG_in [m]"] if with_units else \
        ["t", "t_wg", "eta_WG_in", "target_WG_in"]
    (tmp_path / "gauges.csv").write_text(",".join(head) + "\n0,nan,nan,0\n0.01,0,0.0004,-0.0001\n")
    g = io.gauges(tmp_path)
    assert g.names() == ["t", "t_wg", "eta_WG_in", "target_WG_in"]
    assert g.units["eta_WG_in"] == ("m" if with_units else None)
    assert math.isnan(g["t_wg"][0]) and g["eta_WG_in"][1] == 0.0004
    assert io.coupled_gauge_names(g) == ["WG_in"]
    assert len(g) == 2


def test_empty_cells_read_as_nan_and_bad_cells_are_refused(tmp_path):
    p = tmp_path / "s.csv"
    p.write_text("t,eta,u@0.03\n0,0.1,\n")
    assert math.isnan(io.read_table(p)["u@0.03"][0])
    p.write_text("t,eta\n0,abc\n")
    with pytest.raises(ValueError, match="not a number"):
        io.read_table(p)
    p.write_text("t,eta\n0,1,2\n")
    with pytest.raises(ValueError, match="line 2"):
        io.read_table(p)


def test_missing_column_names_the_columns(tmp_path):
    (tmp_path / "diagnostics.csv").write_text("t,fluid\n0,10\n")
    with pytest.raises(KeyError, match="columns: t, fluid"):
        io.diagnostics(tmp_path)["excluded"]


def test_run_h5_table(tmp_path):
    h5py = pytest.importorskip("h5py")
    with h5py.File(tmp_path / "run.h5", "w") as f:
        d = f.create_dataset("gauges", data=np.array([[0.0, 1.0], [0.5, 2.0]]))
        d.attrs["columns"] = "t [s],front [m]"
    t = io.read_h5_table(tmp_path / "run.h5", "gauges")
    assert t.names() == ["t", "front"] and t.units["front"] == "m" and t["front"][1] == 2.0


def test_broker_record(tmp_path):
    h5py = pytest.importorskip("h5py")
    with h5py.File(tmp_path / "broker.h5", "w") as f:
        f.attrs["producer"] = "wavebroker"
        g = f.create_group("session_000001")
        g.attrs["source"] = json.dumps({"kind": "stokes5", "T": 1.2})
        g.create_dataset("gauge_x", data=[0.16, 3.84])
        g.create_dataset("t", data=[0.0, 0.01])
        g.create_dataset("events", data=[b"t=0.01 session closed: client said bye"])
        g.create_dataset("hello", data=json.dumps({"client_name": "c"}))  # scalar text, as the broker writes it
        c = g.create_group("checks")
        c.attrs["window"] = 1.2
        c.create_dataset("k_d", data=[[1.0, 0.9]])
    (s,) = io.broker_record(tmp_path / "broker.h5")
    assert s.json_attr("source")["T"] == 1.2 and s.json_attr("absorption") == {}
    assert list(s.data["gauge_x"]) == [0.16, 3.84] and "events" not in s.data
    assert s.checks["k_d"][0, 1] == 0.9 and s.checks_attrs["window"] == 1.2
    assert s.events == ["t=0.01 session closed: client said bye"]
    assert s.json_attr("hello")["client_name"] == "c" and "hello" not in s.data


def test_client_log(tmp_path):
    p = tmp_path / "client.log"
    p.write_text(
        "[sph] [info] open boundaries: 160 inlet + outlet buffer particles (8 layers)\n"
        "[sph] [info] case x: 1000 fluid + 480 wall + 2 body particles (dropped: 0)\n"
        '[client] [info] coupled: session 1 with wavebroker 0.1.0, source {"H":0.1,"T":1.2,"x":{"a":1}}; inlet x = 0\n'
        "[sph] [info] t = 1 s, step 5, 580.2 steps/s, 0.95 M particle-steps/s, 1640 particles, ETA 0:00:11\n"
        "[sph] [info] t = 2 s, step 9, 580.2 steps/s, 0.95 M particle-steps/s, 1650 particles, ETA 0:00:01\n"
        "[sph] [info] done: t = 4.8000 s in 12332 steps, 21.2 s wall (582.5 steps/s)\n")
    log = io.client_log(p)
    assert log.source == {"H": 0.1, "T": 1.2, "x": {"a": 1}}
    assert (log.t_end, log.steps, log.wall) == (4.8, 12332, 21.2)
    assert log.particles == 1000 + 480 + 2 + 160 and log.largest_count == 1650


def test_vtu_reader(tmp_path):
    pts = np.array([[0.0, 0.0, 0.1], [0.5, 0.0, 0.2]])
    kind = np.array([0, 1], dtype=np.uint8)
    blocks = [pts.astype("<f8").tobytes(), kind.tobytes()]
    offsets = [0, 8 + len(blocks[0])]
    xml = ('<?xml version="1.0"?>\n<VTKFile><UnstructuredGrid><FieldData><DataArray type="Float64" Name="TimeValue" '
           'NumberOfTuples="1" format="ascii">15.0</DataArray></FieldData><Piece><PointData>'
           f'<DataArray type="UInt8" Name="kind" NumberOfComponents="1" format="appended" offset="{offsets[1]}"/>'
           '</PointData><Points>'
           f'<DataArray type="Float64" Name="Points" NumberOfComponents="3" format="appended" offset="{offsets[0]}"/>'
           '</Points></Piece></UnstructuredGrid>\n  <AppendedData encoding="raw">\n   _')
    raw = xml.encode() + b"".join(len(b).to_bytes(8, "little") + b for b in blocks) + b"\n</AppendedData></VTKFile>\n"
    (tmp_path / "particles_00003.vtu").write_bytes(raw)
    t, a = io.snapshot_near(tmp_path, 14.0)
    assert t == 15.0 and a["Points"].shape == (2, 3) and a["Points"][1, 2] == 0.2 and list(a["kind"]) == [0, 1]


needs_data = pytest.mark.skipif(not (paths.data() / "ren2015_floatingbox").exists(), reason="no ../shared/data")


@needs_data
def test_ren2015_measurement():
    m = io.ren2015()
    assert len(m.t) == 107 and m.t[0] == pytest.approx(1.81, abs=0.01)
    assert np.all(np.diff(m.t) > 0) and np.max(np.abs(m.heave)) < 0.1


@needs_data
def test_ciemito_measurement():
    m, p = io.ciemito(), io.ciemito_piston()
    assert m.names() == ["time_EXP", "PISTON_MOTION", "WG1_EXP", "WG2_EXP", "WG3_EXP"]
    assert len(m) == 401 and p.names() == ["t", "x", "factor"] and p.units["t"] == "s"
