//! Radiation in the time domain (Cummins): impulse-response kernel and
//! infinite-frequency added mass for surge and heave.
//!
//! Radiation force on a translating sphere (per DOF i in {surge, heave}; the
//! sphere's radiation matrices are diagonal and pitch has none):
//!
//! F_rad,i(t) = -A_inf,i xdd_i(t) - int_0^t K_i(t - tau) xd_i(tau) d tau,
//! K_i(t) = (2/pi) int_0^Omega B_i(omega) cos(omega t) d omega.
//!
//! Method:
//! - B(omega) is sampled from a [`HydroSource`] (the multipole solver) on the
//!   uniform grid omega_n = n d omega, n = 1..N, with B(0) = 0, up to the
//!   cutoff Omega where B has decayed below [`KernelSettings::cutoff_rel`] of
//!   its maximum (a submerged sphere's B falls like e^{-2 k f}).
//! - K(t) by the trapezoid rule in omega. B vanishes smoothly at both ends,
//!   so the rule is spectrally accurate (aliasing only at t ~ 2 pi / d omega,
//!   far beyond the truncation time).
//! - K is sampled at half the simulation step, t = i dt / 2, up to the
//!   truncation time t_max (K = 0 beyond).
//! - A_inf by the Ogilvie relation with the truncated kernel,
//!   A_inf = A(omega) + (1/omega) int_0^t_max K(t) sin(omega t) dt, averaged
//!   over the sampled frequencies in [omega_lo, Omega / 2] (the method is
//!   stated in [`RadiationKernel::added_mass_inf_kg`]); the spread of that
//!   estimate over the frequencies is reported as
//!   [`RadiationKernel::added_mass_inf_spread_kg`].
//! - The time integrals (Ogilvie relation, checks, and the convolution in
//!   the simulator) use the trapezoid rule on the step grid.
//!
//! Check ([`RadiationKernel::frequency_response`]): the kernel gives back
//! A(omega) = A_inf - (1/omega) int K sin, B(omega) = int K cos.

use crate::error::{positive, ModelError};
use crate::hydro::HydroSource;

/// How the radiation kernel is built.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KernelSettings {
    /// Frequency step of the B(omega) grid, rad/s (default 0.004).
    pub d_omega_rad_s: f64,
    /// Cutoff: the grid ends where B has fallen below this fraction of its
    /// maximum over the grid (default 1e-10), searched up to
    /// `omega_limit_rad_s`.
    pub cutoff_rel: f64,
    /// Largest cutoff frequency searched, rad/s (default 8).
    pub omega_limit_rad_s: f64,
    /// Truncation time of the kernel t_max, s (default 50; the paper's
    /// sphere's kernel is below 1e-8 of K(0) there).
    pub t_max_s: f64,
}

impl Default for KernelSettings {
    fn default() -> Self {
        Self {
            d_omega_rad_s: 0.004,
            cutoff_rel: 1e-10,
            omega_limit_rad_s: 8.0,
            t_max_s: 50.0,
        }
    }
}

impl KernelSettings {
    /// Checks every field is finite and positive and the grid is not absurdly large.
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("kernel_d_omega_rad_s", self.d_omega_rad_s)?;
        positive("kernel_cutoff_rel", self.cutoff_rel)?;
        positive("kernel_omega_limit_rad_s", self.omega_limit_rad_s)?;
        positive("kernel_t_max_s", self.t_max_s)?;
        if self.omega_limit_rad_s / self.d_omega_rad_s > 1e6 {
            return Err(ModelError::InvalidInput {
                field: "kernel_d_omega_rad_s",
                value: self.d_omega_rad_s,
                rule: "gives more than 1e6 frequencies below omega_limit_rad_s".into(),
            });
        }
        Ok(())
    }
}

/// Sampled radiation coefficients of one sphere: the expensive part of the
/// kernel, independent of the time step.
#[derive(Debug, Clone, PartialEq)]
pub struct RadiationSpectrum {
    /// Frequency step, rad/s; sample n is at omega = n d omega (n = 0 is
    /// omega = 0 where B = 0 and A is not sampled).
    pub d_omega_rad_s: f64,
    /// Radiation damping (surge, heave) at each grid frequency, N s/m.
    pub damping_n_s_m: Vec<[f64; 2]>,
    /// Added mass (surge, heave) at each grid frequency, kg (entry 0 copies entry 1).
    pub added_mass_kg: Vec<[f64; 2]>,
    /// Cutoff Omega (last grid frequency), rad/s.
    pub cutoff_rad_s: f64,
    /// max over DOF of B(Omega) / max B: how negligible the cut tail is.
    pub tail_rel: f64,
}

impl RadiationSpectrum {
    /// Samples `source` on the grid of `settings` up to the cutoff.
    pub fn sample(source: &dyn HydroSource, settings: &KernelSettings) -> Result<Self, ModelError> {
        settings.validate()?;
        let dw = settings.d_omega_rad_s;
        let mut damping = vec![[0.0; 2]];
        let mut added = vec![[0.0; 2]];
        let mut b_max = [0.0f64; 2];
        let mut n = 1usize;
        loop {
            let w = n as f64 * dw;
            let h = source.coefficients(w)?;
            let b = [h.damping_surge_n_s_m, h.damping_heave_n_s_m];
            damping.push(b);
            added.push([h.added_mass_surge_kg, h.added_mass_heave_kg]);
            for i in 0..2 {
                b_max[i] = b_max[i].max(b[i].abs());
            }
            // Below the tolerance, past 1 rad/s (B rises from 0 at omega = 0).
            let small =
                (0..2).all(|i| b_max[i] > 0.0 && b[i].abs() <= settings.cutoff_rel * b_max[i]);
            if (small && w >= 1.0) || w + dw > settings.omega_limit_rad_s {
                break;
            }
            n += 1;
        }
        added[0] = added[1];
        let last = damping[damping.len() - 1];
        let tail_rel = (0..2)
            .map(|i| last[i].abs() / b_max[i].max(f64::MIN_POSITIVE))
            .fold(0.0, f64::max);
        Ok(Self {
            d_omega_rad_s: dw,
            cutoff_rad_s: (damping.len() - 1) as f64 * dw,
            damping_n_s_m: damping,
            added_mass_kg: added,
            tail_rel,
        })
    }

    /// K(t) for (surge, heave), N/(m s) (force per unit velocity per unit
    /// time), by the trapezoid rule in omega.
    pub fn kernel_at(&self, t_s: f64) -> [f64; 2] {
        let dw = self.d_omega_rad_s;
        let n = self.damping_n_s_m.len();
        let mut sum = [0.0; 2];
        // cos(n dw t) by the Chebyshev recurrence (exact to rounding, O(n) cheap).
        let c1 = (dw * t_s).cos();
        let (mut c_prev, mut c) = (c1, 1.0); // cos(-dw t), cos(0)
        for (k, b) in self.damping_n_s_m.iter().enumerate() {
            let w = if k == 0 || k == n - 1 { 0.5 } else { 1.0 };
            sum[0] += w * b[0] * c;
            sum[1] += w * b[1] * c;
            let next = 2.0 * c1 * c - c_prev;
            c_prev = c;
            c = next;
        }
        let f = 2.0 / std::f64::consts::PI * dw;
        [sum[0] * f, sum[1] * f]
    }
}

/// The radiation kernel sampled for a simulation step.
#[derive(Debug, Clone, PartialEq)]
pub struct RadiationKernel {
    /// Simulation step dt, s; the kernel is sampled at t = i dt / 2.
    pub dt_s: f64,
    /// K(i dt / 2) for (surge, heave), N/(m s), i = 0..=2 n_steps, n_steps = t_max / dt.
    pub half_step_samples: Vec<[f64; 2]>,
    /// Truncation time actually used (a whole number of steps), s.
    pub t_max_s: f64,
    /// Infinite-frequency added mass (surge, heave), kg: the mean over the
    /// grid frequencies in [omega_lo, Omega / 2] of the Ogilvie estimate
    /// A(omega) + (1/omega) int_0^t_max K sin(omega t) dt, with
    /// omega_lo = max(0.2 rad/s, 20 pi / t_max) so the truncated sine
    /// transform is resolved.
    pub added_mass_inf_kg: [f64; 2],
    /// Half the range (max - min) of that Ogilvie estimate over the
    /// frequencies averaged, kg: the inconsistency left by truncation.
    pub added_mass_inf_spread_kg: [f64; 2],
    /// Frequency cutoff of the B grid, rad/s.
    pub cutoff_rad_s: f64,
    /// max |K(t)| over the last 10 % of [0, t_max] divided by |K(0)|: how
    /// much the truncation cuts.
    pub truncation_rel: f64,
}

impl RadiationKernel {
    /// Samples the kernel of `spectrum` for step `dt_s` up to `t_max_s`.
    pub fn new(spectrum: &RadiationSpectrum, dt_s: f64, t_max_s: f64) -> Result<Self, ModelError> {
        positive("dt_s", dt_s)?;
        positive("kernel_t_max_s", t_max_s)?;
        let n_steps = (t_max_s / dt_s).round().max(1.0) as usize;
        if n_steps > 2_000_000 {
            return Err(ModelError::InvalidInput {
                field: "kernel_t_max_s",
                value: t_max_s,
                rule: "gives more than 2e6 kernel samples".into(),
            });
        }
        let half: Vec<[f64; 2]> = (0..=2 * n_steps)
            .map(|i| spectrum.kernel_at(i as f64 * 0.5 * dt_s))
            .collect();
        let mut kernel = Self {
            dt_s,
            half_step_samples: half,
            t_max_s: n_steps as f64 * dt_s,
            added_mass_inf_kg: [0.0; 2],
            added_mass_inf_spread_kg: [0.0; 2],
            cutoff_rad_s: spectrum.cutoff_rad_s,
            truncation_rel: 0.0,
        };
        let w_lo = (20.0 * std::f64::consts::PI / kernel.t_max_s).max(0.2);
        let w_hi = 0.5 * spectrum.cutoff_rad_s;
        let mut estimates: Vec<[f64; 2]> = Vec::new();
        for (n, a) in spectrum.added_mass_kg.iter().enumerate().skip(1) {
            let w = n as f64 * spectrum.d_omega_rad_s;
            if w < w_lo || w > w_hi {
                continue;
            }
            let (s, _) = kernel.sine_cosine(w);
            estimates.push([a[0] + s[0] / w, a[1] + s[1] / w]);
        }
        if estimates.is_empty() {
            return Err(ModelError::InvalidInput {
                field: "kernel_t_max_s",
                value: t_max_s,
                rule: "leaves no frequency to fix the infinite-frequency added mass".into(),
            });
        }
        for i in 0..2 {
            let vals: Vec<f64> = estimates.iter().map(|e| e[i]).collect();
            let mean = vals.iter().sum::<f64>() / vals.len() as f64;
            let (lo, hi) = vals
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                    (l.min(v), h.max(v))
                });
            kernel.added_mass_inf_kg[i] = mean;
            kernel.added_mass_inf_spread_kg[i] = 0.5 * (hi - lo);
        }
        let k0 = kernel.half_step_samples[0];
        let tail_from = (kernel.half_step_samples.len() * 9) / 10;
        kernel.truncation_rel = (0..2)
            .map(|i| {
                kernel.half_step_samples[tail_from..]
                    .iter()
                    .map(|k| k[i].abs())
                    .fold(0.0, f64::max)
                    / k0[i].abs().max(f64::MIN_POSITIVE)
            })
            .fold(0.0, f64::max);
        Ok(kernel)
    }

    /// Number of whole steps in the kernel (t_max / dt).
    pub fn steps(&self) -> usize {
        (self.half_step_samples.len() - 1) / 2
    }

    /// (int_0^t_max K sin(omega t) dt, int_0^t_max K cos(omega t) dt) for
    /// (surge, heave), trapezoid on the step grid (the simulator's rule).
    fn sine_cosine(&self, omega_rad_s: f64) -> ([f64; 2], [f64; 2]) {
        let n = self.steps();
        let mut s = [0.0; 2];
        let mut c = [0.0; 2];
        for j in 0..=n {
            let w = if j == 0 || j == n { 0.5 } else { 1.0 } * self.dt_s;
            let t = j as f64 * self.dt_s;
            let (sn, cs) = (omega_rad_s * t).sin_cos();
            let k = self.half_step_samples[2 * j];
            for i in 0..2 {
                s[i] += w * k[i] * sn;
                c[i] += w * k[i] * cs;
            }
        }
        (s, c)
    }

    /// The frequency response this kernel implies at `omega_rad_s` (> 0):
    /// (added mass (surge, heave) kg, damping (surge, heave) N s/m) from
    /// A = A_inf - (1/omega) int K sin, B = int K cos.
    pub fn frequency_response(&self, omega_rad_s: f64) -> ([f64; 2], [f64; 2]) {
        let (s, c) = self.sine_cosine(omega_rad_s);
        (
            [
                self.added_mass_inf_kg[0] - s[0] / omega_rad_s,
                self.added_mass_inf_kg[1] - s[1] / omega_rad_s,
            ],
            c,
        )
    }
}
