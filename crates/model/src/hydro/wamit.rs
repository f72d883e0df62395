//! WAMIT numeric files `.1` (added mass and damping), `.3` (exciting forces)
//! and `.hst` (hydrostatic restoring) of the sphere, in all six rigid-body
//! modes about a body origin on the free surface above the sphere centre,
//! length scale L = 1 m (docs/HYDRO.md section 10). Pure text in, text out:
//! no file I/O here.
//!
//! # Format and normalisation (WAMIT User Manual, chapters 3 and 5)
//!
//! - `.1`: `PER I J Abar Bbar` per period and mode pair, with
//!   Abar = A / (rho L^k), Bbar = B / (rho L^k omega), k = 3 for two
//!   translations, 4 for a translation and a rotation, 5 for two rotations.
//!   The zero- and infinite-frequency limits come first as `PER I J Abar`
//!   rows with PER = -1 (infinite period, omega -> 0) and PER = 0 (zero
//!   period, omega -> inf).
//! - `.3`: `PER BETA I Mod Pha Re Im` per period, heading and mode, with
//!   Xbar = X / (rho g A_w L^m), m = 2 for forces, 3 for moments; BETA in
//!   degrees (0 here: waves toward +x); Pha in degrees.
//! - `.hst`: `I J Cbar` for all 36 pairs, Cbar = C / (rho g L^k), k = 2 for
//!   (3,3), 3 for heave-rotation pairs, 4 for two rotations.
//! - PER is the wave period in seconds, omega = 2 pi / PER.
//!
//! # Reference point and modes
//!
//! The body origin is the point of the free surface above the sphere centre,
//! z up (the still-water-line origin OpenFAST HydroDyn expects); the centre is
//! d = f below it. About the centre a sphere's coefficients are
//! diag(A11, A11, A33, 0, 0, 0); a rigid shift of the reference point by d
//! gives A15 = A51 = -d A11, A24 = A42 = +d A11, A44 = A55 = d^2 A11 (the
//! same for B), X5 = -d X1, X4 = d X2 = 0 at heading 0, with SPEC's mode-5
//! sign (a positive pitch moves a point below the origin toward -x). Yaw is
//! exactly zero. The `.1` rows are the ten pairs WAMIT writes for a body
//! symmetric about both vertical planes (11 15 22 24 33 42 44 51 55 66);
//! the `.3` rows all six modes at heading 0 (sway, roll, yaw exactly zero).
//!
//! # Phase convention
//!
//! WAMIT's chapter 3 defines every complex output through
//! Re{(U + iV) e^{i omega t}} = |U + iV| cos(omega t + delta), with the phase
//! delta taken relative to the incident-wave elevation at X = Y = 0, which is
//! Re{A e^{i omega t}} (crest at the origin at t = 0); delta > 0 leads the
//! wave. That is exactly this crate's convention (exp(+j omega t), crest over
//! the sphere centre at t = 0; the body origin is on the same vertical), so
//! Re and Im are written and read unchanged (no conjugation) and
//! Pha = arg(X) in degrees, in (-180, 180].
//!
//! # Reading
//!
//! Only the translational rows (1 1, 3 3 in `.1`; modes 1, 3 at heading 0 in
//! `.3`) are used: they do not change when the reference point moves along
//! the vertical through the centre, so files about the centre (spamd's older
//! files) and about any point above or below it (spamd's files now, WAMIT
//! runs with the origin on the free surface) give the same coefficients.
//! A reference point off that vertical would shift the phases of the
//! excitation and cannot be undone without knowing where it is: a heave-pitch
//! coupling (3 5 or 5 3) larger than 1e-3 A33 times the body's length scale
//! (A33 / rho)^{1/3} reveals it and is refused. Other rows (sway, roll,
//! pitch, yaw, their couplings), other headings and the special PER = -1 and
//! PER = 0 rows are checked for form and otherwise ignored. Every remaining
//! period must give A11, A33, B11, B33 in `.1` and X1, X3 at heading 0 in
//! `.3`, once each; the result follows the order of the periods in `.1`.
//! Mod/Pha must agree with Re/Im (the latter are used).

use std::fmt::Write as _;

use super::multipole::AddedMassLimits;
use super::{wavenumber_rad_m, HydroCoefficients, SphereGeometry};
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

/// The three WAMIT texts of one sphere, as [`write_wamit`] makes them.
#[derive(Debug, Clone, PartialEq)]
pub struct WamitTexts {
    /// `.1`: added mass and damping (with the PER = -1 and PER = 0 rows when
    /// limits were given).
    pub dot1: String,
    /// `.3`: exciting forces and moments at heading 0.
    pub dot3: String,
    /// `.hst`: hydrostatic restoring, 36 rows.
    pub hst: String,
}

/// The ten mode pairs of `.1`, in WAMIT's order, each with the factors
/// (alpha, beta) that turn the about-centre surge and heave values into the
/// entry about an origin d above the centre: entry = alpha A11 + beta A33
/// (the same for B). With L = 1 m WAMIT's L^k normalisation (k = 3, 4, 5 for
/// the pair's rotations) is 1, so it does not appear.
fn radiation_entries(d: f64) -> [(usize, usize, f64, f64); 10] {
    [
        (1, 1, 1.0, 0.0),
        (1, 5, -d, 0.0),
        (2, 2, 1.0, 0.0),
        (2, 4, d, 0.0),
        (3, 3, 0.0, 1.0),
        (4, 2, d, 0.0),
        (4, 4, d * d, 0.0),
        (5, 1, -d, 0.0),
        (5, 5, d * d, 0.0),
        (6, 6, 0.0, 0.0),
    ]
}

/// Writes the WAMIT `.1`, `.3` and `.hst` texts of `rows` for the sphere
/// `geometry` in the fluid `env`: L = 1 m, body origin on the free surface
/// above the centre (module docs), one block of lines per row in the order
/// given, preceded in `.1` by the zero- and infinite-frequency added mass
/// when `limits` is given; values with 10 significant digits.
///
/// The `.hst` holds the buoyancy moment about the origin, C44 = C55 =
/// -rho g V f (the buoyancy acts at the centre, f below the origin), and
/// nothing else: no waterplane (the sphere is submerged, so C33 = 0) and no
/// weight of the body (as WAMIT writes it with the centre of gravity at the
/// origin; the simulator adds the weight from the body's own mass data).
/// Errors: an invalid geometry or environment ([`ModelError::InvalidInput`]).
pub fn write_wamit(
    rows: &[HydroCoefficients],
    limits: Option<&AddedMassLimits>,
    geometry: &SphereGeometry,
    env: &Environment,
) -> Result<WamitTexts, ModelError> {
    geometry.validate()?;
    env.validate()?;
    let rho = env.rho_kg_m3;
    let g = env.g_m_s2;
    let d = geometry.centre_depth_m;
    let entries = radiation_entries(d);
    let mut dot1 = String::new();
    let mut dot3 = String::new();
    if let Some(l) = limits {
        // PER = -1: infinite period (omega -> 0); PER = 0: zero period.
        for (per, lim) in [(-1.0, &l.zero_frequency), (0.0, &l.infinite_frequency)] {
            for &(i, j, cs, ch) in &entries {
                let a = cs * lim.added_mass_surge_kg + ch * lim.added_mass_heave_kg;
                let _ = writeln!(
                    dot1,
                    "{} {i:5} {j:5} {}",
                    fortran_e(per),
                    fortran_e(a / rho)
                );
            }
        }
    }
    for r in rows {
        let per = 2.0 * std::f64::consts::PI / r.omega_rad_s;
        for &(i, j, cs, ch) in &entries {
            let a = cs * r.added_mass_surge_kg + ch * r.added_mass_heave_kg;
            let b = cs * r.damping_surge_n_s_m + ch * r.damping_heave_n_s_m;
            let _ = writeln!(
                dot1,
                "{} {i:5} {j:5} {} {}",
                fortran_e(per),
                fortran_e(a / rho),
                fortran_e(b / (rho * r.omega_rad_s))
            );
        }
        let zero = Complex::new(0.0, 0.0);
        let x1 = r.excitation_surge_n_m;
        for (mode, x) in [
            (1, x1),
            (2, zero),
            (3, r.excitation_heave_n_m),
            (4, zero),
            (5, x1 * -d),
            (6, zero),
        ] {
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
    let volume_m3 = 4.0 / 3.0 * std::f64::consts::PI * geometry.radius_m.powi(3);
    let mut hst = String::new();
    for i in 1..=6 {
        for j in 1..=6 {
            // rho g V z_b with z_b = -d, divided by rho g L^4.
            let c = if i == j && (i == 4 || i == 5) {
                -volume_m3 * d
            } else {
                0.0
            };
            let _ = writeln!(hst, "{i:6}{j:6} {}", fortran_e(c));
        }
    }
    Ok(WamitTexts { dot1, dot3, hst })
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
    /// The largest heave-pitch coupling |A35|, |A53| (kg m) and its line.
    heave_pitch: Option<(f64, usize)>,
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

/// Reads WAMIT `.1` and `.3` texts (L = 1 m, reference point on the vertical
/// through the sphere centre: module docs) back into the about-centre
/// coefficients, with the wavenumber recomputed from omega for `depth`.
/// Errors ([`ModelError::InvalidTable`]) name the file, the line and the
/// problem: malformed numbers, wrong column counts, negative damping,
/// duplicate or missing entries, Mod/Pha inconsistent with Re/Im, a
/// reference point off the centre's vertical, no usable row at all.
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
            // WAMIT's infinite (PER < 0) and zero (PER = 0) period rows:
            // added mass only, which the interpolated table does not use.
            mode_of(".1", line_no, v[1])?;
            mode_of(".1", line_no, v[2])?;
            continue;
        }
        if v.len() != 5 {
            return Err(table_error(
                ".1",
                line_no,
                "expected 5 columns PER I J Abar Bbar, found 4",
            ));
        }
        let (i, j) = (mode_of(".1", line_no, v[1])?, mode_of(".1", line_no, v[2])?);
        let heave_pitch = matches!((i, j), (3, 5) | (5, 3));
        let k = match slot(i) {
            Some(k) if i == j => k,
            _ if heave_pitch => usize::MAX,
            _ => continue,
        };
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
        if heave_pitch {
            let a = (v[3] * rho).abs();
            let slot = &mut periods[pos].heave_pitch;
            if slot.is_none_or(|(b, _)| a > b) {
                *slot = Some((a, line_no));
            }
            continue;
        }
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
            if let Some((a35, line)) = p.heave_pitch {
                // About a point on the vertical through the centre A35 = 0;
                // a horizontal offset x0 gives A35 = x0 A33.
                let length_m = (a33.abs() / rho).cbrt();
                if a35 > 1e-3 * a33.abs() * length_m {
                    return Err(table_error(
                        ".1",
                        line,
                        format!(
                            "heave-pitch added mass {a35:.4e} kg m at period {} s: the files' reference point is about {:.3} m off the vertical through the sphere centre, so the excitation phases cannot be referred to the centre; write them about a point on that vertical (docs/HYDRO.md section 10)",
                            p.per_s,
                            a35 / a33.abs()
                        ),
                    ));
                }
            }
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

    struct Case {
        rows: Vec<HydroCoefficients>,
        limits: AddedMassLimits,
        geometry: SphereGeometry,
        env: Environment,
    }

    fn case() -> Case {
        let env = Environment::default();
        let geometry = SphereGeometry {
            radius_m: 5.0,
            centre_depth_m: 8.0,
            water_depth: WaterDepth::Finite(60.0),
        };
        let mp = Multipole::new(geometry, env, MultipoleSettings::default()).unwrap();
        let rows = [0.2, 0.5, 0.8, 1.3, 2.0]
            .iter()
            .map(|&w| mp.coefficients(w).unwrap())
            .collect();
        Case {
            rows,
            limits: mp.added_mass_limits().unwrap(),
            geometry,
            env,
        }
    }

    fn write(c: &Case, rows: &[HydroCoefficients]) -> WamitTexts {
        write_wamit(rows, Some(&c.limits), &c.geometry, &c.env).unwrap()
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    fn fields(line: &str) -> Vec<f64> {
        line.split_whitespace()
            .map(|s| s.parse().unwrap())
            .collect()
    }

    #[test]
    fn roundtrip_write_then_read_reproduces_rows() {
        let c = case();
        let t = write(&c, &c.rows);
        // Ten mode pairs per period plus the two limit blocks; six modes.
        assert_eq!(t.dot1.lines().count(), 10 * (c.rows.len() + 2));
        assert_eq!(t.dot3.lines().count(), 6 * c.rows.len());
        assert_eq!(t.hst.lines().count(), 36);
        let back = read_wamit(&t.dot1, &t.dot3, &c.env, c.geometry.water_depth).unwrap();
        assert_eq!(back.len(), c.rows.len());
        for (r, b) in c.rows.iter().zip(&back) {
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

    /// The layout of the WAMIT User Manual's chapter 5 (and of WAMIT's own
    /// files for a body symmetric about x = 0 and y = 0): in `.1` the
    /// PER = -1 block (infinite period, 4 columns) first, then PER = 0 (zero
    /// period, 4 columns), then 5 columns per period; the ten symmetric mode
    /// pairs in the order 11 15 22 24 33 42 44 51 55 66; Abar = A / rho,
    /// Bbar = B / (rho omega) with L = 1 m; the rigid-body transfer to the
    /// origin d = f above the centre (A15 = -d A11, A24 = d A11, A55 = d^2
    /// A11); `.3` with 7 columns, modes 1-6 at heading 0, Xbar = X / (rho g),
    /// X5 = -d X1; `.hst` with all 36 pairs in row-major order, C55 =
    /// -rho g V f / (rho g).
    #[test]
    fn wamit_format_columns_order_and_normalisation() {
        let c = case();
        let r = c.rows[0];
        let t = write(&c, &c.rows[..1]);
        let rho = c.env.rho_kg_m3;
        let g = c.env.g_m_s2;
        let d = c.geometry.centre_depth_m;
        let lines: Vec<Vec<f64>> = t.dot1.lines().map(fields).collect();
        let pairs = [
            (1, 1),
            (1, 5),
            (2, 2),
            (2, 4),
            (3, 3),
            (4, 2),
            (4, 4),
            (5, 1),
            (5, 5),
            (6, 6),
        ];
        for (block, per) in [(0usize, -1.0), (1, 0.0)] {
            let lim = if block == 0 {
                c.limits.zero_frequency
            } else {
                c.limits.infinite_frequency
            };
            for (n, &(i, j)) in pairs.iter().enumerate() {
                let l = &lines[block * 10 + n];
                assert_eq!(l.len(), 4, "limit rows have no damping column");
                assert!((l[0] - per).abs() < 1e-12);
                assert!((l[1] - i as f64).abs() < 1e-12 && (l[2] - j as f64).abs() < 1e-12);
            }
            let l = &lines[block * 10];
            assert!(rel(l[3], lim.added_mass_surge_kg / rho) < 1e-9);
            assert!(rel(lines[block * 10 + 4][3], lim.added_mass_heave_kg / rho) < 1e-9);
            assert!(
                rel(
                    lines[block * 10 + 8][3],
                    d * d * lim.added_mass_surge_kg / rho
                ) < 1e-9
            );
        }
        let per = 2.0 * std::f64::consts::PI / r.omega_rad_s;
        for (n, &(i, j)) in pairs.iter().enumerate() {
            let l = &lines[20 + n];
            assert_eq!(l.len(), 5);
            assert!(rel(l[0], per) < 1e-9);
            assert!((l[1] - i as f64).abs() < 1e-12 && (l[2] - j as f64).abs() < 1e-12);
        }
        let a11 = r.added_mass_surge_kg / rho;
        let b11 = r.damping_surge_n_s_m / (rho * r.omega_rad_s);
        assert!(rel(lines[20][3], a11) < 1e-9 && rel(lines[20][4], b11) < 1e-9);
        assert!(rel(lines[21][3], -d * a11) < 1e-9 && rel(lines[21][4], -d * b11) < 1e-9);
        assert!(rel(lines[23][3], d * a11) < 1e-9 && rel(lines[25][3], d * a11) < 1e-9);
        assert!(rel(lines[24][3], r.added_mass_heave_kg / rho) < 1e-9);
        assert!(rel(lines[26][3], d * d * a11) < 1e-9 && rel(lines[28][4], d * d * b11) < 1e-9);
        assert!(rel(lines[27][3], -d * a11) < 1e-9);
        assert!(lines[29][3].abs() < 1e-300 && lines[29][4].abs() < 1e-300);
        // .3: modes 1..6, heading 0.
        let l3: Vec<Vec<f64>> = t.dot3.lines().map(fields).collect();
        for (n, l) in l3.iter().enumerate() {
            assert_eq!(l.len(), 7);
            assert!(rel(l[0], per) < 1e-9 && l[1].abs() < 1e-12);
            assert!((l[2] - (n + 1) as f64).abs() < 1e-12);
        }
        let x1 = r.excitation_surge_n_m / (rho * g);
        assert!(rel(l3[0][5], x1.re) < 1e-9 && rel(l3[0][6], x1.im) < 1e-9);
        assert!(rel(l3[4][5], -d * x1.re) < 1e-9 && rel(l3[4][6], -d * x1.im) < 1e-9);
        for n in [1, 3, 5] {
            assert!(
                l3[n][3].abs() < 1e-300,
                "mode {} is zero at heading 0",
                n + 1
            );
        }
        // Heave phase near 180 deg at low frequency (crest over the centre).
        assert!((l3[2][4].abs() - 180.0).abs() < 1.0, "phase {}", l3[2][4]);
        assert!(rel(l3[2][3], r.excitation_heave_n_m.norm() / (rho * g)) < 1e-9);
        // .hst: 36 pairs row-major, only the buoyancy moments.
        let volume = 4.0 / 3.0 * std::f64::consts::PI * 125.0;
        for (n, line) in t.hst.lines().enumerate() {
            let l = fields(line);
            assert_eq!(l.len(), 3);
            let (i, j) = (n / 6 + 1, n % 6 + 1);
            assert!((l[0] - i as f64).abs() < 1e-12 && (l[1] - j as f64).abs() < 1e-12);
            if i == j && (i == 4 || i == 5) {
                assert!(rel(l[2], -volume * d) < 1e-9, "C{i}{j} {}", l[2]);
            } else {
                assert!(l[2].abs() < 1e-300, "C{i}{j} {}", l[2]);
            }
        }
        // Fortran-style exponent.
        assert!(
            t.dot1.contains("E+0") || t.dot1.contains("E-0"),
            "{}",
            t.dot1
        );
    }

    /// Files about the sphere centre, as spamd wrote them before the origin
    /// moved to the free surface (surge and heave rows only), read to the
    /// same coefficients: the translational entries do not depend on where
    /// on the centre's vertical the reference point is.
    #[test]
    fn regress_files_about_the_centre_still_read() {
        let c = case();
        let t = write(&c, &c.rows);
        let keep = |text: &str, ok: &dyn Fn(&[&str]) -> bool| -> String {
            text.lines()
                .filter(|l| ok(&l.split_whitespace().collect::<Vec<_>>()))
                .map(|l| format!("{l}\n"))
                .collect()
        };
        let old1 = keep(&t.dot1, &|f| {
            f[0].parse::<f64>().unwrap() > 0.0 && f[1] == f[2] && (f[1] == "1" || f[1] == "3")
        });
        let old3 = keep(&t.dot3, &|f| f[2] == "1" || f[2] == "3");
        assert_eq!(old1.lines().count(), 2 * c.rows.len());
        let a = read_wamit(&old1, &old3, &c.env, c.geometry.water_depth).unwrap();
        let b = read_wamit(&t.dot1, &t.dot3, &c.env, c.geometry.water_depth).unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert!(rel(x.added_mass_surge_kg, y.added_mass_surge_kg) < 1e-15);
            assert!(
                (x.excitation_heave_n_m - y.excitation_heave_n_m).norm()
                    < 1e-300 + 1e-15 * y.excitation_heave_n_m.norm()
            );
        }
    }

    #[test]
    fn read_ignores_special_rows_other_modes_and_headings() {
        let c = case();
        let t = write(&c, &c.rows[..1]);
        let per = fortran_e(2.0 * std::f64::consts::PI / c.rows[0].omega_rad_s);
        let extra1 = format!(
            "  -1.0  1  1  0.5\n   0.0  3  3  0.6\n{}{per} 6 2 1.0 2.0\n{per} 2 6 0.1 0.2\n",
            t.dot1
        );
        let extra3 = format!("{}{per} 90.0 1 1.0 0.0 1.0 0.0\n", t.dot3);
        let back = read_wamit(&extra1, &extra3, &c.env, c.geometry.water_depth).unwrap();
        assert_eq!(back.len(), 1);
        assert!(rel(back[0].added_mass_surge_kg, c.rows[0].added_mass_surge_kg) < 1e-8);
    }

    fn err_text(r: Result<Vec<HydroCoefficients>, ModelError>) -> String {
        match r {
            Err(ModelError::InvalidTable(msg)) => msg,
            other => panic!("expected InvalidTable, got {other:?}"),
        }
    }

    /// A reference point 1 m off the centre's vertical gives A35 = 1 m x A33
    /// (far above 1e-3 A33 (A33 / rho)^{1/3}, about 5e-3 m x A33 here): the
    /// reader refuses it at its line; noise at 1e-6 of that passes.
    #[test]
    fn validation_reference_point_off_the_centre_vertical_is_refused() {
        let c = case();
        let t = write(&c, &c.rows[..1]);
        let per = fortran_e(2.0 * std::f64::consts::PI / c.rows[0].omega_rad_s);
        let a33 = c.rows[0].added_mass_heave_kg / c.env.rho_kg_m3;
        let off = format!("{}{per} 3 5 {} 0.0\n", t.dot1, fortran_e(a33));
        let msg = err_text(read_wamit(&off, &t.dot3, &c.env, c.geometry.water_depth));
        assert!(
            msg.contains(".1 line 31") && msg.contains("off the vertical"),
            "{msg}"
        );
        let noise = format!("{}{per} 5 3 {} 0.0\n", t.dot1, fortran_e(1e-6 * a33));
        assert!(read_wamit(&noise, &t.dot3, &c.env, c.geometry.water_depth).is_ok());
    }

    #[test]
    fn validation_write_rejects_bad_geometry() {
        let c = case();
        let mut g = c.geometry;
        g.centre_depth_m = 4.0;
        assert!(matches!(
            write_wamit(&c.rows, None, &g, &c.env),
            Err(ModelError::InvalidInput {
                field: "centre_depth_m",
                ..
            })
        ));
        // Without limits there are no PER <= 0 rows.
        let t = write_wamit(&c.rows, None, &c.geometry, &c.env).unwrap();
        assert!(t.dot1.lines().all(|l| fields(l)[0] > 0.0));
    }

    #[test]
    fn validation_read_errors_name_line_and_problem() {
        let c = case();
        let depth = c.geometry.water_depth;
        let env = c.env;
        // About the centre (surge and heave only), as the line numbers below assume.
        let t = write(&c, &c.rows[..2]);
        let dot1: String = t
            .dot1
            .lines()
            .filter(|l| {
                let f: Vec<&str> = l.split_whitespace().collect();
                f[0].parse::<f64>().unwrap() > 0.0 && f[1] == f[2] && (f[1] == "1" || f[1] == "3")
            })
            .map(|l| format!("{l}\n"))
            .collect();
        let dot3: String = t
            .dot3
            .lines()
            .filter(|l| matches!(l.split_whitespace().nth(2), Some("1" | "3")))
            .map(|l| format!("{l}\n"))
            .collect();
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
        let per = 2.0 * std::f64::consts::PI / c.rows[0].omega_rad_s;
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
        // Non-integer mode, also on a special row.
        let msg = err_text(read_wamit("10.0 1.5 1.5 1.0 1.0\n", &dot3, &env, depth));
        assert!(msg.contains("line 1") && msg.contains("integer"), "{msg}");
        let msg = err_text(read_wamit("-1.0 1.5 1 1.0\n", &dot3, &env, depth));
        assert!(msg.contains("line 1") && msg.contains("integer"), "{msg}");
    }
}
