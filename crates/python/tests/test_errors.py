"""Bad input raises spamd.SpamdError (a ValueError) naming the field, the
value and the rule, from every function; the rules are the library's
(analytic_*: the values break a stated rule, so the error is certain)."""

from __future__ import annotations

import math

import pytest

import spamd


def test_analytic_negative_damping_names_field_value_rule():
    with pytest.raises(spamd.SpamdError) as e:
        spamd.evaluate(1e5, -1.0, 17.0, omega_rad_s=0.48)
    assert isinstance(e.value, ValueError)
    assert e.value.field == "pto_damping_n_s_m"
    assert e.value.value == -1.0
    assert ">= 0" in e.value.rule


def test_analytic_omega_out_of_range():
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(omega_rad_s=500.0)
    assert (e.value.field, e.value.value) == ("omega_rad_s", 500.0)
    assert "100" in e.value.rule


def test_analytic_omega_missing_for_a_regular_wave():
    with pytest.raises(spamd.SpamdError) as e:
        spamd.evaluate(1e5, 1e5, 17.0)
    assert e.value.field == "omega_rad_s" and "required" in e.value.rule


def test_analytic_custom_buoy_rule_has_its_json_path():
    with pytest.raises(spamd.SpamdError) as e:
        spamd.evaluate(1e5, 1e5, 17.0, omega_rad_s=0.5, buoy={"preset": "spamd", "radius_m": -5})
    assert e.value.field == "buoy.radius_m"
    assert e.value.value == "-5"
    assert e.value.rule


def test_analytic_unknown_buoy_field_is_refused():
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(omega_rad_s=0.5, buoy={"preset": "spamd", "radius": 6})
    assert "radius" in str(e.value)


def test_analytic_pitch_limit_reported_in_degrees():
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(omega_rad_s=0.5, max_pitch_deg=-3.0)
    assert e.value.field == "max_pitch_deg"
    assert math.isclose(e.value.value, -3.0, rel_tol=1e-12)


def test_analytic_sea_state_rules():
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(spectrum="jonswap", hs_m=-2.0, tp_s=10.0)
    assert (e.value.field, e.value.value) == ("hs_m", -2.0)
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(spectrum="jonswap", hs_m=2.0, tp_s=10.0, omega_rad_s=0.5)
    assert e.value.field == "omega_rad_s"
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(spectrum="bretschneider", hs_m=2.0, tp_s=10.0)
    assert e.value.field == "spectrum" and "jonswap" in e.value.rule


def test_analytic_tether_range_inverted():
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(omega_rad_s=0.5, tether_range_m=(30.0, 10.0))
    assert e.value.field == "tether_range_m"


def test_analytic_hydro_sphere_above_the_surface():
    with pytest.raises(spamd.SpamdError) as e:
        spamd.hydro(radius_m=5, centre_depth_m=3, water_depth_m=60, omega_rad_s=[0.5])
    assert e.value.field == "centre_depth_m" and e.value.value == 3.0
    with pytest.raises(spamd.SpamdError) as e:
        spamd.hydro(radius_m=5, submergence_m=-1, water_depth_m=60, omega_rad_s=[0.5])
    assert (e.value.field, e.value.value) == ("submergence_m", -1.0)


def test_analytic_study_error_names_its_json_path(tmp_path):
    study = {
        "schema_version": 1,
        "name": "bad",
        "kind": "frequency_sweep",
        "buoys": [{"preset": "spamd", "weight_to_buoyancy": 1.5}],
        "frequencies": {"list": [0.5]},
    }
    with pytest.raises(spamd.SpamdError) as e:
        spamd.run_study(study, out=tmp_path / "bad", quiet=True)
    assert e.value.field is not None and "weight_to_buoyancy" in e.value.field
    assert e.value.value == "1.5"


def test_analytic_tabulated_spectrum_rules():
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(spectrum=([0.1, 0.05], [1.0, 2.0]), frequency_unit="hz", density_unit="m2_per_hz")
    assert e.value.field == "spectrum" and "index 1: frequency 0.05 hz" in e.value.rule
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(spectrum=([0.05, 0.1], [1.0, 2.0]), density_unit="m2_per_hz")
    assert e.value.field == "frequency_unit" and "stated" in e.value.rule
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(spectrum=([0.05, 0.1], [1.0, 2.0]), frequency_unit="hz", density_unit="m2_per_hz", hs_m=2.0)
    assert e.value.field == "hs_m"
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(spectrum="jonswap", hs_m=2.0, tp_s=10.0, frequency_unit="hz")
    assert e.value.field == "frequency_unit"
    with pytest.raises(spamd.SpamdError) as e:
        spamd.optimise(spectrum=3.0)
    assert e.value.field == "spectrum"
