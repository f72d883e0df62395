use std::sync::OnceLock;

use nalgebra::Vector3;

use super::*;
use crate::buoy::BuoySpec;
use crate::drag::{DragModel, DragSettings};
use crate::environment::Environment;
use crate::hydro::multipole::{Multipole, MultipoleSettings};
use crate::response::solve_response;

/// The SPAMD optimum at 0.48 rad/s, 0.1 m, amplitude drag (spamd optimise).
const OPTIMUM: PtoSettings = PtoSettings {
    stiffness_n_m: 127_197.364_515_144_4,
    damping_n_s_m: 75_413.646_919_142_1,
    tether_length_m: 17.593_533_773_671_51,
};
const OMEGA: f64 = 0.48;

fn spamd() -> Buoy {
    Buoy::new(BuoySpec::paper_spamd(), Environment::default()).unwrap()
}

fn multipole() -> Multipole {
    let b = spamd();
    Multipole::new(b.spec.geometry(), b.env, MultipoleSettings::default()).unwrap()
}

fn model() -> &'static TimeDomainModel {
    static M: OnceLock<TimeDomainModel> = OnceLock::new();
    M.get_or_init(|| TimeDomainModel::new(&multipole(), KernelSettings::default()).unwrap())
}

fn hydro(omega: f64) -> HydroCoefficients {
    multipole().coefficients(omega).unwrap()
}

fn settings(drag: DragVelocity, tether: TetherModel) -> SimulationSettings {
    SimulationSettings {
        drag,
        tether,
        ..SimulationSettings::default()
    }
}

#[test]
fn explore() {
    let m = model();
    let s = &m.spectrum;
    eprintln!(
        "cutoff {} n {} tail {:e}",
        s.cutoff_rad_s,
        s.damping_n_s_m.len(),
        s.tail_rel
    );
    let st = settings(DragVelocity::Off, TetherModel::Linear);
    let k = m.kernel(OMEGA, &st).unwrap();
    eprintln!(
        "ainf {:?} spread {:?} trunc {:e} K0 {:?}",
        k.added_mass_inf_kg, k.added_mass_inf_spread_kg, k.truncation_rel, k.half_step_samples[0]
    );
    for w in [0.2, 0.3, 0.48, 0.8, 1.2, 2.0] {
        let h = hydro(w);
        let (a, b) = k.frequency_response(w);
        eprintln!(
            "w {w} A {:e} {:e} B {:e} {:e}",
            a[0] / h.added_mass_surge_kg - 1.0,
            a[1] / h.added_mass_heave_kg - 1.0,
            b[0] / h.damping_surge_n_s_m - 1.0,
            b[1] / h.damping_heave_n_s_m - 1.0
        );
    }
    let buoy = spamd();
    let h = hydro(OMEGA);
    for (amp, drag, tether) in [
        (1e-3, DragVelocity::Off, TetherModel::Linear),
        (1e-3, DragVelocity::Off, TetherModel::Exact),
        (0.1, DragVelocity::Body, TetherModel::Exact),
    ] {
        let st = settings(drag, tether);
        let t0 = std::time::Instant::now();
        let sim = m.simulate(&buoy, &OPTIMUM, &h, amp, &st).unwrap();
        let el = t0.elapsed();
        let dm = if drag == DragVelocity::Off {
            DragModel::Off
        } else {
            DragModel::Amplitude
        };
        let fd = solve_response(&buoy, &h, &OPTIMUM, amp, &DragSettings::with_model(dm)).unwrap();
        let c = sim.compare(&fd);
        eprintln!(
            "{amp} {drag:?} {tether:?}: {:?} steps {} periods {} change {:e} {:?} energy {:e} {:?}",
            sim.status, sim.steps, sim.periods, sim.steady_change, c, sim.energy_residual, el
        );
    }
}

#[test]
fn analytic_static_equilibrium_and_linearisation() {
    let buoy = spamd();
    let pto = OPTIMUM;
    let geo = TetherGeometry::new(&buoy, pto.tether_length_m);
    let rigid = RigidBody::new(&buoy);
    let force = |q: &Vector3<f64>| {
        let st = geo.state(q, &Vector3::zeros());
        let t = buoy.pretension_n + pto.stiffness_n_m * st.extension_m;
        let mut f = geo.generalised_force(&st, t) + rigid.inertial_and_gravity_force(q[2], 0.0);
        f[1] += buoy.pretension_n;
        f
    };
    let f0 = force(&Vector3::zeros());
    assert!(f0.norm() < 1e-9 * buoy.pretension_n, "{f0}");
    let k = buoy.stiffness_matrix(pto.stiffness_n_m, pto.tether_length_m);
    let scale = k.abs().max();
    for j in 0..3 {
        let h = 1e-5;
        let mut qp = Vector3::zeros();
        qp[j] = h;
        let col = (force(&qp) - force(&-qp)) / (2.0 * h);
        for i in 0..3 {
            assert!(
                (col[i] + k[(i, j)]).abs() < 1e-6 * scale,
                "K[{i}{j}]: fd {} spec {}",
                -col[i],
                k[(i, j)]
            );
        }
    }
}
