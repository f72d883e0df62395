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

mod design_optimisation;
mod design_sweep;
mod evaluate;
mod frequency_sweep;
mod hydro;
pub(crate) mod sea_states;
mod tether_sweep;
mod time_domain_check;

pub(crate) mod kind;

use std::path::Path;

use crate::error::StudyError;
use crate::file::SplitFile;
use crate::study::common::Common;
use crate::study::validate::Ctx;

pub use crate::file::StudyKind;
pub(crate) use kind::{Kind, Visitor};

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
            StudyKind::DesignOptimisation => {
                visitor.visit::<design_optimisation::DesignOptimisation>()
            }
        }
    }

    /// A human name, e.g. "frequency sweep".
    pub fn title(self) -> &'static str {
        self.dispatch(TitleOf)
    }
}

/// The kind-erased operations of a validated study, implemented once for
/// every kind by [`Typed`].
pub(crate) trait Erased: Send + Sync {
    /// Number of cases the study plans.
    fn case_count(&self, common: &Common) -> usize;
    /// The kind's warnings about the file.
    fn warnings(&self) -> Vec<String>;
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
    /// Draws the figures of the complete run in `dir` in `format`.
    fn render(
        &self,
        common: &Common,
        dir: &Path,
        format: crate::figure::FigureFormat,
    ) -> Result<Vec<crate::figure::Rendered>, StudyError>;
}

/// A validated kind section, erased.
pub(crate) struct Typed<K: Kind>(pub K);

impl<K: Kind> Erased for Typed<K> {
    fn case_count(&self, common: &Common) -> usize {
        crate::engine::plan(&self.0, common).len()
    }

    fn warnings(&self) -> Vec<String> {
        self.0.warnings()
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
        format: crate::figure::FigureFormat,
    ) -> Result<Vec<crate::figure::Rendered>, StudyError> {
        crate::figure::render(&self.0, common, dir, format)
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
        let mut common = crate::study::common(self.cx, c, &layout)?;
        let section = K::validate(self.cx, &wire, &common)?;
        // The kind's own input files (a sea-state study's spectrum tables).
        common.inputs = self.cx.inputs_read();
        let per_variant = section.items_per_variant(&common);
        let max_per_variant = crate::study::validate::MAX_CASES_PER_VARIANT;
        if per_variant > max_per_variant {
            return Err(self.cx.err(
                &crate::study::validate::root(),
                format!("{per_variant} cases per variant"),
                format!(
                    "a variant may have <= {max_per_variant} cases (its records are summarised together): use fewer frequencies, lengths or designs, or split the study"
                ),
            ));
        }
        let cases = common.variant_count().saturating_mul(per_variant);
        if cases > crate::study::validate::MAX_CASES {
            return Err(self.cx.err(
                &crate::study::validate::root(),
                format!("{cases} cases"),
                format!(
                    "a study may plan <= {} cases ({} variants x {} per variant here): split it into several studies or shards of the grid",
                    crate::study::validate::MAX_CASES,
                    common.variant_count(),
                    section.items_per_variant(&common)
                ),
            ));
        }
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

/// The kind's own rules in the schema ([`Kind::schema_rules`]).
pub(crate) struct SchemaRules;

impl Visitor for SchemaRules {
    type Output = serde_json::Value;
    fn visit<K: Kind>(self) -> serde_json::Value {
        K::schema_rules()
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
        (Some(_), false) => format!(
            "only {} study takes it, not {}",
            with_article(&either(&owners)),
            with_article(&format!("{} study", kind.wire_name()))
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

/// `name` after "a" or "an", as its first letter asks ("an evaluate").
fn with_article(name: &str) -> String {
    let vowel = name.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {name}", if vowel { "an" } else { "a" })
}

/// "a", "a or b", "a, b or c".
fn either(names: &[String]) -> String {
    match names {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}
