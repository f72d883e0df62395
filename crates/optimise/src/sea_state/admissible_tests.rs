//! The sea-state optimum under statistical limits, checked against an
//! independent recomputation of its statistics from the regular-wave
//! responses of its own design.

use spamd_model::hydro::multipole::{Multipole, MultipoleSettings};
use spamd_model::limits::{bed_gap_m, Limits, SeaStatistic};
use spamd_model::response::LinearSystem;
use spamd_model::sea::{
    ParametricSpectrum, PeriodKind, SeaDragModel, SeaDragSettings, SpectralQuadrature, Spectrum,
    SpectrumShape,
};
use spamd_model::{Buoy, BuoySpec, Complex, DepthFactor, Environment};

use super::{optimise_sea_state_converged, SeaLimits, SeaStateSettings, SpectralSea};
use crate::passive::Problem;

/// The statistic of a Gaussian process from its component phasors, written
/// out here rather than taken from the model: sigma^2 = sum 1/2 |q|^2,
/// sigma_dot^2 = sum 1/2 omega^2 |q|^2, most probable maximum in T seconds
/// sigma sqrt(2 ln(T / Tz)) (at least 2 up-crossings), significant 2 sigma.
fn statistic(q: &[(f64, Complex)], s: SeaStatistic) -> f64 {
    let m0: f64 = q.iter().map(|(_, z)| 0.5 * z.norm_sqr()).sum();
    let m2: f64 = q.iter().map(|(w, z)| 0.5 * w * w * z.norm_sqr()).sum();
    match s {
        SeaStatistic::Significant => 2.0 * m0.sqrt(),
        SeaStatistic::MostProbableMaximum { duration_s } => {
            let tz = 2.0 * std::f64::consts::PI * (m0 / m2).sqrt();
            m0.sqrt() * (2.0 * (duration_s / tz).max(2.0).ln()).sqrt()
        }
    }
}

#[test]
fn prop_sea_state_optimum_meets_its_limits_recomputed_from_regular_waves() {
    let env = Environment::default();
    let buoys = [
        Buoy::new(BuoySpec::paper_spamd(), env).unwrap(),
        Buoy::new(BuoySpec::paper_spamd().generic(), env).unwrap(),
    ];
    let mpm = SeaStatistic::MostProbableMaximum {
        duration_s: 10800.0,
    };
    // (Hs, Tp, drag, statistic, stroke limit)
    let cases = [
        (2.0, 10.0, SeaDragModel::Stochastic, mpm, None),
        (1.0, 7.0, SeaDragModel::Off, mpm, None),
        (3.0, 12.0, SeaDragModel::Stochastic, mpm, Some(2.0)),
        (
            2.5,
            8.0,
            SeaDragModel::Off,
            SeaStatistic::Significant,
            Some(1.0),
        ),
        (
            4.0,
            9.0,
            SeaDragModel::Stochastic,
            SeaStatistic::Significant,
            None,
        ),
    ];
    let mut checked = 0;
    let mut worst = 0.0f64;
    for buoy in &buoys {
        let source =
            Multipole::new(buoy.spec.geometry(), env, MultipoleSettings::default()).unwrap();
        for &(hs, tp, drag, stat, stroke) in &cases {
            let spectrum = Spectrum::Parametric(
                ParametricSpectrum::new(
                    SpectrumShape::Jonswap { gamma: 3.3 },
                    hs,
                    tp,
                    PeriodKind::Peak,
                )
                .unwrap(),
            );
            let limits = SeaLimits {
                limits: Limits {
                    max_stroke_m: stroke,
                    ..Limits::admissible()
                },
                statistic: stat,
            };
            let drag = SeaDragSettings::with_model(drag);
            let c = optimise_sea_state_converged(
                buoy,
                SpectralSea {
                    spectrum: &spectrum,
                    source: &source,
                    range_rad_s: None,
                    quadrature: &SpectralQuadrature::default(),
                },
                &drag,
                DepthFactor::GroupVelocity,
                &Problem::paper(buoy),
                &SeaStateSettings::default(),
                &limits,
            )
            .unwrap();
            let o = &c.optimum;
            assert!(
                o.admissibility.admissible,
                "Hs {hs} Tp {tp}: {:?}",
                o.admissibility
            );
            // Recompute every limited quantity from the regular-wave
            // response of each component at the optimum's shared dampers.
            let pto = o.optimum.pto;
            let (bx, bz) = (
                o.optimum.response.drag.damping_surge_n_s_m,
                o.optimum.response.drag.damping_heave_n_s_m,
            );
            let lever = buoy.pitch_lever_m();
            let mut surface = Vec::new();
            let mut heave = Vec::new();
            let mut stroke_q = Vec::new();
            let mut force = Vec::new();
            for (h, comp) in c.hydro.iter().zip(&c.sea.components) {
                let w = comp.omega_rad_s;
                let sys = LinearSystem::new(buoy, h, &pto, comp.amplitude_m);
                let u = sys.velocity(bx, bz).unwrap();
                let x = u.map(|v| v / Complex::new(0.0, w));
                let dl = x[1] + x[2] * lever;
                surface.push((w, x[1] - comp.amplitude_m));
                heave.push((w, x[1]));
                stroke_q.push((w, dl));
                force.push((
                    w,
                    dl * pto.stiffness_n_m + dl * Complex::new(0.0, w) * pto.damping_n_s_m,
                ));
            }
            let mut bounds = vec![
                (statistic(&surface, stat), buoy.spec.submergence_m),
                (statistic(&heave, stat), bed_gap_m(buoy).unwrap()),
                (statistic(&force, stat), buoy.pretension_n),
            ];
            if let Some(s) = stroke {
                bounds.push((statistic(&stroke_q, stat), s));
            }
            for (value, limit) in bounds {
                worst = worst.max(value / limit);
                assert!(
                    value <= limit * (1.0 + 1e-3),
                    "Hs {hs} Tp {tp}: {value} > {limit}"
                );
                checked += 1;
            }
        }
    }
    println!("{checked} sea-state limit statistics recomputed; worst value / limit {worst:.6}");
    assert_eq!(checked, 2 * (3 * 5 + 2));
}
