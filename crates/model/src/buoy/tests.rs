use super::*;

fn env() -> Environment {
    Environment::default()
}

fn with_mass(mass: MassDistribution, delta: f64) -> BuoySpec {
    BuoySpec {
        mass,
        weight_to_buoyancy: delta,
        ..BuoySpec::paper_spamd()
    }
}

#[test]
fn analytic_paper_table1_alpha_and_pretension() {
    // Both follow from Table 1 alone: F_pre = (1 - delta) rho V g,
    // sin(alpha) = m2 g x2 / (F_pre r).
    let b = Buoy::new(BuoySpec::paper_spamd(), env()).unwrap();
    assert!(
        (b.alpha_rad.to_degrees() - 22.94).abs() < 0.005,
        "alpha = {}",
        b.alpha_rad.to_degrees()
    );
    assert!(
        (b.pretension_n / 2.632e6 - 1.0).abs() < 5e-4,
        "F_pre = {}",
        b.pretension_n
    );
    let v = 4.0 / 3.0 * std::f64::consts::PI * 125.0;
    assert!((b.mass_kg - 0.5 * 1025.0 * v).abs() < 1e-6);
    assert!((b.offset_mass_kg - 0.5 * b.mass_kg).abs() < 1e-6);
    assert!(
        (b.offset_z_m + 2.25).abs() < 1e-12,
        "prose reading: mass below the centre"
    );
    let iy = 2.0 / 3.0 * b.hull_mass_kg * 25.0 + b.offset_mass_kg * 4.5 * 4.5;
    assert!((b.inertia_kg_m2 - iy).abs() < 1e-6 * iy);
    assert!((b.max_tether_length_m() - (60.0 - 8.0 - 5.0 * b.alpha_rad.cos())).abs() < 1e-12);
}

#[test]
fn analytic_generic_buoy_is_symmetric() {
    let b = Buoy::new(BuoySpec::paper_spamd().generic(), env()).unwrap();
    assert!(b.alpha_rad.abs() < 1e-15 && b.offset_mass_kg.abs() < 1e-15);
    let m = b.mass_matrix();
    assert!(m[(0, 2)].abs() < 1e-12 && m[(1, 2)].abs() < 1e-12);
    assert!((m[(2, 2)] - 2.0 / 3.0 * b.mass_kg * 25.0).abs() < 1e-6);
}

#[test]
fn analytic_stiffness_matches_p18_in_the_paper_reading() {
    // With the mass placed above the centre by explicit body coordinates, the
    // pitch term is F r cos(a) - m2 g r_gy sin(phi) as printed in (P18).
    let phi = 30f64.to_radians();
    let spec = with_mass(
        MassDistribution::Offset {
            mass_ratio: 1.0,
            position: OffsetPosition::Body {
                x_m: 4.5 * phi.cos(),
                z_m: 4.5 * phi.sin(),
            },
        },
        0.5,
    );
    let b = Buoy::new(spec, env()).unwrap();
    let (k, l) = (2.0e5, 20.0);
    let kk = b.stiffness_matrix(k, l);
    let (f, rs, rc) = (
        b.pretension_n,
        5.0 * b.alpha_rad.sin(),
        5.0 * b.alpha_rad.cos(),
    );
    let p18 = f * rc - b.offset_mass_kg * 9.81 * 4.5 * phi.sin() + f * rc * rc / l + k * rs * rs;
    assert!((kk[(2, 2)] - p18).abs() < 1e-9 * p18);
    assert!((kk[(0, 0)] - f / l).abs() < 1e-9 && (kk[(1, 1)] - k).abs() < 1e-9);
    assert!((kk[(0, 2)] + f * rc / l).abs() < 1e-9 * f && (kk[(1, 2)] - k * rs).abs() < 1e-9 * k);
    assert!((kk - kk.transpose()).norm() < 1e-9);
}

fn rejects(spec: BuoySpec, needle: &str) {
    match Buoy::new(spec, env()) {
        Err(e) => assert!(
            e.to_string().contains(needle),
            "{e} should mention {needle}"
        ),
        Ok(_) => panic!("expected rejection mentioning {needle}"),
    }
}

#[test]
fn every_validation_rule_rejects() {
    let p = BuoySpec::paper_spamd();
    rejects(BuoySpec { radius_m: 0.0, ..p }, "radius_m");
    rejects(
        BuoySpec {
            radius_m: f64::NAN,
            ..p
        },
        "radius_m",
    );
    rejects(
        BuoySpec {
            submergence_m: -1.0,
            ..p
        },
        "submergence_m",
    );
    rejects(
        BuoySpec {
            water_depth: WaterDepth::Finite(12.0),
            ..p
        },
        "water_depth_m",
    );
    rejects(
        BuoySpec {
            water_depth: WaterDepth::Finite(f64::INFINITY),
            ..p
        },
        "water_depth_m",
    );
    rejects(
        BuoySpec {
            weight_to_buoyancy: 1.0,
            ..p
        },
        "weight_to_buoyancy",
    );
    rejects(
        BuoySpec {
            weight_to_buoyancy: 1.2,
            ..p
        },
        "weight_to_buoyancy",
    );
    rejects(
        BuoySpec {
            weight_to_buoyancy: 0.0,
            ..p
        },
        "weight_to_buoyancy",
    );
    rejects(
        BuoySpec {
            drag_coefficient: -0.1,
            ..p
        },
        "drag_coefficient",
    );
    let offset = |ratio: f64, position| MassDistribution::Offset {
        mass_ratio: ratio,
        position,
    };
    let polar = |r: f64, deg: f64| OffsetPosition::Polar {
        radius_m: r,
        angle_rad: deg.to_radians(),
    };
    rejects(with_mass(offset(0.0, polar(4.5, 30.0)), 0.5), "mass_ratio");
    rejects(
        with_mass(offset(1.0, polar(5.5, 30.0)), 0.5),
        "offset_radius_m",
    );
    rejects(
        with_mass(offset(1.0, polar(-1.0, 30.0)), 0.5),
        "offset_radius_m",
    );
    rejects(
        with_mass(offset(1.0, polar(4.5, f64::NAN)), 0.5),
        "offset_angle_rad",
    );
    // Heavy offset mass far out, little pretension: no moment balance.
    rejects(
        with_mass(offset(0.1, polar(4.5, 0.0)), 0.9),
        "no static moment balance",
    );
    // Heavy mass high above the centre: balanced (x2 = 0) but unstable.
    rejects(
        with_mass(
            offset(0.25, OffsetPosition::Body { x_m: 0.0, z_m: 4.5 }),
            0.8,
        ),
        "statically unstable",
    );
    let bad_env = Environment {
        rho_kg_m3: -1.0,
        g_m_s2: 9.81,
    };
    assert!(Buoy::new(p, bad_env).is_err());
}

#[test]
fn analytic_appendix_a_stability_threshold() {
    // Mass above the centre (phi < 0 in the paper) is stable iff
    // r_gy / r < (m_w - m) / m2 (P37). delta = 0.5, ratio 1: threshold 2,
    // so always stable; with delta = 0.8, ratio 0.25: (0.2)/(0.64) = 0.3125.
    let above = |r_gy: f64| OffsetPosition::Polar {
        radius_m: r_gy,
        angle_rad: (-30f64).to_radians(),
    };
    let ok = with_mass(
        MassDistribution::Offset {
            mass_ratio: 0.25,
            position: above(0.3 * 5.0),
        },
        0.8,
    );
    assert!(Buoy::new(ok, env()).is_ok());
    let bad = with_mass(
        MassDistribution::Offset {
            mass_ratio: 0.25,
            position: above(0.33 * 5.0),
        },
        0.8,
    );
    assert!(Buoy::new(bad, env()).is_err());
}
