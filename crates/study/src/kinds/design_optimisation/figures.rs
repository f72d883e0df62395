//! The design optimisation's figures: the objective against evaluations
//! (each lane's best so far, the study's buoy for reference), and with a
//! front, the front against its cost and the design variables along it.

use super::record::{DesignOptBody, Origin};
use super::search::DesignOptimisation;
use super::summary::{
    cost_unit, cost_words, measure_unit, measure_words, objective_unit, DesignOptSummary,
};
use crate::engine::Record;
use crate::error::StudyError;
use crate::figure::axes::{Figure, MarkerShape, Marks, Panel, Series, Stroke, PALETTE, REFERENCE};
use crate::figure::Figures;
use crate::study::Common;

/// Writes `design-convergence.svg` and, with a front,
/// `design-pareto.svg`.
pub(crate) fn render(
    k: &DesignOptimisation,
    common: &Common,
    records: &[Record<DesignOptBody>],
    summary: &DesignOptSummary,
    figures: &mut Figures,
) -> Result<(), StudyError> {
    let unit = objective_unit(k);
    let mut series = Vec::new();
    for (i, lane) in summary.lanes.iter().enumerate() {
        let pts: Vec<(f64, f64)> = lane
            .best_so_far
            .iter()
            .enumerate()
            .filter_map(|(n, y)| Some(((n + 1) as f64, (*y)?)))
            .collect();
        let label = match lane.cost_cap {
            Some(c) => format!("lane {} (cost <= {})", lane.lane, crate::figure::tag(c)),
            None => format!("lane {}", lane.lane),
        };
        series.push(Series::line(label, pts, PALETTE[i % PALETTE.len()]).widened(2));
    }
    let longest = summary
        .lanes
        .iter()
        .map(|l| l.best_so_far.len())
        .max()
        .unwrap_or(1) as f64;
    if let Some(y) = summary.reference.as_ref().and_then(|r| r.objective) {
        series.push(
            Series::line(
                "study buoy",
                vec![(1.0, y), (longest.max(2.0), y)],
                REFERENCE,
            )
            .stroked(Stroke::Dashed),
        );
    }
    // Every admissible evaluation, at its place in its lane.
    let mut all = Vec::new();
    for r in records {
        let Some(b) = r.body() else { continue };
        if let (Some(step), Some(e)) = (b.step, b.admissible()) {
            if e.origin != Origin::Reference {
                all.push(((step + 1) as f64, e.objective.unwrap_or(f64::NAN)));
            }
        }
    }
    let panel = Panel {
        title: "(a) Objective against evaluations".into(),
        x_label: "evaluation of the lane".into(),
        y_label: format!("objective ({unit})"),
        series,
        marks: vec![Marks::new("admissible design", all, MarkerShape::Circle, REFERENCE).sized(3)],
        ..Panel::default()
    };
    figures.emit(
        &Figure {
            title: format!("Design optimisation — convergence ({})", common.name),
            panels: vec![panel],
            cols: 1,
            panel_px: (900, 560),
            ..Figure::default()
        },
        "design-convergence.svg",
    )?;
    let (Some(front), Some(against)) = (&summary.pareto_front, summary.pareto_against) else {
        return Ok(());
    };
    let cost = cost_words(against);
    let measure = |s: &super::inner::Scored| s.measure(k.measure);
    let mut cloud = Vec::new();
    for r in records {
        let Some(e) = r.body().and_then(|b| b.admissible()) else {
            continue;
        };
        if e.origin == Origin::Reference {
            continue;
        }
        if let (Some(c), Some(m)) = (e.cost, e.scored.as_ref().and_then(measure)) {
            cloud.push((c, m));
        }
    }
    let line: Vec<(f64, f64)> = front
        .iter()
        .filter_map(|p| Some((p.cost?, measure(p.scored.as_ref()?)?)))
        .collect();
    let mut marks =
        vec![Marks::new("admissible design", cloud, MarkerShape::Circle, REFERENCE).sized(3)];
    if let Some(r) = &summary.reference {
        if let (Some(c), Some(m)) = (r.cost, r.scored.as_ref().and_then(measure)) {
            marks.push(
                Marks::new(
                    "study buoy",
                    vec![(c, m)],
                    MarkerShape::Triangle,
                    PALETTE[1],
                )
                .sized(8),
            );
        }
    }
    let a = Panel {
        title: "(a) Pareto front".into(),
        x_label: format!("{cost} ({})", cost_unit(against)),
        y_label: format!("{} ({})", measure_words(k.measure), measure_unit(k.measure)),
        series: vec![Series::line("front", line, PALETTE[0])
            .with_markers()
            .widened(3)],
        marks,
        ..Panel::default()
    };
    let mut vars = Vec::new();
    for (i, (name, lo, hi)) in summary.variables.iter().enumerate() {
        let pts: Vec<(f64, f64)> = front
            .iter()
            .filter_map(|p| Some((p.cost?, (p.design.get(name)? - lo) / (hi - lo))))
            .collect();
        vars.push(
            Series::line(
                format!(
                    "{name} [{} .. {}]",
                    crate::figure::tag(*lo),
                    crate::figure::tag(*hi)
                ),
                pts,
                PALETTE[i % PALETTE.len()],
            )
            .with_markers()
            .widened(2),
        );
    }
    let b = Panel {
        title: "(b) Design variables along the front".into(),
        x_label: format!("{cost} ({})", cost_unit(against)),
        y_label: "position in its bounds (0 = min, 1 = max)".into(),
        series: vars,
        y_range: Some((-0.05, 1.05)),
        ..Panel::default()
    };
    figures.emit(
        &Figure {
            title: format!("Design optimisation — Pareto front ({})", common.name),
            panels: vec![a, b],
            cols: 2,
            panel_px: (760, 560),
            ..Figure::default()
        },
        "design-pareto.svg",
    )
}
