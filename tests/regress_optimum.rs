//! Regression of the optimum (issue 16, "no result moves"): every paper and
//! example study that optimises gives the optimum powers and designs of the
//! optimiser before issue 16's rewrite, commit 4b5ba30. The golden files
//! `tests/golden/optimum/<paper|examples>-<name>.json` hold, per case, the
//! headline, unconstrained and generic optimum powers and K, B, L, and per
//! summary variant the band means and annual energies; their README says
//! how they were made and which studies run on a shard (`--shard K/N`, the
//! same subset here).
//!
//! Tolerance rule (golden `old`, new run `new`; a field's scale is its
//! largest |golden value| in the study):
//!
//! - powers, band means, annual energies: |new - old| <= 1e-6 |old| (floor
//!   1e-12 x scale), both ways. A new value above is reported as "new
//!   optimum is better" with both numbers, for a reviewer to accept by
//!   writing the golden files again; below as "new optimum is worse";
//!   `evaluate` powers (given designs, not optima) as "changed".
//! - K and B: |new - old| <= 1e-2 max(|old|, |new|) + 1e-4 x scale (K = 0
//!   on its bound matches a K within 1e-4 of the study's largest).
//! - L: |new - old| <= 1e-2 m.
//! - a constrained sea-state optimum (headline `constrained`, and an annual
//!   energy of a study with such cells): also accepted down to
//!   [`CONSTRAINED_SEA_REL`] below its golden value, its design not
//!   compared: the golden optima sat up to 5e-5 over their limits, the
//!   current ones meet them (SPEC 10.9).
//!
//! The design tolerance follows from the flatness of the optimum: at an
//! interior optimum the relative power loss of a relative deviation e of one
//! parameter is about c e^2 / 2, c its relative curvature (about 1 for K
//! and B at the impedance match), so powers that agree to 1e-6 put the
//! designs within about 2e-3 / sqrt(c), inside 1e-2 for c >= 0.04; a
//! parameter on a bound is pinned there. Where the power does not depend on
//! a parameter at all, the golden files leave it out: the generic buoy's L
//! (`Buoy::power_independent_of_tether`), a tether sweep's L and an
//! evaluated design (inputs). A case flatter than c = 0.04 fails the design
//! check with its powers agreeing (the message says so); after review it
//! goes into [`FLAT`] with the reason.

use std::collections::BTreeMap;
use std::fs;
use std::path::PathBuf;

use serde_json::Value;

use crate::support::{repo, spamd};

/// Relative tolerance of an optimum power.
const POWER_REL: f64 = 1e-6;
/// Absolute floor of a power, relative to its scale in the study.
const POWER_FLOOR: f64 = 1e-12;
/// Relative tolerance of K and B.
const KB_REL: f64 = 1e-2;
/// Absolute floor of K and B, relative to its scale in the study.
const KB_FLOOR: f64 = 1e-4;
/// Absolute tolerance of L, m.
const L_ABS_M: f64 = 1e-2;

/// How far below its golden value the power of a constrained sea-state
/// optimum (and an annual energy over such cells) may be, relative. The
/// golden optima came from a penalised Nelder-Mead search that ended up to
/// 5e-5 over its limits (ratios up to 1.00005 in two limits at once); the
/// augmented Lagrangian of SPEC 10.9 meets them to 1e-6, and power goes
/// as amplitude squared: 2 x 2 x 5e-5. Above its golden value by more than
/// the power tolerance is still reported, as a better optimum to review.
const CONSTRAINED_SEA_REL: f64 = 2e-4;

/// Design parameters accepted as flat after review: (golden file stem,
/// case, field, why). Empty: no case of the current version needs one.
const FLAT: &[(&str, u64, &str, &str)] = &[];

/// Cases whose optimum moved by more than the power tolerance since the
/// golden files (the issue-16 rewrite of the optimisers, the augmented
/// Lagrangian of constrained sea states), reviewed: (golden file stem, case,
/// the range its powers may move in, relative, and why). Their designs are
/// not compared (they moved with the power).
const MOVED: &[(&str, u64, (f64, f64), &str)] = &[
    (
        "examples-design-sweep-1000",
        27602,
        (0.0, 2.5e-2),
        "better (+2.27 %): Newton from the scan point where the seed changes branch \
         reaches a basin (L = 20.4 m) that Nelder-Mead from the three best scan \
         points did not",
    ),
    (
        "examples-site-annual-energy",
        15,
        (-2e-4, 2e-3),
        "the surface clearance binds (SPAMD and generic): the SPAMD's optimum is better \
         (+0.154 %, 65,291.8 W against 65,191.1 W, at L = 10.87 m) where the penalised \
         Nelder-Mead stopped short; the generic's is 2.0e-5 below its golden value, \
         which was over its limit; both now meet it (ratio 0.999999). The unconstrained \
         optimum moved by -1.4e-6 with the quadratures the converged re-grids chose",
    ),
    (
        "examples-design-annual-energy",
        11,
        (0.0, 1e-4),
        "better (+1.67e-5): a constrained sea state (surface clearance, ratio 0.999999) \
         resolved by the augmented Lagrangian, where the penalised Nelder-Mead stopped short",
    ),
    (
        "examples-design-annual-energy",
        17,
        (0.0, 1e-4),
        "better (+6.26e-5, L 5.634 -> 5.559 m): a constrained sea state (surface \
         clearance, ratio 0.999999) resolved by the augmented Lagrangian, where the \
         penalised Nelder-Mead stopped short",
    ),
    (
        "examples-design-annual-energy",
        5,
        (-2e-5, 0.0),
        "worse (-9.7e-6): the limits bind; the constrained sea-state optimum \
         comes from the penalised Nelder-Mead search (unchanged), which starts \
         from the unconstrained optimum; that start moved within its flatness, \
         and the penalised search resolves the constrained optimum to ~1e-5 only",
    ),
];

/// Shipped studies without a golden file, and why.
const NOT_COVERED: &[(&str, &str)] = &[
    (
        "paper-hydro-coefficients",
        "hydro kind: no optimum (tests/regress.rs checks the coefficients)",
    ),
    (
        "examples-hydro-deep-vs-finite",
        "hydro kind: no optimum (tests/regress.rs checks the coefficients)",
    ),
    (
        "examples-design-optimisation-site",
        "design optimisation: new, too slow for CI (tests/design_optimisation.rs)",
    ),
    (
        "examples-design-optimisation-pareto",
        "design optimisation: new, too slow for CI (tests/design_optimisation.rs)",
    ),
];

/// What a golden field is, for its tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Class {
    /// A power, band mean or annual energy.
    Power,
    /// K or B.
    StiffnessOrDamping,
    /// L.
    TetherLength,
}

/// The class of golden field `field` (a record path such as
/// `generic.pto_damping_n_s_m`).
fn class(field: &str) -> Class {
    let last = field.rsplit('.').next().unwrap_or(field);
    match last {
        "pto_stiffness_n_m" | "pto_damping_n_s_m" => Class::StiffnessOrDamping,
        "tether_length_m" => Class::TetherLength,
        _ => Class::Power,
    }
}

/// How `new` compares with `old` for a field of class `class` with scale
/// `scale`: `Ordering::Equal` within the tolerance, `Greater` above it,
/// `Less` below.
fn judge(class: Class, old: f64, new: f64, scale: f64) -> std::cmp::Ordering {
    let tol = match class {
        Class::Power => (POWER_REL * old.abs()).max(POWER_FLOOR * scale),
        Class::StiffnessOrDamping => KB_REL * old.abs().max(new.abs()) + KB_FLOOR * scale,
        Class::TetherLength => L_ABS_M,
    };
    if new > old + tol {
        std::cmp::Ordering::Greater
    } else if new < old - tol {
        std::cmp::Ordering::Less
    } else {
        std::cmp::Ordering::Equal
    }
}

/// Whether golden field `field` of record `entry` belongs to a sea-state
/// optimum whose headline is constrained (the record's own fields, or its
/// generic counterpart's under `generic.`; not the unconstrained optimum).
fn constrained_sea(entry: &Value, field: &str) -> bool {
    if entry.get("sea_state").is_none() {
        return false;
    }
    let (level, last) = match field.strip_prefix("generic.") {
        Some(rest) => (&entry["generic"], rest),
        None => (entry, field),
    };
    !last.starts_with("unconstrained") && level["headline"] == "constrained"
}

/// Whether any record is a sea-state optimum with a constrained headline.
fn any_constrained_sea(records: &[Value]) -> bool {
    records
        .iter()
        .any(|r| constrained_sea(r, "power_w") || constrained_sea(r, "generic.power_w"))
}

/// The number at `path` (`a.b` steps into object `a`) of `v`.
fn at(v: &Value, path: &str) -> Option<f64> {
    path.split('.')
        .try_fold(v, |o, k| o.get(k))
        .and_then(Value::as_f64)
}

/// Removes the run folder when dropped, also when the test panics.
struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// A golden section (`cases` or `summary`): entries by index, each its
/// fields by path.
type Section = BTreeMap<u64, BTreeMap<String, f64>>;

fn section(golden: &Value, name: &str) -> Section {
    golden[name]
        .as_object()
        .unwrap_or_else(|| panic!("golden file lacks {name:?}"))
        .iter()
        .map(|(k, fields)| {
            let fields = fields
                .as_object()
                .unwrap()
                .iter()
                .map(|(f, v)| (f.clone(), v.as_f64().unwrap()))
                .collect();
            (k.parse().unwrap(), fields)
        })
        .collect()
}

/// The largest |golden value| of every field of `s`.
fn scales(s: &Section) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for fields in s.values() {
        for (f, v) in fields {
            let m = out.entry(f.clone()).or_insert(0.0_f64);
            *m = m.max(v.abs());
        }
    }
    out
}

/// Compares one golden section with the new entries (by index), pushing a
/// line per disagreement. `optimum` is false for given designs (`evaluate`).
fn compare(
    stem: &str,
    what: &str,
    golden: &Section,
    new: &BTreeMap<u64, &Value>,
    (optimum, constrained_seas): (bool, bool),
    out: &mut Vec<String>,
) -> usize {
    let scale = scales(golden);
    let mut compared = 0;
    for (i, fields) in golden {
        let Some(entry) = new.get(i) else {
            out.push(format!("{what} {i}: missing from the new run"));
            continue;
        };
        let moved = MOVED
            .iter()
            .find(|(s, case, _, _)| *s == stem && *case == *i)
            .map(|m| m.2);
        let mut powers_agree = true;
        let mut design = Vec::new();
        for (field, &old) in fields {
            if let Some((lo, hi)) = moved {
                compared += 1;
                let new = at(entry, field);
                if class(field) == Class::Power {
                    let rel = new.map(|n| (n - old) / old.abs());
                    if !rel.is_some_and(|r| {
                        (lo..=hi).contains(&r)
                            || judge(Class::Power, old, new.unwrap(), scale[field])
                                == std::cmp::Ordering::Equal
                    }) {
                        out.push(format!(
                            "{what} {i} {field}: reviewed move [{lo:e}, {hi:e}] exceeded: old {old}, new {new:?}"
                        ));
                    }
                }
                continue;
            }
            compared += 1;
            let Some(new) = at(entry, field) else {
                out.push(format!("{what} {i} {field}: old {old}, new <missing>"));
                continue;
            };
            let c = class(field);
            let constrained = constrained_sea(entry, field) || constrained_seas;
            if constrained && c != Class::Power {
                // Its design moved with the limits' resolution (the golden
                // one sat over them).
                continue;
            }
            let mut verdict = judge(c, old, new, scale[field]);
            if constrained
                && verdict == std::cmp::Ordering::Less
                && new >= old * (1.0 - CONSTRAINED_SEA_REL)
            {
                verdict = std::cmp::Ordering::Equal;
            }
            if verdict == std::cmp::Ordering::Equal {
                continue;
            }
            let rel = (new - old) / old.abs();
            match c {
                Class::Power => {
                    powers_agree = false;
                    let how = match (optimum, verdict) {
                        (false, _) => "changed",
                        (true, std::cmp::Ordering::Greater) => "new optimum is better",
                        _ => "new optimum is worse",
                    };
                    out.push(format!(
                        "{what} {i} {field}: {how}: old {old}, new {new} ({rel:+.3e} relative)"
                    ));
                }
                _ if FLAT
                    .iter()
                    .any(|(s, case, f, _)| *s == stem && *case == *i && *f == field) => {}
                _ => design.push(format!(
                    "{what} {i} {field}: old {old}, new {new} ({rel:+.3e} relative)"
                )),
            }
        }
        let note = if powers_agree {
            " [its powers agree to 1e-6: the optimum is flat in it? see FLAT]"
        } else {
            ""
        };
        out.extend(design.into_iter().map(|d| format!("{d}{note}")));
    }
    for i in new.keys().filter(|i| !golden.contains_key(i)) {
        out.push(format!(
            "{what} {i}: in the new run, not in the golden file"
        ));
    }
    compared
}

/// Runs the study of golden file `stem` (on its shard) and checks every
/// golden value.
fn check(stem: &str) {
    let path = repo().join(format!("tests/golden/optimum/{stem}.json"));
    let golden: Value = serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    let study = golden["study"].as_str().unwrap();
    let kind = serde_json::from_str::<Value>(&fs::read_to_string(repo().join(study)).unwrap())
        .unwrap()["kind"]
        .clone();
    let out = TempDir(std::env::temp_dir().join(format!(
        "spamd-regress-optimum-{}-{stem}",
        std::process::id()
    )));
    let _ = fs::remove_dir_all(&out.0);
    let (study_arg, out_arg) = (
        repo().join(study).display().to_string(),
        out.0.display().to_string(),
    );
    let mut args = vec!["run", &study_arg, "--out", &out_arg, "--quiet"];
    let shard = golden["shard"].as_str();
    if let Some(s) = shard {
        args.extend(["--shard", s]);
    }
    let o = spamd(&args);
    assert!(
        o.status.success(),
        "{study}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let records: Vec<Value> = fs::read_to_string(out.0.join("results.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.0.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        Some(records.len() as u64),
        golden["planned_cases"].as_u64(),
        "{study}: cases run"
    );

    let mut mismatches = Vec::new();
    let optimum = kind != "evaluate";
    let golden_cases = section(&golden, "cases");
    // Records without a golden field (time-domain amplitudes other than the
    // optimum's) are not compared.
    let new_cases: BTreeMap<u64, &Value> = records
        .iter()
        .map(|r| (r["case"].as_u64().unwrap(), r))
        .filter(|(i, _)| golden_cases.contains_key(i))
        .collect();
    let mut compared = compare(
        stem,
        "case",
        &golden_cases,
        &new_cases,
        (optimum, false),
        &mut mismatches,
    );
    let golden_summary = section(&golden, "summary");
    let new_variants: BTreeMap<u64, &Value> = summary["variants"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|v| (v["variant"].as_u64().unwrap(), v))
        .filter(|(i, _)| golden_summary.contains_key(i))
        .collect();
    compared += compare(
        stem,
        "summary variant",
        &golden_summary,
        &new_variants,
        (optimum, any_constrained_sea(&records)),
        &mut mismatches,
    );
    println!(
        "{study}{}: {} cases, {compared} values compared",
        shard.map_or(String::new(), |s| format!(" shard {s}")),
        golden_cases.len()
    );
    assert!(
        mismatches.is_empty(),
        "{study}: {} mismatch(es) with commit 4b5ba30's optimum ({compared} values compared; \
         tolerances in tests/golden/optimum/README.md):\n{}",
        mismatches.len(),
        mismatches.join("\n")
    );
}

/// One test per golden file, and the list of them.
macro_rules! golden {
    ($($test:ident => $stem:literal,)*) => {
        const GOLDEN: &[&str] = &[$($stem),*];
        $(
            #[test]
            fn $test() {
                check($stem);
            }
        )*
    };
}

golden! {
    regress_optimum_paper_frequency_sweep => "paper-frequency-sweep",
    regress_optimum_paper_frequency_sweep_equation_reading => "paper-frequency-sweep-equation-reading",
    regress_optimum_paper_modes_and_trajectories => "paper-modes-and-trajectories",
    regress_optimum_paper_tether_sweep => "paper-tether-sweep",
    regress_optimum_design_annual_energy => "examples-design-annual-energy",
    regress_optimum_design_sweep_1000 => "examples-design-sweep-1000",
    regress_optimum_design_sweep => "examples-design-sweep",
    regress_optimum_evaluate_grid => "examples-evaluate-grid",
    regress_optimum_frequency_sweep => "examples-frequency-sweep",
    regress_optimum_power_vs_heave_limit => "examples-power-vs-heave-limit",
    regress_optimum_site_annual_energy_limits => "examples-site-annual-energy-limits",
    regress_optimum_site_annual_energy => "examples-site-annual-energy",
    regress_optimum_tether_sweep => "examples-tether-sweep",
    regress_optimum_time_domain_check => "examples-time-domain-check",
}

/// Every shipped study has a golden file with a test, or a reason in
/// [`NOT_COVERED`]; every golden file is of a shipped study.
#[test]
fn regress_optimum_covers_every_study() {
    let mut shipped = Vec::new();
    for group in ["paper", "examples"] {
        for entry in fs::read_dir(repo().join("studies").join(group)).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_some_and(|e| e == "json") {
                let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
                shipped.push(format!("{group}-{stem}"));
            }
        }
    }
    for s in &shipped {
        let covered = GOLDEN.contains(&s.as_str());
        let excused = NOT_COVERED.iter().any(|(n, _)| n == s);
        assert!(
            covered != excused,
            "{s}: needs a golden file and test (tests/golden/optimum/extract.py) or a NOT_COVERED reason, not both"
        );
        assert_eq!(
            covered,
            repo()
                .join(format!("tests/golden/optimum/{s}.json"))
                .exists(),
            "{s}"
        );
    }
    for g in GOLDEN {
        assert!(shipped.iter().any(|s| s == g), "{g}: no shipped study");
    }
}

#[test]
fn regress_optimum_tolerance_rule() {
    use std::cmp::Ordering::{Equal, Greater, Less};
    // Powers: 1e-6 relative, both ways.
    assert_eq!(judge(Class::Power, 1e3, 1e3 * (1.0 + 0.9e-6), 1e3), Equal);
    assert_eq!(judge(Class::Power, 1e3, 1e3 * (1.0 + 1.1e-6), 1e3), Greater);
    assert_eq!(judge(Class::Power, 1e3, 1e3 * (1.0 - 1.1e-6), 1e3), Less);
    // K, B: 1e-2 relative with a floor of 1e-4 of the scale (K = 0 on its bound).
    assert_eq!(judge(Class::StiffnessOrDamping, 1e5, 1.009e5, 1e5), Equal);
    assert_eq!(judge(Class::StiffnessOrDamping, 1e5, 1.02e5, 1e5), Greater);
    assert_eq!(judge(Class::StiffnessOrDamping, 0.0, 5.0, 1e5), Equal);
    assert_eq!(judge(Class::StiffnessOrDamping, 0.0, 20.0, 1e5), Greater);
    // L: 1e-2 m.
    assert_eq!(judge(Class::TetherLength, 17.0, 17.009, 45.0), Equal);
    assert_eq!(judge(Class::TetherLength, 17.0, 16.98, 45.0), Less);
    assert_eq!(
        class("generic.pto_damping_n_s_m"),
        Class::StiffnessOrDamping
    );
    assert_eq!(class("unconstrained.tether_length_m"), Class::TetherLength);
    assert_eq!(class("generic.annual.annual_energy_mwh"), Class::Power);
}
