//! The generic counterpart of a design sweep is optimised once per distinct
//! input (its buoy depends on the weight-to-buoyancy ratio, not on the
//! offset angle), on any shard of the cases, and the records are those of
//! cases that each optimise their own.

use std::collections::HashSet;

use rayon::prelude::*;

use super::record::{DesignBody, DesignShared, DesignSweep, Objective};
use crate::engine::{plan, Case, RunContext};
use crate::hydro::HydroProvider;
use crate::kinds::Kind;
use crate::study::{parse_study, Common, Ctx};

/// 2 weight-to-buoyancy ratios x 3 offset angles, 2 frequencies: 12 cases,
/// 4 distinct generic buoys-and-frequencies.
const RCW: &str = r#"{
  "schema_version": 1, "name": "t", "kind": "design_sweep",
  "buoys": [{"preset": "spamd"}],
  "frequencies": {"list": [0.5, 0.8]},
  "parameters": [
    {"name": "buoy.weight_to_buoyancy", "values": {"list": [0.4, 0.5]}},
    {"name": "buoy.offset_angle_deg", "values": {"list": [10.0, 30.0, 50.0]}}
  ]
}"#;

/// The same designs scored in 2 sea states on 8 bins: 12 cases, 4 distinct
/// generic buoys-and-sea-states.
const SEA: &str = r#"{
  "schema_version": 1, "name": "t", "kind": "design_sweep", "objective": "annual_energy",
  "buoys": [{"preset": "spamd"}],
  "frequencies": {"range": {"from": 0.3, "to": 1.5, "count": 8}},
  "parameters": [
    {"name": "buoy.weight_to_buoyancy", "values": {"list": [0.4, 0.5]}},
    {"name": "buoy.offset_angle_deg", "values": {"list": [10.0, 30.0, 50.0]}}
  ],
  "sea_states": {
    "spectrum": "jonswap", "hs_m": {"list": [2.0]}, "periods_s": {"list": [8.0, 11.0]},
    "occurrence": {"unit": "probability", "table": [[0.5, 0.5]]},
    "quadrature": {"kind": "study_frequencies"}
  }
}"#;

/// Runs `cases` of `kind` with `shared` in parallel, in plan order.
fn bodies(
    kind: &DesignSweep,
    run: &RunContext<'_>,
    shared: &DesignShared,
    cases: &[&Case<super::DesignItem>],
) -> Vec<Result<DesignBody, String>> {
    cases
        .par_iter()
        .map(|c| kind.run(run, shared, &run.common.variants[c.variant], &c.item))
        .collect()
}

/// The generic inputs that differ between the designs of these studies:
/// weight-to-buoyancy ratio and item.
fn distinct(common: &Common, cases: &[&Case<super::DesignItem>]) -> usize {
    cases
        .iter()
        .map(|c| {
            let g = common.variants[c.variant].generic.unwrap();
            let item = match c.item {
                super::DesignItem::Frequency(w) => w.to_bits(),
                super::DesignItem::SeaState(s) => s as u64,
            };
            (g.spec.weight_to_buoyancy.to_bits(), item)
        })
        .collect::<HashSet<_>>()
        .len()
}

/// The validated study `text` and its typed section.
fn typed(text: &str) -> (crate::study::Study, DesignSweep) {
    let study = parse_study(text, "t.json").unwrap();
    let split = crate::file::parse_common(text, "t.json").unwrap();
    let wire: super::wire::DesignSweepWire =
        crate::file::parse_kind(&split.kind_fields, study.kind, text, "t.json").unwrap();
    let kind = DesignSweep::validate(&Ctx::new(text, "t.json"), &wire, &study.common).unwrap();
    (study, kind)
}

/// Checks the study `text` on every shard of 1, 2 and 5: the generics
/// computed are the distinct ones of the shard's cases, and the bodies
/// equal those of cases that share nothing.
fn check(text: &str) {
    let (study, kind) = typed(text);
    let common = &study.common;
    let buoys: Vec<_> = common.variants.iter().map(|v| v.buoy).collect();
    let hydro =
        HydroProvider::build(common.hydro.clone(), &buoys, &common.frequencies_rad_s).unwrap();
    let run = RunContext {
        common,
        hydro: &hydro,
    };
    let all = plan(&kind, common).cases;
    assert_eq!(all.len(), 12);
    let unshared = DesignShared::default();
    let alone = bodies(&kind, &run, &unshared, &all.iter().collect::<Vec<_>>());
    assert!(alone.iter().all(Result::is_ok), "{alone:?}");
    // Without a plan every case optimises its own generic buoy.
    assert_eq!(unshared.frequency.computed() + unshared.sea.computed(), 12);
    for n in [1, 2, 5] {
        for k in 0..n {
            let mine: Vec<&Case<_>> = all.iter().filter(|c| c.index % n == k).collect();
            let shared = kind.prepare(&run, &mine).unwrap();
            let got = bodies(&kind, &run, &shared, &mine);
            let computed = shared.frequency.computed() + shared.sea.computed();
            assert_eq!(computed, distinct(common, &mine), "shard {k} of {n}");
            assert_eq!(shared.frequency.held() + shared.sea.held(), 0);
            for (c, b) in mine.iter().zip(&got) {
                assert_eq!(b, &alone[c.index], "case {}", c.index);
            }
        }
    }
}

#[test]
fn regress_generic_optimised_once_per_distinct_input_rcw() {
    check(RCW);
}

#[test]
fn regress_generic_optimised_once_per_distinct_input_sea_states() {
    let (_, kind) = typed(SEA);
    assert!(matches!(kind.objective, Objective::AnnualEnergy(_)));
    check(SEA);
}
