"""spamd.run_study on small studies: one DataFrame row per record (read by
column name), the xarray view over the swept parameters and frequencies,
resuming, and Ctrl-C stopping cleanly (KeyboardInterrupt, the folder
resumable)."""

from __future__ import annotations

import json
import math
import os
import signal
import threading

import pytest

import spamd

from conftest import REPO


def small_design_sweep() -> dict:
    """studies/examples/design-sweep.json trimmed: 2 x 2 designs, 3 frequencies."""
    study = json.loads((REPO / "studies" / "examples" / "design-sweep.json").read_text())
    study["name"] = "design-sweep-trimmed"
    study["frequencies"] = {"range": {"from": 0.4, "to": 1.0, "count": 3}}
    study["parameters"][0]["values"] = {"list": [0.4, 0.5]}
    study["parameters"][1]["values"] = {"list": [0.0, 30.0]}
    return study


def test_regress_design_sweep_frame_has_one_row_per_record(tmp_path):
    results = spamd.run_study(small_design_sweep(), out=tmp_path / "ds", threads=1, quiet=True)
    frame = results.frame
    records = results.records
    assert len(records) == 2 * 2 * 3
    # One row per record (the generic counterpart may be rows of its own, with a role).
    assert frame["case"].nunique() == len(records)
    if "role" not in frame.columns:
        assert len(frame) == len(records)
    assert results.report["computed"] == len(records) and not results.report["interrupted"]
    # Columns by name: each record's power where the file puts it.
    by_case = {r["case"]: r for r in records}
    main = frame[frame["role"] == frame["role"].iloc[0]] if "role" in frame.columns else frame
    for _, row in main.iterrows():
        assert math.isclose(row["power_w"], by_case[int(row["case"])]["power_w"], rel_tol=1e-12)


def test_regress_design_sweep_to_xarray_dims(tmp_path):
    results = spamd.run_study(small_design_sweep(), out=tmp_path / "ds", threads=2, quiet=True)
    ds = results.to_xarray()
    assert ds.sizes["buoy.weight_to_buoyancy"] == 2
    assert ds.sizes["buoy.offset_angle_deg"] == 2
    assert ds.sizes["omega_rad_s"] == 3
    p = ds["power_w"]
    if "role" in ds.dims:
        p = p.isel(role=0)
    assert p.notnull().all()
    one = results.records[0]
    got = p.sel({
        "buoy.weight_to_buoyancy": one["parameters"]["buoy.weight_to_buoyancy"],
        "buoy.offset_angle_deg": one["parameters"]["buoy.offset_angle_deg"],
        "omega_rad_s": one["omega_rad_s"],
    })
    assert math.isclose(float(got), one["power_w"], rel_tol=1e-12)


def test_regress_frequency_sweep_from_file_and_force(tmp_path):
    path = tmp_path / "fs.json"
    study = json.loads((REPO / "studies" / "examples" / "frequency-sweep.json").read_text())
    study["frequencies"] = {"list": [0.4, 0.8]}
    path.write_text(json.dumps(study))
    first = spamd.run_study(path, out=tmp_path / "fs", quiet=True)
    assert first.report["computed"] == len(first.records) > 0
    with pytest.raises(spamd.SpamdError):
        spamd.run_study(path, out=tmp_path / "fs", quiet=True)  # a used folder needs force or resume
    again = spamd.run_study(path, out=tmp_path / "fs", force=True, quiet=True)
    assert list(again.frame["power_w"]) == list(first.frame["power_w"])
    assert "omega_rad_s" in again.to_xarray().dims


def test_regress_ctrl_c_stops_cleanly_and_resumes(tmp_path):
    """SIGINT during a run raises KeyboardInterrupt once the cases in flight
    finish; the folder resumes to the full set of records. The signal comes
    when the first records reach the file (not after a fixed time: the
    whole run now takes about half a second on one thread)."""
    study = small_design_sweep()
    study["name"] = "interrupted"
    study["frequencies"] = {"range": {"from": 0.3, "to": 1.5, "count": 30}}
    study["parameters"][0]["values"] = {"range": {"from": 0.3, "to": 0.7, "count": 20}}
    study["parameters"][1]["values"] = {"range": {"from": 0.0, "to": 60.0, "count": 10}}
    out = tmp_path / "int"
    results = out / "results.jsonl"
    stop = threading.Event()

    def interrupt_at_the_first_records():
        while not stop.wait(0.001):
            if results.exists() and results.stat().st_size > 0:
                os.kill(os.getpid(), signal.SIGINT)
                return

    watcher = threading.Thread(target=interrupt_at_the_first_records, daemon=True)
    watcher.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            spamd.run_study(study, out=out, threads=1, quiet=True)
    finally:
        stop.set()
        watcher.join()
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest.get("state") != "complete"
    done = spamd.run_study(study, out=out, resume=True, threads=2, quiet=True)
    assert done.report["reused"] > 0
    assert len(done.records) == 20 * 10 * 30


def test_xval_numpy_pandas_spectrum_csv_as_a_sea_state(tmp_path):
    """A spectrum as MHKiT or wavespectra hand it over (a pandas Series of
    S in m^2/Hz indexed by frequency in Hz), written with Series.to_csv, is
    a sea state of a study: its Hs is 4 sqrt(m0) with m0 the trapezoid rule
    over the table (exact for the linear interpolation spamd uses, so to
    rounding), and the run gives it a power."""
    import numpy as np
    import pandas as pd

    f_hz = np.round(np.arange(0.02, 0.6 + 1e-9, 0.002), 6)
    hs_m, fp_hz = 2.0, 0.1
    # Pierson-Moskowitz in Hz.
    s = 5.0 / 16.0 * hs_m**2 * fp_hz**4 * f_hz**-5 * np.exp(-1.25 * (fp_hz / f_hz) ** 4)
    series = pd.Series(s, index=pd.Index(f_hz, name="frequency_hz"), name="S_m2_per_hz")
    csv = tmp_path / "pm.csv"
    series.to_csv(csv)
    study = {
        "schema_version": 1,
        "name": "pandas-spectrum",
        "kind": "sea_states",
        "buoys": [{"preset": "spamd"}],
        "compare_generic": False,
        "sea_states": {
            "spectrum_files": [{"file": str(csv), "frequency_unit": "hz", "density_unit": "m2_per_hz"}],
        },
    }
    results = spamd.run_study(study, out=tmp_path / "out", quiet=True)
    row = results.frame.iloc[0]
    m0 = float(np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(f_hz)))
    assert row["spectrum"] == "pm"
    assert math.isclose(row["hs_m"], 4.0 * math.sqrt(m0), rel_tol=1e-12), (row["hs_m"], m0)
    assert math.isclose(row["tp_s"], 1.0 / fp_hz, rel_tol=1e-9)
    assert row["power_w"] > 0.0
