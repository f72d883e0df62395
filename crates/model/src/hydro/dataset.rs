//! Coefficients as a labelled dataset in Capytaine's layout (docs/HYDRO.md
//! section 11): the one definition of that layout, which the study crate
//! writes as NetCDF and the Python package turns into an `xarray.Dataset`.
//! Pure data: no file format here.
//!
//! The layout follows what Capytaine's `assemble_dataset` produces, so that
//! Capytaine's reader, WecOptTool's `WEC.from_bem` and WEC-Sim's BEMIO take
//! it as one of Capytaine's own:
//! - dimensions `omega`, `radiating_dof`, `influenced_dof`, `wave_direction`;
//! - the six rigid-body degrees of freedom `Surge` .. `Yaw` about the sphere
//!   centre (the rotation centre), the heading 0 (waves toward +x);
//! - complex values in Capytaine's time convention exp(-i omega t): the
//!   complex conjugate of this crate's exp(+j omega t) excitation (SPEC
//!   section 1); added mass and damping are the same in both;
//! - the excitation split into `Froude_Krylov_force` and `diffraction_force`
//!   (their sum is `excitation_force`);
//! - `inertia_matrix` and `hydrostatic_stiffness` of the neutrally buoyant
//!   uniform sphere (mass rho V, centre of mass at the centre), which is
//!   what the coefficients alone describe; a buoy's own mass distribution
//!   replaces them.

use super::{split_excitation, HydroCoefficients, SphereGeometry};
use crate::environment::{Environment, WaterDepth};
use crate::error::ModelError;
use crate::Complex;

/// Values of one variable, row-major over its dimensions (a scalar has no
/// dimensions and one value).
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Real numbers.
    Real(Vec<f64>),
    /// Complex numbers (in the dataset's own time convention).
    Complex(Vec<Complex>),
    /// Labels.
    Text(Vec<String>),
}

impl Values {
    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            Values::Real(v) => v.len(),
            Values::Complex(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }

    /// True if there are no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// An attribute value.
#[derive(Debug, Clone, PartialEq)]
pub enum AttributeValue {
    /// Text.
    Text(String),
    /// A number.
    Real(f64),
}

/// One variable: a coordinate or a data variable.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelledVariable {
    /// Name (Capytaine's spelling).
    pub name: String,
    /// Names of its dimensions, outermost first.
    pub dimensions: Vec<String>,
    /// Its values.
    pub values: Values,
    /// Its attributes (`long_name`, `units`).
    pub attributes: Vec<(String, AttributeValue)>,
    /// True for a coordinate, false for a data variable.
    pub coordinate: bool,
}

/// A labelled dataset: dimensions, variables and global attributes, each in
/// a fixed order.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelledDataset {
    /// Dimension names and lengths.
    pub dimensions: Vec<(String, usize)>,
    /// Coordinates and data variables.
    pub variables: Vec<LabelledVariable>,
    /// Global attributes.
    pub attributes: Vec<(String, AttributeValue)>,
}

impl LabelledDataset {
    /// The variable called `name`, if any.
    pub fn variable(&self, name: &str) -> Option<&LabelledVariable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// Capytaine's names of the six rigid-body degrees of freedom, in its order.
pub const RIGID_BODY_DOFS: [&str; 6] = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"];

fn text(s: &str) -> AttributeValue {
    AttributeValue::Text(s.to_owned())
}

fn variable(
    name: &str,
    dimensions: &[&str],
    values: Values,
    attributes: &[(&str, &str)],
    coordinate: bool,
) -> LabelledVariable {
    LabelledVariable {
        name: name.to_owned(),
        dimensions: dimensions.iter().map(|d| (*d).to_owned()).collect(),
        values,
        attributes: attributes
            .iter()
            .map(|(k, v)| ((*k).to_owned(), text(v)))
            .collect(),
        coordinate,
    }
}

/// A 6 x 6 matrix per frequency with `diagonal(row)` on the diagonal, the
/// rest zero, flattened row-major over (omega, radiating, influenced).
fn diagonal_blocks(
    rows: &[HydroCoefficients],
    diagonal: impl Fn(&HydroCoefficients) -> [f64; 6],
) -> Vec<f64> {
    let mut out = vec![0.0; rows.len() * 36];
    for (n, row) in rows.iter().enumerate() {
        for (i, value) in diagonal(row).into_iter().enumerate() {
            out[n * 36 + i * 7] = value;
        }
    }
    out
}

/// The dataset of `rows` (coefficients of the sphere `geometry` in `env`,
/// at increasing frequencies) in Capytaine's layout; `provenance` says
/// where the coefficients came from (a global attribute).
pub fn capytaine_dataset(
    geometry: &SphereGeometry,
    env: &Environment,
    rows: &[HydroCoefficients],
    provenance: &str,
) -> Result<LabelledDataset, ModelError> {
    geometry.validate()?;
    env.validate()?;
    if rows.is_empty() {
        return Err(ModelError::InvalidInput {
            field: "omega_rad_s",
            value: 0.0,
            rule: "at least one frequency is needed for a dataset".into(),
        });
    }
    let n = rows.len();
    let omegas: Vec<f64> = rows.iter().map(|r| r.omega_rad_s).collect();
    let two_pi = 2.0 * std::f64::consts::PI;
    let per_omega =
        |f: &dyn Fn(&HydroCoefficients) -> f64| Values::Real(rows.iter().map(f).collect());
    let dofs = || Values::Text(RIGID_BODY_DOFS.iter().map(|s| (*s).to_owned()).collect());

    // Excitation per (omega, wave_direction = 1, influenced_dof), conjugated
    // into exp(-i omega t); only surge and heave are non-zero at heading 0
    // about the centre.
    let mut total = vec![Complex::new(0.0, 0.0); n * 6];
    let mut froude_krylov = total.clone();
    let mut diffraction = total.clone();
    for (i, row) in rows.iter().enumerate() {
        let split = split_excitation(geometry, env, row)?;
        total[i * 6] = row.excitation_surge_n_m.conj();
        total[i * 6 + 2] = row.excitation_heave_n_m.conj();
        froude_krylov[i * 6] = split.froude_krylov_surge_n_m.conj();
        froude_krylov[i * 6 + 2] = split.froude_krylov_heave_n_m.conj();
        diffraction[i * 6] = split.diffraction_surge_n_m.conj();
        diffraction[i * 6 + 2] = split.diffraction_heave_n_m.conj();
    }

    let a = geometry.radius_m;
    let mass_kg = env.rho_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * a * a * a;
    let moment_kg_m2 = 0.4 * mass_kg * a * a;
    let mut inertia = vec![0.0; 36];
    for (i, m) in [
        mass_kg,
        mass_kg,
        mass_kg,
        moment_kg_m2,
        moment_kg_m2,
        moment_kg_m2,
    ]
    .into_iter()
    .enumerate()
    {
        inertia[i * 7] = m;
    }
    let water_depth_m = match geometry.water_depth {
        WaterDepth::Finite(h) => h,
        WaterDepth::Infinite => f64::INFINITY,
    };

    let radiation = ["omega", "radiating_dof", "influenced_dof"];
    let force = ["omega", "wave_direction", "influenced_dof"];
    let matrix = ["influenced_dof", "radiating_dof"];
    let variables = vec![
        variable(
            "omega",
            &["omega"],
            Values::Real(omegas),
            &[("long_name", "Angular frequency"), ("units", "rad/s")],
            true,
        ),
        variable(
            "freq",
            &["omega"],
            per_omega(&|r| r.omega_rad_s / two_pi),
            &[("long_name", "Frequency"), ("units", "Hz")],
            true,
        ),
        variable(
            "period",
            &["omega"],
            per_omega(&|r| two_pi / r.omega_rad_s),
            &[("long_name", "Period"), ("units", "s")],
            true,
        ),
        variable(
            "wavenumber",
            &["omega"],
            per_omega(&|r| r.wavenumber_rad_m),
            &[("long_name", "Angular wavenumber"), ("units", "rad/m")],
            true,
        ),
        variable(
            "wavelength",
            &["omega"],
            per_omega(&|r| two_pi / r.wavenumber_rad_m),
            &[("long_name", "Wave length"), ("units", "m")],
            true,
        ),
        variable(
            "radiating_dof",
            &["radiating_dof"],
            dofs(),
            &[("long_name", "Radiating DOF")],
            true,
        ),
        variable(
            "influenced_dof",
            &["influenced_dof"],
            dofs(),
            &[("long_name", "Influenced DOF")],
            true,
        ),
        variable(
            "wave_direction",
            &["wave_direction"],
            Values::Real(vec![0.0]),
            &[("long_name", "Wave direction"), ("units", "rad")],
            true,
        ),
        variable("g", &[], Values::Real(vec![env.g_m_s2]), &[], true),
        variable("rho", &[], Values::Real(vec![env.rho_kg_m3]), &[], true),
        variable(
            "body_name",
            &[],
            Values::Text(vec!["sphere".to_owned()]),
            &[],
            true,
        ),
        variable(
            "water_depth",
            &[],
            Values::Real(vec![water_depth_m]),
            &[],
            true,
        ),
        variable("forward_speed", &[], Values::Real(vec![0.0]), &[], true),
        variable(
            "added_mass",
            &radiation,
            Values::Real(diagonal_blocks(rows, |r| {
                [
                    r.added_mass_surge_kg,
                    r.added_mass_surge_kg,
                    r.added_mass_heave_kg,
                    0.0,
                    0.0,
                    0.0,
                ]
            })),
            &[("long_name", "Added mass")],
            false,
        ),
        variable(
            "radiation_damping",
            &radiation,
            Values::Real(diagonal_blocks(rows, |r| {
                [
                    r.damping_surge_n_s_m,
                    r.damping_surge_n_s_m,
                    r.damping_heave_n_s_m,
                    0.0,
                    0.0,
                    0.0,
                ]
            })),
            &[("long_name", "Radiation damping")],
            false,
        ),
        variable(
            "diffraction_force",
            &force,
            Values::Complex(diffraction),
            &[("long_name", "Diffraction force")],
            false,
        ),
        variable(
            "Froude_Krylov_force",
            &force,
            Values::Complex(froude_krylov),
            &[("long_name", "Froude Krylov force")],
            false,
        ),
        variable(
            "excitation_force",
            &force,
            Values::Complex(total),
            &[],
            false,
        ),
        variable("inertia_matrix", &matrix, Values::Real(inertia), &[], false),
        variable(
            "hydrostatic_stiffness",
            &matrix,
            Values::Real(vec![0.0; 36]),
            &[],
            false,
        ),
    ];
    let f = geometry.centre_depth_m;
    Ok(LabelledDataset {
        dimensions: vec![
            ("omega".to_owned(), n),
            ("radiating_dof".to_owned(), 6),
            ("influenced_dof".to_owned(), 6),
            ("wave_direction".to_owned(), 1),
        ],
        variables,
        attributes: vec![
            ("source".to_owned(), text(provenance)),
            ("spamd_version".to_owned(), text(env!("CARGO_PKG_VERSION"))),
            ("sphere_radius_m".to_owned(), AttributeValue::Real(a)),
            ("sphere_centre_depth_m".to_owned(), AttributeValue::Real(f)),
            ("rotation_center".to_owned(), text(&format!("0 0 {}", -f))),
            (
                "mass_properties".to_owned(),
                text("neutrally buoyant uniform sphere: mass rho V, centre of mass at the sphere centre"),
            ),
        ],
    })
}

fn capytaine_error(problem: impl std::fmt::Display) -> ModelError {
    ModelError::InvalidTable(format!("Capytaine dataset: {problem}"))
}

/// A variable's values at given positions along named dimensions: the one
/// lookup that does not assume an order of the dimensions in the file.
struct Indexer<'d> {
    var: &'d LabelledVariable,
    strides: Vec<(String, usize, usize)>,
}

impl<'d> Indexer<'d> {
    /// Indexes `name` of `ds`, which must have exactly the dimensions
    /// `wanted` (in any order) plus any of length 1.
    fn new(ds: &'d LabelledDataset, name: &str, wanted: &[&str]) -> Result<Self, ModelError> {
        let var = ds
            .variable(name)
            .ok_or_else(|| capytaine_error(format!("no variable `{name}`")))?;
        let len_of = |d: &str| ds.dimensions.iter().find(|(n, _)| n == d).map(|(_, l)| *l);
        let mut strides = Vec::new();
        let mut stride = 1;
        for d in var.dimensions.iter().rev() {
            let len = len_of(d).ok_or_else(|| {
                capytaine_error(format!(
                    "`{name}` has dimension `{d}`, which the dataset does not declare"
                ))
            })?;
            if !wanted.contains(&d.as_str()) && len != 1 {
                return Err(capytaine_error(format!(
                    "`{name}` has dimension `{d}` of length {len}: only one value of it can be used; select one first (e.g. with xarray's .sel)"
                )));
            }
            strides.push((d.clone(), stride, len));
            stride *= len;
        }
        for w in wanted {
            if !var.dimensions.iter().any(|d| d == w) {
                return Err(capytaine_error(format!("`{name}` has no dimension `{w}`")));
            }
        }
        if var.values.len() != stride {
            return Err(capytaine_error(format!(
                "`{name}` holds {} values, its dimensions need {stride}",
                var.values.len()
            )));
        }
        Ok(Self { var, strides })
    }

    fn offset(&self, at: &[(&str, usize)]) -> usize {
        self.strides
            .iter()
            .map(|(d, stride, _)| {
                at.iter()
                    .find(|(n, _)| n == d)
                    .map_or(0, |(_, i)| i * stride)
            })
            .sum()
    }

    fn real(&self, at: &[(&str, usize)]) -> Result<f64, ModelError> {
        match &self.var.values {
            Values::Real(v) => Ok(v[self.offset(at)]),
            _ => Err(capytaine_error(format!("`{}` must be real", self.var.name))),
        }
    }

    fn complex(&self, at: &[(&str, usize)]) -> Result<Complex, ModelError> {
        match &self.var.values {
            Values::Complex(v) => Ok(v[self.offset(at)]),
            Values::Real(v) => Ok(Complex::new(v[self.offset(at)], 0.0)),
            Values::Text(_) => Err(capytaine_error(format!(
                "`{}` must be numbers",
                self.var.name
            ))),
        }
    }
}

/// The scalar `name` of `ds`, if present and real.
fn scalar(ds: &LabelledDataset, name: &str) -> Option<f64> {
    match ds.variable(name).map(|v| &v.values) {
        Some(Values::Real(v)) if v.len() == 1 => Some(v[0]),
        _ => None,
    }
}

/// Position of `label` (case-insensitive) in the text coordinate `dim`.
fn label_index(ds: &LabelledDataset, dim: &str, label: &str) -> Result<usize, ModelError> {
    match ds.variable(dim).map(|v| &v.values) {
        Some(Values::Text(labels)) => labels
            .iter()
            .position(|l| l.trim().eq_ignore_ascii_case(label))
            .ok_or_else(|| {
                capytaine_error(format!("`{dim}` has no `{label}` (it has {labels:?})"))
            }),
        _ => Err(capytaine_error(format!("no text coordinate `{dim}`"))),
    }
}

/// Reads the surge and heave coefficients of a sphere out of a dataset in
/// Capytaine's layout (one that Capytaine wrote, or [`capytaine_dataset`]),
/// for the fluid `env` and the water depth `depth` of the study's buoy:
/// complex values converted from exp(-i omega t) to exp(+j omega t), the
/// heading 0 (waves toward +x; the sphere centre must be at x = y = 0, the
/// origin of Capytaine's incident-wave phase), the excitation from
/// `excitation_force` or else the sum of `Froude_Krylov_force` and
/// `diffraction_force`, the wavenumber recomputed from omega, rows sorted
/// by omega. Only the translational modes are read, so the rotation centre
/// does not matter. Errors ([`ModelError::InvalidTable`]) name the variable
/// and the rule: another fluid or depth than the buoy's, no heading 0, a
/// forward speed, a frequency <= 0 or repeated, negative damping.
pub fn coefficients_from_capytaine(
    ds: &LabelledDataset,
    env: &Environment,
    depth: WaterDepth,
) -> Result<Vec<HydroCoefficients>, ModelError> {
    env.validate()?;
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
    for (name, ours) in [("rho", env.rho_kg_m3), ("g", env.g_m_s2)] {
        if let Some(theirs) = scalar(ds, name) {
            if !same(theirs, ours) {
                return Err(capytaine_error(format!(
                    "`{name}` = {theirs} differs from the buoy's {ours}: coefficients of another fluid"
                )));
            }
        }
    }
    if let Some(h) = scalar(ds, "water_depth") {
        let ok = match depth {
            WaterDepth::Infinite => h.is_infinite(),
            WaterDepth::Finite(d) => same(h, d),
        };
        if !ok {
            return Err(capytaine_error(format!(
                "`water_depth` = {h} m differs from the buoy's {} m",
                depth.metres()
            )));
        }
    }
    if let Some(u) = scalar(ds, "forward_speed") {
        if u != 0.0 {
            return Err(capytaine_error(format!(
                "`forward_speed` = {u} m/s: spamd's model has no forward speed (must be 0)"
            )));
        }
    }
    let Some(Values::Real(omegas)) = ds.variable("omega").map(|v| &v.values) else {
        return Err(capytaine_error("no real coordinate `omega` (rad/s)"));
    };
    let heading = match ds.variable("wave_direction").map(|v| &v.values) {
        Some(Values::Real(b)) => b.iter().position(|b| b.abs() < 1e-9).ok_or_else(|| {
            capytaine_error(format!(
                "`wave_direction` has no 0 (it has {b:?} rad): spamd's waves travel toward +x"
            ))
        })?,
        _ => 0,
    };
    let surge_r = label_index(ds, "radiating_dof", "Surge")?;
    let heave_r = label_index(ds, "radiating_dof", "Heave")?;
    let surge_i = label_index(ds, "influenced_dof", "Surge")?;
    let heave_i = label_index(ds, "influenced_dof", "Heave")?;
    let radiation = ["omega", "radiating_dof", "influenced_dof"];
    let added = Indexer::new(ds, "added_mass", &radiation)?;
    let damping = Indexer::new(ds, "radiation_damping", &radiation)?;
    let force = ["omega", "wave_direction", "influenced_dof"];
    let force_dims: &[&str] = if ds.variable("wave_direction").is_some() {
        &force
    } else {
        &force[..1]
    };
    let excitation: Vec<Indexer> = if ds.variable("excitation_force").is_some() {
        vec![Indexer::new(ds, "excitation_force", force_dims)?]
    } else {
        vec![
            Indexer::new(ds, "Froude_Krylov_force", force_dims)?,
            Indexer::new(ds, "diffraction_force", force_dims)?,
        ]
    };

    let mut rows = Vec::with_capacity(omegas.len());
    for (n, &omega) in omegas.iter().enumerate() {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(capytaine_error(format!(
                "`omega`[{n}] = {omega}: every frequency must be finite and > 0 rad/s (zero and infinite frequency limits are not read)"
            )));
        }
        let rad = |idx: &Indexer, r: usize, i: usize| {
            idx.real(&[("omega", n), ("radiating_dof", r), ("influenced_dof", i)])
        };
        let exc = |i: usize| -> Result<Complex, ModelError> {
            let at = [
                ("omega", n),
                ("wave_direction", heading),
                ("influenced_dof", i),
            ];
            excitation
                .iter()
                .try_fold(Complex::new(0.0, 0.0), |sum, part| {
                    Ok(sum + part.complex(&at)?)
                })
        };
        let row = HydroCoefficients {
            omega_rad_s: omega,
            wavenumber_rad_m: super::wavenumber_rad_m(omega, env.g_m_s2, depth)?,
            added_mass_surge_kg: rad(&added, surge_r, surge_i)?,
            added_mass_heave_kg: rad(&added, heave_r, heave_i)?,
            damping_surge_n_s_m: rad(&damping, surge_r, surge_i)?,
            damping_heave_n_s_m: rad(&damping, heave_r, heave_i)?,
            excitation_surge_n_m: exc(surge_i)?.conj(),
            excitation_heave_n_m: exc(heave_i)?.conj(),
        };
        for (name, b) in [
            ("surge", row.damping_surge_n_s_m),
            ("heave", row.damping_heave_n_s_m),
        ] {
            // Panel codes give damping a rounding-level negative value where
            // it vanishes; a real negative damping is a broken file.
            if !b.is_finite() || b < -1e-6 * row.added_mass_heave_kg.abs() * omega {
                return Err(capytaine_error(format!(
                    "`radiation_damping` ({name}) = {b} N s/m at omega = {omega} rad/s: must be >= 0"
                )));
            }
        }
        let values = [
            row.added_mass_surge_kg,
            row.added_mass_heave_kg,
            row.excitation_surge_n_m.re,
            row.excitation_surge_n_m.im,
            row.excitation_heave_n_m.re,
            row.excitation_heave_n_m.im,
        ];
        if values.iter().any(|v| !v.is_finite()) {
            return Err(capytaine_error(format!(
                "a value at omega = {omega} rad/s is not finite"
            )));
        }
        rows.push(HydroCoefficients {
            damping_surge_n_s_m: row.damping_surge_n_s_m.max(0.0),
            damping_heave_n_s_m: row.damping_heave_n_s_m.max(0.0),
            ..row
        });
    }
    rows.sort_by(|a, b| a.omega_rad_s.total_cmp(&b.omega_rad_s));
    if let Some(w) = rows
        .windows(2)
        .find(|w| same(w[0].omega_rad_s, w[1].omega_rad_s))
    {
        return Err(capytaine_error(format!(
            "`omega` = {} rad/s appears twice",
            w[0].omega_rad_s
        )));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::multipole::{Multipole, MultipoleSettings};
    use crate::HydroSource;

    fn paper() -> (SphereGeometry, Environment, Vec<HydroCoefficients>) {
        let sphere = SphereGeometry {
            radius_m: 5.0,
            centre_depth_m: 8.0,
            water_depth: WaterDepth::Finite(60.0),
        };
        let env = Environment::default();
        let solver = Multipole::new(sphere, env, MultipoleSettings::default()).unwrap();
        let rows = [0.3, 0.48, 1.2]
            .iter()
            .map(|&w| solver.coefficients(w).unwrap())
            .collect();
        (sphere, env, rows)
    }

    /// Every variable holds exactly the product of its dimensions' lengths,
    /// over dimensions the dataset declares.
    #[test]
    fn prop_every_variable_fills_its_dimensions() {
        let (sphere, env, rows) = paper();
        let ds = capytaine_dataset(&sphere, &env, &rows, "test").unwrap();
        for v in &ds.variables {
            let len: usize = v
                .dimensions
                .iter()
                .map(|d| ds.dimensions.iter().find(|(n, _)| n == d).unwrap().1)
                .product();
            assert_eq!(v.values.len(), len, "{}", v.name);
        }
    }

    /// The excitation is the conjugate of the exp(+j omega t) value (SPEC
    /// section 1), the parts sum to it, and sway = surge in radiation.
    #[test]
    fn analytic_capytaine_convention_is_the_conjugate() {
        let (sphere, env, rows) = paper();
        let ds = capytaine_dataset(&sphere, &env, &rows, "test").unwrap();
        let complex = |name: &str| match &ds.variable(name).unwrap().values {
            Values::Complex(v) => v.clone(),
            _ => panic!("{name} is not complex"),
        };
        let (total, fk, diff) = (
            complex("excitation_force"),
            complex("Froude_Krylov_force"),
            complex("diffraction_force"),
        );
        for (i, row) in rows.iter().enumerate() {
            let heave = total[i * 6 + 2];
            assert!((heave - row.excitation_heave_n_m.conj()).norm() <= 1e-12 * heave.norm());
            assert!((fk[i * 6 + 2] + diff[i * 6 + 2] - heave).norm() <= 1e-9 * heave.norm());
        }
        let Values::Real(added) = &ds.variable("added_mass").unwrap().values else {
            panic!("added_mass is not real")
        };
        let a11 = rows[1].added_mass_surge_kg;
        assert!(
            (added[36] - a11).abs() <= 1e-12 * a11 && (added[36 + 7] - a11).abs() <= 1e-12 * a11
        );
    }
}

#[cfg(test)]
mod read_tests {
    use super::*;
    use crate::hydro::multipole::{Multipole, MultipoleSettings};
    use crate::HydroSource;

    /// Writing a dataset and reading it back gives the coefficients again,
    /// exactly (no arithmetic but two conjugations and a sum of parts).
    #[test]
    fn prop_dataset_round_trip_returns_the_coefficients() {
        let sphere = SphereGeometry {
            radius_m: 3.0,
            centre_depth_m: 7.0,
            water_depth: WaterDepth::Finite(40.0),
        };
        let env = Environment::default();
        let solver = Multipole::new(sphere, env, MultipoleSettings::default()).unwrap();
        let rows: Vec<_> = [1.1, 0.4, 0.7]
            .iter()
            .map(|&w| solver.coefficients(w).unwrap())
            .collect();
        let mut ds = capytaine_dataset(&sphere, &env, &rows, "test").unwrap();
        let back = coefficients_from_capytaine(&ds, &env, sphere.water_depth).unwrap();
        assert_eq!(back.len(), 3);
        for b in &back {
            let a = rows
                .iter()
                .find(|r| r.omega_rad_s == b.omega_rad_s)
                .unwrap();
            let rel = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs().max(1.0);
            assert!(
                rel(b.added_mass_heave_kg, a.added_mass_heave_kg)
                    && rel(b.damping_surge_n_s_m, a.damping_surge_n_s_m)
            );
            assert!(
                (b.excitation_heave_n_m - a.excitation_heave_n_m).norm()
                    <= 1e-9 * a.excitation_heave_n_m.norm()
            );
        }
        // Without the total, the two parts are summed.
        ds.variables.retain(|v| v.name != "excitation_force");
        let parts = coefficients_from_capytaine(&ds, &env, sphere.water_depth).unwrap();
        assert!(
            (parts[0].excitation_surge_n_m - back[0].excitation_surge_n_m).norm()
                <= 1e-9 * back[0].excitation_surge_n_m.norm()
        );
        // Another fluid is refused, naming the variable.
        let sea = Environment {
            rho_kg_m3: 1000.0,
            ..env
        };
        let err = coefficients_from_capytaine(&ds, &sea, sphere.water_depth)
            .unwrap_err()
            .to_string();
        assert!(err.contains("`rho` = 1025"), "{err}");
    }
}
