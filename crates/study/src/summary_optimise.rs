//! Summaries of optimisation studies (wired with the optimiser crate).

use serde_json::Value;

use crate::domain::{Study, Variant};

/// Adds optimisation digests to a variant summary.
pub fn extend(_study: &Study, _v: &Variant, _records: &[&Value], _s: &mut Value) {}
