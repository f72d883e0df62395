//! Ranges of study-file values that the schema states (as `schemars`
//! transforms of the wire types) and validation checks.

use schemars::Schema;
use serde_json::{json, Value};

/// Highest wave frequency a study may ask for, rad/s: ocean waves are below
/// about 10 rad/s; far above, the impedance becomes numerically singular.
pub const MAX_OMEGA_RAD_S: f64 = 100.0;

/// A number (or an absent one) finite and > 0.
pub(crate) fn positive(schema: &mut Schema) {
    schema.insert("exclusiveMinimum".into(), json!(0));
}

/// A list or range (`ValuesWire`) whose every value meets `each`.
fn values_meeting(schema: &mut Schema, each: Value) {
    schema.insert(
        "properties".into(),
        json!({
            "list": { "items": each },
            "range": { "properties": { "from": each, "to": each } },
        }),
    );
}

/// A list or range of values > 0.
pub(crate) fn positive_values(schema: &mut Schema) {
    values_meeting(schema, json!({ "exclusiveMinimum": 0 }));
}

/// A list or range of wave frequencies, rad/s, in the range a study takes.
pub(crate) fn frequency_values(schema: &mut Schema) {
    values_meeting(
        schema,
        json!({
            "minimum": spamd_model::error::ranges::MIN_OMEGA_RAD_S,
            "maximum": MAX_OMEGA_RAD_S,
        }),
    );
}
