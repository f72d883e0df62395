//! `spamd._native`: the extension module of the `spamd` Python package.
//!
//! Every function here takes the keyword dictionary its Python wrapper in
//! `python/spamd/__init__.py` builds (the wrappers hold the signatures,
//! defaults and docstrings users see), turns it into the library's
//! validated inputs, calls the library crates (`spamd_study::single` for
//! what `spamd evaluate` / `spamd optimise` compute, the study engine for
//! studies, `spamd_model::hydro` for coefficients) with the GIL released,
//! and returns plain Python values. No physics and no record layout live
//! here: records are the CLI's `--json` objects, converted generically.

mod convert;
mod error;
mod hydro;
mod request;
mod study;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use convert::{record_to_python, Kwargs};
use error::{constrained_error, detached, model_error, optimise_error};
use request::{Common, SeaOrWave};
use spamd_model::{HydroSource as _, PtoSettings};
use spamd_study::single::{evaluate_regular, evaluate_sea, optimise_regular, optimise_sea};

/// One design (K, B, L) in a regular wave or a sea state: the record of
/// `spamd evaluate --json`.
#[pyfunction]
fn evaluate<'py>(py: Python<'py>, kwargs: Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    let mut k = Kwargs::new(kwargs);
    let c = Common::read(&mut k)?;
    let pto = PtoSettings {
        stiffness_n_m: k.f64_required("pto_stiffness_n_m")?,
        damping_n_s_m: k.f64_required("pto_damping_n_s_m")?,
        tether_length_m: k.f64_required("tether_length_m")?,
    };
    let bins = request::bins(&mut k)?;
    k.finish()?;
    let rename = request::rename;
    let buoy = &c.buoy;
    match &c.wave {
        SeaOrWave::Wave { omega_rad_s, wave } => {
            let out = detached(py, || {
                let hydro = c.source.coefficients(*omega_rad_s)?;
                evaluate_regular(buoy, &hydro, &pto, wave, &c.limits)
            })?
            .map_err(|e| model_error(py, e, &rename))?;
            record_to_python(py, &out.record(&c.name, buoy))
        }
        SeaOrWave::Sea { sea, depth_factor } => {
            let out = detached(py, || {
                evaluate_sea(
                    buoy,
                    &c.source,
                    None,
                    sea,
                    &pto,
                    &c.limits,
                    *depth_factor,
                    bins.as_ref(),
                )
            })?
            .map_err(|e| model_error(py, e, &rename))?;
            record_to_python(py, &out)
        }
    }
}

/// The best passive design (K >= 0, B >= 0, L) under the limits in a
/// regular wave or a sea state: the record of `spamd optimise --json`.
#[pyfunction]
fn optimise<'py>(py: Python<'py>, kwargs: Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    let mut k = Kwargs::new(kwargs);
    let c = Common::read(&mut k)?;
    let problem = request::problem(&mut k, &c.buoy)?;
    let method = request::method(&mut k)?;
    let bounds = k.bool("bounds", false)?;
    k.finish()?;
    let rename = request::rename;
    let buoy = &c.buoy;
    match &c.wave {
        SeaOrWave::Wave { omega_rad_s, wave } => {
            if bounds {
                return Err(error::spamd_error_text(
                    py,
                    "bounds",
                    "True",
                    "applies to a sea state only (a regular wave's optimum always reports its bounds under limits)",
                ));
            }
            let out = detached(py, || {
                let hydro = c
                    .source
                    .coefficients(*omega_rad_s)
                    .map_err(spamd_optimise::constrained::ConstrainedError::Model)?;
                optimise_regular(buoy, &hydro, wave, &problem, method, &c.limits)
            })?
            .map_err(|e| constrained_error(py, e, &rename))?;
            record_to_python(py, &out.record(&c.name))
        }
        SeaOrWave::Sea { sea, depth_factor } => {
            let out = detached(py, || {
                optimise_sea(
                    buoy,
                    &c.source,
                    None,
                    sea,
                    *depth_factor,
                    &problem,
                    &c.limits,
                    bounds,
                )
            })?
            .map_err(|e| optimise_error(py, e, &rename))?;
            record_to_python(py, &out.record(&c.name))
        }
    }
}

/// The module: `evaluate`, `optimise`, `hydro_dataset`, `run_study`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(optimise, m)?)?;
    m.add_function(wrap_pyfunction!(hydro::hydro_dataset, m)?)?;
    m.add_function(wrap_pyfunction!(study::run_study, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
