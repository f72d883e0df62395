//! The frequency sweep's fields of the study file, and the
//! `trajectory_samples` rule the regular-wave kinds share.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::StudyError;
use crate::file::default_true;
use crate::study::{root, Ctx};

/// Most trajectory samples per period a study may record.
pub(crate) const MAX_TRAJECTORY_SAMPLES: usize = 10_000;

/// The frequency sweep's fields of the study file.
#[derive(Debug, Clone, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FrequencySweepWire {
    /// Also optimise each buoy's generic counterpart and report
    /// q = RCW / RCW_generic (default true).
    #[serde(default = "default_true")]
    pub compare_generic: bool,
    /// Samples of the trajectory per period to record at each case (0 = none).
    #[serde(default)]
    #[schemars(extend("maximum" = MAX_TRAJECTORY_SAMPLES))]
    pub trajectory_samples: usize,
}

/// Validates a `trajectory_samples` field.
pub(crate) fn trajectory_samples(cx: &Ctx, n: usize) -> Result<usize, StudyError> {
    if n > MAX_TRAJECTORY_SAMPLES {
        return Err(cx.err(
            &root().key("trajectory_samples"),
            n,
            format!("must be <= {MAX_TRAJECTORY_SAMPLES}"),
        ));
    }
    Ok(n)
}
