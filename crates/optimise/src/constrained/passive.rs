//! The constrained passive design: K_pto >= 0, B_pto >= 0 and L in a box
//! maximising the absorbed power under the limits. Global over L
//! (`passive_global`): at each scanned length the exact best passive
//! design of the linear plant (limits are circles in the impedance plane),
//! then Nelder-Mead (argmin) on a quadratic penalty of the relative
//! violations from the best local maxima over L. Each evaluation is the full model response (drag fixed point of
//! SPEC section 4). The bounds are kept by the search core's folded maps
//! (|K|, |B|, L reflected into its box), so every evaluated design is
//! within the K, B and L bounds; the Nelder-Mead runs and their status are the core's too.

use std::cell::Cell;

use argmin::core::CostFunction;
use serde::Serialize;
use spamd_model::{
    solve_response, Buoy, Complex, DragOutcome, HydroCoefficients, PtoSettings, WaveCase,
};

use spamd_model::response::LinearSystem;

use super::limits::{active_names, limit_value, LimitName, LimitValue, Limits};
use super::reactive::quantity;
use super::reactive::Plant;
use super::settings::ConstrainedSettings;
use crate::search::nelder_mead::{self, initial_simplex};
use crate::search::scan::{golden_max, scan_lengths};
use crate::search::{Layout, Status};
use crate::tether::Tether;

/// The best spring-damper design found under the limits: passive
/// (K_pto >= 0) for [`super::ConstrainedReport::passive`], K_pto of either
/// sign for [`super::ConstrainedReport::reactive_refined`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassiveOptimum {
    /// The design (B_pto >= 0, L in its range; K_pto >= 0 when passive).
    pub pto: PtoSettings,
    /// Mean absorbed power, W.
    pub power_w: f64,
    /// Largest relative violation max(0, value / limit - 1) over the limits.
    pub violation: f64,
    /// `violation <= settings.feasibility_tol`.
    pub feasible: bool,
    /// Every set limit at the design (no duals).
    pub limits: Vec<LimitValue>,
    /// Names of the binding limits.
    pub active: Vec<LimitName>,
    /// The drag linearisation of the design's response.
    pub drag: DragOutcome,
    /// Model evaluations spent (full responses with their drag fixed
    /// point, the fixed-length scan's included).
    pub evaluations: usize,
    /// Fixed-length passive solves on the frozen-drag linear plant spent by
    /// the scan over L (0 for a search started from given points only):
    /// closed-form, each far cheaper than a model evaluation.
    pub length_solves: usize,
    /// How the last penalty stage of the search that found the design
    /// ended (`Failed` with a note when no start gave a solvable design).
    pub status: Status,
    /// Why the status is not `Converged`, if known.
    pub note: Option<String>,
}

/// A design evaluated: power and each limited quantity.
#[derive(Clone)]
struct Eval {
    power_w: f64,
    values: Vec<f64>,
    drag: DragOutcome,
}

fn evaluate(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    pto: &PtoSettings,
    entries: &[(LimitName, f64)],
) -> Option<Eval> {
    let r = solve_response(buoy, hydro, pto, wave.amplitude_m, &wave.drag).ok()?;
    let w = hydro.omega_rad_s;
    let z_pto = Complex::new(pto.damping_n_s_m, -pto.stiffness_n_m / w);
    let force = z_pto * r.tether_velocity_m_s;
    let lever = buoy.pitch_lever_m();
    let values = entries
        .iter()
        .map(|&(name, _)| {
            name.map(lever)
                .phasor(&r.displacement, wave.amplitude_m, force)
                .norm()
        })
        .collect::<Vec<_>>();
    if !r.power.total_w.is_finite() || values.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(Eval {
        power_w: r.power.total_w,
        values,
        drag: r.drag,
    })
}

/// The cost of one penalty stage: -P / P_scale plus `penalty` times the
/// squared relative violations of the limits tightened by `margin` (so the
/// quadratic penalty's small overshoot stays inside the limit); 1e12 where
/// the model cannot solve the design.
struct Penalised<'a> {
    buoy: &'a Buoy,
    hydro: &'a HydroCoefficients,
    wave: &'a WaveCase,
    entries: &'a [(LimitName, f64)],
    layout: Layout,
    power_scale: f64,
    penalty: f64,
    margin: f64,
    evaluations: Cell<usize>,
}

impl Penalised<'_> {
    /// Sum of the squared relative violations of the tightened limits.
    fn violation_sq(&self, values: &[f64]) -> f64 {
        self.entries
            .iter()
            .zip(values)
            .map(|(&(_, limit), &v)| (v / (limit * (1.0 - self.margin)) - 1.0).max(0.0).powi(2))
            .sum()
    }
}

impl CostFunction for &Penalised<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, argmin::core::Error> {
        self.evaluations.set(self.evaluations.get() + 1);
        let pto = self.layout.decode(x);
        Ok(
            match evaluate(self.buoy, self.hydro, self.wave, &pto, self.entries) {
                Some(e) => {
                    -e.power_w / self.power_scale + self.penalty * self.violation_sq(&e.values)
                }
                None => 1e12,
            },
        )
    }
}

/// Constrained passive optimum from `starts` (clamped into the bounds);
/// `power_scale_w` normalises the objective (e.g. the reactive bound).
/// With `signed_stiffness` K_pto may be negative (a reactive design).
/// Inputs are assumed validated; `starts` must not be empty.
#[allow(clippy::too_many_arguments)]
pub(crate) fn passive_unchecked(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    tether: Tether,
    limits: &Limits,
    starts: &[PtoSettings],
    power_scale_w: f64,
    signed_stiffness: bool,
    settings: &ConstrainedSettings,
) -> PassiveOptimum {
    let entries = limits.entries(buoy);
    let mut best: Option<(PtoSettings, Eval, f64, Status, Option<String>)> = None;
    let mut evaluations = 0;
    for start in starts {
        let layout = Layout::folded(
            start.stiffness_n_m.abs().max(1e4),
            signed_stiffness,
            start.damping_n_s_m.abs().max(1e4),
            tether,
        );
        let mut x = layout.encode(start);
        let (mut status, mut note) = (Status::Converged, None);
        // Penalty stages, each a Nelder-Mead run from the last one's best
        // vertex with a simplex 0.3 times as large (K and B relative to
        // their values, L 0.25 of the step in its range).
        let mut step = 0.2;
        for &penalty in &settings.passive_penalties {
            let cost = Penalised {
                buoy,
                hydro,
                wave,
                entries: &entries,
                layout,
                power_scale: power_scale_w.max(f64::MIN_POSITIVE),
                penalty,
                margin: settings.passive_margin,
                evaluations: Cell::new(0),
            };
            let steps: Vec<f64> = (0..x.len())
                .map(|i| {
                    if Some(i) == layout.length_index() {
                        0.25
                    } else {
                        x[i].abs().max(0.05)
                    }
                })
                .collect();
            let simplex = initial_simplex(&x, &steps, step);
            match nelder_mead::run(&cost, simplex, 1e-12, settings.passive_max_iters) {
                Ok(run) => {
                    evaluations += cost.evaluations.get();
                    if let Some(p) = run.param {
                        x = p;
                    }
                    (status, note) = (run.status, run.note);
                }
                Err(e) => {
                    (status, note) = (Status::Failed, Some(e));
                    break;
                }
            }
            step *= 0.3;
        }
        let pto = layout.decode(&x);
        if let Some(e) = evaluate(buoy, hydro, wave, &pto, &entries) {
            let viol = max_violation(&entries, &e.values);
            let better = match &best {
                None => true,
                Some((_, b, bv, _, _)) => {
                    let feas = viol <= settings.feasibility_tol;
                    let bfeas = *bv <= settings.feasibility_tol;
                    // Feasible beats infeasible; among feasible designs
                    // the larger power, among infeasible ones the smaller
                    // violation (the least-violating design is reported).
                    match (feas, bfeas) {
                        (true, false) => true,
                        (true, true) => e.power_w > b.power_w,
                        (false, false) => viol < *bv,
                        (false, true) => false,
                    }
                }
            };
            if better {
                best = Some((pto, e, viol, status, note));
            }
        }
    }
    match best {
        Some((pto, e, viol, status, note)) => {
            optimum_from(pto, e, viol, &entries, evaluations, status, note, settings)
        }
        None => PassiveOptimum {
            pto: starts[0],
            power_w: 0.0,
            violation: f64::INFINITY,
            feasible: false,
            limits: Vec::new(),
            active: Vec::new(),
            drag: DragOutcome {
                status: spamd_model::DragStatus::NotConverged,
                iterations: 0,
                residual: f64::INFINITY,
                damping_surge_n_s_m: 0.0,
                damping_heave_n_s_m: 0.0,
            },
            evaluations,
            length_solves: 0,
            status: Status::Failed,
            note: Some("no start gave a design the model could solve".into()),
        },
    }
}

/// The report of an evaluated design.
#[allow(clippy::too_many_arguments)]
fn optimum_from(
    pto: PtoSettings,
    e: Eval,
    viol: f64,
    entries: &[(LimitName, f64)],
    evaluations: usize,
    status: Status,
    note: Option<String>,
    settings: &ConstrainedSettings,
) -> PassiveOptimum {
    let values: Vec<LimitValue> = entries
        .iter()
        .zip(&e.values)
        .map(|(&(n, l), &v)| limit_value(n, l, v, None, settings.active_tol))
        .collect();
    PassiveOptimum {
        pto,
        power_w: e.power_w,
        violation: viol,
        feasible: viol <= settings.feasibility_tol,
        active: active_names(&values),
        limits: values,
        drag: e.drag,
        evaluations,
        length_solves: 0,
        status,
        note,
    }
}

fn max_violation(entries: &[(LimitName, f64)], values: &[f64]) -> f64 {
    entries
        .iter()
        .zip(values)
        .map(|(&(_, l), &v)| (v / l - 1.0).max(0.0))
        .fold(0.0, f64::max)
}

// The global search over L (SPEC 9.5): at each scanned length the exact
// best passive design of the linear plant, then 3-D refinement.
//
// At fixed L and fixed drag dampers the plant seen from the tether is
// dL_dot = v0 + G f, u = u0 + w f (SPEC 9.1), and a passive PTO of
// impedance Z = B - j K / omega gives f = -Z dL_dot, so
// dL_dot = v0 / (1 + G Z). Every limited quantity |alpha f + beta| / d is
// then |beta + (beta G - alpha v0) Z| / (d |1 + G Z|): the limit is the
// inside or outside of a circle (or a half-plane) in the Z plane, as are
// K >= 0 (Im Z <= 0) and B >= 0 (Re Z >= 0). The power
// P = 1/2 Re(Z) |v0|^2 / |1 + G Z|^2 is smooth, so its constrained maximum
// is the unconstrained one, a stationary point of P along one boundary
// circle, or a point where two boundaries cross: all in closed form, so the
// best passive design at fixed L is found exactly by enumeration.

/// A real quadratic form a |z|^2 + 2 Re(conj(b) z) + c of the normalised
/// impedance z = Z / Z_s; the constraint is form <= 0.
#[derive(Debug, Clone, Copy)]
struct Form {
    a: f64,
    b: Complex,
    c: f64,
}

/// The zero set of a [`Form`].
#[derive(Debug, Clone, Copy)]
enum Curve {
    Circle { centre: Complex, radius: f64 },
    Line { point: Complex, dir: Complex },
}

impl Form {
    /// The same constraint scaled to unit largest coefficient.
    fn normalised(self) -> Self {
        let s = self.a.abs().max(self.b.norm()).max(self.c.abs());
        if s > 0.0 && s.is_finite() {
            Form {
                a: self.a / s,
                b: self.b / s,
                c: self.c / s,
            }
        } else {
            self
        }
    }

    /// Its zero set (`None` if empty or a point).
    fn curve(&self) -> Option<Curve> {
        if self.a.abs() > 1e-12 {
            let centre = -self.b / self.a;
            let r2 = self.b.norm_sqr() / (self.a * self.a) - self.c / self.a;
            (r2 > 0.0 && r2.is_finite()).then(|| Curve::Circle {
                centre,
                radius: r2.sqrt(),
            })
        } else {
            let n = self.b.norm();
            (n > 0.0).then(|| Curve::Line {
                point: -self.b * (self.c / (2.0 * n * n)),
                dir: self.b * Complex::new(0.0, 1.0) / n,
            })
        }
    }
}

/// Real roots of a t^2 + b t + c = 0 (the linear root when a is negligible).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    let s = a.abs().max(b.abs()).max(c.abs());
    if s == 0.0 || !s.is_finite() {
        return Vec::new();
    }
    if a.abs() <= 1e-14 * s {
        return if b != 0.0 { vec![-c / b] } else { Vec::new() };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return Vec::new();
    }
    // The stable pair q = -(b + sign(b) sqrt(disc)) / 2: roots q / a, c / q.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return vec![0.0];
    }
    vec![q / a, c / q]
}

/// Points of the line p + t d (|d| = 1) on the circle |z - centre| = r.
fn line_circle(p: Complex, d: Complex, centre: Complex, r: f64) -> Vec<Complex> {
    let q = p - centre;
    quadratic_roots(1.0, 2.0 * (d.conj() * q).re, q.norm_sqr() - r * r)
        .into_iter()
        .map(|t| p + d * t)
        .collect()
}

/// Where the zero sets of two forms cross.
fn crossings(f1: &Form, f2: &Form) -> Vec<Complex> {
    match (f1.curve(), f2.curve()) {
        (Some(Curve::Circle { centre, radius }), Some(Curve::Circle { .. })) => {
            // The radical line f1 / a1 - f2 / a2 = 0, crossed with circle 1.
            let radical = Form {
                a: 0.0,
                b: f1.b / f1.a - f2.b / f2.a,
                c: f1.c / f1.a - f2.c / f2.a,
            };
            match radical.normalised().curve() {
                Some(Curve::Line { point, dir }) => line_circle(point, dir, centre, radius),
                _ => Vec::new(),
            }
        }
        (Some(Curve::Line { point, dir }), Some(Curve::Circle { centre, radius }))
        | (Some(Curve::Circle { centre, radius }), Some(Curve::Line { point, dir })) => {
            line_circle(point, dir, centre, radius)
        }
        (Some(Curve::Line { point: p1, dir: d1 }), Some(Curve::Line { point: p2, dir: d2 })) => {
            // p1 + t d1 = p2 + s d2: cross both sides with d2.
            let den = (d2.conj() * d1).im;
            if den.abs() <= 1e-12 {
                Vec::new()
            } else {
                vec![p1 + d1 * ((d2.conj() * (p2 - p1)).im / den)]
            }
        }
        _ => Vec::new(),
    }
}

/// Stationary points of Re(z) / |1 + g z|^2 along a curve.
fn stationary_on(curve: Curve, g: Complex) -> Vec<Complex> {
    let one = Complex::new(1.0, 0.0);
    match curve {
        Curve::Circle { centre, radius: r } => {
            // z = centre + r e^{j theta}: N = x + r cos, D = a0 + b0 cos + s0 sin;
            // N' D - N D' = 0 is (b0 x - r a0) sin - s0 x cos = r s0.
            let m = one + g * centre;
            let k = m.conj() * g;
            let x = centre.re;
            let a0 = m.norm_sqr() + g.norm_sqr() * r * r;
            let (b0, s0) = (2.0 * r * k.re, -2.0 * r * k.im);
            let (p, q, rhs) = (b0 * x - r * a0, -s0 * x, r * s0);
            let amp = p.hypot(q);
            if amp == 0.0 || !amp.is_finite() {
                return Vec::new();
            }
            let phi = p.atan2(q);
            let delta = (rhs / amp).clamp(-1.0, 1.0).acos();
            [phi + delta, phi - delta]
                .iter()
                .map(|&t| centre + Complex::from_polar(r, t))
                .collect()
        }
        Curve::Line { point, dir } => {
            // z = p + t d: N = x0 + dx t, D = g2 t^2 + 2 e t + h;
            // N' D - N D' = 0 is g2 dx t^2 + 2 g2 x0 t - dx h + 2 e x0 = 0.
            let m = one + g * point;
            let g2 = g.norm_sqr();
            let e = (m.conj() * g * dir).re;
            let h = m.norm_sqr();
            let (x0, dx) = (point.re, dir.re);
            quadratic_roots(g2 * dx, 2.0 * g2 * x0, -dx * h + 2.0 * e * x0)
                .into_iter()
                .map(|t| point + dir * t)
                .collect()
        }
    }
}

/// The best passive impedance Z = B - j K / omega on `plant` under the
/// limits (relative tolerance `tol`): `(Z, power W)`, `None` when no passive
/// design meets them.
fn best_passive_on_plant(
    plant: &Plant,
    entries: &[(LimitName, f64)],
    tol: f64,
) -> Option<(Complex, f64)> {
    let g = plant.g;
    if !(g.norm() > 0.0 && g.is_finite()) {
        return None;
    }
    let one = Complex::new(1.0, 0.0);
    let zs = 1.0 / g.norm();
    let gn = g * zs;
    let mut forms = vec![
        // B >= 0: -Re z <= 0; K >= 0: Im z <= 0.
        Form {
            a: 0.0,
            b: Complex::new(-0.5, 0.0),
            c: 0.0,
        },
        Form {
            a: 0.0,
            b: Complex::new(0.0, 0.5),
            c: 0.0,
        },
    ];
    for &(name, limit) in entries {
        // |c0 + c1 z|^2 - lambda^2 |1 + gn z|^2 <= 0.
        let (alpha, beta, d) = plant.affine(name);
        let c0 = beta;
        let c1 = (beta * g - alpha * plant.v0) * zs;
        let l2 = (limit * d).powi(2);
        forms.push(
            Form {
                a: c1.norm_sqr() - l2 * gn.norm_sqr(),
                b: c0 * c1.conj() - gn.conj() * l2,
                c: c0.norm_sqr() - l2,
            }
            .normalised(),
        );
    }
    // Candidates: the unconstrained passive optimum (conjugate match when
    // X_t >= 0, else K = 0 and B = |Z_t|), the stationary points along each
    // boundary and the boundaries' crossings.
    let zt = one / gn;
    let mut cands = vec![if zt.im >= 0.0 {
        zt.conj()
    } else {
        Complex::new(zt.norm(), 0.0)
    }];
    for (i, f) in forms.iter().enumerate() {
        if let Some(c) = f.curve() {
            cands.extend(stationary_on(c, gn));
        }
        for f2 in &forms[i + 1..] {
            cands.extend(crossings(f, f2));
        }
    }
    let mut best: Option<(Complex, f64)> = None;
    for z in cands {
        if !(z.re.is_finite() && z.im.is_finite()) {
            continue;
        }
        let slack = tol * z.norm();
        if z.re < -slack || z.im > slack {
            continue;
        }
        let zp = Complex::new(z.re.max(0.0), z.im.min(0.0)) * zs;
        let dl = plant.v0 / (one + g * zp);
        let f = -zp * dl;
        let ok = entries
            .iter()
            .all(|&(name, limit)| quantity(plant, name, f) <= limit * (1.0 + tol));
        let p = 0.5 * zp.re * dl.norm_sqr();
        if ok && p.is_finite() && best.is_none_or(|(_, bp)| p > bp) {
            best = Some((zp, p));
        }
    }
    best
}

/// The best passive design at length `l`: [`best_passive_on_plant`] with
/// the drag dampers iterated to the design's own amplitudes (relaxed
/// U <- (U + |u|) / 2, at most 30 rounds, to 1e-6; a seed, not an optimum).
/// `None` when the limits cannot be met at this length.
fn seed_at_length(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    entries: &[(LimitName, f64)],
    l: f64,
    solves: &mut usize,
) -> Option<PtoSettings> {
    let pto0 = PtoSettings {
        stiffness_n_m: 0.0,
        damping_n_s_m: 0.0,
        tether_length_m: l,
    };
    let system = LinearSystem::new(buoy, hydro, &pto0, wave.amplitude_m);
    let scale = wave.drag.model.factor() * system.drag_scale_kg_m;
    let w = hydro.omega_rad_s;
    let design = |z: Complex| PtoSettings {
        stiffness_n_m: (-w * z.im).max(0.0),
        damping_n_s_m: z.re.max(0.0),
        tether_length_m: l,
    };
    if scale <= 0.0 {
        *solves += 1;
        let plant = Plant::new(&system, wave.amplitude_m, 0.0, 0.0)?;
        return best_passive_on_plant(&plant, entries, 1e-9).map(|(z, _)| design(z));
    }
    let mut amp = [wave.drag.initial_velocity_m_s; 2];
    let mut out = None;
    for _ in 0..30 {
        *solves += 1;
        let plant = Plant::new(&system, wave.amplitude_m, scale * amp[0], scale * amp[1])?;
        // Where the limits cannot be met at these dampers, follow the
        // unconstrained passive optimum's motion (the set may open up).
        let found = best_passive_on_plant(&plant, entries, 1e-9);
        let z = match found {
            Some((z, _)) => z,
            None => best_passive_on_plant(&plant, &[], 1e-9)?.0,
        };
        out = found.map(|(z, _)| design(z));
        let dl = plant.v0 / (Complex::new(1.0, 0.0) + plant.g * z);
        let u = plant.u0 + plant.w * (-z * dl);
        let got = [u[0].norm(), u[1].norm()];
        let done = (0..2).all(|i| (got[i] - amp[i]).abs() <= 1e-6 * amp[i].max(got[i]));
        if done {
            break;
        }
        for i in 0..2 {
            amp[i] = (0.5 * (amp[i] + got[i])).max(1e-300);
        }
    }
    out
}

/// The constrained passive optimum, global over L (SPEC 9.5): at each of
/// the reactive scan's lengths the exact best passive design of the
/// frozen-drag plant ([`seed_at_length`]), evaluated on the full model; the
/// best `passive_candidates` local maxima of that scan refined over L by
/// golden section between their neighbours, then over (K, B, L) by the
/// penalised Nelder-Mead of [`passive_unchecked`]. The better of the
/// refinement and its feasible seed is returned. When no scanned length
/// admits a feasible design, the search starts from `fallback_starts`
/// instead (it then reports the least-violating design it finds).
/// Inputs are assumed validated; `fallback_starts` must not be empty.
#[allow(clippy::too_many_arguments)]
pub(crate) fn passive_global(
    buoy: &Buoy,
    hydro: &HydroCoefficients,
    wave: &WaveCase,
    tether: Tether,
    limits: &Limits,
    fallback_starts: &[PtoSettings],
    power_scale_w: f64,
    settings: &ConstrainedSettings,
) -> PassiveOptimum {
    let entries = limits.entries(buoy);
    let (lo, hi) = tether.range_m();
    let lengths = if tether.is_free() {
        scan_lengths(lo, hi, settings.tether_scan_points, None)
    } else {
        vec![lo]
    };
    let (mut evaluations, mut solves) = (0usize, 0usize);
    // The feasible power at L (-inf where no passive design meets the
    // limits) and its design.
    let mut at = |l: f64| -> Option<(f64, PtoSettings, Eval, f64)> {
        let pto = seed_at_length(buoy, hydro, wave, &entries, l, &mut solves)?;
        evaluations += 1;
        let e = evaluate(buoy, hydro, wave, &pto, &entries)?;
        let viol = max_violation(&entries, &e.values);
        (viol <= settings.feasibility_tol).then_some((e.power_w, pto, e, viol))
    };
    let power =
        |r: &Option<(f64, PtoSettings, Eval, f64)>| r.as_ref().map_or(f64::NEG_INFINITY, |x| x.0);
    let scan: Vec<_> = lengths.iter().map(|&l| at(l)).collect();
    let n = scan.len();
    let mut peaks: Vec<usize> = (0..n)
        .filter(|&i| {
            let p = power(&scan[i]);
            p.is_finite()
                && (i == 0 || p >= power(&scan[i - 1]))
                && (i + 1 == n || p >= power(&scan[i + 1]))
        })
        .collect();
    peaks.sort_by(|&a, &b| power(&scan[b]).total_cmp(&power(&scan[a])));
    peaks.truncate(settings.passive_candidates.max(1));
    let mut seeds = Vec::new();
    for &i in &peaks {
        let mut best = scan[i].clone();
        if n > 1 {
            // Golden section between the neighbouring scan lengths, keeping
            // the best length evaluated (the power may drop off a cliff
            // where the limits stop being met).
            let bracket = (lengths[i.saturating_sub(1)], lengths[(i + 1).min(n - 1)]);
            let r = golden_max(bracket, settings.tether_refine_iterations, &mut at, power);
            if power(&r) > power(&best) {
                best = r;
            }
        }
        seeds.extend(best);
    }
    seeds.sort_by(|a, b| b.0.total_cmp(&a.0));
    let starts: Vec<PtoSettings> = if seeds.is_empty() {
        fallback_starts.to_vec()
    } else {
        seeds.iter().map(|s| s.1).collect()
    };
    let mut opt = passive_unchecked(
        buoy,
        hydro,
        wave,
        tether,
        limits,
        &starts,
        power_scale_w,
        false,
        settings,
    );
    evaluations += opt.evaluations;
    if let Some((p, pto, e, viol)) = seeds.into_iter().next() {
        if !opt.feasible || p > opt.power_w {
            let (status, note) = (opt.status, opt.note.take());
            opt = optimum_from(pto, e, viol, &entries, 0, status, note, settings);
        }
    }
    opt.evaluations = evaluations;
    opt.length_solves = solves;
    opt
}
