//! The summary of a design optimisation: the best admissible design and
//! the study's buoy on the same objective, each lane's history, and the
//! Pareto front.

use std::collections::BTreeMap;

use serde::Serialize;
use spamd_optimise::design::non_dominated;

use super::inner::{Descriptors, Scored};
use super::record::{DesignOptBody, Evaluated, Origin};
use super::search::DesignOptimisation;
use super::wire::{CostWire, MeasureWire};
use crate::engine::table::{Cell, SummaryTable};
use crate::engine::Record;

/// A design the summary reports.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Reported {
    /// Its case.
    pub case: usize,
    /// Its lane (absent for the reference).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lane: Option<usize>,
    /// Its evaluation of the lane.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step: Option<usize>,
    /// The objective.
    pub objective: Option<f64>,
    /// The Pareto cost (with a front).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost: Option<f64>,
    /// The variables.
    pub design: BTreeMap<String, f64>,
    /// Its cost proxies.
    pub descriptors: Option<Descriptors>,
    /// Its inner problem: settings per frequency or sea state, with their
    /// admissibility.
    pub scored: Option<Scored>,
}

impl Reported {
    fn of(case: usize, body: &DesignOptBody, e: &Evaluated) -> Self {
        Self {
            case,
            lane: body.lane,
            step: body.step,
            objective: e.objective,
            cost: e.cost,
            design: e.design.clone(),
            descriptors: e.descriptors,
            scored: e.scored.clone(),
        }
    }
}

/// One lane of the search.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct LaneResult {
    /// The lane.
    pub lane: usize,
    /// Its cap on the Pareto cost.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cost_cap: Option<f64>,
    /// Designs it evaluated.
    pub designs_evaluated: usize,
    /// Its best admissible objective.
    pub best_objective: Option<f64>,
    /// How it ended (absent when it used its whole budget).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ended: Option<String>,
    /// The best admissible objective after each of its evaluations
    /// (`null` before the first).
    pub best_so_far: Vec<Option<f64>>,
}

/// The objective, in words and unit.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct ObjectiveSummary {
    /// The measure maximised.
    pub maximise: MeasureWire,
    /// Per unit of this cost.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub per: Option<CostWire>,
    /// The objective's unit.
    pub unit: String,
}

/// The design optimisation's part of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct DesignOptSummary {
    /// What is maximised.
    pub objective: ObjectiveSummary,
    /// The variables and their bounds: (name, min, max).
    pub variables: Vec<(String, f64, f64)>,
    /// The Pareto cost, with a front.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pareto_against: Option<CostWire>,
    /// Designs evaluated (every lane, the reference left out).
    pub designs_evaluated: usize,
    /// Of those, designs that break a static or geometry rule.
    pub infeasible_designs: usize,
    /// Of those, designs with a setting that misses a limit.
    pub inadmissible_designs: usize,
    /// Of those, designs whose inner problem failed.
    pub failed_designs: usize,
    /// Inner optimisations run (a setting per frequency or sea state of
    /// every scored design, the reference included).
    pub inner_optimisations: usize,
    /// The best admissible design found.
    pub best: Option<Reported>,
    /// The study's buoy as written, on the same objective.
    pub reference: Option<Reported>,
    /// best / reference objective.
    pub best_over_reference: Option<f64>,
    /// Each lane.
    pub lanes: Vec<LaneResult>,
    /// The admissible designs no other admissible design beats in both
    /// the measure and the cost, by increasing cost.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pareto_front: Option<Vec<Reported>>,
}

/// The objective's unit.
pub(crate) fn objective_unit(k: &DesignOptimisation) -> String {
    let measure = measure_unit(k.measure);
    match k.per {
        None => measure.to_string(),
        Some(c) => format!("{measure} per {}", cost_unit(c)),
    }
}

/// The unit of a measure.
pub(crate) fn measure_unit(m: MeasureWire) -> &'static str {
    match m {
        MeasureWire::AnnualEnergy => "MWh/yr",
        MeasureWire::BandMeanPower => "W",
        MeasureWire::BandMeanRcw => "1",
    }
}

/// A measure in words, for axis labels.
pub(crate) fn measure_words(m: MeasureWire) -> &'static str {
    match m {
        MeasureWire::AnnualEnergy => "annual energy",
        MeasureWire::BandMeanPower => "band-mean power",
        MeasureWire::BandMeanRcw => "band-mean RCW",
    }
}

/// A cost in words, for axis labels.
pub(crate) fn cost_words(c: CostWire) -> &'static str {
    match c {
        CostWire::DisplacedVolume => "displaced volume",
        CostWire::StructuralMass => "structural mass",
        CostWire::SurfaceArea => "surface area",
        CostWire::PtoForceRating => "PTO force rating",
    }
}

/// The unit of a cost.
pub(crate) fn cost_unit(c: CostWire) -> &'static str {
    match c {
        CostWire::DisplacedVolume => "m^3",
        CostWire::StructuralMass => "kg",
        CostWire::SurfaceArea => "m^2",
        CostWire::PtoForceRating => "N",
    }
}

/// `x` with the objective's unit, for the progress line.
pub(crate) fn objective_text(k: &DesignOptimisation, x: f64) -> String {
    format!("{} {}", crate::figure::tag(x), objective_unit(k))
}

/// The summary of every record of the run.
pub(crate) fn summarise(
    k: &DesignOptimisation,
    records: &[Record<DesignOptBody>],
) -> DesignOptSummary {
    let mut lanes: Vec<LaneResult> = (0..k.lanes())
        .map(|lane| LaneResult {
            lane,
            cost_cap: k.cap(lane).map(|c| c.1),
            designs_evaluated: 0,
            best_objective: None,
            ended: None,
            best_so_far: Vec::new(),
        })
        .collect();
    let (mut evaluated, mut infeasible, mut inadmissible, mut failed, mut inner) = (0, 0, 0, 0, 0);
    let mut best: Option<Reported> = None;
    let mut reference = None;
    let mut candidates: Vec<(usize, &DesignOptBody, &Evaluated)> = Vec::new();
    for r in records {
        let Some(body) = r.body() else { continue };
        if let (Some(l), Some(note)) = (body.lane, &body.lane_done) {
            if let Some(lane) = lanes.get_mut(l) {
                lane.ended.get_or_insert_with(|| note.clone());
            }
            continue;
        }
        let Some(e) = body.evaluated.as_deref() else {
            continue;
        };
        inner += e.scored.as_ref().map_or(0, |s| s.settings.len());
        if e.origin == Origin::Reference {
            reference = Some(Reported::of(r.header.case, body, e));
            continue;
        }
        evaluated += 1;
        infeasible += usize::from(!e.feasible);
        failed += usize::from(e.feasible && e.scored.is_none());
        inadmissible += usize::from(e.scored.as_ref().is_some_and(|s| !s.admissible));
        let ok = body.admissible().and_then(|e| e.objective);
        if let Some(lane) = body.lane.and_then(|l| lanes.get_mut(l)) {
            lane.designs_evaluated += 1;
            let so_far = match (lane.best_objective, ok) {
                (Some(a), Some(b)) => Some(a.max(b)),
                (a, b) => a.or(b),
            };
            lane.best_objective = so_far;
            lane.best_so_far.push(so_far);
        }
        if let Some(x) = ok {
            candidates.push((r.header.case, body, e));
            if best
                .as_ref()
                .is_none_or(|b| b.objective.is_some_and(|y| x > y))
            {
                best = Some(Reported::of(r.header.case, body, e));
            }
        }
    }
    let pareto_front = k.pareto.as_ref().map(|_| {
        let points: Vec<(f64, f64)> = candidates
            .iter()
            .map(|(_, _, e)| {
                let m = e.scored.as_ref().and_then(|s| s.measure(k.measure));
                (m.unwrap_or(f64::NAN), e.cost.unwrap_or(f64::NAN))
            })
            .collect();
        non_dominated(&points)
            .into_iter()
            .map(|i| {
                let (case, body, e) = candidates[i];
                Reported::of(case, body, e)
            })
            .collect()
    });
    let ratio = match (&best, &reference) {
        (Some(b), Some(r)) => match (b.objective, r.objective) {
            (Some(x), Some(y)) if y > 0.0 => Some(x / y),
            _ => None,
        },
        _ => None,
    };
    DesignOptSummary {
        objective: ObjectiveSummary {
            maximise: k.measure,
            per: k.per,
            unit: objective_unit(k),
        },
        variables: k
            .space
            .variables
            .iter()
            .map(|v| (v.parameter.name().to_string(), v.min, v.max))
            .collect(),
        pareto_against: k.pareto.as_ref().map(|p| p.against),
        designs_evaluated: evaluated,
        infeasible_designs: infeasible,
        inadmissible_designs: inadmissible,
        failed_designs: failed,
        inner_optimisations: inner,
        best,
        reference,
        best_over_reference: ratio,
        lanes,
        pareto_front,
    }
}

/// The terminal table: the best design and the reference, their
/// objective and variables.
pub(crate) fn table(k: &DesignOptimisation, s: &DesignOptSummary) -> SummaryTable {
    let unit = objective_unit(k);
    let names: Vec<String> = s.variables.iter().map(|v| v.0.clone()).collect();
    let mut columns: Vec<(&str, Option<&str>)> = vec![
        ("design", None),
        ("objective", Some(unit.as_str())),
        ("admissible", None),
    ];
    let short: Vec<String> = names
        .iter()
        .map(|n| n.strip_prefix("buoy.").unwrap_or(n).to_string())
        .collect();
    columns.extend(short.iter().map(|n| (n.as_str(), None)));
    let mut t = SummaryTable::new(
        format!(
            "{} designs in {} lanes ({} inner optimisations), best admissible first",
            s.designs_evaluated,
            s.lanes.len(),
            s.inner_optimisations
        ),
        &columns,
    );
    let row = |label: &str, r: &Reported| {
        let mut cells = vec![
            Cell::Text(label.to_string()),
            Cell::number(r.objective),
            Cell::Text(r.scored.as_ref().map_or("-".into(), |x| {
                if x.admissible {
                    "yes".into()
                } else {
                    format!("no ({})", x.inadmissible_settings)
                }
            })),
        ];
        cells.extend(names.iter().map(|n| Cell::number(r.design.get(n).copied())));
        cells
    };
    if let Some(b) = &s.best {
        t.push(row("best", b));
    }
    if let Some(r) = &s.reference {
        t.push(row("study buoy", r));
    }
    if let Some(front) = &s.pareto_front {
        for (i, p) in front.iter().enumerate() {
            t.push(row(&format!("front {}", i + 1), p));
        }
    }
    if let Some(x) = s.best_over_reference {
        t.notes
            .push(format!("best / study buoy on the same objective: {x:.4}"));
    }
    if s.best.is_none() {
        t.notes
            .push("no admissible design was found: widen the bounds or relax the limits".into());
    }
    t.notes.push(format!(
        "{} infeasible, {} inadmissible, {} failed of {} designs",
        s.infeasible_designs, s.inadmissible_designs, s.failed_designs, s.designs_evaluated
    ));
    t.finish()
}
