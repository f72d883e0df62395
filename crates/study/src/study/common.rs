//! What every kind shares: the validated common part of a study and its
//! variants.

use spamd_model::{Buoy, WaveCase};
use spamd_optimise::passive::Settings;

use crate::hydro::HydroChoice;

/// One grid point: (position of the parameter in the list, name, value).
pub(crate) type GridPoint = Vec<(usize, String, f64)>;

/// An input file a study reads.
#[derive(Debug, Clone)]
pub(crate) struct InputFile {
    /// Its file name, under which a run keeps a copy in `inputs/`.
    pub name: String,
    /// SHA-256 of its content.
    pub sha256: String,
    /// Its content as read (copied into a run's `inputs/`).
    pub bytes: std::sync::Arc<[u8]>,
}

/// What every kind shares.
#[derive(Debug, Clone)]
pub(crate) struct Common {
    /// Study name.
    pub name: String,
    /// Files the study reads (a `wamit` source's), in the order read.
    pub inputs: Vec<InputFile>,
    /// The feasible buoy / wave / bound combinations, in file order (design
    /// sweeps: buoy major, then the parameter grid in row-major order). A
    /// variant's [`Variant::index`] counts the infeasible ones too: look a
    /// variant up by index with [`Common::variant`], not by position.
    pub variants: Vec<Variant>,
    /// The design-grid points whose design breaks a rule of the model
    /// (docs/SPEC.md section 8.6), in index order: their cases are
    /// recorded as infeasible, not run. Empty for a kind without a grid.
    pub infeasible: Vec<InfeasibleVariant>,
    /// Wave frequencies, rad/s, in file order.
    pub frequencies_rad_s: Vec<f64>,
    /// Coefficient source.
    pub hydro: HydroChoice,
    /// Optimiser settings (method, regime tolerance).
    pub optimiser: Settings,
    /// The tether bounds the file gives (`optimiser.tether_min_m`,
    /// `tether_max_m`), m; `None` where each variant takes the default
    /// (r, min(9 r, the room under it)). A kind that rebuilds a variant's
    /// buoy applies the same rule to the new buoy.
    pub tether_bounds_given_m: (Option<f64>, Option<f64>),
}

impl Common {
    /// Every variant, feasible or not (the plan's variant count).
    pub fn variant_count(&self) -> usize {
        self.variants.len() + self.infeasible.len()
    }

    /// The feasible variant of index `index`, if it is one.
    pub fn variant(&self, index: usize) -> Option<&Variant> {
        self.variants
            .binary_search_by_key(&index, |v| v.index)
            .ok()
            .map(|i| &self.variants[i])
    }

    /// The infeasible variant of index `index`, if it is one.
    pub fn infeasible_variant(&self, index: usize) -> Option<&InfeasibleVariant> {
        self.infeasible
            .binary_search_by_key(&index, |v| v.index)
            .ok()
            .map(|i| &self.infeasible[i])
    }
}

/// The rule of the model a design breaks, as the model states it: the
/// field and value when the rule is about one (`buoy.offset_radius_m`,
/// 4.5), and the rule's text.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct Infeasibility {
    /// The study name of the field the rule is about, e.g.
    /// `buoy.water_depth_m` (absent for a rule of the whole design, such
    /// as the static moment balance).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// Its value, in the field's unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// The rule, e.g. `must be <= radius_m = 3 (the offset mass sits
    /// inside the hull)`.
    pub rule: String,
}

impl std::fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (&self.field, self.value) {
            (Some(field), Some(v)) => {
                write!(
                    f,
                    "{field} = {}: {}",
                    spamd_model::error::Shown(v),
                    self.rule
                )
            }
            (Some(field), None) => write!(f, "{field}: {}", self.rule),
            _ => f.write_str(&self.rule),
        }
    }
}

/// A grid point as errors and warnings name it: `name = value, ...`.
pub(crate) fn point_text(parameters: &[(String, f64)]) -> String {
    parameters
        .iter()
        .map(|(n, v)| format!("{n} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A design-grid point whose design is infeasible: what its records say
/// instead of results.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct InfeasibleVariant {
    /// Its variant index (as a feasible variant's).
    pub index: usize,
    /// Label of the buoy in outputs.
    pub buoy_name: String,
    /// Swept parameter values of this grid point (name, value).
    pub parameters: Vec<(String, f64)>,
    /// Its cost proxies, from its spec (no rule needs to hold for them).
    pub descriptors: crate::records::Descriptors,
    /// The rule it breaks (the first found).
    pub reason: Infeasibility,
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
    /// Limits every design of this variant is held to (physical
    /// admissibility by default).
    pub limits: spamd_model::Limits,
    /// The sea-state statistic the limits bound.
    pub statistic: spamd_model::SeaStatistic,
}

impl Variant {
    /// The passive problem with K and B free and L in this variant's bounds.
    pub fn free_problem(&self) -> spamd_optimise::passive::Problem {
        use spamd_optimise::passive::{Problem, Tether, Variable};
        Problem {
            stiffness: Variable::Free,
            damping: Variable::Free,
            tether: Tether::Range {
                min_m: self.tether_min_m,
                max_m: self.tether_max_m,
            },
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
    /// `None` when the kind needs the study's `frequencies`; otherwise why
    /// it does not use them (then they must be left out).
    pub frequencies_unused: Option<&'static str>,
}

impl Layout {
    /// This layout for a kind that does not use the study's `frequencies`
    /// (`why` says what it uses instead).
    pub fn without_frequencies(self, why: &'static str) -> Self {
        Self {
            frequencies_unused: Some(why),
            ..self
        }
    }

    /// No grid; the generic counterparts if `compare_generic`.
    pub fn comparing(compare_generic: bool) -> Self {
        Self {
            compare_generic,
            ..Self::single()
        }
    }

    /// No grid, no generic counterpart.
    pub fn single() -> Self {
        Self {
            grid: vec![Vec::new()],
            compare_generic: false,
            frequencies_unused: None,
        }
    }
}
