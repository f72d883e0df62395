//! The design space: the variables, their bounds, and the trial design
//! (a [`Variant`]) at a point of it, built from the study's buoy with the
//! same rules as a design-sweep grid point (docs/SPEC.md section 8.6). A
//! trial design that breaks a rule is infeasible, not an error.
//!
//! Parameters that follow others: the offset mass radius is either a
//! variable itself (`buoy.offset_radius_m`), a fraction of the hull radius
//! (`buoy.offset_radius_fraction`), or, when only the hull radius varies,
//! keeps the study buoy's fraction, so that a smaller hull never leaves
//! its offset mass outside.

use schemars::{json_schema, Schema, SchemaGenerator};
use spamd_model::{Buoy, BuoySpec, MassDistribution, OffsetPosition, WaterDepth};
use spamd_optimise::passive::Problem;

use super::inner::Descriptors;
use super::wire::CostWire;
use crate::study::common::{Infeasibility, Variant};
use crate::study::design_rules::{buoy_rule, limits_rule};

/// One design parameter the search can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Parameter {
    RadiusM,
    SubmergenceM,
    WaterDepthM,
    WeightToBuoyancy,
    MassRatio,
    OffsetRadiusM,
    OffsetRadiusFraction,
    OffsetAngleDeg,
    DragCoefficient,
}

/// Every variable name, as study files write them, with its parameter.
pub(crate) const NAMES: &[(&str, Parameter)] = &[
    ("buoy.radius_m", Parameter::RadiusM),
    ("buoy.submergence_m", Parameter::SubmergenceM),
    ("buoy.water_depth_m", Parameter::WaterDepthM),
    ("buoy.weight_to_buoyancy", Parameter::WeightToBuoyancy),
    ("buoy.mass_ratio", Parameter::MassRatio),
    ("buoy.offset_radius_m", Parameter::OffsetRadiusM),
    (
        "buoy.offset_radius_fraction",
        Parameter::OffsetRadiusFraction,
    ),
    ("buoy.offset_angle_deg", Parameter::OffsetAngleDeg),
    ("buoy.drag_coefficient", Parameter::DragCoefficient),
];

/// The schema of `variables[].name`: one of [`NAMES`].
pub(crate) fn name_schema(_: &mut SchemaGenerator) -> Schema {
    let names: Vec<&str> = NAMES.iter().map(|(n, _)| *n).collect();
    json_schema!({ "type": "string", "enum": names })
}

impl Parameter {
    /// The parameter of a variable name.
    pub fn of(name: &str) -> Option<Self> {
        NAMES.iter().find(|(n, _)| *n == name).map(|(_, p)| *p)
    }

    /// Its name in study files and records.
    pub fn name(self) -> &'static str {
        NAMES
            .iter()
            .find(|(_, p)| *p == self)
            .map_or("?", |(n, _)| n)
    }

    /// Whether it changes the sphere (and so its coefficients).
    pub fn is_geometry(self) -> bool {
        matches!(
            self,
            Parameter::RadiusM | Parameter::SubmergenceM | Parameter::WaterDepthM
        )
    }

    /// Whether it needs a buoy with an offset mass in polar form.
    pub fn is_offset(self) -> bool {
        matches!(
            self,
            Parameter::MassRatio
                | Parameter::OffsetRadiusM
                | Parameter::OffsetRadiusFraction
                | Parameter::OffsetAngleDeg
        )
    }
}

/// Why a trial design cannot be built.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Trial {
    /// It breaks a rule relating several values: an infeasible design.
    Rule(Infeasibility),
    /// A value outside its own range (validation refuses bounds that
    /// reach one).
    Input(String),
}

/// A variable with its bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Variable {
    /// Which parameter.
    pub parameter: Parameter,
    /// Lower bound, the parameter's unit.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// The design space of a study: its buoy and what varies.
#[derive(Debug, Clone)]
pub(crate) struct DesignSpace {
    /// The study's buoy as a variant (its wave, limits, statistic).
    pub base: Variant,
    /// The variables, in file order.
    pub variables: Vec<Variable>,
    /// The tether bounds the file sets, m (`None`: per design, r and
    /// min(9 r, the room under the buoy), as for any study).
    pub tether_min_m: Option<f64>,
    /// See `tether_min_m`.
    pub tether_max_m: Option<f64>,
}

impl DesignSpace {
    /// The variables' values at the point `unit` of the unit cube.
    pub fn values(&self, unit: &[f64]) -> Vec<f64> {
        self.variables
            .iter()
            .zip(unit)
            .map(|(v, t)| v.min + (v.max - v.min) * t)
            .collect()
    }

    /// The point of the unit cube of `values` (outside it for values
    /// outside the bounds).
    pub fn unit_of(&self, values: &[f64]) -> Vec<f64> {
        self.variables
            .iter()
            .zip(values)
            .map(|(v, x)| (x - v.min) / (v.max - v.min))
            .collect()
    }

    /// The study buoy's value of every variable.
    pub fn reference_values(&self) -> Vec<f64> {
        let spec = &self.base.buoy.spec;
        let (mass_ratio, offset) = match spec.mass {
            MassDistribution::Offset {
                mass_ratio,
                position:
                    OffsetPosition::Polar {
                        radius_m,
                        angle_rad,
                    },
            } => (mass_ratio, Some((radius_m, angle_rad.to_degrees()))),
            MassDistribution::Offset { mass_ratio, .. } => (mass_ratio, None),
            MassDistribution::Uniform => (f64::NAN, None),
        };
        self.variables
            .iter()
            .map(|v| match v.parameter {
                Parameter::RadiusM => spec.radius_m,
                Parameter::SubmergenceM => spec.submergence_m,
                Parameter::WaterDepthM => spec.water_depth.metres(),
                Parameter::WeightToBuoyancy => spec.weight_to_buoyancy,
                Parameter::MassRatio => mass_ratio,
                Parameter::OffsetRadiusM => offset.map_or(f64::NAN, |o| o.0),
                Parameter::OffsetRadiusFraction => offset.map_or(f64::NAN, |o| o.0 / spec.radius_m),
                Parameter::OffsetAngleDeg => offset.map_or(f64::NAN, |o| o.1),
                Parameter::DragCoefficient => spec.drag_coefficient,
            })
            .collect()
    }

    /// (name, value) of every variable at `values`.
    pub fn named(&self, values: &[f64]) -> Vec<(String, f64)> {
        self.variables
            .iter()
            .zip(values)
            .map(|(v, x)| (v.parameter.name().to_string(), *x))
            .collect()
    }

    /// The study buoy's spec with `values` of the variables.
    fn spec_at(&self, values: &[f64]) -> BuoySpec {
        let base = self.base.buoy.spec;
        let mut spec = base;
        let mut fraction = None;
        let mut offset_radius = None;
        for (v, &x) in self.variables.iter().zip(values) {
            match v.parameter {
                Parameter::RadiusM => spec.radius_m = x,
                Parameter::SubmergenceM => spec.submergence_m = x,
                Parameter::WaterDepthM => spec.water_depth = WaterDepth::Finite(x),
                Parameter::WeightToBuoyancy => spec.weight_to_buoyancy = x,
                Parameter::DragCoefficient => spec.drag_coefficient = x,
                Parameter::MassRatio => {
                    if let MassDistribution::Offset { mass_ratio, .. } = &mut spec.mass {
                        *mass_ratio = x;
                    }
                }
                Parameter::OffsetRadiusM => offset_radius = Some(x),
                Parameter::OffsetRadiusFraction => fraction = Some(x),
                Parameter::OffsetAngleDeg => {
                    if let MassDistribution::Offset {
                        position: OffsetPosition::Polar { angle_rad, .. },
                        ..
                    } = &mut spec.mass
                    {
                        *angle_rad = x.to_radians();
                    }
                }
            }
        }
        if let MassDistribution::Offset {
            position: OffsetPosition::Polar { radius_m, .. },
            ..
        } = &mut spec.mass
        {
            // The offset radius follows the hull unless it is a variable.
            let base_fraction = *radius_m / base.radius_m;
            *radius_m =
                offset_radius.unwrap_or_else(|| fraction.unwrap_or(base_fraction) * spec.radius_m);
        }
        spec
    }

    /// The descriptor `cost` of the design at `values`, from its spec
    /// alone (no rule checked); `None` for the PTO force rating.
    pub fn descriptor(&self, values: &[f64], cost: CostWire) -> Option<f64> {
        Descriptors::of_spec(&self.spec_at(values), &self.base.buoy.env).cost(cost)
    }

    /// The trial design at `values`, or why it cannot be built.
    pub fn variant(&self, values: &[f64]) -> Result<Variant, Trial> {
        let base = &self.base;
        let spec = self.spec_at(values);
        let buoy = Buoy::new(spec, base.buoy.env)
            .map_err(|e| buoy_rule(&e).map_or_else(|| Trial::Input(e.to_string()), Trial::Rule))?;
        let room = buoy.max_tether_length_m();
        let (paper_lo, paper_hi) = Problem::paper(&buoy).tether.range_m();
        let lo = self.tether_min_m.unwrap_or(paper_lo);
        let hi = self.tether_max_m.unwrap_or(paper_hi);
        if hi > room {
            return Err(Trial::Rule(Infeasibility {
                field: Some("optimiser.tether_max_m".into()),
                value: Some(hi),
                rule: format!(
                    "must be <= {room:.6} m, the room under the buoy (h - f - r cos alpha)"
                ),
            }));
        }
        if lo >= hi {
            return Err(Trial::Rule(Infeasibility {
                field: Some("optimiser.tether_min_m".into()),
                value: Some(lo),
                rule: format!("must be < tether_max_m = {hi} (the tether range is empty)"),
            }));
        }
        base.limits.validate(&buoy).map_err(|e| {
            limits_rule(&e).map_or_else(|| Trial::Input(e.to_string()), Trial::Rule)
        })?;
        Ok(Variant {
            index: base.index,
            buoy_name: base.buoy_name.clone(),
            buoy,
            generic: None,
            wave: base.wave,
            tether_min_m: lo,
            tether_max_m: hi,
            parameters: self.named(values),
            limits: base.limits,
            statistic: base.statistic,
        })
    }
}
