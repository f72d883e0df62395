//! `spamd hydro`: hydrodynamic coefficients of a submerged sphere by the
//! multipole method, as a table, JSON, and optionally WAMIT `.1`/`.3`/`.hst`
//! files (docs/HYDRO.md section 10) and a Capytaine-layout NetCDF dataset
//! (section 11).
//!
//! Conventions: exp(+j omega t); excitation per unit wave amplitude (N/m)
//! for a wave toward +x with its crest over the sphere centre at t = 0.

use std::io::Write as _;
use std::path::PathBuf;

use spamd_model::hydro::dataset::capytaine_dataset;
use spamd_model::hydro::multipole::{Multipole, MultipoleResult};
use spamd_model::hydro::split_excitation;
use spamd_model::hydro::wamit::write_wamit;
use spamd_model::{Environment, ModelError, SphereGeometry};

use spamd_study::{write_netcdf, HydroFields};

use super::common::{parse_depth, HydroTolArg};
use super::CliError;

/// Arguments of `spamd hydro`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("frequencies").required(true).multiple(false).args(["omega", "omega_range"])))]
#[command(group(clap::ArgGroup::new("depth_of_sphere").required(true).multiple(false).args(["submergence", "centre_depth"])))]
pub struct Args {
    /// Sphere radius r, m (study: `radius_m`).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub radius: f64,
    /// Submergence d: depth of the top of the sphere below the free
    /// surface, m (study: `submergence_m`); the centre is d + r deep. Or
    /// give --centre-depth.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub submergence: Option<f64>,
    /// Depth of the sphere centre below the free surface f = d + r, m (>
    /// radius): the older alternative to --submergence.
    #[arg(long = "centre-depth", value_name = "M", allow_hyphen_values = true)]
    pub centre_depth: Option<f64>,
    /// Water depth h in m (> centre depth + radius), or `inf` for deep water
    /// (study: `water_depth_m`).
    #[arg(long = "water-depth", value_name = "M|inf", allow_hyphen_values = true)]
    pub water_depth: String,
    /// Comma-separated wave frequencies, rad/s (each > 0).
    #[arg(long, value_name = "W1,W2,...", allow_hyphen_values = true)]
    pub omega: Option<String>,
    /// Evenly spaced frequencies FROM:TO:COUNT, rad/s, both ends included
    /// (0 < FROM <= TO, COUNT >= 1).
    #[arg(
        long = "omega-range",
        value_name = "FROM:TO:COUNT",
        allow_hyphen_values = true
    )]
    pub omega_range: Option<String>,
    /// Water density, kg/m^3 (study: `environment.rho_kg_m3`).
    #[arg(
        long,
        default_value_t = 1025.0,
        value_name = "KG_M3",
        allow_hyphen_values = true
    )]
    pub rho: f64,
    /// Gravitational acceleration, m/s^2 (study: `environment.g_m_s2`).
    #[arg(
        long,
        default_value_t = 9.81,
        value_name = "M_S2",
        allow_hyphen_values = true
    )]
    pub g: f64,
    /// The multipole tolerance.
    #[command(flatten)]
    pub tol: HydroTolArg,
    /// Print a JSON array (one object per frequency) instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also write WAMIT files PREFIX.1 (added mass and damping, with the
    /// zero- and infinite-frequency limits as PER = -1 and PER = 0 rows),
    /// PREFIX.3 (excitation, heading 0) and PREFIX.hst (hydrostatics), in all
    /// six modes, L = 1 m, about the point of the free surface above the
    /// sphere centre (z up), as OpenFAST HydroDyn and BEMRosetta read them.
    #[arg(long, value_name = "PREFIX")]
    pub wamit: Option<PathBuf>,
    /// Also write FILE, a NetCDF dataset in Capytaine's layout (exp(-i omega
    /// t), six rigid-body DOFs about the sphere centre, the excitation split
    /// into Froude-Krylov and diffraction forces), which Capytaine's
    /// reader, xarray, WecOptTool's `WEC.from_bem` and BEMIO open.
    #[arg(long, value_name = "FILE")]
    pub netcdf: Option<PathBuf>,
}

/// Parses a positive, finite frequency given to `flag`.
fn positive_omega(flag: &str, text: &str) -> Result<f64, CliError> {
    let t = text.trim();
    let v: f64 = t
        .parse()
        .map_err(|_| CliError::Input(format!("{flag}: `{t}` is not a number")))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(CliError::Input(format!(
            "{flag} = {t}: each frequency must be finite and > 0 rad/s"
        )));
    }
    Ok(v)
}

/// Parses `--omega W1,W2,...`.
fn parse_omega_list(text: &str) -> Result<Vec<f64>, CliError> {
    text.split(',')
        .map(|item| positive_omega("--omega", item))
        .collect()
}

/// Parses `--omega-range FROM:TO:COUNT` into COUNT evenly spaced values.
/// Most frequencies one `spamd hydro` computes: far more than any table
/// needs, few enough to finish in minutes and fit in memory.
pub const MAX_OMEGAS: usize = 100_000;

fn parse_omega_range(text: &str) -> Result<Vec<f64>, CliError> {
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(CliError::Input(format!(
            "--omega-range = {text}: expected FROM:TO:COUNT (three fields separated by `:`)"
        )));
    }
    let from = positive_omega("--omega-range FROM", parts[0])?;
    let to = positive_omega("--omega-range TO", parts[1])?;
    let count_text = parts[2].trim();
    let count: usize = count_text.parse().map_err(|_| {
        CliError::Input(format!(
            "--omega-range COUNT = {count_text}: must be an integer >= 1"
        ))
    })?;
    if count > MAX_OMEGAS {
        return Err(CliError::Input(format!(
            "--omega-range COUNT = {count}: must be <= {MAX_OMEGAS} (one multipole solve each)"
        )));
    }
    if count < 1 {
        return Err(CliError::Input(format!(
            "--omega-range COUNT = {count}: must be >= 1"
        )));
    }
    if to < from {
        return Err(CliError::Input(format!(
            "--omega-range = {text}: TO ({to}) must be >= FROM ({from})"
        )));
    }
    if count == 1 {
        return Ok(vec![from]);
    }
    let step = (to - from) / (count - 1) as f64;
    Ok((0..count)
        .map(|i| {
            if i + 1 == count {
                to
            } else {
                from + step * i as f64
            }
        })
        .collect())
}

/// Maps a model field name back to the flag the user typed.
fn flag_of(field: &str) -> &str {
    match field {
        "radius_m" => "--radius",
        "centre_depth_m" => "--centre-depth",
        "water_depth_m" => "--water-depth",
        "rho_kg_m3" => "--rho",
        "g_m_s2" => "--g",
        "rel_tol" => "--hydro-tol",
        "omega_rad_s" => "--omega",
        other => other,
    }
}

/// Turns a model error into bad-input CLI error naming the flag; a centre
/// depth derived from `--submergence` is reported as the submergence.
fn input_error(err: ModelError, args: &Args) -> CliError {
    match err {
        ModelError::InvalidInput { field, value, rule } => {
            let (flag, value) = match (field, args.submergence) {
                ("centre_depth_m", Some(d)) => ("--submergence", d),
                _ => (flag_of(field), value),
            };
            CliError::Input(format!(
                "{flag} = {}: {rule}{}",
                spamd_model::error::Shown(value),
                if flag == "--submergence" {
                    " (of the centre depth, submergence + radius)"
                } else {
                    ""
                }
            ))
        }
        other => CliError::input(other),
    }
}

/// Computes every requested frequency (validating everything first).
fn compute(
    args: &Args,
) -> Result<(Vec<MultipoleResult>, SphereGeometry, Environment, Multipole), CliError> {
    let omegas = match (&args.omega, &args.omega_range) {
        (Some(list), None) => parse_omega_list(list)?,
        (None, Some(range)) => parse_omega_range(range)?,
        _ => {
            return Err(CliError::Input(
                "exactly one of --omega and --omega-range is required".into(),
            ))
        }
    };
    for &w in &omegas {
        super::common::omega_flag(w)?;
    }
    let geometry = spamd_study::single::sphere_geometry(
        args.radius,
        args.centre_depth,
        args.submergence,
        parse_depth("--water-depth", &args.water_depth)?,
    )
    .map_err(|e| match e {
        ModelError::InvalidInput {
            field: "submergence_m",
            value,
            rule,
        } if value.is_finite() || args.submergence.is_some() => CliError::Input(format!(
            "--submergence = {}: {rule}",
            spamd_model::error::Shown(value)
        )),
        ModelError::InvalidInput {
            field: "submergence_m",
            ..
        } => CliError::Input("exactly one of --submergence and --centre-depth is required".into()),
        other => CliError::input(other),
    })?;
    let env = Environment {
        rho_kg_m3: args.rho,
        g_m_s2: args.g,
    };
    let solver =
        Multipole::new(geometry, env, args.tol.settings()).map_err(|e| input_error(e, args))?;
    let results = omegas
        .iter()
        .map(|&w| solver.solve(w).map_err(|e| input_error(e, args)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((results, geometry, env, solver))
}

/// Renders the JSON array.
fn render_json(
    results: &[MultipoleResult],
    geometry: &SphereGeometry,
    env: &Environment,
) -> Result<String, CliError> {
    /// One row: the fields a hydro study records, the excitation's
    /// Froude-Krylov / diffraction split, and the truncation used.
    #[derive(serde::Serialize)]
    struct Row {
        #[serde(flatten)]
        coefficients: HydroFields,
        froude_krylov_surge_n_m: [f64; 2],
        froude_krylov_heave_n_m: [f64; 2],
        diffraction_surge_n_m: [f64; 2],
        diffraction_heave_n_m: [f64; 2],
        truncation_order: usize,
        truncation_capped: bool,
    }
    let pair = |z: spamd_model::Complex| [z.re, z.im];
    let rows = results
        .iter()
        .map(|r| {
            let split =
                split_excitation(geometry, env, &r.coefficients).map_err(CliError::failure)?;
            Ok(Row {
                coefficients: HydroFields::from(&r.coefficients),
                froude_krylov_surge_n_m: pair(split.froude_krylov_surge_n_m),
                froude_krylov_heave_n_m: pair(split.froude_krylov_heave_n_m),
                diffraction_surge_n_m: pair(split.diffraction_surge_n_m),
                diffraction_heave_n_m: pair(split.diffraction_heave_n_m),
                truncation_order: r.truncation_order,
                truncation_capped: r.order_capped,
            })
        })
        .collect::<Result<Vec<Row>, CliError>>()?;
    serde_json::to_string_pretty(&rows).map_err(CliError::failure)
}

/// Renders the aligned table.
fn render_table(results: &[MultipoleResult]) -> String {
    let mut out = String::new();
    out.push_str("# multipole (Linton 1991); exp(+j omega t); excitation per unit wave amplitude, phase relative to the crest over the centre\n");
    let header = [
        "omega[rad/s]",
        "k[rad/m]",
        "A11[kg]",
        "A33[kg]",
        "B11[N s/m]",
        "B33[N s/m]",
        "|X1|[N/m]",
        "argX1[deg]",
        "|X3|[N/m]",
        "argX3[deg]",
        "N",
    ];
    let widths = [12, 12, 13, 13, 13, 13, 13, 11, 13, 11, 4];
    let line: Vec<String> = header
        .iter()
        .zip(widths)
        .map(|(h, w)| format!("{h:>w$}"))
        .collect();
    out.push_str(&line.join(" "));
    out.push('\n');
    for r in results {
        let c = &r.coefficients;
        let cells = [
            format!("{:.6}", c.omega_rad_s),
            format!("{:.6}", c.wavenumber_rad_m),
            format!("{:.6e}", c.added_mass_surge_kg),
            format!("{:.6e}", c.added_mass_heave_kg),
            format!("{:.6e}", c.damping_surge_n_s_m),
            format!("{:.6e}", c.damping_heave_n_s_m),
            format!("{:.6e}", c.excitation_surge_n_m.norm()),
            format!("{:.4}", c.excitation_surge_n_m.arg().to_degrees()),
            format!("{:.6e}", c.excitation_heave_n_m.norm()),
            format!("{:.4}", c.excitation_heave_n_m.arg().to_degrees()),
            format!("{}", r.truncation_order),
        ];
        let line: Vec<String> = cells
            .iter()
            .zip(widths)
            .map(|(s, w)| format!("{s:>w$}"))
            .collect();
        out.push_str(&line.join(" "));
        out.push('\n');
    }
    out
}

/// Computes, writes the WAMIT files if asked, and returns the text to print.
fn execute(args: &Args) -> Result<String, CliError> {
    let (results, geometry, env, solver) = compute(args)?;
    let capped: Vec<String> = results
        .iter()
        .filter(|r| r.order_capped)
        .map(|r| format!("{}", r.coefficients.omega_rad_s))
        .collect();
    if !capped.is_empty() {
        // Not an error: the coefficients are the best the cap allows.
        note!(
            "warning: truncation capped at order {} before reaching --hydro-tol at omega = {} rad/s (sphere very close to the surface or bed)",
            results[0].truncation_order.max(1),
            capped.join(", ")
        );
    }
    if let Some(prefix) = &args.wamit {
        if prefix.file_name().is_none() || prefix.to_string_lossy().ends_with('/') {
            return Err(CliError::Input(format!(
                "--wamit {}: must be a file prefix such as out/sphere (writes out/sphere.1, out/sphere.3 and out/sphere.hst), not a folder",
                prefix.display()
            )));
        }
        let rows: Vec<_> = results.iter().map(|r| r.coefficients).collect();
        let limits = solver
            .added_mass_limits()
            .map_err(|e| input_error(e, args))?;
        let texts = write_wamit(&rows, Some(&limits), solver.geometry(), &env)
            .map_err(|e| input_error(e, args))?;
        for (ext, text) in [("1", texts.dot1), ("3", texts.dot3), ("hst", texts.hst)] {
            let mut path = prefix.clone().into_os_string();
            path.push(".");
            path.push(ext);
            let path = PathBuf::from(path);
            std::fs::write(&path, text)
                .map_err(|e| CliError::Failure(format!("cannot write {}: {e}", path.display())))?;
            note!("wrote {}", path.display());
        }
        // WAMIT numeric files have no header: say where their origin is.
        note!(
            "WAMIT files: L = 1 m, body origin on the free surface {} m above the sphere centre, z up, heading 0 deg (docs/HYDRO.md section 10)",
            solver.geometry().centre_depth_m
        );
    }
    if let Some(path) = &args.netcdf {
        let rows: Vec<_> = results.iter().map(|r| r.coefficients).collect();
        let provenance = format!(
            "spamd multipole (Linton 1991), relative tolerance {}",
            args.tol.settings().rel_tol
        );
        let dataset =
            capytaine_dataset(&geometry, &env, &rows, &provenance).map_err(CliError::failure)?;
        write_netcdf(&dataset, path).map_err(CliError::failure)?;
        note!("wrote {}", path.display());
    }
    if args.json {
        let mut s = render_json(&results, &geometry, &env)?;
        s.push('\n');
        Ok(s)
    } else {
        Ok(render_table(&results))
    }
}

/// Runs `spamd hydro`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let text = execute(args)?;
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(|e| CliError::Failure(format!("cannot write to stdout: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use spamd_model::WaterDepth;

    fn args(omega: Option<&str>, range: Option<&str>) -> Args {
        Args {
            radius: 5.0,
            submergence: None,
            centre_depth: Some(8.0),
            water_depth: "60".into(),
            omega: omega.map(String::from),
            omega_range: range.map(String::from),
            rho: 1025.0,
            g: 9.81,
            tol: HydroTolArg {
                hydro_tol: Some(1e-8),
            },
            json: true,
            wamit: None,
            netcdf: None,
        }
    }

    fn input_message(r: Result<String, CliError>) -> String {
        match r {
            Err(CliError::Input(msg)) => msg,
            other => panic!("expected bad input, got {other:?}"),
        }
    }

    #[test]
    fn json_has_documented_keys_and_values() {
        let out = execute(&args(Some("0.5,0.8"), None)).unwrap();
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let rows = v.as_array().unwrap();
        assert_eq!(rows.len(), 2);
        for key in [
            "omega_rad_s",
            "wavenumber_rad_m",
            "added_mass_surge_kg",
            "added_mass_heave_kg",
            "damping_surge_n_s_m",
            "damping_heave_n_s_m",
            "excitation_surge_n_m",
            "excitation_heave_n_m",
            "truncation_order",
        ] {
            assert!(rows[0].get(key).is_some(), "missing {key}");
        }
        assert!((rows[1]["omega_rad_s"].as_f64().unwrap() - 0.8).abs() < 1e-15);
        assert_eq!(rows[0]["excitation_heave_n_m"].as_array().unwrap().len(), 2);
        // Added mass of the paper's sphere is about 0.55 rho V.
        let mass = 1025.0 * 4.0 / 3.0 * std::f64::consts::PI * 125.0;
        let a33 = rows[0]["added_mass_heave_kg"].as_f64().unwrap() / mass;
        assert!(a33 > 0.4 && a33 < 0.8, "{a33}");
    }

    #[test]
    fn table_lists_every_frequency_with_units() {
        let mut a = args(None, Some("0.4:1.2:5"));
        a.json = false;
        let out = execute(&a).unwrap();
        assert!(out.contains("A33[kg]") && out.contains("omega[rad/s]"));
        assert_eq!(out.lines().count(), 2 + 5);
    }

    #[test]
    fn range_parsing() {
        let v = parse_omega_range("0.2:1.0:5").unwrap();
        assert_eq!(v.len(), 5);
        assert!((v[1] - 0.4).abs() < 1e-12 && (v[4] - 1.0).abs() < 1e-15);
        assert_eq!(parse_omega_range("0.5:0.5:1").unwrap().len(), 1);
        for bad in [
            "0.2:1.0",
            "0.2:1.0:0",
            "0.2:1.0:x",
            "-1:1:3",
            "1:0.5:3",
            "a:1:2",
            "0.2:1.0:2.5",
        ] {
            assert!(
                matches!(parse_omega_range(bad), Err(CliError::Input(_))),
                "{bad}"
            );
        }
        let depth = |t| parse_depth("--water-depth", t);
        assert_eq!(depth("inf").unwrap(), WaterDepth::Infinite);
        assert_eq!(depth("60").unwrap(), WaterDepth::Finite(60.0));
        assert!(depth("deep").is_err());
    }

    #[test]
    fn bad_input_names_flag_value_and_rule() {
        let mut a = args(Some("0.5"), None);
        a.centre_depth = Some(4.0);
        let msg = input_message(execute(&a));
        assert!(
            msg.contains("--centre-depth") && msg.contains('4') && msg.contains("must exceed"),
            "{msg}"
        );
        let msg = input_message(execute(&args(Some("0.5,-1"), None)));
        assert!(
            msg.contains("--omega") && msg.contains("-1") && msg.contains("> 0"),
            "{msg}"
        );
        let msg = input_message(execute(&args(Some("0.5,,1"), None)));
        assert!(msg.contains("--omega"), "{msg}");
        let msg = input_message(execute(&args(None, Some("0.5:1:0"))));
        assert!(msg.contains("COUNT") && msg.contains(">= 1"), "{msg}");
        let mut a = args(Some("0.5"), None);
        a.water_depth = "12".into();
        let msg = input_message(execute(&a));
        assert!(msg.contains("--water-depth") && msg.contains("12"), "{msg}");
        let mut a = args(Some("0.5"), None);
        a.tol.hydro_tol = Some(2.0);
        assert!(input_message(execute(&a)).contains("--hydro-tol"));
        let mut a = args(Some("0.5"), None);
        a.rho = -1.0;
        assert!(input_message(execute(&a)).contains("--rho"));
        assert!(input_message(execute(&args(None, None))).contains("exactly one"));
        assert_eq!(CliError::Input(String::new()).exit_code(), 2);
    }

    #[test]
    fn wamit_files_written_and_io_failure_reported() {
        let dir = std::env::temp_dir().join(format!("spamd-hydro-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut a = args(Some("0.5,0.8,1.1"), None);
        a.wamit = Some(dir.join("sphere"));
        execute(&a).unwrap();
        let dot1 = std::fs::read_to_string(dir.join("sphere.1")).unwrap();
        let dot3 = std::fs::read_to_string(dir.join("sphere.3")).unwrap();
        let hst = std::fs::read_to_string(dir.join("sphere.hst")).unwrap();
        // Ten mode pairs for each of the 3 periods and the 2 limits; six
        // modes per period; 36 restoring pairs.
        assert_eq!(dot1.lines().count(), 10 * 5);
        assert_eq!(dot3.lines().count(), 6 * 3);
        assert_eq!(hst.lines().count(), 36);
        assert!(dot1
            .lines()
            .next()
            .unwrap()
            .trim_start()
            .starts_with("-1.0"));
        std::fs::remove_dir_all(&dir).unwrap();
        a.wamit = Some(dir.join("missing-subdir").join("sphere"));
        match execute(&a) {
            Err(e @ CliError::Failure(_)) => assert_eq!(e.exit_code(), 1),
            other => panic!("expected failure, got {other:?}"),
        }
    }
}
