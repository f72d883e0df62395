//! What the design-sweep figures share: design labels and the designs'
//! admissibility from the records.

use spamd_model::LimitName;

use crate::engine::Record;
use crate::figure::axes::{MarkerShape, Marks, INADMISSIBLE};
use crate::figure::inadmissible_label;
use crate::study::{Common, Variant};

/// Most lines that get a legend entry.
pub(super) const MAX_LEGEND: usize = 12;

/// Whether each design meets the limits, from the records the figures
/// have: a design is inadmissible when one of its optima (frequencies or
/// sea states) misses a limit; unknown without records.
pub(crate) struct Admissibility {
    /// Per variant: `Some(true)` inadmissible, `Some(false)` admissible,
    /// `None` no records.
    bad: Vec<Option<bool>>,
    /// The limits the inadmissible designs miss, first seen first.
    names: Vec<LimitName>,
}

impl Admissibility {
    /// The designs' admissibility from `records`; `of` gives a body's
    /// admissibility and the limits it misses.
    pub(super) fn of<B>(
        common: &Common,
        records: &[Record<B>],
        of: impl Fn(&B) -> (bool, &[LimitName]),
    ) -> Self {
        // By variant index (infeasible designs, never drawn, included).
        let mut bad = vec![None; common.variant_count()];
        let mut names = Vec::new();
        for r in records {
            let (Some(b), Some(slot)) = (r.body(), bad.get_mut(r.header.variant)) else {
                continue;
            };
            let (ok, violated) = of(b);
            *slot = Some(slot.unwrap_or(false) || !ok);
            for n in violated {
                if !names.contains(n) {
                    names.push(*n);
                }
            }
        }
        Self { bad, names }
    }

    /// True if variant `v` is known to be inadmissible.
    pub(super) fn is_bad(&self, v: usize) -> bool {
        self.bad.get(v).copied().flatten().unwrap_or(false)
    }

    /// The legend text of the inadmissible designs.
    pub(super) fn label(&self) -> String {
        inadmissible_label(&self.names)
    }

    /// Red crosses at the points `(x, y, variant)` of inadmissible designs;
    /// none when every design there is admissible.
    pub(super) fn marks(&self, points: impl IntoIterator<Item = (f64, f64, usize)>) -> Vec<Marks> {
        let pts: Vec<(f64, f64)> = points
            .into_iter()
            .filter(|p| self.is_bad(p.2))
            .map(|p| (p.0, p.1))
            .collect();
        if pts.is_empty() {
            return Vec::new();
        }
        vec![Marks::new(self.label(), pts, MarkerShape::Cross, INADMISSIBLE).sized(7)]
    }
}

/// A parameter value as a label shows it: four decimals at most, trailing
/// zeros dropped (33.333333333333336 -> 33.3333).
pub(super) fn short(x: f64) -> String {
    let t = format!("{x:.4}");
    let t = t.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" {
        "0".into()
    } else {
        t.to_string()
    }
}

/// True if the study's designs use more than one buoy.
pub(super) fn several_buoys(variants: &[Variant]) -> bool {
    variants
        .iter()
        .any(|v| v.buoy_name != variants[0].buoy_name)
}

/// A design's legend label: its parameters by short name (and its buoy
/// when there are several).
pub(super) fn design_label(v: &Variant, several_buoys: bool) -> String {
    let label = v
        .parameters
        .iter()
        .map(|(n, x)| format!("{} = {}", n.rsplit('.').next().unwrap_or(n), short(*x)))
        .collect::<Vec<_>>()
        .join(", ");
    if several_buoys {
        format!("{}: {label}", v.buoy_name)
    } else {
        label
    }
}
