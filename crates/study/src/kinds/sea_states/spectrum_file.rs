//! Spectrum table files: the text of a measured or modelled spectrum (one
//! (frequency, density) pair per line) into a [`TableSpectrum`] in rad/s
//! and m^2 s/rad, with the line of any fault in the message.

use std::f64::consts::PI;

use spamd_model::sea::TableSpectrum;

use super::wire::{DensityUnitWire, FrequencyUnitWire};

/// Most rows a spectrum table may have.
pub(crate) const MAX_ROWS: usize = 100_000;

/// The (frequency, density) columns of `text` as written: `#` comments and
/// blank lines skipped, a first line that is not two numbers taken as a
/// header, fields separated by commas, semicolons, tabs or spaces. `Err`
/// says which line breaks which rule.
fn columns(text: &str) -> Result<(Vec<f64>, Vec<f64>), String> {
    let (mut f, mut s) = (Vec::new(), Vec::new());
    let mut header_allowed = true;
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|x| !x.is_empty())
            .collect();
        let numbers: Option<Vec<f64>> = fields.iter().map(|x| x.parse().ok()).collect();
        match numbers {
            None if header_allowed => {}
            None => {
                return Err(format!(
                    "line {}: \"{line}\" is not two numbers (frequency, density)",
                    n + 1
                ))
            }
            Some(v) if v.len() != 2 => {
                return Err(format!(
                    "line {}: {} fields; a spectrum table has two columns (frequency, density)",
                    n + 1,
                    v.len()
                ))
            }
            Some(v) => {
                if !(v[0].is_finite() && v[1].is_finite()) {
                    return Err(format!("line {}: values must be finite", n + 1));
                }
                f.push(v[0]);
                s.push(v[1]);
                if f.len() > MAX_ROWS {
                    return Err(format!("more than {MAX_ROWS} rows"));
                }
            }
        }
        header_allowed = false;
    }
    Ok((f, s))
}

/// The spectrum of a table file's `text` in the given units. `Err` names
/// the line or the rule broken (strictly increasing frequencies >= 0,
/// densities >= 0, at least 2 rows, a positive variance, and S = 0 at a
/// frequency of 0, where the energy period's m_{-1} would diverge).
pub(crate) fn read_spectrum(
    text: &str,
    frequency_unit: FrequencyUnitWire,
    density_unit: DensityUnitWire,
) -> Result<TableSpectrum, String> {
    let (f, s) = columns(text)?;
    let omega_per_unit = match frequency_unit {
        FrequencyUnitWire::Hz => 2.0 * PI,
        FrequencyUnitWire::RadS => 1.0,
    };
    // S(omega) d omega = S(f) d f: a density per Hz is divided by 2 pi.
    let density_per_unit = match density_unit {
        DensityUnitWire::M2PerHz => 1.0 / (2.0 * PI),
        DensityUnitWire::M2SPerRad => 1.0,
    };
    // The model's rows count from 0, the file's lines from 1 and past
    // comments: the model's message names the row and the value.
    let t = TableSpectrum::new(
        f.iter().map(|x| x * omega_per_unit).collect(),
        s.iter().map(|x| x * density_per_unit).collect(),
    )
    .map_err(|e| {
        format!("{e} (rows count data lines from 0; omega and S in rad/s and m^2 s/rad)")
    })?;
    if t.energy_period_s().is_infinite() {
        return Err(
            "the density at frequency 0 must be 0 (the energy period's integral of S / omega diverges otherwise)"
                .into(),
        );
    }
    Ok(t)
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
    fn bad_tables_name_the_line_and_the_rule() {
        let units = (FrequencyUnitWire::Hz, DensityUnitWire::M2PerHz);
        let bad = |text: &str| read_spectrum(text, units.0, units.1).unwrap_err();
        assert!(
            bad("f,S\n0.1,1\nx,2\n").contains("line 3"),
            "{}",
            bad("f,S\n0.1,1\nx,2\n")
        );
        assert!(bad("0.1,1,3\n").contains("line 1: 3 fields"));
        assert!(bad("0.1,1\n0.05,2\n").contains("must exceed the previous"));
        assert!(bad("0.1,1\n0.2,-2\n").contains("must be finite and >= 0"));
        assert!(bad("0.1,1\n").contains("at least 2 rows"));
        assert!(bad("0,1\n0.1,2\n").contains("frequency 0 must be 0"));
        assert!(bad("0.1,inf\n0.2,1\n").contains("finite"));
    }
}
