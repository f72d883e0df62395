"""WecOptTool round trip: spamd.hydro's dataset through
wecopttool.WEC.from_bem, heave only, unconstrained optimal control of a
heave PTO in a regular wave, against spamd's heave-only bound
|X3|^2 A^2 / (8 B33) (drag off) from the CLI's coefficients (xval_cli_*).
The wave has one frequency, f1; the dataset also holds its harmonics 2 f1
and 3 f1 because WecOptTool's state drops the sine of its highest
frequency (nfreq = 1 would see no power at all). With an ideal force the
optimum is complex-conjugate control, whose power is that bound exactly;
1e-6 relative is the optimiser's convergence, far below any modelling
difference (measured: 2e-13)."""

from __future__ import annotations

import math

import numpy as np
import wecopttool as wot

import spamd

from conftest import cli_json

#: The paper's generic buoy's hull: r = 5 m, centre 8 m deep, h = 60 m.
RADIUS_M, CENTRE_M, DEPTH_M = 5.0, 8.0, 60.0
OMEGA_RAD_S = 0.48
NFREQ = 3
AMPLITUDE_M = 0.1
RHO, G = 1025.0, 9.81


def heave_bound_w() -> float:
    """spamd's heave-only bound from `spamd hydro --json` (exp(+j omega t))."""
    row = cli_json(
        "hydro", "--radius", str(RADIUS_M), "--centre-depth", str(CENTRE_M), "--water-depth", str(DEPTH_M),
        "--omega", str(OMEGA_RAD_S),
    )[0]
    x3 = complex(*row["excitation_heave_n_m"])
    return abs(x3) ** 2 * AMPLITUDE_M**2 / (8.0 * row["damping_heave_n_s_m"])


def wecopttool_heave_optimum_w(ds) -> float:
    """WecOptTool's optimal heave power for the dataset `ds` (Capytaine's
    layout, NFREQ harmonics of OMEGA_RAD_S) in the regular wave."""
    heave = ds.sel(radiating_dof=["Heave"], influenced_dof=["Heave"])
    bem = wot.change_bem_convention(heave.copy())
    # The structure's mass and stiffness do not change the bound (a reactive
    # PTO cancels them); a neutrally buoyant sphere and no waterplane.
    mass_kg = RHO * 4.0 / 3.0 * math.pi * RADIUS_M**3
    dims = ("influenced_dof", "radiating_dof")
    if "inertia_matrix" not in bem:
        bem["inertia_matrix"] = (dims, [[mass_kg]])
    if "hydrostatic_stiffness" not in bem:
        bem["hydrostatic_stiffness"] = (dims, [[0.0]])
    f1 = OMEGA_RAD_S / (2.0 * math.pi)
    nfreq = NFREQ
    pto = wot.pto.PTO(ndof=1, kinematics=np.eye(1), names=["heave PTO"])
    wec = wot.WEC.from_bem(bem, f_add={"PTO": pto.force_on_wec}, min_damping=None)
    waves = wot.waves.regular_wave(f1, nfreq, freq=f1, amplitude=AMPLITUDE_M, phase=0.0)
    result = wec.solve(waves, pto.mechanical_average_power, nstate_opt=2 * nfreq)[0]
    return -float(result.fun)


def test_xval_cli_wecopttool_heave_optimal_control_reaches_the_heave_bound():
    ds = spamd.hydro(
        radius_m=RADIUS_M, centre_depth_m=CENTRE_M, water_depth_m=DEPTH_M, omega_rad_s=[OMEGA_RAD_S * (i + 1) for i in range(NFREQ)],
        rho_kg_m3=RHO, g_m_s2=G,
    )
    absorbed_w = wecopttool_heave_optimum_w(ds)
    bound_w = heave_bound_w()
    assert math.isclose(absorbed_w, bound_w, rel_tol=1e-6), (absorbed_w, bound_w)
    # The number a previous engineer measured WecOptTool reproducing (regress).
    assert math.isclose(bound_w, 23_368.46, rel_tol=1e-6)


def test_xval_cli_netcdf_file_through_wecopttools_reader_reaches_the_heave_bound(tmp_path):
    """`spamd hydro --netcdf` read back by WecOptTool's own reader
    (wot.read_netcdf: xarray plus Capytaine's merge of complex values), as
    a user would load a Capytaine file, then the same optimum."""
    import subprocess

    from conftest import spamd_binary

    path = tmp_path / "spamd.nc"
    omegas = ",".join(str(OMEGA_RAD_S * (i + 1)) for i in range(NFREQ))
    subprocess.run(
        [str(spamd_binary()), "hydro", "--radius", str(RADIUS_M), "--centre-depth", str(CENTRE_M),
         "--water-depth", str(DEPTH_M), "--omega", omegas, "--netcdf", str(path)],
        check=True, capture_output=True,
    )
    ds = wot.read_netcdf(str(path))
    assert ds["added_mass"].dtype.kind == "f" and ds["excitation_force"].dtype.kind == "c"
    absorbed_w = wecopttool_heave_optimum_w(ds)
    assert math.isclose(absorbed_w, heave_bound_w(), rel_tol=1e-6), absorbed_w
