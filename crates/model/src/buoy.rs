//! The buoy: hull, offset mass, pretension and tether attachment (SPEC
//! section 2), with validation and the derived matrices of SPEC section 3.
//!
//! Conventions: body frame at the sphere centre, x toward the incoming wave's
//! travel direction, z up. The offset mass sits at body position (x2, z2).
//! Given as an offset radius and angle, (x2, z2) = (r_gy cos phi,
//! -r_gy sin phi): a positive angle puts the mass BELOW the centre, as the
//! paper's prose says (SPEC section 2). The paper's equations (P4), (P18) read
//! as a mass above the centre; that reading is available by giving body
//! coordinates explicitly ([`OffsetPosition::Body`]).

use nalgebra::{Matrix3, RowVector3};
use serde::{Deserialize, Serialize};

use crate::environment::{Environment, WaterDepth};
use crate::error::{finite, non_negative, positive, ModelError};
use crate::hydro::SphereGeometry;

/// Smooth-sphere drag coefficient of the paper (P14).
pub const PAPER_DRAG_COEFFICIENT: f64 = 0.18;

/// Where the offset mass sits in the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum OffsetPosition {
    /// Offset radius r_gy (m) and angle phi (rad) from +x, positive BELOW the
    /// centre: (x2, z2) = (r_gy cos phi, -r_gy sin phi).
    Polar {
        /// Offset radius r_gy, metres.
        radius_m: f64,
        /// Offset angle phi, radians, positive below the centre.
        angle_rad: f64,
    },
    /// Explicit body coordinates of the offset mass, metres (z up).
    Body {
        /// x2, metres.
        x_m: f64,
        /// z2, metres (negative is below the centre).
        z_m: f64,
    },
}

impl OffsetPosition {
    /// Body coordinates (x2, z2) in metres.
    pub fn body_xz_m(&self) -> (f64, f64) {
        match *self {
            OffsetPosition::Polar {
                radius_m,
                angle_rad,
            } => (radius_m * angle_rad.cos(), -radius_m * angle_rad.sin()),
            OffsetPosition::Body { x_m, z_m } => (x_m, z_m),
        }
    }
}

/// How the buoy's mass is distributed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum MassDistribution {
    /// All mass spread uniformly over the shell (the paper's "generic" buoy):
    /// m2 = 0, Iy = 2/3 m r^2, tether straight below (alpha = 0).
    Uniform,
    /// A hull m1 (thin shell at the centre) plus a point mass m2 at `position`.
    Offset {
        /// Mass ratio m1 / m2 (> 0).
        mass_ratio: f64,
        /// Position of the offset mass.
        position: OffsetPosition,
    },
}

/// Everything that defines a buoy and its site, as a user gives it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BuoySpec {
    /// Sphere radius r, metres.
    pub radius_m: f64,
    /// Submergence d: top of the sphere to the free surface, metres (centre at f = d + r).
    pub submergence_m: f64,
    /// Water depth h.
    pub water_depth: WaterDepth,
    /// Weight-to-buoyancy ratio delta = m / (rho V), in (0, 1).
    pub weight_to_buoyancy: f64,
    /// Mass distribution (uniform shell, or hull plus offset mass).
    pub mass: MassDistribution,
    /// Morison drag coefficient C_D for surge and heave (paper: 0.18).
    pub drag_coefficient: f64,
}

impl BuoySpec {
    /// The SPAMD of the paper's Table 1: r = 5 m, d = 3 m, h = 60 m,
    /// delta = 0.5, m1/m2 = 1, r_gy = 4.5 m, phi = 30 deg (below), C_D = 0.18.
    pub fn paper_spamd() -> Self {
        Self {
            radius_m: 5.0,
            submergence_m: 3.0,
            water_depth: WaterDepth::Finite(60.0),
            weight_to_buoyancy: 0.5,
            mass: MassDistribution::Offset {
                mass_ratio: 1.0,
                position: OffsetPosition::Polar {
                    radius_m: 4.5,
                    angle_rad: 30f64.to_radians(),
                },
            },
            drag_coefficient: PAPER_DRAG_COEFFICIENT,
        }
    }

    /// The paper's generic buoy derived from this one: same hull, site, total
    /// mass and drag, the mass spread uniformly over the shell.
    pub fn generic(&self) -> Self {
        Self {
            mass: MassDistribution::Uniform,
            ..*self
        }
    }

    /// Centre depth f = d + r, metres.
    pub fn centre_depth_m(&self) -> f64 {
        self.submergence_m + self.radius_m
    }

    /// The hydrodynamic geometry (radius, centre depth, water depth).
    pub fn geometry(&self) -> SphereGeometry {
        SphereGeometry {
            radius_m: self.radius_m,
            centre_depth_m: self.centre_depth_m(),
            water_depth: self.water_depth,
        }
    }

    /// Volume, masses and pretension of this spec in `env`, with no rule
    /// checked: [`Buoy::new`] derives its own from here, and a design that
    /// breaks a rule (an infeasible grid point, a trial design of a
    /// search) still has them, as cost proxies.
    pub fn mass_properties(&self, env: &Environment) -> MassProperties {
        let volume_m3 = 4.0 / 3.0 * std::f64::consts::PI * self.radius_m.powi(3);
        let displaced_mass_kg = env.rho_kg_m3 * volume_m3;
        let mass_kg = self.weight_to_buoyancy * displaced_mass_kg;
        MassProperties {
            volume_m3,
            displaced_mass_kg,
            mass_kg,
            pretension_n: (displaced_mass_kg - mass_kg) * env.g_m_s2,
        }
    }
}

/// The quantities of a buoy that follow from its radius, weight-to-buoyancy
/// ratio and fluid alone ([`BuoySpec::mass_properties`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Displaced volume V = 4/3 pi r^3, m^3.
    pub volume_m3: f64,
    /// Displaced mass m_w = rho V, kg.
    pub displaced_mass_kg: f64,
    /// Total mass m = delta m_w, kg.
    pub mass_kg: f64,
    /// Tether pretension F_pre = (m_w - m) g, N.
    pub pretension_n: f64,
}

/// A validated buoy with every derived quantity of SPEC section 2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Buoy {
    /// The specification it was built from.
    pub spec: BuoySpec,
    /// Fluid constants.
    pub env: Environment,
    /// Displaced volume V = 4/3 pi r^3, m^3.
    pub volume_m3: f64,
    /// Displaced mass m_w = rho V, kg.
    pub displaced_mass_kg: f64,
    /// Total mass m = delta m_w, kg.
    pub mass_kg: f64,
    /// Hull mass m1 (point mass at the centre, thin-shell inertia), kg.
    pub hull_mass_kg: f64,
    /// Offset mass m2, kg (0 for a uniform buoy).
    pub offset_mass_kg: f64,
    /// Offset-mass body x2, metres.
    pub offset_x_m: f64,
    /// Offset-mass body z2, metres (z up).
    pub offset_z_m: f64,
    /// Pitch inertia about the centre Iy = 2/3 m1 r^2 + m2 r_gy^2, kg m^2.
    pub inertia_kg_m2: f64,
    /// Tether pretension F_pre = (m_w - m) g, N.
    pub pretension_n: f64,
    /// Tether attachment angle alpha from -z toward -x, radians.
    pub alpha_rad: f64,
}

impl Buoy {
    /// True if the absorbed power cannot depend on the tether length: the
    /// tether runs through the centre (alpha = 0) and no offset mass sits
    /// off the vertical through it, so heave, the only motion the PTO sees,
    /// decouples from surge and pitch, the only motions L enters (the
    /// pendulum stiffness F_pre / L). The paper's generic buoy is one. Its
    /// optimal L is then one of a continuum of equal optima, and L, surge
    /// and pitch at it are arbitrary (they matter only through surge or
    /// pitch limits).
    pub fn power_independent_of_tether(&self) -> bool {
        let scale_kg_m = self.mass_kg * self.spec.radius_m;
        self.alpha_rad.abs() < 1e-9
            && (self.offset_mass_kg * self.offset_x_m).abs() <= 1e-9 * scale_kg_m
    }

    /// Validates `spec` and derives masses, inertia, pretension and alpha.
    ///
    /// Rejects: non-finite or non-positive lengths; a sphere that pierces the
    /// surface or touches the bed; delta outside (0, 1) (weight must be below
    /// buoyancy so the tether is taut); an offset mass outside the hull; no
    /// static moment balance (m2 g |x2| > F_pre r); static instability
    /// (F_pre r cos alpha - m2 g z2 <= 0); a negative drag coefficient.
    pub fn new(spec: BuoySpec, env: Environment) -> Result<Self, ModelError> {
        env.validate()?;
        let r = positive("radius_m", spec.radius_m)?;
        positive("submergence_m", spec.submergence_m)?;
        if let WaterDepth::Finite(h) = spec.water_depth {
            positive("water_depth_m", h)?;
            let bottom = spec.centre_depth_m() + r;
            if bottom >= h {
                return Err(ModelError::InvalidInput {
                    field: "water_depth_m",
                    value: h,
                    rule: format!(
                        "must exceed submergence_m + 2 radius_m = {bottom} (the sphere must fit in the water column)"
                    ),
                });
            }
        }
        let delta = positive("weight_to_buoyancy", spec.weight_to_buoyancy)?;
        if delta >= 1.0 {
            return Err(ModelError::InvalidInput {
                field: "weight_to_buoyancy",
                value: delta,
                rule:
                    "must be < 1 (weight >= buoyancy leaves no pretension for a single taut tether)"
                        .into(),
            });
        }
        non_negative("drag_coefficient", spec.drag_coefficient)?;
        crate::error::within(
            "drag_coefficient",
            spec.drag_coefficient,
            0.0,
            crate::error::ranges::MAX_DRAG_COEFFICIENT,
            "a Morison drag coefficient",
        )?;

        let MassProperties {
            volume_m3,
            displaced_mass_kg,
            mass_kg,
            pretension_n,
        } = spec.mass_properties(&env);

        let (hull_mass_kg, offset_mass_kg, x2, z2) = match spec.mass {
            MassDistribution::Uniform => (mass_kg, 0.0, 0.0, 0.0),
            MassDistribution::Offset {
                mass_ratio,
                position,
            } => {
                let ratio = positive("mass_ratio", mass_ratio)?;
                if let OffsetPosition::Polar {
                    radius_m,
                    angle_rad,
                } = position
                {
                    non_negative("offset_radius_m", radius_m)?;
                    finite("offset_angle_rad", angle_rad)?;
                }
                let (x2, z2) = position.body_xz_m();
                finite("offset_x_m", x2)?;
                finite("offset_z_m", z2)?;
                let r_gy = x2.hypot(z2);
                if r_gy > r {
                    return Err(ModelError::InvalidInput {
                        field: "offset_radius_m",
                        value: r_gy,
                        rule: format!(
                            "must be <= radius_m = {r} (the offset mass sits inside the hull)"
                        ),
                    });
                }
                let m2 = mass_kg / (1.0 + ratio);
                (mass_kg - m2, m2, x2, z2)
            }
        };
        let inertia_kg_m2 = 2.0 / 3.0 * hull_mass_kg * r * r + offset_mass_kg * (x2 * x2 + z2 * z2);

        // Static moment balance (P28): F_pre r sin(alpha) = m2 g x2.
        let moment = offset_mass_kg * env.g_m_s2 * x2;
        let capacity = pretension_n * r;
        if moment.abs() > capacity {
            return Err(ModelError::InvalidDesign(format!(
                "no static moment balance: offset-mass moment m2 g |x2| = {:.6e} N m exceeds the tether's F_pre r = {:.6e} N m",
                moment.abs(),
                capacity
            )));
        }
        let alpha_rad = (moment / capacity).asin();

        // Static pitch stability (Appendix A, P32 in body coordinates).
        let restoring = pretension_n * r * alpha_rad.cos();
        let gravity = offset_mass_kg * env.g_m_s2 * z2;
        if restoring - gravity <= 0.0 {
            return Err(ModelError::InvalidDesign(format!(
                "statically unstable in pitch: F_pre r cos(alpha) = {restoring:.6e} N m must exceed m2 g z2 = {gravity:.6e} N m"
            )));
        }

        Ok(Self {
            spec,
            env,
            volume_m3,
            displaced_mass_kg,
            mass_kg,
            hull_mass_kg,
            offset_mass_kg,
            offset_x_m: x2,
            offset_z_m: z2,
            inertia_kg_m2,
            pretension_n,
            alpha_rad,
        })
    }

    /// Sphere radius r, metres.
    pub fn radius_m(&self) -> f64 {
        self.spec.radius_m
    }

    /// Lever arm of the tether in pitch, r sin(alpha), metres.
    pub fn pitch_lever_m(&self) -> f64 {
        self.spec.radius_m * self.alpha_rad.sin()
    }

    /// The longest nominal tether that fits under the buoy, h - f - r cos(alpha),
    /// metres (infinite in deep water).
    pub fn max_tether_length_m(&self) -> f64 {
        self.spec.water_depth.metres()
            - self.spec.centre_depth_m()
            - self.spec.radius_m * self.alpha_rad.cos()
    }

    /// Mass matrix about the centre (P4) in (surge, heave, pitch).
    pub fn mass_matrix(&self) -> Matrix3<f64> {
        rigid_mass_matrix(
            self.mass_kg,
            self.offset_mass_kg,
            (self.offset_x_m, self.offset_z_m),
            self.inertia_kg_m2,
        )
    }

    /// PTO Jacobian J = (0, 1, r sin alpha): tether extension dL = J x (P9, P10).
    pub fn pto_jacobian(&self) -> RowVector3<f64> {
        RowVector3::new(0.0, 1.0, self.pitch_lever_m())
    }

    /// Stiffness matrix (P18, SPEC section 3) for PTO stiffness `k_pto_n_m`
    /// and nominal tether length `tether_length_m`.
    pub fn stiffness_matrix(&self, k_pto_n_m: f64, tether_length_m: f64) -> Matrix3<f64> {
        let f = self.pretension_n;
        let l = tether_length_m;
        let rc = self.spec.radius_m * self.alpha_rad.cos();
        let j = self.pto_jacobian();
        let pitch =
            f * rc - self.offset_mass_kg * self.env.g_m_s2 * self.offset_z_m + f * rc * rc / l;
        let static_part = Matrix3::new(
            f / l,
            0.0,
            -f * rc / l,
            0.0,
            0.0,
            0.0,
            -f * rc / l,
            0.0,
            pitch,
        );
        static_part + j.transpose() * j * k_pto_n_m
    }
}

/// The mass matrix (P4) about the centre in (surge, heave, pitch) of a body
/// of total mass `mass_kg` whose offset mass `offset_mass_kg` sits at body
/// position `offset_xz_m` (m, z up), with pitch inertia `inertia_kg_m2`.
pub fn rigid_mass_matrix(
    mass_kg: f64,
    offset_mass_kg: f64,
    offset_xz_m: (f64, f64),
    inertia_kg_m2: f64,
) -> Matrix3<f64> {
    let (m, m2) = (mass_kg, offset_mass_kg);
    let (x2, z2) = offset_xz_m;
    Matrix3::new(
        m,
        0.0,
        m2 * z2,
        0.0,
        m,
        -m2 * x2,
        m2 * z2,
        -m2 * x2,
        inertia_kg_m2,
    )
}

#[cfg(test)]
mod tests;
