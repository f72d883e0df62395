//! Exact tether geometry (P8, P11-P13) and the exact rigid-body terms of the
//! offset mass (P4, P5 without their small-angle approximations).
//!
//! Coordinates: q = (x, z, theta) is the displacement of the sphere centre
//! from its rest position and the pitch angle (SPEC section 1: positive pitch
//! moves the +x side down). A body point (px, pz) sits, relative to the rest
//! centre, at (x, z) + R(theta) (px, pz) with
//! R(theta) (px, pz) = (px cos theta + pz sin theta, -px sin theta + pz cos theta).
//!
//! The tether runs from the attachment point (body (-r sin alpha, -r cos alpha))
//! to the anchor, a fixed point L below the attachment point at rest. Its
//! length is L + dL; the tension T acts on the buoy at the attachment point
//! along the unit vector toward the anchor,
//! e = (-sin beta, -cos beta) (beta: tether angle from -z toward -x, as alpha).
//! The generalised force is T (e_x, e_z, M_y / T) with the moment about the
//! centre M_y = (P - C)_z F_x - (P - C)_x F_z = -T r sin(alpha + theta - beta)
//! = -T r_dis (P13 exactly, r_dis the lever arm).

use nalgebra::Vector3;

use crate::buoy::Buoy;

/// The tether of one design: attachment point and anchor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TetherGeometry {
    /// Body x of the attachment point, -r sin alpha, m.
    pub attach_x_m: f64,
    /// Body z of the attachment point, -r cos alpha, m.
    pub attach_z_m: f64,
    /// Nominal tether length L, m.
    pub length_m: f64,
    /// Sphere radius r, m.
    pub radius_m: f64,
    /// Attachment angle alpha, rad.
    pub alpha_rad: f64,
}

/// The tether at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TetherState {
    /// Extension dL = |anchor - attachment| - L, m.
    pub extension_m: f64,
    /// Extension rate dL_dot, m/s.
    pub extension_rate_m_s: f64,
    /// Tether angle beta from -z toward -x, rad: direction to the anchor
    /// (-sin beta, -cos beta).
    pub angle_rad: f64,
    /// Lever arm r_dis = r sin(alpha + theta - beta), m: the pitch moment of
    /// a tension T is -T r_dis.
    pub lever_arm_m: f64,
    /// Unit vector from the attachment point to the anchor (x, z).
    pub direction: [f64; 2],
    /// Attachment point relative to the centre, rotated (x, z), m.
    pub arm_m: [f64; 2],
}

impl TetherGeometry {
    /// The tether of `buoy` with nominal length `length_m`.
    pub fn new(buoy: &Buoy, length_m: f64) -> Self {
        let r = buoy.radius_m();
        Self {
            attach_x_m: -r * buoy.alpha_rad.sin(),
            attach_z_m: -r * buoy.alpha_rad.cos(),
            length_m,
            radius_m: r,
            alpha_rad: buoy.alpha_rad,
        }
    }

    /// Tether state at displacement `q` (m, m, rad) and velocity `v` (m/s, m/s, rad/s).
    pub fn state(&self, q: &Vector3<f64>, v: &Vector3<f64>) -> TetherState {
        let (s, c) = q[2].sin_cos();
        let (ax, az) = (self.attach_x_m, self.attach_z_m);
        // Rotated arm.
        let arm_x = ax * c + az * s;
        let arm_z = -ax * s + az * c;
        // Attachment point and its velocity relative to the rest centre.
        let px = q[0] + arm_x;
        let pz = q[1] + arm_z;
        let pdx = v[0] + arm_z * v[2];
        let pdz = v[1] - arm_x * v[2];
        // Anchor at (ax, az - L).
        let dx = ax - px;
        let dz = az - self.length_m - pz;
        let len = dx.hypot(dz);
        let (ex, ez) = (dx / len, dz / len);
        let rate = -(ex * pdx + ez * pdz);
        let angle = (-ex).atan2(-ez);
        TetherState {
            extension_m: len - self.length_m,
            extension_rate_m_s: rate,
            angle_rad: angle,
            lever_arm_m: self.radius_m * (self.alpha_rad + q[2] - angle).sin(),
            direction: [ex, ez],
            arm_m: [arm_x, arm_z],
        }
    }

    /// Generalised force (N, N, N m) of tension `tension_n` (N, > 0 pulls the
    /// buoy toward the anchor) in state `st`.
    pub fn generalised_force(&self, st: &TetherState, tension_n: f64) -> Vector3<f64> {
        let fx = tension_n * st.direction[0];
        let fz = tension_n * st.direction[1];
        Vector3::new(fx, fz, st.arm_m[1] * fx - st.arm_m[0] * fz)
    }
}

/// Exact rigid-body terms of a hull (mass at the centre) plus an offset point
/// mass m2 at body (x2, z2), rotated to (X2, Z2) = R(theta) (x2, z2).
///
/// Kinetic energy T = 1/2 m (xd^2 + zd^2) + m2 thetad (xd Z2 - zd X2) +
/// 1/2 Iy thetad^2, so the mass matrix is P4 with (x2, z2) replaced by the
/// rotated (X2, Z2), and Lagrange's equations add the centripetal force
/// (m2 X2 thetad^2, m2 Z2 thetad^2, 0) on the right-hand side. Gravity of m2
/// gives the pitch moment m2 g X2(theta) (P5 exactly).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// Total mass m, kg.
    pub mass_kg: f64,
    /// Offset mass m2, kg.
    pub offset_mass_kg: f64,
    /// Offset-mass body x2, m.
    pub offset_x_m: f64,
    /// Offset-mass body z2, m.
    pub offset_z_m: f64,
    /// Pitch inertia about the centre, kg m^2.
    pub inertia_kg_m2: f64,
    /// Gravity, m/s^2.
    pub g_m_s2: f64,
}

impl RigidBody {
    /// The rigid body of `buoy`.
    pub fn new(buoy: &Buoy) -> Self {
        Self {
            mass_kg: buoy.mass_kg,
            offset_mass_kg: buoy.offset_mass_kg,
            offset_x_m: buoy.offset_x_m,
            offset_z_m: buoy.offset_z_m,
            inertia_kg_m2: buoy.inertia_kg_m2,
            g_m_s2: buoy.env.g_m_s2,
        }
    }

    /// Rotated offset-mass position (X2, Z2) at pitch `theta_rad`, m.
    pub fn offset_position_m(&self, theta_rad: f64) -> (f64, f64) {
        let (s, c) = theta_rad.sin_cos();
        let (x2, z2) = (self.offset_x_m, self.offset_z_m);
        (x2 * c + z2 * s, -x2 * s + z2 * c)
    }

    /// Mass matrix at pitch `theta_rad` (P4 at the rotated offset position).
    pub fn mass_matrix(&self, theta_rad: f64) -> nalgebra::Matrix3<f64> {
        crate::buoy::rigid_mass_matrix(
            self.mass_kg,
            self.offset_mass_kg,
            self.offset_position_m(theta_rad),
            self.inertia_kg_m2,
        )
    }

    /// Gravity moment of m2 plus the centripetal force at pitch `theta_rad`
    /// and pitch rate `theta_dot_rad_s` (N, N, N m). Hull gravity and
    /// buoyancy act at the centre and only enter the constant net heave force.
    pub fn inertial_and_gravity_force(&self, theta_rad: f64, theta_dot_rad_s: f64) -> Vector3<f64> {
        let (x2, z2) = self.offset_position_m(theta_rad);
        let m2 = self.offset_mass_kg;
        let w2 = theta_dot_rad_s * theta_dot_rad_s;
        Vector3::new(m2 * x2 * w2, m2 * z2 * w2, m2 * self.g_m_s2 * x2)
    }
}
