"""spamd.evaluate and spamd.optimise against the CLI's --json for the same
inputs (xval_cli_*: both call spamd_study::single, so every key and value
must agree; the tolerance is 1e-12 relative: the same IEEE arithmetic, no
fused operations, JSON's shortest round-trip floats), and against numbers
the README states (regress_readme_*)."""

from __future__ import annotations

import math

import spamd

from conftest import assert_same_record, cli_json

#: Same code, same arithmetic: only float printing could differ.
SAME = 1e-12


def test_xval_cli_evaluate_regular_wave_paper_spamd():
    cli = cli_json("evaluate", "--omega", "0.48", "--pto-stiffness", "3e5", "--pto-damping", "1.5e5", "--tether-length", "17")
    py = spamd.evaluate(3e5, 1.5e5, 17.0, omega_rad_s=0.48)
    assert_same_record(py, cli, SAME)
    assert py["power_w"] > 0.0


def test_xval_cli_evaluate_with_limits_lorentz_drag_amplitude():
    cli = cli_json(
        "evaluate", "--omega", "0.6", "--pto-stiffness", "2e5", "--pto-damping", "1e5", "--tether-length", "20",
        "--wave-amplitude", "0.5", "--drag", "lorentz", "--max-stroke", "0.3", "--max-pitch-deg", "2", "--surface-margin", "0.5",
    )
    py = spamd.evaluate(
        2e5, 1e5, 20.0, omega_rad_s=0.6, wave_amplitude_m=0.5, drag="lorentz", max_stroke_m=0.3, max_pitch_deg=2.0,
        surface_margin_m=0.5,
    )
    assert_same_record(py, cli, SAME)
    assert {c["name"] for c in py["limit_checks"]} >= {"stroke", "pitch"}


def test_xval_cli_evaluate_sea_state():
    args = ["--spectrum", "jonswap", "--hs", "2", "--tp", "10", "--pto-stiffness", "127197", "--pto-damping", "75414", "--tether-length", "17.594"]
    cli = cli_json("evaluate", *args)
    py = spamd.evaluate(127197.0, 75414.0, 17.594, spectrum="jonswap", hs_m=2.0, tp_s=10.0)
    assert_same_record(py, cli, SAME)
    assert py["hs_m"] == 2.0 and py["components"] > 0


def test_xval_cli_evaluate_custom_buoy():
    cli = cli_json(
        "evaluate", "--omega", "0.5", "--pto-stiffness", "1e5", "--pto-damping", "2e5", "--tether-length", "15",
        "--radius", "6", "--submergence", "4", "--weight-to-buoyancy", "0.6", "--no-admissibility",
    )
    buoy = {"preset": "spamd", "radius_m": 6, "submergence_m": 4, "weight_to_buoyancy": 0.6}
    py = spamd.evaluate(1e5, 2e5, 15.0, omega_rad_s=0.5, buoy=buoy, admissibility=False)
    # The CLI labels a flag-modified buoy "(modified by flags)"; the record is otherwise the same.
    assert py["buoy"] == "spamd" and cli["buoy"].startswith("spamd")
    cli["buoy"] = py["buoy"]
    assert_same_record(py, cli, SAME)
    assert py["limit_checks"] == []


def test_xval_cli_optimise_regular_wave_generic():
    cli = cli_json("optimise", "--omega", "0.7", "--buoy", "generic", "--tether-range", "6:40")
    py = spamd.optimise(omega_rad_s=0.7, buoy="generic", tether_range_m=(6.0, 40.0))
    assert_same_record(py, cli, SAME)
    assert py["tether_bounds_m"] == [6.0, 40.0]


def test_xval_cli_optimise_with_heave_limit_and_bounds():
    cli = cli_json("optimise", "--omega", "0.45", "--drag", "off", "--max-heave", "0.5")
    py = spamd.optimise(omega_rad_s=0.45, drag="off", max_heave_m=0.5)
    assert_same_record(py, cli, SAME)
    assert "reactive_bound_w" in py and py["headline"] == "constrained"


def test_xval_cli_optimise_sea_state_with_stroke_limit():
    cli = cli_json("optimise", "--spectrum", "jonswap", "--hs", "2", "--tp", "10", "--max-stroke", "2")
    py = spamd.optimise(spectrum="jonswap", hs_m=2.0, tp_s=10.0, max_stroke_m=2.0)
    assert_same_record(py, cli, SAME)


def test_regress_readme_heave_limited_pure_damper():
    """README: `spamd optimise --omega 0.45 --drag off --max-heave 0.5` finds
    a pure damper at L = 20.11 m absorbing 17.76 kW while the unconstrained
    optimum (58.1 kW) heaves 1.09 m. Four significant figures: 5e-4."""
    o = spamd.optimise(omega_rad_s=0.45, drag="off", max_heave_m=0.5)
    assert math.isclose(o["power_w"], 17.76e3, rel_tol=5e-4)
    assert math.isclose(o["tether_length_m"], 20.11, rel_tol=5e-4)
    assert o["pto_stiffness_n_m"] < 1e-6 * o["pto_damping_n_s_m"]
    assert o["heave_amplitude_m"] <= 0.5 * (1 + 1e-6)
    assert math.isclose(o["unconstrained"]["power_w"], 58.1e3, rel_tol=1e-3)
    assert math.isclose(o["unconstrained"]["heave_amplitude_m"], 1.09, rel_tol=5e-3)


def pm_series(hs_m: float, tp_s: float):
    """Pierson-Moskowitz from its closed form as a pandas Series of S in
    m^2/Hz indexed by frequency in Hz (0.001 Hz steps over 0.02-1 Hz), the
    shape MHKiT hands over."""
    import numpy as np
    import pandas as pd

    f = np.round(np.arange(0.02, 1.0 + 1e-9, 0.001), 6)
    fp = 1.0 / tp_s
    s = 5.0 / 16.0 * hs_m**2 * fp**4 * f**-5 * np.exp(-1.25 * (fp / f) ** 4)
    return pd.Series(s, index=pd.Index(f, name="frequency_hz"))


def test_analytic_tabulated_pm_spectrum_gives_the_parametric_sea_state():
    """A table of the closed form against the parametric spectrum, both
    converged to 1e-5: the tabulation's own error (linear interpolation in
    0.001 Hz steps, the tails beyond 0.02-1 Hz: about 1e-4 of m0)."""
    table = dict(spectrum=pm_series(2.0, 10.0), frequency_unit="hz", density_unit="m2_per_hz")
    parametric = dict(spectrum="pierson_moskowitz", hs_m=2.0, tp_s=10.0)
    design = (1.3e5, 7.5e4, 17.6)
    a = spamd.evaluate(*design, quadrature_rel_tol=1e-5, **table)
    b = spamd.evaluate(*design, quadrature_rel_tol=1e-5, **parametric)
    assert a["spectrum"] == "table" and b["spectrum"] == "pierson_moskowitz"
    assert math.isclose(a["tp_s"], 10.0, rel_tol=1e-9)  # 0.1 Hz is a node
    assert math.isclose(a["hs_m"], 2.0, rel_tol=2e-4), a["hs_m"]
    assert math.isclose(a["power_w"], b["power_w"], rel_tol=5e-4), (a["power_w"], b["power_w"])
    o = spamd.optimise(**table)
    p = spamd.optimise(**parametric)
    assert math.isclose(o["power_w"], p["power_w"], rel_tol=1e-3), (o["power_w"], p["power_w"])
    # The same table as a (frequency, density) pair in rad/s.
    import numpy as np

    series = pm_series(2.0, 10.0)
    pair = (2 * np.pi * series.index.to_numpy(), series.to_numpy() / (2 * np.pi))
    c = spamd.evaluate(*design, quadrature_rel_tol=1e-5, spectrum=pair, frequency_unit="rad_s", density_unit="m2_s_per_rad")
    assert math.isclose(c["power_w"], a["power_w"], rel_tol=1e-9)
