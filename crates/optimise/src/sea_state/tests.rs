use super::*;
use spamd_model::sea::{
    discretise, FrequencyGrid, Normalisation, ParametricSpectrum, PeriodKind, SeaDragModel,
    Spectrum, SpectrumShape,
};
use spamd_model::{BuoySpec, DragSettings, Environment, HydroSource, HydroTable};

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn generic() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd().generic(), Environment::default()).unwrap()
}

/// JONSWAP (gamma 3.3) on `n` equal bins over 0.3-2 rad/s with the paper
/// panel table's coefficients (shared by the sea-state unit tests).
pub(crate) fn sea(hs: f64, tp: f64, n: usize) -> (DiscreteSea, Vec<HydroCoefficients>) {
    let s = Spectrum::Parametric(
        ParametricSpectrum::new(
            SpectrumShape::Jonswap { gamma: 3.3 },
            hs,
            tp,
            PeriodKind::Peak,
        )
        .unwrap(),
    );
    on_bins(&s, n)
}

/// `spectrum` on `n` equal bins over 0.3-2 rad/s with the paper panel
/// table's coefficients at their centres.
fn on_bins(spectrum: &Spectrum, n: usize) -> (DiscreteSea, Vec<HydroCoefficients>) {
    let grid = FrequencyGrid::uniform(0.3, 2.0, n).unwrap();
    let d = discretise(spectrum, &grid, Normalisation::AsIs).unwrap();
    let t = HydroTable::paper_panel();
    let h = d
        .omegas_rad_s()
        .iter()
        .map(|&w| t.coefficients(w).unwrap())
        .collect();
    (d, h)
}

#[test]
fn regress_sea_state_optimum_is_a_local_maximum() {
    let b = spamd();
    let (d, h) = sea(2.0, 9.0, 32);
    let drag = SeaDragSettings::default();
    let problem = Problem::paper(&b);
    let t0 = std::time::Instant::now();
    let o = optimise_sea_state(
        &b,
        &h,
        &d,
        &drag,
        DepthFactor::GroupVelocity,
        &problem,
        &SeaStateSettings::default(),
    )
    .unwrap();
    eprintln!(
        "sea-state optimum: {:?} P = {:.4e} W, CWR = {:.4}, {} evaluations, {:?}, {:.0} ms",
        o.pto,
        o.response.mean_power_w,
        o.response.rcw,
        o.evaluations,
        o.status,
        t0.elapsed().as_secs_f64() * 1e3
    );
    assert_eq!(o.response.drag.status, DragStatus::Converged);
    let p0 = o.response.mean_power_w;
    assert!(p0 > 0.0);
    for (dk, db, dl) in [
        (1.05, 1.0, 1.0),
        (0.95, 1.0, 1.0),
        (1.0, 1.05, 1.0),
        (1.0, 0.95, 1.0),
        (1.0, 1.0, 1.02),
        (1.0, 1.0, 0.98),
    ] {
        let pto = PtoSettings {
            stiffness_n_m: o.pto.stiffness_n_m * dk,
            damping_n_s_m: o.pto.damping_n_s_m * db,
            tether_length_m: (o.pto.tether_length_m * dl).clamp(5.0, 45.0),
        };
        let p = solve_sea_response(&b, &h, &d, &pto, &drag, DepthFactor::GroupVelocity)
            .unwrap()
            .mean_power_w;
        assert!(p <= p0 * (1.0 + 1e-7), "{pto:?}: {p} > {p0}");
    }
}

#[test]
fn analytic_optimised_power_matrix_scales_with_hs_squared_without_drag() {
    let b = spamd();
    let off = SeaDragSettings::with_model(SeaDragModel::Off);
    let problem = Problem::paper(&b);
    let mut per_hs2 = Vec::new();
    for hs in [0.5, 1.0, 2.5, 4.0] {
        let (d, h) = sea(hs, 8.0, 24);
        let o = optimise_sea_state(
            &b,
            &h,
            &d,
            &off,
            DepthFactor::GroupVelocity,
            &problem,
            &SeaStateSettings::default(),
        )
        .unwrap();
        per_hs2.push((o.response.mean_power_w / (hs * hs), o.pto));
    }
    for (p, pto) in &per_hs2[1..] {
        let rel = (p / per_hs2[0].0 - 1.0).abs();
        eprintln!("P/Hs^2 residual {rel:.2e}");
        assert!(rel < 1e-9, "{rel}");
        let dk = (pto.stiffness_n_m / per_hs2[0].1.stiffness_n_m - 1.0).abs();
        assert!(dk < 1e-3, "K differs by {dk}");
    }
}

#[test]
fn xval_per_frequency_reference_bounds_one_setting_without_drag() {
    let b = generic();
    let (d, h) = sea(1.5, 10.0, 16);
    let problem = Problem::paper(&b);
    let o = optimise_sea_state(
        &b,
        &h,
        &d,
        &SeaDragSettings::with_model(SeaDragModel::Off),
        DepthFactor::GroupVelocity,
        &problem,
        &SeaStateSettings::default(),
    )
    .unwrap();
    let wave = WaveCase {
        drag: DragSettings::with_model(spamd_model::DragModel::Off),
        ..WaveCase::default()
    };
    let r = per_frequency_optimal(&b, &h, &d, &wave, &problem, &Settings::default()).unwrap();
    eprintln!(
        "per-frequency reference {:.4e} W vs one setting {:.4e} W",
        r.mean_power_w, o.response.mean_power_w
    );
    assert!(r.mean_power_w >= o.response.mean_power_w * (1.0 - 1e-9));
    assert_eq!(r.components.len(), d.components.len());
}

#[test]
fn rejects_bad_sea_state_settings_and_coefficients() {
    let b = spamd();
    let (d, h) = sea(1.0, 8.0, 8);
    let bad = SeaStateSettings {
        tether_scan_points: 1,
        ..SeaStateSettings::default()
    };
    assert!(optimise_sea_state(
        &b,
        &h,
        &d,
        &SeaDragSettings::default(),
        DepthFactor::GroupVelocity,
        &Problem::paper(&b),
        &bad
    )
    .is_err());
    assert!(optimise_sea_state(
        &b,
        &h[1..],
        &d,
        &SeaDragSettings::default(),
        DepthFactor::GroupVelocity,
        &Problem::paper(&b),
        &SeaStateSettings::default()
    )
    .is_err());
}

/// A swell (Hs 1.5 m, Tp 14 s, gamma 5) and a wind sea (Hs 1.5 m, Tp 6 s,
/// gamma 3.3) together, tabulated every 0.005 rad/s and binned on `n` equal
/// bins over 0.3-2 rad/s, with the paper panel table's coefficients.
fn bimodal_sea(n: usize) -> (DiscreteSea, Vec<HydroCoefficients>) {
    let part = |hs, tp, gamma| {
        ParametricSpectrum::new(SpectrumShape::Jonswap { gamma }, hs, tp, PeriodKind::Peak).unwrap()
    };
    let (swell, wind) = (part(1.5, 14.0, 5.0), part(1.5, 6.0, 3.3));
    let w: Vec<f64> = (0..=500).map(|i| 0.2 + 0.005 * i as f64).collect();
    let s: Vec<f64> = w
        .iter()
        .map(|&w| swell.density_m2_s_rad(w) + wind.density_m2_s_rad(w))
        .collect();
    let table = Spectrum::Table(spamd_model::sea::TableSpectrum::new(w, s).unwrap());
    on_bins(&table, n)
}

#[test]
fn prop_bimodal_sea_optimum_beats_a_brute_force_grid() {
    // Seeded at the swell alone, the scan's continuation stayed on the
    // swell-tuned branch (27.4 kW for the generic buoy in this sea) while
    // a setting tuned to the wind sea gives 37.4 kW: the other mode is
    // seeded too (modes.rs).
    let (d, h) = bimodal_sea(48);
    let drag = SeaDragSettings::default();
    for (name, b) in [("generic", generic()), ("spamd", spamd())] {
        let problem = Problem::paper(&b);
        let o = optimise_sea_state(
            &b,
            &h,
            &d,
            &drag,
            DepthFactor::GroupVelocity,
            &problem,
            &SeaStateSettings::default(),
        )
        .unwrap();
        let p0 = o.response.mean_power_w;
        let mut best = (f64::NEG_INFINITY, o.pto);
        for il in 0..9 {
            for ik in 0..24 {
                for ib in 0..16 {
                    let pto = PtoSettings {
                        tether_length_m: 5.0 + 5.0 * il as f64,
                        stiffness_n_m: 1e4 * 10f64.powf(ik as f64 / 8.0),
                        damping_n_s_m: 1e4 * 10f64.powf(ib as f64 / 8.0),
                    };
                    let p = solve_sea_response(&b, &h, &d, &pto, &drag, DepthFactor::GroupVelocity)
                        .unwrap()
                        .mean_power_w;
                    if p > best.0 {
                        best = (p, pto);
                    }
                }
            }
        }
        eprintln!(
            "bimodal sea, {name}: optimum {p0:.1} W at {:?}; best of the grid {:.1} W at {:?}",
            o.pto, best.0, best.1
        );
        assert!(p0 >= best.0 * (1.0 - 1e-9), "{p0} < {}", best.0);
    }
}
