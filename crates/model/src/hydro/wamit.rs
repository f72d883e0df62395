//! WAMIT numeric output files: `.1` (added mass and damping) and `.3`
//! (exciting forces), surge (mode 1) and heave (mode 3) only, length scale
//! L = 1 m. Pure text in, text out: no file I/O here.
//!
//! # Format and normalisation (WAMIT User Manual, chapters 3 and 5)
//!
//! - `.1`: one line per period and mode pair, `PER I J Abar Bbar`, with
//!   Abar = A / (rho L^3) and Bbar = B / (rho L^3 omega) for the
//!   translational modes written here.
//! - `.3`: one line per period, heading and mode, `PER BETA I Mod Pha Re Im`,
//!   with Xbar = X / (rho g A_w L^2) for forces; BETA in degrees (0 here:
//!   waves toward +x); Pha in degrees.
//! - PER is the wave period in seconds, omega = 2 pi / PER.
//!
//! # Phase convention
//!
//! WAMIT's chapter 3 defines every complex output through
//! Re{(U + iV) e^{i omega t}} = |U + iV| cos(omega t + delta), with the phase
//! delta taken relative to the incident-wave elevation at X = Y = 0, which is
//! Re{A e^{i omega t}} (crest at the origin at t = 0); delta > 0 leads the
//! wave. That is exactly this crate's convention (exp(+j omega t), crest over
//! the sphere centre, which is the body origin, at t = 0), so Re and Im are
//! written and read unchanged (no conjugation) and Pha = arg(X) in degrees,
//! in (-180, 180].
//!
//! # Reading
//!
//! Rows for other modes (e.g. pitch, 5), coupling rows (I != J) and other
//! headings are ignored, as are WAMIT's special zero/infinite period rows
//! (PER = -1 and PER = 0), which carry no damping or excitation. Every
//! remaining period must give A11, A33, B11, B33 in `.1` and X1, X3 at
//! heading 0 in `.3`, once each; the result follows the order of the
//! periods in `.1`. Mod/Pha must agree with Re/Im (the latter are used).

use std::fmt::Write as _;

use super::{wavenumber_rad_m, HydroCoefficients};
use crate::environment::{Environment, WaterDepth};
use crate::error::{finite, non_negative, ModelError};
use crate::Complex;

/// Formats like Fortran's `ES17.9`: `-1.234567890E+01`, right-aligned.
fn fortran_e(x: f64) -> String {
    let s = format!("{x:.9E}");
    let (mantissa, exponent) = s.split_once('E').unwrap_or((&s, "0"));
    let e: i32 = exponent.parse().unwrap_or(0);
    let sign = if e < 0 { '-' } else { '+' };
    format!("{:>17}", format!("{mantissa}E{sign}{:02}", e.abs()))
}

/// Writes the WAMIT `.1` and `.3` texts (in that order) for `rows`, with
/// L = 1 m and the fluid constants of `env`. One block of lines per row, in
/// the order given; values with 10 significant digits.
pub fn write_wamit(rows: &[HydroCoefficients], env: &Environment) -> (String, String) {
    let rho = env.rho_kg_m3;
    let g = env.g_m_s2;
    let mut dot1 = String::new();
    let mut dot3 = String::new();
    for r in rows {
        let per = 2.0 * std::f64::consts::PI / r.omega_rad_s;
        for (mode, a, b) in [
            (1, r.added_mass_surge_kg, r.damping_surge_n_s_m),
            (3, r.added_mass_heave_kg, r.damping_heave_n_s_m),
        ] {
            let _ = writeln!(
                dot1,
                "{} {mode:5} {mode:5} {} {}",
                fortran_e(per),
                fortran_e(a / rho),
                fortran_e(b / (rho * r.omega_rad_s))
            );
        }
        for (mode, x) in [(1, r.excitation_surge_n_m), (3, r.excitation_heave_n_m)] {
            let xbar = x / (rho * g);
            let _ = writeln!(
                dot3,
                "{} {} {mode:5} {} {} {} {}",
                fortran_e(per),
                fortran_e(0.0),
                fortran_e(xbar.norm()),
                fortran_e(xbar.arg().to_degrees()),
                fortran_e(xbar.re),
                fortran_e(xbar.im)
            );
        }
    }
    (dot1, dot3)
}

fn table_error(file: &str, line: usize, problem: impl std::fmt::Display) -> ModelError {
    ModelError::InvalidTable(format!("WAMIT {file} line {line}: {problem}"))
}

/// Splits a line into numbers; `None` for a blank line.
fn numbers(file: &str, line_no: usize, line: &str) -> Result<Option<Vec<f64>>, ModelError> {
    let fields: Vec<&str> = line.split_whitespace().collect();
    if fields.is_empty() {
        return Ok(None);
    }
    fields
        .iter()
        .map(|f| {
            // Fortran may write D exponents.
            let v: f64 = f
                .replace(['D', 'd'], "E")
                .parse()
                .map_err(|_| table_error(file, line_no, format!("`{f}` is not a number")))?;
            finite("value", v).map_err(|e| table_error(file, line_no, e))
        })
        .collect::<Result<Vec<f64>, _>>()
        .map(Some)
}

fn mode_of(file: &str, line_no: usize, v: f64) -> Result<i64, ModelError> {
    if v.fract() != 0.0 || v.abs() > 1e6 {
        return Err(table_error(
            file,
            line_no,
            format!("mode index {v} is not an integer"),
        ));
    }
    Ok(v as i64)
}

/// One period's values as they are collected.
#[derive(Default)]
struct Period {
    per_s: f64,
    line: usize,
    /// A, B for surge (0) and heave (1), with the line they came from.
    radiation: [Option<(f64, f64)>; 2],
    excitation: [Option<Complex>; 2],
}

fn same_period(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

fn slot(mode: i64) -> Option<usize> {
    match mode {
        1 => Some(0),
        3 => Some(1),
        _ => None,
    }
}

/// Reads WAMIT `.1` and `.3` texts (L = 1 m) back into coefficients, with
/// the wavenumber recomputed from omega for `depth`. Errors
/// ([`ModelError::InvalidTable`]) name the file, the line and the problem:
/// malformed numbers, wrong column counts, negative damping, duplicate or
/// missing entries, Mod/Pha inconsistent with Re/Im, no usable row at all.
pub fn read_wamit(
    dot1: &str,
    dot3: &str,
    env: &Environment,
    depth: WaterDepth,
) -> Result<Vec<HydroCoefficients>, ModelError> {
    env.validate()?;
    let rho = env.rho_kg_m3;
    let g = env.g_m_s2;
    let mut periods: Vec<Period> = Vec::new();

    for (idx, line) in dot1.lines().enumerate() {
        let line_no = idx + 1;
        let Some(v) = numbers(".1", line_no, line)? else {
            continue;
        };
        if v.len() < 4 || v.len() > 5 {
            return Err(table_error(
                ".1",
                line_no,
                format!("expected 5 columns PER I J Abar Bbar, found {}", v.len()),
            ));
        }
        let per = v[0];
        if per <= 0.0 {
            continue; // WAMIT's zero / infinite period rows
        }
        if v.len() != 5 {
            return Err(table_error(
                ".1",
                line_no,
                "expected 5 columns PER I J Abar Bbar, found 4",
            ));
        }
        let (i, j) = (mode_of(".1", line_no, v[1])?, mode_of(".1", line_no, v[2])?);
        let Some(k) = slot(i) else { continue };
        if i != j {
            continue;
        }
        let pos = match periods.iter().position(|p| same_period(p.per_s, per)) {
            Some(pos) => pos,
            None => {
                periods.push(Period {
                    per_s: per,
                    line: line_no,
                    ..Default::default()
                });
                periods.len() - 1
            }
        };
        let entry = &mut periods[pos].radiation[k];
        if entry.is_some() {
            return Err(table_error(
                ".1",
                line_no,
                format!("duplicate entry for PER {per} I {i} J {j}"),
            ));
        }
        let omega = 2.0 * std::f64::consts::PI / per;
        non_negative("damping Bbar", v[4]).map_err(|e| table_error(".1", line_no, e))?;
        *entry = Some((v[3] * rho, v[4] * rho * omega));
    }

    if periods.is_empty() {
        return Err(ModelError::InvalidTable(
            "WAMIT .1: no added-mass/damping rows with a positive period".into(),
        ));
    }
    for (idx, line) in dot3.lines().enumerate() {
        let line_no = idx + 1;
        let Some(v) = numbers(".3", line_no, line)? else {
            continue;
        };
        if v.len() != 7 {
            return Err(table_error(
                ".3",
                line_no,
                format!(
                    "expected 7 columns PER BETA I Mod Pha Re Im, found {}",
                    v.len()
                ),
            ));
        }
        let per = v[0];
        if per <= 0.0 || v[1].abs() > 1e-9 {
            continue;
        }
        let i = mode_of(".3", line_no, v[2])?;
        let Some(k) = slot(i) else { continue };
        let Some(pos) = periods.iter().position(|p| same_period(p.per_s, per)) else {
            return Err(table_error(
                ".3",
                line_no,
                format!("period {per} s has no added mass/damping in .1"),
            ));
        };
        let x = Complex::new(v[5], v[6]);
        let from_polar = Complex::from_polar(v[3], v[4].to_radians());
        if (x - from_polar).norm() > 1e-6 * x.norm().max(v[3].abs()) + 1e-300 {
            return Err(table_error(
                ".3",
                line_no,
                format!(
                    "Mod {} / Pha {} deg disagree with Re {} / Im {}",
                    v[3], v[4], v[5], v[6]
                ),
            ));
        }
        let entry = &mut periods[pos].excitation[k];
        if entry.is_some() {
            return Err(table_error(
                ".3",
                line_no,
                format!("duplicate entry for PER {per} BETA 0 I {i}"),
            ));
        }
        *entry = Some(x * (rho * g));
    }

    periods
        .iter()
        .map(|p| {
            let missing =
                |what: &str| table_error(".1", p.line, format!("period {} s: no {what}", p.per_s));
            let (a11, b11) = p.radiation[0].ok_or_else(|| missing("surge (1 1) row in .1"))?;
            let (a33, b33) = p.radiation[1].ok_or_else(|| missing("heave (3 3) row in .1"))?;
            let x1 = p.excitation[0]
                .ok_or_else(|| missing("surge (mode 1) exciting force at heading 0 in .3"))?;
            let x3 = p.excitation[1]
                .ok_or_else(|| missing("heave (mode 3) exciting force at heading 0 in .3"))?;
            let omega = 2.0 * std::f64::consts::PI / p.per_s;
            Ok(HydroCoefficients {
                omega_rad_s: omega,
                wavenumber_rad_m: wavenumber_rad_m(omega, g, depth)?,
                added_mass_surge_kg: a11,
                added_mass_heave_kg: a33,
                damping_surge_n_s_m: b11,
                damping_heave_n_s_m: b33,
                excitation_surge_n_m: x1,
                excitation_heave_n_m: x3,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::multipole::{Multipole, MultipoleSettings};
    use crate::hydro::{HydroSource, SphereGeometry};

    fn rows() -> (Vec<HydroCoefficients>, Environment, WaterDepth) {
        let env = Environment::default();
        let depth = WaterDepth::Finite(60.0);
        let geometry = SphereGeometry {
            radius_m: 5.0,
            centre_depth_m: 8.0,
            water_depth: depth,
        };
        let mp = Multipole::new(geometry, env, MultipoleSettings::default()).unwrap();
        let rows = [0.2, 0.5, 0.8, 1.3, 2.0]
            .iter()
            .map(|&w| mp.coefficients(w).unwrap())
            .collect();
        (rows, env, depth)
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn roundtrip_write_then_read_reproduces_rows() {
        let (rows, env, depth) = rows();
        let (dot1, dot3) = write_wamit(&rows, &env);
        assert_eq!(dot1.lines().count(), 2 * rows.len());
        assert_eq!(dot3.lines().count(), 2 * rows.len());
        let back = read_wamit(&dot1, &dot3, &env, depth).unwrap();
        assert_eq!(back.len(), rows.len());
        for (r, b) in rows.iter().zip(&back) {
            // 10 significant digits are printed.
            let tol = 1e-8;
            assert!(rel(b.omega_rad_s, r.omega_rad_s) < tol);
            assert!(rel(b.wavenumber_rad_m, r.wavenumber_rad_m) < tol);
            assert!(rel(b.added_mass_surge_kg, r.added_mass_surge_kg) < tol);
            assert!(rel(b.added_mass_heave_kg, r.added_mass_heave_kg) < tol);
            assert!(rel(b.damping_surge_n_s_m, r.damping_surge_n_s_m) < tol);
            assert!(rel(b.damping_heave_n_s_m, r.damping_heave_n_s_m) < tol);
            assert!(
                (b.excitation_surge_n_m - r.excitation_surge_n_m).norm()
                    < tol * r.excitation_surge_n_m.norm()
            );
            assert!(
                (b.excitation_heave_n_m - r.excitation_heave_n_m).norm()
                    < tol * r.excitation_heave_n_m.norm()
            );
        }
    }

    #[test]
    fn wamit_format_columns_and_normalisation() {
        let (rows, env, _) = rows();
        let (dot1, dot3) = write_wamit(&rows[..1], &env);
        let r = rows[0];
        let l1: Vec<f64> = dot1
            .lines()
            .next()
            .unwrap()
            .split_whitespace()
            .map(|s| s.parse().unwrap())
            .collect();
        assert_eq!(l1.len(), 5);
        assert!(rel(l1[0], 2.0 * std::f64::consts::PI / r.omega_rad_s) < 1e-9);
        assert!((l1[1] - 1.0).abs() < 1e-12 && (l1[2] - 1.0).abs() < 1e-12);
        assert!(rel(l1[3], r.added_mass_surge_kg / env.rho_kg_m3) < 1e-9);
        assert!(
            rel(
                l1[4],
                r.damping_surge_n_s_m / (env.rho_kg_m3 * r.omega_rad_s)
            ) < 1e-9
        );
        // Heave line of .3: phase near 180 deg at low frequency, as
        // WAMIT (exp(+i omega t), phase relative to the crest) would give.
        let l3: Vec<f64> = dot3
            .lines()
            .nth(1)
            .unwrap()
            .split_whitespace()
            .map(|s| s.parse().unwrap())
            .collect();
        assert_eq!(l3.len(), 7);
        assert!((l3[2] - 3.0).abs() < 1e-12 && l3[1].abs() < 1e-12);
        assert!((l3[4].abs() - 180.0).abs() < 1.0, "phase {}", l3[4]);
        assert!(
            rel(
                l3[3],
                r.excitation_heave_n_m.norm() / (env.rho_kg_m3 * env.g_m_s2)
            ) < 1e-9
        );
        assert!(
            rel(
                l3[5],
                r.excitation_heave_n_m.re / (env.rho_kg_m3 * env.g_m_s2)
            ) < 1e-9
        );
        // Fortran-style exponent.
        assert!(dot1.contains("E+0") || dot1.contains("E-0"), "{dot1}");
    }

    #[test]
    fn read_ignores_special_rows_other_modes_and_headings() {
        let (rows, env, depth) = rows();
        let (dot1, dot3) = write_wamit(&rows[..1], &env);
        let extra1 = format!(
            "  -1.0  1  1  0.5\n   0.0  3  3  0.6\n{dot1}{} 5 5 1.0 2.0\n{} 1 5 0.1 0.2\n",
            fortran_e(2.0 * std::f64::consts::PI / rows[0].omega_rad_s),
            fortran_e(2.0 * std::f64::consts::PI / rows[0].omega_rad_s)
        );
        let extra3 = format!(
            "{dot3}{} 90.0 1 1.0 0.0 1.0 0.0\n",
            fortran_e(2.0 * std::f64::consts::PI / rows[0].omega_rad_s)
        );
        let back = read_wamit(&extra1, &extra3, &env, depth).unwrap();
        assert_eq!(back.len(), 1);
        assert!(rel(back[0].added_mass_surge_kg, rows[0].added_mass_surge_kg) < 1e-8);
    }

    fn err_text(r: Result<Vec<HydroCoefficients>, ModelError>) -> String {
        match r {
            Err(ModelError::InvalidTable(msg)) => msg,
            other => panic!("expected InvalidTable, got {other:?}"),
        }
    }

    #[test]
    fn validation_read_errors_name_line_and_problem() {
        let (rows, env, depth) = rows();
        let (dot1, dot3) = write_wamit(&rows[..2], &env);
        // Malformed number on line 2 of .1.
        let mut lines: Vec<String> = dot1.lines().map(String::from).collect();
        lines[1] = lines[1].replacen("E", "X", 1);
        let msg = err_text(read_wamit(&lines.join("\n"), &dot3, &env, depth));
        assert!(
            msg.contains(".1 line 2") && msg.contains("not a number"),
            "{msg}"
        );
        // Wrong column count in .3, line 3.
        let mut lines: Vec<String> = dot3.lines().map(String::from).collect();
        lines[2] = "1.0 0.0 1 2.0".into();
        let msg = err_text(read_wamit(&dot1, &lines.join("\n"), &env, depth));
        assert!(
            msg.contains(".3 line 3") && msg.contains("7 columns"),
            "{msg}"
        );
        // Duplicate line.
        let dup = format!("{dot1}{}\n", dot1.lines().next().unwrap());
        let msg = err_text(read_wamit(&dup, &dot3, &env, depth));
        assert!(msg.contains("line 5") && msg.contains("duplicate"), "{msg}");
        // Missing heave row.
        let only_surge: String = dot1
            .lines()
            .filter(|l| l.split_whitespace().nth(1) == Some("1"))
            .map(|l| format!("{l}\n"))
            .collect();
        let msg = err_text(read_wamit(&only_surge, &dot3, &env, depth));
        assert!(msg.contains("line 1") && msg.contains("heave"), "{msg}");
        // Missing excitation.
        let msg = err_text(read_wamit(&dot1, "", &env, depth));
        assert!(msg.contains("exciting force"), "{msg}");
        // Excitation for a period absent from .1.
        let msg = err_text(read_wamit(
            &dot1,
            "99.0 0.0 1 1.0 0.0 1.0 0.0\n",
            &env,
            depth,
        ));
        assert!(msg.contains(".3 line 1") && msg.contains("99"), "{msg}");
        // Mod/Pha inconsistent with Re/Im.
        let per = 2.0 * std::f64::consts::PI / rows[0].omega_rad_s;
        let bad3 = format!("{dot3}{per} 0.0 1 1.0 90.0 1.0 0.0\n");
        let msg = err_text(read_wamit(&dot1, &bad3, &env, depth));
        assert!(msg.contains("line 5") && msg.contains("disagree"), "{msg}");
        // Negative damping.
        let neg = dot1.replacen(
            &dot1
                .lines()
                .next()
                .unwrap()
                .split_whitespace()
                .nth(4)
                .unwrap()
                .to_string(),
            "-1.0",
            1,
        );
        let msg = err_text(read_wamit(&neg, &dot3, &env, depth));
        assert!(msg.contains("line 1") && msg.contains("damping"), "{msg}");
        // Nothing to read.
        let msg = err_text(read_wamit("\n  \n", &dot3, &env, depth));
        assert!(msg.contains("no added-mass"), "{msg}");
        // Non-integer mode.
        let msg = err_text(read_wamit("10.0 1.5 1.5 1.0 1.0\n", &dot3, &env, depth));
        assert!(msg.contains("line 1") && msg.contains("integer"), "{msg}");
    }
}
