//! Spectrum table files: the text of a measured or modelled spectrum (one
//! (frequency, density) pair per line) into a [`TableSpectrum`] in rad/s
//! and m^2 s/rad, with the line of any fault in the message.

use std::f64::consts::PI;

use spamd_model::sea::TableSpectrum;

use super::wire::{DensityUnitWire, FrequencyUnitWire};

/// Most rows a spectrum table may have.
pub(crate) const MAX_ROWS: usize = 100_000;

/// Highest frequency a table may hold, rad/s (15.9 Hz): a study's
/// frequency rule; shorter waves are beyond linear theory for a sphere of
/// metres (and the multipole series).
const MAX_OMEGA_RAD_S: f64 = crate::file::MAX_OMEGA_RAD_S;

/// The hint for a line with other than two fields.
const FIELDS_HINT: &str = "a spectrum table has two columns, frequency and density (a pandas index column? write the Series with its frequency as the index, or the DataFrame with index=False; decimal commas? use decimal points)";

/// The rows of `text` as written, with their 1-based line numbers: `#`
/// comments and blank lines skipped, a leading byte-order mark dropped, a
/// first line that is not all numbers (or starts with an empty field, as
/// pandas writes an unnamed index) taken as a header, fields separated by
/// commas, semicolons, tabs or spaces (empty trailing fields ignored).
/// `Err` says which line breaks which rule.
fn rows(text: &str) -> Result<Vec<(usize, f64, f64)>, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out = Vec::new();
    let mut first = true;
    for (n, line) in text.lines().enumerate() {
        let (n, line) = (n + 1, line.trim());
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let leading_empty = line.starts_with([',', ';']);
        let fields: Vec<&str> = line
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|x| !x.is_empty())
            .collect();
        let numbers: Option<Vec<f64>> = fields.iter().map(|x| x.parse().ok()).collect();
        let header = first && (numbers.is_none() || leading_empty);
        first = false;
        if header {
            continue;
        }
        let Some(v) = numbers else {
            return Err(format!(
                "line {n}: \"{line}\" is not two numbers (frequency, density)"
            ));
        };
        if v.len() != 2 {
            return Err(format!("line {n}: {} fields; {FIELDS_HINT}", v.len()));
        }
        out.push((n, v[0], v[1]));
        if out.len() > MAX_ROWS {
            return Err(format!("more than {MAX_ROWS} rows: at most {MAX_ROWS}"));
        }
    }
    Ok(out)
}

/// The spectrum of a table file's `text` in the given units. `Err` names
/// the line (in the file's own units) or the rule broken: see
/// [`checked_table`].
pub(crate) fn read_spectrum(
    text: &str,
    frequency_unit: FrequencyUnitWire,
    density_unit: DensityUnitWire,
) -> Result<TableSpectrum, String> {
    let rows = rows(text)?;
    checked_table(&rows, frequency_unit, density_unit, &|n| {
        format!("line {n}")
    })
}

/// A spectrum given as two columns (a notebook's arrays) in the given
/// units, as a study's spectrum file is read (docs/SPEC.md 10.1). `Err`
/// names the 0-based index, in the given units, or the rule broken: as
/// many densities as frequencies, at least 2 rows and at most 100 000,
/// frequencies >= 0, strictly increasing and at most 100 rad/s (15.9 Hz),
/// densities >= 0 and finite, a positive variance, and S = 0 at a
/// frequency of 0.
pub fn table_spectrum(
    frequency: &[f64],
    density: &[f64],
    frequency_unit: FrequencyUnitWire,
    density_unit: DensityUnitWire,
) -> Result<TableSpectrum, String> {
    if frequency.len() != density.len() {
        return Err(format!(
            "{} frequencies but {} densities: give one density per frequency",
            frequency.len(),
            density.len()
        ));
    }
    if frequency.len() > MAX_ROWS {
        return Err(format!("more than {MAX_ROWS} rows: at most {MAX_ROWS}"));
    }
    let rows: Vec<(usize, f64, f64)> = frequency
        .iter()
        .zip(density)
        .enumerate()
        .map(|(i, (&f, &d))| (i, f, d))
        .collect();
    checked_table(&rows, frequency_unit, density_unit, &|i| {
        format!("index {i}")
    })
}

/// The table of `rows` ((where, frequency, density) as given) in rad/s and
/// m^2 s/rad. `Err` names the row by `at(where)`, in the given units, or
/// the rule broken: at least 2 rows, finite values, frequencies >= 0,
/// strictly increasing and at most 100 rad/s (15.9 Hz), densities >= 0, a
/// positive variance,
/// and S = 0 at a frequency of 0, where the energy period's m_{-1} would
/// diverge.
fn checked_table(
    rows: &[(usize, f64, f64)],
    frequency_unit: FrequencyUnitWire,
    density_unit: DensityUnitWire,
    at: &dyn Fn(usize) -> String,
) -> Result<TableSpectrum, String> {
    let (omega_per_unit, f_unit) = match frequency_unit {
        FrequencyUnitWire::Hz => (2.0 * PI, "hz"),
        FrequencyUnitWire::RadS => (1.0, "rad_s"),
    };
    // S(omega) d omega = S(f) d f: a density per Hz is divided by 2 pi.
    let (density_per_unit, s_unit) = match density_unit {
        DensityUnitWire::M2PerHz => (1.0 / (2.0 * PI), "m2_per_hz"),
        DensityUnitWire::M2SPerRad => (1.0, "m2_s_per_rad"),
    };
    if rows.len() < 2 {
        return Err(format!(
            "{} data rows: a spectrum table needs at least 2",
            rows.len()
        ));
    }
    for (i, &(n, f, d)) in rows.iter().enumerate() {
        let n = at(n);
        if !(f.is_finite() && d.is_finite()) {
            return Err(format!("{n}: values must be finite"));
        }
        if f < 0.0 {
            return Err(format!("{n}: frequency {f} {f_unit} must be >= 0"));
        }
        if let Some(&(_, previous, _)) = i.checked_sub(1).and_then(|j| rows.get(j)) {
            if f <= previous {
                return Err(format!(
                    "{n}: frequency {f} {f_unit} must be above the previous row's {previous}"
                ));
            }
        }
        if f * omega_per_unit > MAX_OMEGA_RAD_S {
            return Err(format!(
                "{n}: frequency {f} {f_unit} is above {MAX_OMEGA_RAD_S} rad/s ({:.2} Hz), the highest a study takes: end the table there",
                MAX_OMEGA_RAD_S / (2.0 * PI)
            ));
        }
        if d < 0.0 {
            return Err(format!("{n}: density {d} {s_unit} must be >= 0"));
        }
        if f == 0.0 && d > 0.0 {
            return Err(format!(
                "{n}: density {d} {s_unit} at frequency 0 must be 0 (the energy period's integral of S / omega diverges otherwise)"
            ));
        }
    }
    TableSpectrum::new(
        rows.iter().map(|r| r.1 * omega_per_unit).collect(),
        rows.iter().map(|r| r.2 * density_per_unit).collect(),
    )
    .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_hz_table_converts_to_rad_s_with_the_same_variance() {
        let text = "# a test spectrum\nfrequency_hz,S_m2_hz\n0.05,0\n0.1,2.0\n0.15,1.0\n";
        let t = read_spectrum(text, FrequencyUnitWire::Hz, DensityUnitWire::M2PerHz).unwrap();
        let w = t.omega_rad_s();
        assert!((w[1] - 0.2 * PI).abs() < 1e-15);
        // Trapezoids in Hz: 0.05 (0 + 2) / 2 + 0.05 (2 + 1) / 2 = 0.125 m^2,
        // the same variance in any unit.
        assert!((t.variance_m2() - 0.125).abs() < 1e-15);
        let same = read_spectrum(
            "0.05 0\n0.1\t2.0\n0.15; 1.0",
            FrequencyUnitWire::Hz,
            DensityUnitWire::M2PerHz,
        )
        .unwrap();
        assert_eq!(same.omega_rad_s(), t.omega_rad_s());
        let rad = read_spectrum(
            "0.5,0\n1.0,2.0\n1.5,1.0",
            FrequencyUnitWire::RadS,
            DensityUnitWire::M2SPerRad,
        )
        .unwrap();
        assert!((rad.variance_m2() - 1.25).abs() < 1e-15);
    }

    #[test]
    fn analytic_pandas_and_spreadsheet_exports_read_as_written() {
        let units = (FrequencyUnitWire::RadS, DensityUnitWire::M2SPerRad);
        // An unnamed pandas Series: header ",0"; a byte-order mark before a
        // first data line (no header); CRLF line ends.
        for text in [
            ",0\n0.5,0\n1.0,2.0\n1.5,1.0\n",
            "\u{feff}0.5,0\r\n1.0,2.0\r\n1.5,1.0\r\n",
        ] {
            let t = read_spectrum(text, units.0, units.1).unwrap();
            assert_eq!(t.omega_rad_s().len(), 3, "{text:?}");
            assert!((t.variance_m2() - 1.25).abs() < 1e-15);
        }
    }

    #[test]
    fn analytic_arrays_read_as_the_same_table() {
        let (f, d) = ([0.05, 0.1, 0.15], [0.0, 2.0, 1.0]);
        let t = table_spectrum(&f, &d, FrequencyUnitWire::Hz, DensityUnitWire::M2PerHz).unwrap();
        assert!((t.variance_m2() - 0.125).abs() < 1e-15);
        let bad = table_spectrum(
            &[0.1, 0.05],
            &[1.0, 1.0],
            FrequencyUnitWire::Hz,
            DensityUnitWire::M2PerHz,
        )
        .unwrap_err();
        assert!(bad.contains("index 1: frequency 0.05 hz"), "{bad}");
        assert!(table_spectrum(
            &[0.1],
            &[1.0, 2.0],
            FrequencyUnitWire::Hz,
            DensityUnitWire::M2PerHz
        )
        .unwrap_err()
        .contains("one density per frequency"));
    }

    #[test]
    fn bad_tables_name_the_line_and_the_rule() {
        let units = (FrequencyUnitWire::Hz, DensityUnitWire::M2PerHz);
        let bad = |text: &str| read_spectrum(text, units.0, units.1).unwrap_err();
        assert!(
            bad("f,S\n0.1,1\nx,2\n").contains("line 3"),
            "{}",
            bad("f,S\n0.1,1\nx,2\n")
        );
        assert!(bad("0.1,1,3\n").contains("line 1: 3 fields"));
        assert!(bad("0.1,1,3\n").contains("index=False"));
        let decreasing = bad("# c\n0.1,1\n0.05,2\n");
        assert!(
            decreasing.contains("line 3: frequency 0.05 hz must be above the previous row's 0.1"),
            "{decreasing}"
        );
        assert!(bad("0.1,1\n0.2,-2\n").contains("line 2: density -2 m2_per_hz must be >= 0"));
        assert!(bad("0.1,1\n").contains("at least 2"));
        assert!(bad("0,1\n0.1,2\n").contains("frequency 0 must be 0"));
        assert!(bad("0.1,inf\n0.2,1\n").contains("finite"));
        assert!(bad("0.1,1\n20,0.01\n").contains("line 2: frequency 20 hz is above 100 rad/s"));
    }
}
