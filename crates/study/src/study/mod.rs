//! The validated study: the common part every kind shares ([`Common`]:
//! buoys resolved into [`Variant`]s, frequencies, hydrodynamic source,
//! optimiser settings) and the validated section of its kind, behind the
//! kind-erased [`crate::kinds::Erased`]. Domain types hold no wire types.

mod grid;
mod validate;

#[cfg(test)]
mod tests;

use spamd_model::{Buoy, WaveCase};
use spamd_optimise::passive::Settings;

use crate::error::StudyError;
use crate::hydro::HydroChoice;
use crate::kinds::{Erased, StudyKind};

pub(crate) use grid::{parameter_grid, GridPoint};
pub use validate::MAX_OMEGA_RAD_S;
pub(crate) use validate::{common, designs, root, values, Ctx};

/// A validated study, ready to plan and run.
pub struct Study {
    pub(crate) kind: StudyKind,
    pub(crate) common: Common,
    pub(crate) section: Box<dyn Erased>,
}

impl std::fmt::Debug for Study {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Study")
            .field("name", &self.common.name)
            .field("kind", &self.kind)
            .field("variants", &self.common.variants.len())
            .finish()
    }
}

impl Study {
    /// The study's name.
    pub fn name(&self) -> &str {
        &self.common.name
    }

    /// Its kind.
    pub fn kind(&self) -> StudyKind {
        self.kind
    }

    /// Number of variants (buoys times design-grid points).
    pub fn variant_count(&self) -> usize {
        self.common.variants.len()
    }

    /// Number of cases the study plans.
    pub fn case_count(&self) -> usize {
        self.section.case_count(&self.common)
    }
}

/// Parses and validates a study file; `file` names it in errors.
pub fn parse_study(text: &str, file: &str) -> Result<Study, StudyError> {
    let split = crate::file::parse_common(text, file)?;
    let cx = Ctx::new(text, file);
    let kind = split.common.kind;
    let section = kind.dispatch(crate::kinds::Validate {
        cx: &cx,
        split: &split,
    })?;
    let (common, section) = section;
    Ok(Study {
        kind,
        common,
        section,
    })
}

/// What every kind shares.
#[derive(Debug, Clone)]
pub(crate) struct Common {
    /// Study name.
    pub name: String,
    /// Buoy / wave / bound combinations, in file order (design sweeps: buoy
    /// major, then the parameter grid in row-major order).
    pub variants: Vec<Variant>,
    /// Wave frequencies, rad/s, in file order.
    pub frequencies_rad_s: Vec<f64>,
    /// Coefficient source.
    pub hydro: HydroChoice,
    /// Optimiser settings (method, regime tolerance).
    pub optimiser: Settings,
}

/// One buoy with its wave and tether bounds (one grid point of a design sweep).
#[derive(Debug, Clone)]
pub(crate) struct Variant {
    /// Position in [`Common::variants`].
    pub index: usize,
    /// Label of the buoy in outputs.
    pub buoy_name: String,
    /// The validated buoy.
    pub buoy: Buoy,
    /// Its generic counterpart, when the study compares.
    pub generic: Option<Buoy>,
    /// Wave amplitude, drag and D(kh).
    pub wave: WaveCase,
    /// Lower tether bound, m.
    pub tether_min_m: f64,
    /// Upper tether bound, m.
    pub tether_max_m: f64,
    /// Swept parameter values of this grid point (name, value).
    pub parameters: Vec<(String, f64)>,
}

impl Variant {
    /// The passive problem with K and B free and L in this variant's bounds.
    pub fn free_problem(&self) -> spamd_optimise::passive::Problem {
        use spamd_optimise::passive::{Bounds, Problem, TetherChoice, Variable};
        Problem {
            stiffness: Variable::Free,
            damping: Variable::Free,
            tether: TetherChoice::Range(Bounds {
                min: self.tether_min_m,
                max: self.tether_max_m,
            }),
        }
    }
}

/// How a kind lays out its variants: the design grid (one empty point for
/// kinds without one) and whether each buoy gets its generic counterpart.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    /// Grid points, each a list of (parameter position, name, value).
    pub grid: Vec<GridPoint>,
    /// Build the generic counterpart of every offset-mass buoy.
    pub compare_generic: bool,
}

impl Layout {
    /// No grid, no generic counterpart.
    pub fn single() -> Self {
        Self {
            grid: vec![Vec::new()],
            compare_generic: false,
        }
    }
}
