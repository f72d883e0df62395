//! Reading a run folder for plotting and pulling numbers out of records.
//! Missing or malformed values become NaN (a gap in a line), never a panic.

use std::path::Path;

use serde_json::Value;

use crate::error::StudyError;
use crate::output::{load_records, read_manifest, RunState, RESULTS_JSONL, STUDY_COPY, SUMMARY};
use crate::wire::StudyKind;
use crate::Study;

/// A complete run folder, loaded.
pub struct Run {
    /// The validated study it ran.
    pub study: Study,
    /// Records sorted by case (error records dropped).
    pub records: Vec<Value>,
    /// `summary.json`.
    pub summary: Value,
}

fn plot_input(dir: &Path, message: impl Into<String>) -> StudyError {
    StudyError::Output {
        dir: dir.to_path_buf(),
        message: message.into(),
    }
}

impl Run {
    /// Loads `dir`; it must hold a complete spamd run.
    pub fn load(dir: &Path) -> Result<Self, StudyError> {
        if !dir.is_dir() {
            return Err(plot_input(dir, "no such run folder"));
        }
        let manifest = read_manifest(dir)?.ok_or_else(|| {
            plot_input(
                dir,
                "not a spamd run folder (no manifest.json); run a study with `spamd run` first",
            )
        })?;
        if manifest.state != RunState::Complete {
            return Err(plot_input(
                dir,
                format!(
                    "the run is {:?}, not complete: finish it with `spamd run STUDY --out {} --resume` (or merge its shards) before plotting",
                    manifest.state,
                    dir.display()
                )
                .to_lowercase(),
            ));
        }
        let study_path = dir.join(STUDY_COPY);
        let text =
            std::fs::read_to_string(&study_path).map_err(|e| StudyError::io(&study_path, e))?;
        let study = crate::parse_study(&text, &study_path.display().to_string())?;
        if !dir.join(RESULTS_JSONL).exists() {
            return Err(plot_input(dir, format!("{RESULTS_JSONL} is missing")));
        }
        let records: Vec<Value> = load_records(dir)?
            .into_iter()
            .filter(|r| r.get("status").and_then(Value::as_str) != Some("error"))
            .collect();
        let summary_path = dir.join(SUMMARY);
        let summary = match std::fs::read_to_string(&summary_path) {
            Ok(t) => serde_json::from_str(&t)
                .map_err(|e| plot_input(dir, format!("{SUMMARY} is not JSON ({e})")))?,
            Err(_) => Value::Null,
        };
        Ok(Self {
            study,
            records,
            summary,
        })
    }

    /// The study kind.
    pub fn kind(&self) -> StudyKind {
        self.study.kind
    }

    /// Records of variant `v`, sorted by frequency (then case).
    pub fn variant_records(&self, v: usize) -> Vec<&Value> {
        let mut out: Vec<&Value> = self
            .records
            .iter()
            .filter(|r| r.get("variant").and_then(Value::as_u64) == Some(v as u64))
            .collect();
        out.sort_by(|a, b| num(a, "omega_rad_s").total_cmp(&num(b, "omega_rad_s")));
        out
    }

    /// Summary object of variant `v`, if any.
    pub fn variant_summary(&self, v: usize) -> Option<&Value> {
        self.summary
            .get("variants")?
            .as_array()?
            .iter()
            .find(|s| s.get("variant").and_then(Value::as_u64) == Some(v as u64))
    }
}

/// A number under `key`, NaN if absent.
pub fn num(r: &Value, key: &str) -> f64 {
    r.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN)
}

/// Element `i` of the array under `key`, NaN if absent.
pub fn num_at(r: &Value, key: &str, i: usize) -> f64 {
    r.get(key)
        .and_then(|a| a.get(i))
        .and_then(Value::as_f64)
        .unwrap_or(f64::NAN)
}

/// |z| of an `[re, im]` pair, NaN if absent.
pub fn abs_pair(v: Option<&Value>) -> f64 {
    match v.and_then(Value::as_array).map(|a| a.as_slice()) {
        Some([re, im]) => match (re.as_f64(), im.as_f64()) {
            (Some(re), Some(im)) => re.hypot(im),
            _ => f64::NAN,
        },
        _ => f64::NAN,
    }
}

/// Component `c` of mode `i` (`mode_shapes[i][c]`), NaN if absent.
pub fn mode_component(r: &Value, i: usize, c: usize) -> f64 {
    r.get("mode_shapes")
        .and_then(|m| m.get(i))
        .and_then(|v| v.get(c))
        .and_then(Value::as_f64)
        .unwrap_or(f64::NAN)
}

/// The nested generic record, if the study compared.
pub fn generic(r: &Value) -> Option<&Value> {
    r.get("generic").filter(|g| g.is_object())
}

/// `(x, f(record))` for each record.
pub fn xy(
    records: &[&Value],
    x: impl Fn(&Value) -> f64,
    f: impl Fn(&Value) -> f64,
) -> Vec<(f64, f64)> {
    records.iter().map(|r| (x(r), f(r))).collect()
}

/// True if any point has a finite y.
pub fn has_data(points: &[(f64, f64)]) -> bool {
    points.iter().any(|p| p.0.is_finite() && p.1.is_finite())
}

/// A file-name-safe rendering of a number, e.g. 0.48 -> "0.48".
pub fn tag(x: f64) -> String {
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.replace('-', "m")
}

/// A file-name-safe rendering of a label.
pub fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect()
}
