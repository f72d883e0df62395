"""spamd.hydro: the dataset opens as xarray in Capytaine's layout
(analytic_*: what the layout must be), holds the CLI's multipole numbers
in Capytaine's exp(-i omega t) convention (xval_cli_*: the same solver, so
1e-12 relative), and survives Capytaine's netCDF export and xarray's read
with Capytaine's merge of complex values (xval_capytaine_*: float64 in a
file is exact)."""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from capytaine.io.xarray import export_dataset, merge_complex_values

import spamd

from conftest import cli_json

PAPER = dict(radius_m=5.0, centre_depth_m=8.0, water_depth_m=60.0)
OMEGAS = [0.5, 1.0]
SAME = 1e-12


def paper_dataset() -> xr.Dataset:
    return spamd.hydro(omega_rad_s=OMEGAS, **PAPER)


def test_analytic_layout_is_capytaines():
    ds = paper_dataset()
    assert isinstance(ds, xr.Dataset)
    assert ds.sizes["omega"] == 2 and ds.sizes["wave_direction"] == 1
    dofs = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
    assert list(ds["radiating_dof"].values) == dofs and list(ds["influenced_dof"].values) == dofs
    np.testing.assert_allclose(ds["omega"].values, OMEGAS, rtol=SAME)
    for name in ("added_mass", "radiation_damping"):
        assert ds[name].dims == ("omega", "radiating_dof", "influenced_dof")
        assert ds[name].dtype == np.float64
    for name in ("Froude_Krylov_force", "diffraction_force", "excitation_force"):
        assert ds[name].dims == ("omega", "wave_direction", "influenced_dof")
        assert ds[name].dtype == np.complex128
    for name in ("g", "rho", "water_depth"):
        assert name in ds.coords
    assert math.isclose(float(ds["rho"]), 1025.0, rel_tol=SAME)
    # Excitation = Froude-Krylov + diffraction, as Capytaine defines it.
    np.testing.assert_allclose(
        ds["excitation_force"].values,
        (ds["Froude_Krylov_force"] + ds["diffraction_force"]).values,
        rtol=SAME,
    )


def test_analytic_submergence_is_centre_depth_less_radius():
    a = spamd.hydro(radius_m=5.0, submergence_m=3.0, water_depth_m=60.0, omega_rad_s=OMEGAS)
    b = paper_dataset()
    np.testing.assert_allclose(a["added_mass"].values, b["added_mass"].values, rtol=SAME)


def test_xval_cli_values_in_capytaine_convention():
    ds = paper_dataset()
    rows = cli_json("hydro", "--radius", "5", "--centre-depth", "8", "--water-depth", "60", "--omega", "0.5,1.0")
    for i, row in enumerate(rows):
        at = ds.isel(omega=i)
        heave = dict(radiating_dof="Heave", influenced_dof="Heave")
        surge = dict(radiating_dof="Surge", influenced_dof="Surge")
        assert math.isclose(float(at["added_mass"].sel(heave)), row["added_mass_heave_kg"], rel_tol=SAME)
        assert math.isclose(float(at["added_mass"].sel(surge)), row["added_mass_surge_kg"], rel_tol=SAME)
        assert math.isclose(float(at["radiation_damping"].sel(heave)), row["damping_heave_n_s_m"], rel_tol=SAME)
        assert math.isclose(float(at["radiation_damping"].sel(surge)), row["damping_surge_n_s_m"], rel_tol=SAME)
        # spamd's exp(+j omega t) excitation is the conjugate of Capytaine's.
        for dof, key in (("Heave", "excitation_heave_n_m"), ("Surge", "excitation_surge_n_m")):
            got = complex(at["excitation_force"].sel(influenced_dof=dof).values.item())
            want = complex(*row[key]).conjugate()
            assert abs(got - want) <= SAME * abs(want)
        fk = complex(at["Froude_Krylov_force"].sel(influenced_dof="Heave").values.item())
        want = complex(*row["froude_krylov_heave_n_m"]).conjugate()
        assert abs(fk - want) <= SAME * abs(want)


def test_xval_capytaine_netcdf_round_trip(tmp_path):
    ds = paper_dataset()
    path = tmp_path / "sphere.nc"
    export_dataset(path, ds, format="netcdf")
    with xr.open_dataset(path) as opened:
        back = merge_complex_values(opened.load())
    for name in ("added_mass", "radiation_damping", "Froude_Krylov_force", "diffraction_force", "excitation_force"):
        np.testing.assert_allclose(back[name].values, ds[name].values, rtol=1e-15, atol=0.0)
    assert list(back["influenced_dof"].values) == list(ds["influenced_dof"].values)


def test_xval_cli_netcdf_file_equals_the_python_dataset(tmp_path):
    """`spamd hydro --netcdf` writes the same layout (one Rust definition)."""
    import subprocess

    from conftest import spamd_binary

    path = tmp_path / "cli.nc"
    subprocess.run(
        [str(spamd_binary()), "hydro", "--radius", "5", "--centre-depth", "8", "--water-depth", "60", "--omega", "0.5,1.0", "--netcdf", str(path)],
        check=True, capture_output=True,
    )
    ds = paper_dataset()
    with xr.open_dataset(path) as opened:
        cli = merge_complex_values(opened.load())
    assert set(cli.data_vars) == set(ds.data_vars)
    for name in ds.data_vars:
        np.testing.assert_allclose(cli[name].values, ds[name].values, rtol=SAME)


def test_analytic_deep_water_is_accepted():
    ds = spamd.hydro(radius_m=5.0, submergence_m=3.0, omega_rad_s=[0.8])
    assert math.isinf(float(ds["water_depth"])) or float(ds["water_depth"]) > 1e6
