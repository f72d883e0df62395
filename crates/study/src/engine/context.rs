//! What a case computation sees besides its variant and item.

use crate::hydro::HydroProvider;
use crate::study::common::Common;

/// What a case computation sees besides its variant and item.
pub(crate) struct RunContext<'a> {
    /// The study's common part.
    pub common: &'a Common,
    /// The run's hydrodynamics.
    pub hydro: &'a HydroProvider,
}
