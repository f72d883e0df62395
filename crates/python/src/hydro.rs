//! `hydro_dataset`: multipole coefficients of a submerged sphere as the
//! labelled dataset `spamd_model::hydro::dataset` defines (Capytaine's
//! layout, its exp(-i omega t) convention), handed to Python as plain
//! lists so `spamd.hydro` builds an `xarray.Dataset` from it without any
//! knowledge of the layout.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use spamd_model::hydro::dataset::{capytaine_dataset, AttributeValue, LabelledDataset, Values};
use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::{Environment, ModelError, WaterDepth};

use crate::error::{detached, model_error, spamd_error};

/// Attributes as a dict of str to str or float.
fn attributes<'py>(
    py: Python<'py>,
    attrs: &[(String, AttributeValue)],
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (k, v) in attrs {
        match v {
            AttributeValue::Text(t) => dict.set_item(k, t)?,
            AttributeValue::Real(x) => dict.set_item(k, *x)?,
        }
    }
    Ok(dict)
}

/// The dataset as `{"dimensions": [(name, size)], "variables": [{"name",
/// "dimensions", "kind": "real" | "complex" | "text", "values" (flat,
/// row-major; complex as (re list, im list)), "attributes", "coordinate"}],
/// "attributes": {...}}`.
fn to_python<'py>(py: Python<'py>, d: &LabelledDataset) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("dimensions", d.dimensions.clone())?;
    let variables = PyList::empty(py);
    for v in &d.variables {
        let var = PyDict::new(py);
        var.set_item("name", &v.name)?;
        var.set_item("dimensions", v.dimensions.clone())?;
        match &v.values {
            Values::Real(x) => {
                var.set_item("kind", "real")?;
                var.set_item("values", x.clone())?;
            }
            Values::Complex(z) => {
                var.set_item("kind", "complex")?;
                let re: Vec<f64> = z.iter().map(|c| c.re).collect();
                let im: Vec<f64> = z.iter().map(|c| c.im).collect();
                var.set_item("values", (re, im))?;
            }
            Values::Text(t) => {
                var.set_item("kind", "text")?;
                var.set_item("values", t.clone())?;
            }
        }
        var.set_item("attributes", attributes(py, &v.attributes)?)?;
        var.set_item("coordinate", v.coordinate)?;
        variables.append(var)?;
    }
    out.set_item("variables", variables)?;
    out.set_item("attributes", attributes(py, &d.attributes)?)?;
    Ok(out)
}

/// Multipole coefficients of the sphere (radius, centre depth or
/// submergence, water depth; `inf` for deep water) at `omega_rad_s`, in
/// water of `rho_kg_m3` and gravity `g_m_s2`, to `rel_tol`, as the
/// labelled dataset of Capytaine's layout (see `to_python`).
#[pyfunction]
#[pyo3(signature = (radius_m, centre_depth_m, submergence_m, water_depth_m, omega_rad_s, rho_kg_m3, g_m_s2, rel_tol))]
#[allow(clippy::too_many_arguments)] // the keywords of the Python function, one each
pub fn hydro_dataset<'py>(
    py: Python<'py>,
    radius_m: f64,
    centre_depth_m: Option<f64>,
    submergence_m: Option<f64>,
    water_depth_m: f64,
    omega_rad_s: Vec<f64>,
    rho_kg_m3: f64,
    g_m_s2: f64,
    rel_tol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let water_depth = if water_depth_m.is_infinite() && water_depth_m > 0.0 {
        WaterDepth::Infinite
    } else {
        WaterDepth::Finite(water_depth_m)
    };
    if omega_rad_s.is_empty() {
        return Err(spamd_error(
            py,
            "omega_rad_s",
            f64::NAN,
            "must hold at least one frequency",
        ));
    }
    let geometry =
        spamd_study::single::sphere_geometry(radius_m, centre_depth_m, submergence_m, water_depth)
            .map_err(|e| model_error(py, e, &|f| f.to_string()))?;
    let env = Environment { rho_kg_m3, g_m_s2 };
    let dataset = detached(py, || -> Result<LabelledDataset, ModelError> {
        let solver = Multipole::new(
            geometry,
            env,
            MultipoleSettings {
                rel_tol,
                ..MultipoleSettings::default()
            },
        )?;
        let rows = omega_rad_s
            .iter()
            .map(|&w| {
                spamd_study::single::check_omega(w)?;
                solver.solve(w).map(|r| r.coefficients)
            })
            .collect::<Result<Vec<_>, _>>()?;
        // The words `spamd hydro --netcdf` writes.
        let provenance = format!("spamd multipole (Linton 1991), relative tolerance {rel_tol}");
        capytaine_dataset(&geometry, &env, &rows, &provenance)
    })?
    .map_err(|e| model_error(py, e, &|f| f.to_string()))?;
    to_python(py, &dataset)
}
