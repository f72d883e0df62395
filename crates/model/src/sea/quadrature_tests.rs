use std::sync::OnceLock;

use super::*;
use crate::buoy::{Buoy, BuoySpec};
use crate::environment::Environment;
use crate::hydro::multipole::{Multipole, MultipoleSettings};
use crate::hydro::{HydroCoefficients, HydroSource};
use crate::power::DepthFactor;
use crate::response::PtoSettings;

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn generic() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd().generic(), Environment::default()).unwrap()
}

fn multipole() -> &'static Multipole {
    static M: OnceLock<Multipole> = OnceLock::new();
    M.get_or_init(|| {
        let b = spamd();
        Multipole::new(b.spec.geometry(), b.env, MultipoleSettings::default()).unwrap()
    })
}

/// The design of the brief: the SPAMD regular-wave optimum at 0.48 rad/s.
const DESIGN: PtoSettings = PtoSettings {
    stiffness_n_m: 127_197.364_515_144_4,
    damping_n_s_m: 75_413.646_919_142_1,
    tether_length_m: 17.593_533_773_671_51,
};

fn jonswap(hs: f64, tp: f64, gamma: f64) -> Spectrum {
    Spectrum::Parametric(
        ParametricSpectrum::new(SpectrumShape::Jonswap { gamma }, hs, tp, PeriodKind::Peak)
            .unwrap(),
    )
}

fn pm(hs: f64, tp: f64) -> Spectrum {
    Spectrum::Parametric(
        ParametricSpectrum::new(SpectrumShape::PiersonMoskowitz, hs, tp, PeriodKind::Peak).unwrap(),
    )
}

fn off() -> SeaDragSettings {
    SeaDragSettings::with_model(SeaDragModel::Off)
}

#[test]
#[ignore]
fn explore() {
    let t0 = std::time::Instant::now();
    let mp = multipole();
    for w in [0.05, 0.3, 1.0, 3.0, 6.0, 8.0, 12.0] {
        let t = std::time::Instant::now();
        let h = mp.coefficients(w).unwrap();
        eprintln!(
            "omega {w}: {:?} in {:?}",
            h.excitation_heave_n_m,
            t.elapsed()
        );
    }
    let s = jonswap(2.0, 10.0, 3.3);
    let b = spamd();
    // 36-bin geometric
    let c: Vec<f64> = (0..36)
        .map(|i| 0.25 * (2.0f64 / 0.25).powf(i as f64 / 35.0))
        .collect();
    let g = FrequencyGrid::from_centres(&c).unwrap();
    let sea = discretise(&s, &g, Normalisation::AsIs).unwrap();
    let h: Vec<HydroCoefficients> = sea
        .omegas_rad_s()
        .iter()
        .map(|&w| mp.coefficients(w).unwrap())
        .collect();
    let r = solve_sea_response(&b, &h, &sea, &DESIGN, &off(), DepthFactor::GroupVelocity).unwrap();
    eprintln!("36 bins: {} W", r.mean_power_w);
    let t = std::time::Instant::now();
    let q = converged_sea_response(
        &b,
        mp,
        &s,
        &DESIGN,
        &off(),
        DepthFactor::GroupVelocity,
        &SpectralQuadrature::default(),
        None,
    )
    .unwrap();
    eprintln!(
        "converged: {} W, err {:.3e} (disc {:.3e}, trunc {:.3e}) n={} it={} {:?} in {:?} span {:?}",
        q.response.mean_power_w,
        q.quadrature_error_rel,
        q.discretisation_error_rel,
        q.truncation_error_rel,
        q.components,
        q.iterations,
        q.status,
        t.elapsed(),
        q.grid.span_rad_s()
    );
    eprintln!("{:?}", q.errors);
    eprintln!("total {:?}", t0.elapsed());
}
