//! The trait every study kind implements, and the visitor by which code
//! generic over kinds is called for one.

use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::engine::context::RunContext;
use crate::engine::csv::{CsvError, CsvRows};
use crate::engine::record::Record;
use crate::engine::summary::VariantSummary;
use crate::engine::table::SummaryTable;
use crate::engine::Case;
use crate::error::StudyError;
use crate::figure::sink::Figures;
use crate::file::StudyKind;
use crate::study::common::{Common, Layout, Variant};
use crate::study::validate::Ctx;

/// Most variants drawn one by one in a run's figures (the best by the
/// kind's objective when a study has more).
pub(crate) const MAX_FIGURE_VARIANTS: usize = 8;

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
    /// The record header carries the variant's design [`crate::records::Descriptors`]:
    /// true for every kind whose case is the variant's design; a kind whose
    /// cases are other designs (a design optimisation's trials) describes
    /// them in its body.
    const HEADER_DESCRIPTORS: bool = true;
    /// The kind's own top-level fields of the study file.
    type Wire: DeserializeOwned + JsonSchema;
    /// What one case of a variant computes.
    type Item: Copy + Send + Sync;
    /// The result fields of one case (after the shared record header).
    type Body: Serialize + DeserializeOwned + Send + Sync;
    /// The digest of one variant's records in `summary.json`.
    type Digest: Serialize + Send;
    /// The kind's part of `summary.json`.
    type Summary: Serialize;
    /// Data built once per run and shared by every case (`()` for most).
    type Shared: Sync + Default;

    /// What the schema of study files says of a study of this kind beyond
    /// the fields it requires and forbids: a list of schemas the file must
    /// all meet (the `allOf` of the kind's `then`). Default: the kind needs
    /// the study's `frequencies`.
    fn schema_rules() -> serde_json::Value {
        serde_json::json!([{ "required": ["frequencies"] }])
    }

    /// The variants the kind asks for (design grid, generic counterparts).
    fn layout(_cx: &Ctx, _wire: &Self::Wire) -> Result<Layout, StudyError> {
        Ok(Layout::single())
    }

    /// Validates the kind's fields against the validated common part.
    fn validate(cx: &Ctx, wire: &Self::Wire, common: &Common) -> Result<Self, StudyError>;

    /// How many items every variant has, counted without building them
    /// (the case cap is checked against it before anything is planned).
    fn items_per_variant(&self, common: &Common) -> usize;

    /// The items of one variant, in plan order.
    fn items(&self, common: &Common, variant: &Variant) -> Vec<Self::Item>;

    /// The cases of a variant whose design is infeasible (a design-grid
    /// point that breaks a rule of the model), as many as a feasible
    /// variant has, in plan order: per case, the fields its record gives to
    /// say which case it is (a frequency, a sea state), named as the kind's
    /// records name them. Default: [`Kind::items_per_variant`] cases with
    /// no such field.
    fn infeasible_cases(&self, common: &Common) -> Vec<serde_json::Map<String, serde_json::Value>> {
        vec![serde_json::Map::new(); self.items_per_variant(common)]
    }

    /// The columns of `results.csv` that say which case of its variant a
    /// row is (a frequency, a sea state, a tether length ...), in the order
    /// they follow the design columns; the result columns come after them
    /// in the order the body serialises its fields (`engine::csv`). A name
    /// no record has is ignored. Default: the frequency.
    fn csv_case_columns() -> Vec<&'static str> {
        vec!["omega_rad_s"]
    }

    /// The rows of `results.csv` a body gives (the header and role of each
    /// are added by `rows`). Default: one design row of the whole body; a
    /// kind that compares with the generic counterpart gives it a row of
    /// its own.
    fn csv_rows(body: &Self::Body, rows: &mut CsvRows<'_>) -> Result<(), CsvError> {
        rows.design(body, &[])
    }

    /// The body of a record line (a deserializer of its fields but the
    /// header's). Default: the body's derived deserialisation; a kind whose
    /// body is an untagged enum reads the variant its study writes, which
    /// spares serde buffering the line to try each variant.
    fn read_body<'de, D: serde::Deserializer<'de>>(&self, line: D) -> Result<Self::Body, D::Error> {
        serde::Deserialize::deserialize(line)
    }

    /// What a user should know about how the study file was read (a
    /// normalised table, say); printed by the CLI, kept in the summary where
    /// the kind has one. Default: nothing.
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }

    /// Builds the per-run shared data from the cases this run computes
    /// (`cases`: the pending cases of its shard, in plan order; default:
    /// none). Called on the run's rayon pool.
    fn prepare(
        &self,
        _run: &RunContext<'_>,
        _cases: &[&Case<Self::Item>],
    ) -> Result<Self::Shared, StudyError> {
        Ok(Self::Shared::default())
    }

    /// The lane of a case whose item depends on the results of earlier
    /// cases (a design optimisation's search): a lane's cases run one after
    /// another in plan order, each given the records of the lane's earlier
    /// cases ([`Kind::run_in_lane`]); lanes run in parallel, and a shard
    /// owns whole lanes. `None` (the default): the case depends on no
    /// other.
    fn lane(&self, _item: &Self::Item) -> Option<usize> {
        None
    }

    /// Computes a case of a lane given the records of the lane's earlier
    /// cases in plan order (as parsed from `results.jsonl`, in a fresh run
    /// as in a resumed one). Default: [`Kind::run`].
    fn run_in_lane(
        &self,
        run: &RunContext<'_>,
        shared: &Self::Shared,
        variant: &Variant,
        item: &Self::Item,
        _earlier: &[Record<Self::Body>],
    ) -> Result<Self::Body, String> {
        self.run(run, shared, variant, item)
    }

    /// A number the progress display keeps the largest of, with its text
    /// (a design optimisation's objective: "best 812.3 MWh/yr"). Default:
    /// none.
    fn score(&self, _body: &Self::Body) -> Option<(f64, String)> {
        None
    }

    /// Computes one case. `Err` is a message recorded with the case.
    fn run(
        &self,
        run: &RunContext<'_>,
        shared: &Self::Shared,
        variant: &Variant,
        item: &Self::Item,
    ) -> Result<Self::Body, String>;

    /// Digests the records of one variant (all its cases, in plan order).
    /// Called once per variant while the sorted records stream past, so a
    /// run's summary never holds more than one variant's records.
    fn digest(
        &self,
        common: &Common,
        variant: &Variant,
        records: &[Record<Self::Body>],
    ) -> Self::Digest;

    /// The kind's summary from every variant's digest, in variant order.
    fn summary(
        &self,
        common: &Common,
        variants: Vec<VariantSummary<Self::Digest>>,
    ) -> Self::Summary;

    /// The few numbers of the summary a reader wants first (per buoy or
    /// design: band means, peaks, regime changes, annual energy, the best
    /// designs), which `spamd run` prints after a complete run.
    fn table(&self, common: &Common, summary: &Self::Summary) -> SummaryTable;

    /// The variants whose records the figures draw one by one (per-design
    /// figures); every variant for a study of a few, the best few by the
    /// kind's objective otherwise. Figures over all variants draw from the
    /// summary.
    fn figure_variants(&self, common: &Common, _summary: &Self::Summary) -> Vec<usize> {
        (0..common.variants.len().min(MAX_FIGURE_VARIANTS)).collect()
    }

    /// Draws the kind's figures of a complete run: `records` are those of
    /// [`Kind::figure_variants`], in plan order.
    fn figures(
        &self,
        common: &Common,
        records: &[Record<Self::Body>],
        summary: &Self::Summary,
        figures: &mut Figures,
    ) -> Result<(), StudyError>;
}
