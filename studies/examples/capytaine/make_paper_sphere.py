"""Regenerates paper-sphere.nc: Capytaine's panel-method coefficients of the
paper's sphere (radius 5 m, centre 8 m deep, water 60 m deep, rho 1025,
g 9.81) at 17 frequencies in 0.3-1.5 rad/s, the six rigid-body DOFs about the
centre, waves toward +x. Not run by CI; the file is committed. Needs capytaine (tested
with 2.3.1) and netCDF4 from PyPI:

    python studies/examples/capytaine/make_paper_sphere.py

Mesh: Capytaine's own sphere mesher at resolution (24, 48), 1,152 panels;
about 1 % from the multipole solution in added mass and excitation
(docs/HYDRO.md section 11 gives the measured differences).
"""
from pathlib import Path

import capytaine as cpt
import numpy as np
import xarray as xr

centre = (0.0, 0.0, -8.0)
mesh = cpt.mesh_sphere(radius=5.0, center=centre, resolution=(24, 48))
body = cpt.FloatingBody(
    mesh=mesh,
    dofs=cpt.rigid_body_dofs(rotation_center=centre),
    center_of_mass=centre,
    name="paper_sphere",
)
body.inertia_matrix = body.compute_rigid_body_inertia()
body.hydrostatic_stiffness = body.immersed_part().compute_hydrostatic_stiffness()
test = xr.Dataset(
    coords={
        "omega": np.linspace(0.3, 1.5, 17),
        "wave_direction": [0.0],
        "radiating_dof": list(body.dofs),
        "water_depth": [60.0],
        "rho": [1025.0],
        "g": [9.81],
    }
)
dataset = cpt.BEMSolver().fill_dataset(test, body)
out = Path(__file__).with_name("paper-sphere.nc")
cpt.export_dataset(out, dataset, format="netcdf")
print(f"wrote {out}")
