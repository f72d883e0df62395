//! Amplitude, stroke, force and admissibility limits (SPEC section 9.2):
//! the definitions live with the model ([`spamd_model::limits`]); this
//! module adds the duals the cone programs give.

pub(crate) use spamd_model::limits::LimitMap;
pub use spamd_model::limits::{LimitName, LimitValue, Limits};

/// Builds a [`LimitValue`] with its dual; `active_tol` is the relative
/// tolerance for "binds".
pub(crate) fn limit_value(
    name: LimitName,
    limit: f64,
    value: f64,
    dual: Option<f64>,
    active_tol: f64,
) -> LimitValue {
    let mut v = LimitValue::new(name, limit, value);
    v.dual_w_per_unit = dual;
    v.active = v.ratio >= 1.0 - active_tol;
    v
}

/// Names of the active limits.
pub(crate) fn active_names(values: &[LimitValue]) -> Vec<LimitName> {
    values.iter().filter(|v| v.active).map(|v| v.name).collect()
}
