use super::*;
use crate::buoy::{Buoy, BuoySpec};
use crate::drag::{DragSettings, DragStatus};
use crate::environment::Environment;
use crate::hydro::table::HydroTable;
use crate::hydro::{HydroCoefficients, HydroSource};
use crate::power::DepthFactor;
use crate::response::{drag_fixed_point, solve_response, LinearSystem, PtoSettings};
use crate::DragModel;

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn hydro_at(omegas: &[f64]) -> Vec<HydroCoefficients> {
    let t = HydroTable::paper_panel();
    omegas.iter().map(|&w| t.coefficients(w).unwrap()).collect()
}

const PTO: PtoSettings = PtoSettings {
    stiffness_n_m: 3.0e5,
    damping_n_s_m: 2.0e5,
    tether_length_m: 17.0,
};

fn pm(hs: f64, tp: f64) -> Spectrum {
    Spectrum::Parametric(
        ParametricSpectrum::new(SpectrumShape::PiersonMoskowitz, hs, tp, PeriodKind::Peak).unwrap(),
    )
}

fn jonswap(hs: f64, tp: f64, gamma: f64) -> Spectrum {
    Spectrum::Parametric(
        ParametricSpectrum::new(SpectrumShape::Jonswap { gamma }, hs, tp, PeriodKind::Peak)
            .unwrap(),
    )
}

fn discrete_variance(s: &Spectrum, grid: &FrequencyGrid) -> f64 {
    discretise(s, grid, Normalisation::AsIs)
        .unwrap()
        .raw_variance_m2
}

#[test]
fn analytic_pm_spectrum_integrates_to_hs2_over_16() {
    let (hs, tp) = (2.5, 9.0);
    let s = pm(hs, tp);
    let m0 = hs * hs / 16.0;
    let wp = 2.0 * std::f64::consts::PI / tp;
    // The quadrature normaliser of gamma = 1 is the analytic 1.
    let c = SpectrumShape::Jonswap { gamma: 1.0 }.normaliser();
    assert!((c - 1.0).abs() < 1e-12, "C(1) = {c}");
    // Midpoint rule against the exact band integral
    // m0 [exp(-5/4 (wp/b)^4) - exp(-5/4 (wp/a)^4)].
    let (a, b) = (0.3 * wp, 8.0 * wp);
    let band = m0 * ((-1.25 * (wp / b).powi(4)).exp() - (-1.25 * (wp / a).powi(4)).exp());
    for (n, tol) in [(200usize, 1e-8), (800, 1e-9)] {
        let grid = FrequencyGrid::uniform(a, b, n).unwrap();
        let got = discrete_variance(&s, &grid);
        let err = (got - band).abs() / band;
        eprintln!(
            "PM N={n}: midpoint error vs exact band {err:.3e}, vs Hs^2/16 {:.3e}",
            (got - m0).abs() / m0
        );
        assert!(err < tol, "N={n}: {err}");
        // Against Hs^2/16: the tail above b (1 - exp(-5/4 / 8^4) = 3.05e-4 of m0) dominates.
        assert!(((got - m0).abs() / m0 - 3.05e-4).abs() < 1e-6);
    }
    // Normalised: exact.
    let grid = FrequencyGrid::uniform(a, b, 50).unwrap();
    let d = discretise(&s, &grid, Normalisation::Variance).unwrap();
    let v: f64 = d
        .components
        .iter()
        .map(|c| 0.5 * c.amplitude_m.powi(2))
        .sum();
    assert!((v - m0).abs() < 1e-14 * m0);
    assert!((d.hs_m() - hs).abs() < 1e-12);
}

#[test]
fn analytic_jonswap_spectrum_integrates_to_hs2_over_16() {
    for gamma in [1.0, 3.3, 7.0] {
        let (hs, tp) = (1.5, 11.0);
        let s = jonswap(hs, tp, gamma);
        let m0 = hs * hs / 16.0;
        // Auto grid leaving 1e-4 of the variance in the tails.
        let grid = FrequencyGrid::auto(&s, 1500, 1e-4).unwrap();
        let got = discrete_variance(&s, &grid);
        let err = (got - m0).abs() / m0;
        eprintln!("JONSWAP gamma={gamma} N=1500 tail 1e-4: |sum S dw / (Hs^2/16) - 1| = {err:.3e}");
        assert!(err < 1.5e-4, "gamma={gamma}: {err}");
        // The tail frequencies really leave 1e-4 / 2 on each side.
        let (lo, hi) = s.tail_frequencies_rad_s(1e-4).unwrap();
        assert!((s.cumulative_fraction(lo) - 5e-5).abs() < 1e-8);
        assert!((s.cumulative_fraction(hi) - (1.0 - 5e-5)).abs() < 1e-8);
    }
}

#[test]
fn analytic_te_over_tp_ratios() {
    let q = SpectrumShape::Jonswap { gamma: 1.0 }.te_over_tp();
    assert!((q - PM_TE_OVER_TP).abs() < 1e-12, "{q}");
    for gamma in [2.0f64, 3.3, 5.0] {
        let q = SpectrumShape::Jonswap { gamma }.te_over_tp();
        let dnv = 0.8255 + 0.03852 * gamma - 0.005537 * gamma.powi(2) + 0.0003154 * gamma.powi(3);
        assert!(
            (q / dnv - 1.0).abs() < 2e-3,
            "gamma={gamma}: {q} vs DNV {dnv}"
        );
    }
    // Te given: the spectrum's Te recomputed from its moments by the midpoint sum.
    let p = ParametricSpectrum::new(
        SpectrumShape::Jonswap { gamma: 3.3 },
        2.0,
        8.0,
        PeriodKind::Energy,
    )
    .unwrap();
    let s = Spectrum::Parametric(p);
    let grid = FrequencyGrid::auto(&s, 4000, 1e-7).unwrap();
    let (mut m0, mut mm1) = (0.0, 0.0);
    for (&w, &d) in grid.centres_rad_s().iter().zip(grid.widths_rad_s()) {
        m0 += s.density_m2_s_rad(w) * d;
        mm1 += s.density_m2_s_rad(w) * d / w;
    }
    let te = 2.0 * std::f64::consts::PI * mm1 / m0;
    assert!((te - 8.0).abs() < 1e-3, "Te = {te}");
}

#[test]
fn analytic_table_spectrum_interpolates_and_integrates() {
    let t = TableSpectrum::new(vec![0.5, 1.0, 1.5], vec![0.0, 2.0, 1.0]).unwrap();
    let s = Spectrum::Table(t.clone());
    assert!((s.density_m2_s_rad(0.75) - 1.0).abs() < 1e-15);
    assert!((s.density_m2_s_rad(1.25) - 1.5).abs() < 1e-15);
    assert!(s.density_m2_s_rad(0.4).abs() < 1e-300 && s.density_m2_s_rad(1.6).abs() < 1e-300);
    // Trapezoids: 0.5 * 2 * 0.5 + 0.5 * 3 * 0.5 = 1.25.
    assert!((t.variance_m2() - 1.25).abs() < 1e-15);
    assert!((s.peak_rad_s() - 1.0).abs() < 1e-15);
    assert!((s.cumulative_fraction(1.0) - 0.4).abs() < 1e-14);
    assert!(TableSpectrum::new(vec![1.0, 0.5], vec![1.0, 1.0]).is_err());
    assert!(TableSpectrum::new(vec![0.5, 1.0], vec![0.0, 0.0]).is_err());
    assert!(TableSpectrum::new(vec![0.5, 1.0], vec![-1.0, 1.0]).is_err());
}

#[test]
fn analytic_table_inverse_moment_is_exact_for_the_piecewise_linear_s() {
    // S = 0 -> 2 on [0.5, 1], 2 -> 1 on [1, 1.5]: per segment S = a + b w,
    // integral of S / w = a ln(w1 / w0) + b (w1 - w0).
    let t = TableSpectrum::new(vec![0.5, 1.0, 1.5], vec![0.0, 2.0, 1.0]).unwrap();
    let want = (-2.0 * 2.0_f64.ln() + 4.0 * 0.5) + (4.0 * 1.5_f64.ln() - 2.0 * 0.5);
    assert!((t.inverse_moment_m2_s_rad() - want).abs() < 1e-14);
    let te = 2.0 * std::f64::consts::PI * want / 1.25;
    assert!((t.energy_period_s() - te).abs() < 1e-13);
    // From omega = 0: S = b omega integrates without a log; S(0) > 0 diverges.
    let origin = TableSpectrum::new(vec![0.0, 1.0], vec![0.0, 2.0]).unwrap();
    assert!((origin.inverse_moment_m2_s_rad() - 2.0).abs() < 1e-15);
    let diverging = TableSpectrum::new(vec![0.0, 1.0], vec![1.0, 2.0]).unwrap();
    assert!(diverging.energy_period_s().is_infinite());
    // A fine tabulation of a JONSWAP spectrum gives its Te (to 20 rad/s:
    // the omega^-5 tail beyond holds 1.2e-6 of m0).
    let j = jonswap(2.0, 10.0, 3.3);
    let w: Vec<f64> = (1..=20_000).map(|i| 0.001 * i as f64).collect();
    let s: Vec<f64> = w.iter().map(|&w| j.density_m2_s_rad(w)).collect();
    let table = TableSpectrum::new(w, s).unwrap();
    let Spectrum::Parametric(p) = &j else {
        unreachable!()
    };
    let te = p.tp_s * p.shape.te_over_tp();
    assert!(
        (table.energy_period_s() / te - 1.0).abs() < 1e-4,
        "{}",
        table.energy_period_s()
    );
}

/// A single-bin sea of variance m0 at omega0: a triangle table of base
/// `width` and one bin of that width centred on the apex.
fn single_bin(omega0: f64, hs: f64) -> (DiscreteSea, f64) {
    let width = 0.01;
    let m0 = hs * hs / 16.0;
    let peak = m0 / (0.5 * 2.0 * width);
    let t = TableSpectrum::new(
        vec![omega0 - width, omega0, omega0 + width],
        vec![0.0, peak, 0.0],
    )
    .unwrap();
    // One bin of width `width` at the apex: S(omega0) width = m0.
    let grid = FrequencyGrid::from_bins(vec![omega0], vec![width]).unwrap();
    let sea = discretise(&Spectrum::Table(t), &grid, Normalisation::AsIs).unwrap();
    assert!((sea.variance_ratio() - 1.0).abs() < 1e-12);
    (sea, hs / (2.0 * std::f64::consts::SQRT_2))
}

#[test]
fn analytic_single_bin_sea_is_the_regular_wave_without_drag() {
    let b = spamd();
    for omega in [0.4, 0.6, 0.9, 1.3] {
        let (sea, a) = single_bin(omega, 1.7);
        assert!((sea.components[0].amplitude_m - a).abs() < 1e-14);
        let h = hydro_at(&[omega]);
        let off = SeaDragSettings::with_model(SeaDragModel::Off);
        let r = solve_sea_response(&b, &h, &sea, &PTO, &off, DepthFactor::GroupVelocity).unwrap();
        let reg = solve_response(
            &b,
            &h[0],
            &PTO,
            a,
            &DragSettings::with_model(DragModel::Off),
        )
        .unwrap();
        let rel = (r.mean_power_w / reg.power.total_w - 1.0).abs();
        assert!(rel < 1e-12, "omega={omega}: {rel}");
        // Variances of one component: sigma^2 = |X|^2 / 2, so 4 sigma = 2 sqrt(2) |X|.
        let s = 2.0 * std::f64::consts::SQRT_2;
        assert!((r.heave_significant_m / (s * reg.displacement[1].norm()) - 1.0).abs() < 1e-12);
        assert!((r.stroke_significant_m / (s * reg.tether_extension_m.norm()) - 1.0).abs() < 1e-12);
        // J of one component is the regular-wave flux.
        let flux = crate::power::WaveEnergyFlux::new(
            1025.0,
            9.81,
            omega,
            h[0].wavenumber_rad_m,
            b.spec.water_depth.metres(),
            a,
            DepthFactor::GroupVelocity,
        );
        assert!((r.incident_power_w_m / flux.power_per_metre_w_m - 1.0).abs() < 1e-12);
        assert!((r.rcw - flux.rcw(reg.power.total_w, 5.0)).abs() < 1e-12);
    }
}

#[test]
fn analytic_single_bin_stochastic_drag_is_regular_drag_with_factor_two_over_sqrt_pi() {
    let b = spamd();
    let c_stochastic = 2.0 / std::f64::consts::PI.sqrt();
    assert!((STOCHASTIC_DRAG_FACTOR / std::f64::consts::SQRT_2 - c_stochastic).abs() < 1e-15);
    for omega in [0.45, 0.7, 1.1] {
        let (sea, a) = single_bin(omega, 2.0);
        let h = hydro_at(&[omega]);
        let r = solve_sea_response(
            &b,
            &h,
            &sea,
            &PTO,
            &SeaDragSettings {
                rel_tol: 1e-12,
                ..SeaDragSettings::default()
            },
            DepthFactor::GroupVelocity,
        )
        .unwrap();
        assert_eq!(r.drag.status, DragStatus::Converged);
        let sys = LinearSystem::new(&b, &h[0], &PTO, a);
        let tight = DragSettings {
            rel_tol: 1e-13,
            max_iterations: 5000,
            ..DragSettings::default()
        };
        let power = |c: f64| {
            let (u, o) = drag_fixed_point(&sys, c, &tight).unwrap();
            let jl = u[1] + b.pitch_lever_m() * u[2];
            (0.5 * PTO.damping_n_s_m * jl.norm_sqr(), o)
        };
        let (p_equiv, o_equiv) = power(c_stochastic);
        let (p_amp, o_amp) = power(DragModel::Amplitude.factor());
        let (p_lor, _) = power(DragModel::Lorentz.factor());
        let rel = (r.mean_power_w / p_equiv - 1.0).abs();
        eprintln!(
            "omega={omega}: P_sea={:.6e} P_reg(c=2/sqrt(pi))={p_equiv:.6e} P_amplitude={p_amp:.6e} P_lorentz={p_lor:.6e} rel={rel:.2e}",
            r.mean_power_w
        );
        // The sea with stochastic drag is exactly the regular wave with c = 2/sqrt(pi).
        assert!(rel < 1e-8, "omega={omega}: {rel}");
        assert!((r.drag.damping_heave_n_s_m / o_equiv.damping_heave_n_s_m - 1.0).abs() < 1e-8);
        // The difference from the paper's regular-wave linearisation is the
        // factor alone: the same damper law with c = 1 (amplitude) or
        // 8/(3 pi) (Lorentz) instead of 2/sqrt(pi) gives the regular powers,
        // and b_sea / b_amplitude = (2/sqrt(pi)) |U_sea| / |U_amplitude|.
        let u_ratio = r.drag.damping_heave_n_s_m
            / (c_stochastic * sys.drag_scale_kg_m)
            / (o_amp.damping_heave_n_s_m / sys.drag_scale_kg_m);
        let ratio = r.drag.damping_heave_n_s_m / o_amp.damping_heave_n_s_m;
        assert!((ratio / (c_stochastic * u_ratio) - 1.0).abs() < 1e-12);
        assert!(
            (r.mean_power_w / p_amp - 1.0).abs() > 1e-6,
            "drag matters here"
        );
        assert!((p_lor / p_amp - 1.0).abs() > 1e-7, "drag matters here");
    }
}

#[test]
fn xval_narrow_jonswap_approaches_the_regular_wave() {
    let b = spamd();
    let (hs, tp) = (1.0, 2.0 * std::f64::consts::PI / 0.6);
    let s = jonswap(hs, tp, 1e4);
    let grid = FrequencyGrid::uniform(0.45, 0.75, 600).unwrap();
    let sea = discretise(&s, &grid, Normalisation::Variance).unwrap();
    let h = hydro_at(&sea.omegas_rad_s());
    let off = SeaDragSettings::with_model(SeaDragModel::Off);
    let r = solve_sea_response(&b, &h, &sea, &PTO, &off, DepthFactor::GroupVelocity).unwrap();
    let a = hs / (2.0 * std::f64::consts::SQRT_2);
    let h0 = HydroTable::paper_panel().coefficients(0.6).unwrap();
    let reg = solve_response(&b, &h0, &PTO, a, &DragSettings::with_model(DragModel::Off)).unwrap();
    let rel = (r.mean_power_w / reg.power.total_w - 1.0).abs();
    eprintln!("JONSWAP gamma=1e4 vs regular wave at omega_p: rel diff {rel:.3e}");
    // JONSWAP's width is set by sigma (0.07 / 0.09 omega_p), not by gamma, so
    // it cannot shrink to a line: near the heave resonance of this PTO the
    // power per unit variance varies by several % across +-0.05 rad/s.
    assert!(rel < 0.06, "{rel}");
    // A table spectrum that does shrink converges to the regular wave
    // (second order in its width).
    let mut prev = f64::INFINITY;
    for width in [0.02, 0.005, 0.00125] {
        let m0 = hs * hs / 16.0;
        let t = TableSpectrum::new(
            vec![0.6 - width, 0.6, 0.6 + width],
            vec![0.0, m0 / width, 0.0],
        )
        .unwrap();
        let grid = FrequencyGrid::uniform(0.6 - width, 0.6 + width, 40).unwrap();
        let sea = discretise(&Spectrum::Table(t), &grid, Normalisation::Variance).unwrap();
        let h = hydro_at(&sea.omegas_rad_s());
        let r = solve_sea_response(&b, &h, &sea, &PTO, &off, DepthFactor::GroupVelocity).unwrap();
        let rel = (r.mean_power_w / reg.power.total_w - 1.0).abs();
        eprintln!("triangle table half-width {width}: rel diff {rel:.3e}");
        assert!(rel < prev / 8.0 || rel < 1e-6, "{width}: {rel} vs {prev}");
        prev = rel;
    }
    assert!(prev < 1e-4, "{prev}");
}

#[test]
fn xval_mean_power_converges_with_the_frequency_grid() {
    let b = spamd();
    let s = jonswap(2.0, 10.0, 3.3);
    let mut last: Option<(usize, f64)> = None;
    for n in [48usize, 96, 192] {
        let grid = FrequencyGrid::uniform(0.3, 2.0, n).unwrap();
        let sea = discretise(&s, &grid, Normalisation::AsIs).unwrap();
        let h = hydro_at(&sea.omegas_rad_s());
        let r = solve_sea_response(
            &b,
            &h,
            &sea,
            &PTO,
            &SeaDragSettings::default(),
            DepthFactor::GroupVelocity,
        )
        .unwrap();
        assert_eq!(r.drag.status, DragStatus::Converged);
        if let Some((m, p)) = last {
            let rel: f64 = (r.mean_power_w / p - 1.0_f64).abs();
            eprintln!(
                "grid N={m} vs N={n}: mean power rel diff {rel:.3e} (P = {:.4e} W)",
                r.mean_power_w
            );
            if n == 192 {
                assert!(rel < 2e-3, "N={m} vs {n}: {rel}");
            }
        }
        last = Some((n, r.mean_power_w));
    }
}

#[test]
fn analytic_power_scales_with_hs_squared_without_drag() {
    let b = spamd();
    let grid = FrequencyGrid::uniform(0.3, 2.0, 40).unwrap();
    let sea = discretise(&pm(1.0, 8.0), &grid, Normalisation::AsIs).unwrap();
    let h = hydro_at(&sea.omegas_rad_s());
    let off = SeaDragSettings::with_model(SeaDragModel::Off);
    let r1 = solve_sea_response(&b, &h, &sea, &PTO, &off, DepthFactor::GroupVelocity).unwrap();
    for f in [0.5, 2.0, 3.7] {
        let r = solve_sea_response(
            &b,
            &h,
            &sea.scaled(f),
            &PTO,
            &off,
            DepthFactor::GroupVelocity,
        )
        .unwrap();
        assert!((r.mean_power_w / (f * f * r1.mean_power_w) - 1.0).abs() < 1e-12);
        assert!((r.rcw / r1.rcw - 1.0).abs() < 1e-12);
        assert!((r.stroke_significant_m / (f * r1.stroke_significant_m) - 1.0).abs() < 1e-12);
    }
    // Parametric spectra scale exactly too.
    let sea2 = discretise(&pm(2.0, 8.0), &grid, Normalisation::AsIs).unwrap();
    let r2 = solve_sea_response(&b, &h, &sea2, &PTO, &off, DepthFactor::GroupVelocity).unwrap();
    assert!((r2.mean_power_w / (4.0 * r1.mean_power_w) - 1.0).abs() < 1e-12);
}

#[test]
fn analytic_shared_dampers_satisfy_the_stochastic_fixed_point() {
    let b = spamd();
    let grid = FrequencyGrid::uniform(0.3, 2.0, 40).unwrap();
    let sea = discretise(&jonswap(3.0, 9.0, 3.3), &grid, Normalisation::AsIs).unwrap();
    let h = hydro_at(&sea.omegas_rad_s());
    let d = SeaDragSettings::default();
    let r = solve_sea_response(&b, &h, &sea, &PTO, &d, DepthFactor::GroupVelocity).unwrap();
    assert_eq!(r.drag.status, DragStatus::Converged);
    let c = STOCHASTIC_DRAG_FACTOR * 0.5 * 1025.0 * 0.18 * std::f64::consts::PI * 25.0;
    assert!((r.drag.damping_surge_n_s_m / (c * r.surge_rms_velocity_m_s) - 1.0).abs() < 1e-7);
    assert!((r.drag.damping_heave_n_s_m / (c * r.heave_rms_velocity_m_s) - 1.0).abs() < 1e-7);
    eprintln!(
        "spectral drag fixed point: {} iterations",
        r.drag.iterations
    );
    assert!(r.drag.iterations < 30, "{}", r.drag.iterations);
    // The power split sums to the total and the components to the mean.
    let p = &r.power;
    assert!((p.heave_w + p.pitch_w + p.cross_w - p.total_w).abs() < 1e-9 * p.total_w);
    let sum: f64 = r.component_power_w.iter().sum();
    assert!((sum - r.mean_power_w).abs() < 1e-9 * r.mean_power_w);
    // A one-iteration cap is a status, not an error.
    let capped = SeaDragSettings {
        max_iterations: 1,
        ..d
    };
    let r = solve_sea_response(&b, &h, &sea, &PTO, &capped, DepthFactor::GroupVelocity).unwrap();
    assert_eq!(r.drag.status, DragStatus::NotConverged);
}

#[test]
fn rejects_bad_sea_input() {
    assert!(
        ParametricSpectrum::new(SpectrumShape::PiersonMoskowitz, 0.0, 8.0, PeriodKind::Peak)
            .is_err()
    );
    assert!(
        ParametricSpectrum::new(SpectrumShape::PiersonMoskowitz, 1.0, -8.0, PeriodKind::Peak)
            .is_err()
    );
    assert!(ParametricSpectrum::new(
        SpectrumShape::Jonswap { gamma: 0.5 },
        1.0,
        8.0,
        PeriodKind::Peak
    )
    .is_err());
    assert!(FrequencyGrid::from_centres(&[0.5, 0.4]).is_err());
    let grid = FrequencyGrid::uniform(5.0, 6.0, 4).unwrap();
    let t = TableSpectrum::new(vec![0.5, 1.0], vec![1.0, 1.0]).unwrap();
    assert!(discretise(&Spectrum::Table(t), &grid, Normalisation::AsIs).is_err());
    let b = spamd();
    let grid = FrequencyGrid::uniform(0.5, 1.0, 4).unwrap();
    let sea = discretise(&pm(1.0, 8.0), &grid, Normalisation::AsIs).unwrap();
    let h = hydro_at(&[0.5, 0.6, 0.7]);
    assert!(solve_sea_response(
        &b,
        &h,
        &sea,
        &PTO,
        &SeaDragSettings::default(),
        DepthFactor::GroupVelocity
    )
    .is_err());
}

#[test]
fn analytic_annual_energy_weights_caps_and_normalises() {
    let diagram = ScatterDiagram::new(
        vec![1.0, 2.0],
        vec![8.0, 10.0],
        &[vec![1000.0, 3000.0], vec![0.0, 4766.0]],
    )
    .unwrap();
    let total: f64 = diagram.probability.iter().flatten().sum();
    assert!((total - 1.0).abs() < 1e-15);
    let m = vec![vec![Some(1e5), Some(2e5)], vec![Some(5e5), Some(9e5)]];
    let e = annual_energy(&m, &diagram, None);
    // Hours: 1000 * 0.1 MW + 3000 * 0.2 MW + 4766 * 0.9 MW = 100 + 600 + 4289.4 MWh.
    let expected = 100.0 + 600.0 + 4289.4;
    assert!(
        (e.annual_energy_mwh - expected).abs() < 1e-9,
        "{}",
        e.annual_energy_mwh
    );
    let c = annual_energy(&m, &diagram, Some(5e5));
    let capped = 100.0 + 600.0 + 4766.0 * 0.5;
    assert!((c.annual_energy_mwh - capped).abs() < 1e-9);
    assert!((c.capacity_factor.unwrap() - capped / (0.5 * HOURS_PER_YEAR)).abs() < 1e-12);
    assert!(c.uncapped_mean_power_w > c.mean_power_w);
    let missing = vec![vec![None, Some(2e5)], vec![Some(5e5), Some(9e5)]];
    let e = annual_energy(&missing, &diagram, None);
    assert!((e.covered_probability - (1.0 - 1000.0 / HOURS_PER_YEAR)).abs() < 1e-12);
}

#[test]
fn rejects_bad_scatter_diagrams() {
    assert!(ScatterDiagram::new(vec![1.0], vec![8.0], &[vec![0.0]]).is_err());
    assert!(ScatterDiagram::new(vec![1.0], vec![8.0], &[vec![-1.0]]).is_err());
    assert!(ScatterDiagram::new(vec![1.0, 2.0], vec![8.0], &[vec![1.0]]).is_err());
    assert!(ScatterDiagram::new(vec![1.0], vec![8.0, 9.0], &[vec![1.0]]).is_err());
}
