//! One study `buoy` object on its own (an entry of a study's `buoys`), as
//! the CLI's `--buoy-file` and buoy flags give it: read and validated by
//! the study's own rules, with the study's errors.

use spamd_model::{Buoy, Environment, ModelError};

use super::validate::{buoy_spec, wire_field};
use super::{root, Ctx};
use crate::error::StudyError;
use crate::file::{parse_object, BuoyWire};

/// Parses `text`, one study `buoy` object named `file` in errors, into its
/// validated buoy in `env`. Unknown fields, wrong types and broken rules
/// give the errors a study gives for the same object, their paths relative
/// to it (`radius_m`, `offset`, ...).
pub fn parse_buoy(text: &str, file: &str, env: Environment) -> Result<Buoy, StudyError> {
    let cx = Ctx::new(text, file);
    let wire: BuoyWire = parse_object(text, file)?;
    let spec = buoy_spec(&cx, &root(), &wire)?;
    Buoy::new(spec, env).map_err(|e| match e {
        ModelError::InvalidInput { field, value, rule } => {
            cx.err(&root().key(wire_field(field)), value, rule)
        }
        other => cx.err(&root(), "{...}", other.to_string()),
    })
}
