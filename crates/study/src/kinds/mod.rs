//! Study kinds. Each kind is a type implementing [`Kind`] and lives in one
//! folder: its fields of the study file, their validation, its items, the
//! execution of one case, its record body, its summary and its figures.
//! [`StudyKind::dispatch`] is the one place that names every kind; the
//! engine (plan, run, output, merge) is generic over [`Kind`] and knows no
//! kind.
//!
//! Adding a kind: a folder here with a type implementing [`Kind`], a
//! variant of [`StudyKind`], its arm in [`StudyKind::dispatch`], and the
//! regenerated schema (`spamd schema > studies/study.schema.json`).

mod design_sweep;
mod evaluate;
mod frequency_sweep;
mod hydro;
mod sea_states;
mod tether_sweep;
mod time_domain_check;

use std::path::Path;

use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::engine::{Record, RunContext};
use crate::error::StudyError;
use crate::figure::Figures;
use crate::file::SplitFile;
use crate::study::{Common, Ctx, Layout, Variant};

/// The kinds of study (the `kind` field of a study file).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StudyKind {
    /// Hydrodynamic coefficients of each buoy's sphere at each frequency.
    Hydro,
    /// Given designs evaluated at each frequency, for each buoy.
    Evaluate,
    /// K and B optimised at each tether length and frequency (paper 5.1).
    TetherSweep,
    /// K, B and L optimised at each frequency (paper 5.2).
    FrequencySweep,
    /// A frequency sweep (or a site's sea states) for every point of a
    /// parameter grid.
    DesignSweep,
    /// K, B and L optimised per irregular sea state of an (Hs, T) grid;
    /// power matrix and annual energy (see `sea_states`).
    SeaStates,
    /// Time-domain simulation (exact tether, quadratic drag) of designs at
    /// several wave amplitudes, compared with the frequency-domain model.
    TimeDomainCheck,
}

impl StudyKind {
    /// Calls `visitor` with the type of this kind: the one match over kinds.
    pub(crate) fn dispatch<V: Visitor>(self, visitor: V) -> V::Output {
        match self {
            StudyKind::Hydro => visitor.visit::<hydro::Hydro>(),
            StudyKind::Evaluate => visitor.visit::<evaluate::Evaluate>(),
            StudyKind::TetherSweep => visitor.visit::<tether_sweep::TetherSweep>(),
            StudyKind::FrequencySweep => visitor.visit::<frequency_sweep::FrequencySweep>(),
            StudyKind::DesignSweep => visitor.visit::<design_sweep::DesignSweep>(),
            StudyKind::SeaStates => visitor.visit::<sea_states::SeaStates>(),
            StudyKind::TimeDomainCheck => visitor.visit::<time_domain_check::TimeDomainCheck>(),
        }
    }

    /// The name as written in study files, e.g. `frequency_sweep`.
    pub fn wire_name(self) -> String {
        serde_json::to_value(self)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default()
    }

    /// A human name, e.g. "frequency sweep".
    pub fn title(self) -> &'static str {
        self.dispatch(TitleOf)
    }

    /// Every kind, in declaration order (from the schema of the enum, so
    /// the list cannot fall out of step with it).
    pub fn all() -> Vec<StudyKind> {
        let schema = serde_json::to_value(schemars::schema_for!(StudyKind)).unwrap_or_default();
        let names: Vec<serde_json::Value> = schema
            .get("oneOf")
            .and_then(|v| v.as_array())
            .map(|variants| {
                variants
                    .iter()
                    .filter_map(|v| v.get("const").or_else(|| v.get("enum")?.get(0)))
                    .cloned()
                    .collect()
            })
            .or_else(|| schema.get("enum").and_then(|v| v.as_array()).cloned())
            .unwrap_or_default();
        names
            .into_iter()
            .filter_map(|n| serde_json::from_value(n).ok())
            .collect()
    }
}

impl std::fmt::Display for StudyKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.wire_name())
    }
}

/// An operation generic over the kind, run by [`StudyKind::dispatch`].
pub(crate) trait Visitor {
    /// What the operation returns.
    type Output;
    /// Runs the operation for kind `K`.
    fn visit<K: Kind>(self) -> Self::Output;
}

/// What every study kind provides.
pub(crate) trait Kind: Sized + Send + Sync + 'static {
    /// Which kind this is.
    const KIND: StudyKind;
    /// A human name for terminal output.
    const TITLE: &'static str;
    /// The kind's own top-level fields of the study file.
    type Wire: DeserializeOwned + JsonSchema;
    /// What one case of a variant computes.
    type Item: Copy + Send + Sync;
    /// The result fields of one case (after the shared record header).
    type Body: Serialize + DeserializeOwned + Send + Sync;
    /// The kind's part of `summary.json`.
    type Summary: Serialize;
    /// Data built once per run and shared by every case.
    type Shared: Sync;

    /// The variants the kind asks for (design grid, generic counterparts).
    fn layout(_cx: &Ctx, _wire: &Self::Wire) -> Result<Layout, StudyError> {
        Ok(Layout::single())
    }

    /// Validates the kind's fields against the validated common part.
    fn validate(cx: &Ctx, wire: &Self::Wire, common: &Common) -> Result<Self, StudyError>;

    /// The items of one variant, in plan order.
    fn items(&self, common: &Common, variant: &Variant) -> Vec<Self::Item>;

    /// Builds the per-run shared data.
    fn prepare(&self, run: &RunContext<'_>) -> Result<Self::Shared, StudyError>;

    /// Computes one case. `Err` is a message recorded with the case.
    fn run(
        &self,
        run: &RunContext<'_>,
        shared: &Self::Shared,
        variant: &Variant,
        item: &Self::Item,
    ) -> Result<Self::Body, String>;

    /// Summarises the sorted records of a complete run.
    fn summarise(&self, common: &Common, records: &[Record<Self::Body>]) -> Self::Summary;

    /// Draws the kind's figures of a complete run.
    fn figures(
        &self,
        common: &Common,
        records: &[Record<Self::Body>],
        summary: &Self::Summary,
        figures: &mut Figures,
    ) -> Result<(), StudyError>;
}

/// The kind-erased operations of a validated study, implemented once for
/// every kind by [`Typed`].
pub(crate) trait Erased: Send + Sync {
    /// Number of cases the study plans.
    fn case_count(&self, common: &Common) -> usize;
    /// Runs (or resumes) the study into a folder.
    fn run(
        &self,
        common: &Common,
        job: &crate::engine::Job<'_>,
    ) -> Result<crate::engine::RunReport, StudyError>;
    /// Merges complete shard folders of the study into `out`.
    fn merge(
        &self,
        common: &Common,
        job: &crate::engine::MergeJob<'_>,
    ) -> Result<crate::engine::RunReport, StudyError>;
    /// Draws the figures of the complete run in `dir`.
    fn render(
        &self,
        common: &Common,
        dir: &Path,
    ) -> Result<Vec<crate::figure::Rendered>, StudyError>;
}

/// A validated kind section, erased.
pub(crate) struct Typed<K: Kind>(pub K);

impl<K: Kind> Erased for Typed<K> {
    fn case_count(&self, common: &Common) -> usize {
        crate::engine::plan(&self.0, common).len()
    }

    fn run(
        &self,
        common: &Common,
        job: &crate::engine::Job<'_>,
    ) -> Result<crate::engine::RunReport, StudyError> {
        crate::engine::run(&self.0, common, job)
    }

    fn merge(
        &self,
        common: &Common,
        job: &crate::engine::MergeJob<'_>,
    ) -> Result<crate::engine::RunReport, StudyError> {
        crate::engine::merge(&self.0, common, job)
    }

    fn render(
        &self,
        common: &Common,
        dir: &Path,
    ) -> Result<Vec<crate::figure::Rendered>, StudyError> {
        crate::figure::render(&self.0, common, dir)
    }
}

/// Validation of a whole study file for its kind.
pub(crate) struct Validate<'a> {
    /// The raw file.
    pub cx: &'a Ctx<'a>,
    /// The parsed common part and the kind's raw fields.
    pub split: &'a SplitFile,
}

impl Visitor for Validate<'_> {
    type Output = Result<(Common, Box<dyn Erased>), StudyError>;

    fn visit<K: Kind>(self) -> Self::Output {
        let c = &self.split.common;
        let wire: K::Wire = crate::file::parse_kind(
            &self.split.kind_fields,
            c.kind,
            self.cx.text(),
            self.cx.file(),
        )
        .map_err(|e| name_owner(e, c.kind))?;
        let layout = K::layout(self.cx, &wire)?;
        let common = crate::study::common(self.cx, c, &layout)?;
        let section = K::validate(self.cx, &wire, &common)?;
        Ok((common, Box::new(Typed(section))))
    }
}

struct TitleOf;

impl Visitor for TitleOf {
    type Output = &'static str;
    fn visit<K: Kind>(self) -> &'static str {
        K::TITLE
    }
}

/// The JSON Schema of a kind's own fields.
pub(crate) struct WireSchema;

impl Visitor for WireSchema {
    type Output = schemars::Schema;
    fn visit<K: Kind>(self) -> schemars::Schema {
        schemars::schema_for!(K::Wire)
    }
}

/// Adds to an unknown-field error of kind `kind` the kinds that do take the
/// field, e.g. "objective: only a design_sweep study takes it".
fn name_owner(e: StudyError, kind: StudyKind) -> StudyError {
    let StudyError::Parse {
        file,
        path,
        line,
        column,
        message,
    } = e
    else {
        return e;
    };
    let field = message
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split('`').next())
        .map(str::to_string);
    let owners: Vec<String> = field.as_ref().map_or_else(Vec::new, |f| {
        StudyKind::all()
            .into_iter()
            .filter(|k| *k != kind)
            .filter(|k| {
                k.dispatch(WireSchema)
                    .to_value()
                    .get("properties")
                    .and_then(|p| p.get(f.as_str()))
                    .is_some()
            })
            .map(|k| k.wire_name())
            .collect()
    });
    let message = match (&field, owners.is_empty()) {
        (Some(f), false) => format!(
            "{f}: only a {} study takes it, not a {} study",
            owners.join(" or "),
            kind.wire_name()
        ),
        _ => message,
    };
    StudyError::Parse {
        file,
        path,
        line,
        column,
        message,
    }
}
