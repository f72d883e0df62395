use super::*;

/// Drives lane `lane` on `f` until it is done; returns the history.
fn drive(
    lane: usize,
    dims: usize,
    s: &LaneSettings,
    f: &dyn Fn(&[f64]) -> Option<f64>,
    violation: &dyn Fn(&[f64]) -> f64,
) -> Vec<Evaluated> {
    drive_with_excess(lane, dims, s, f, violation, &|_| 0.0)
}

/// [`drive`] with a constraint known after each evaluation.
fn drive_with_excess(
    lane: usize,
    dims: usize,
    s: &LaneSettings,
    f: &dyn Fn(&[f64]) -> Option<f64>,
    violation: &dyn Fn(&[f64]) -> f64,
    excess: &dyn Fn(&[f64]) -> f64,
) -> Vec<Evaluated> {
    let mut history = Vec::new();
    while let Next::Evaluate { unit, .. } = next(lane, dims, s, &history, violation).unwrap() {
        let objective = f(&unit);
        let excess = excess(&unit);
        history.push(Evaluated {
            unit,
            objective,
            excess,
        });
    }
    history
}

fn best(history: &[Evaluated]) -> &Evaluated {
    history
        .iter()
        .max_by(|a, b| {
            a.objective
                .unwrap_or(0.0)
                .total_cmp(&b.objective.unwrap_or(0.0))
        })
        .unwrap()
}

/// A smooth bowl 1 - 2 |t - c|^2: the lane finds its maximum to 10x the
/// simplex tolerance of 1e-6 in the objective, so to sqrt(1e-5 / 2) ~
/// 2.2e-3 of the range in position.
#[test]
fn analytic_lane_finds_the_maximum_of_a_bowl() {
    let c = [0.3, 0.72, 0.55];
    let f = |t: &[f64]| {
        let d: f64 = t.iter().zip(&c).map(|(x, y)| (x - y).powi(2)).sum();
        Some(1.0 - 2.0 * d)
    };
    let s = LaneSettings {
        evaluations: 300,
        ..LaneSettings::default()
    };
    let h = drive(0, 3, &s, &f, &|_| 0.0);
    let b = best(&h);
    assert!((b.objective.unwrap() - 1.0).abs() < 1e-5, "{b:?}");
    for (x, y) in b.unit.iter().zip(&c) {
        assert!((x - y).abs() < 3e-3, "{b:?}");
    }
    assert!(h.len() < 300, "did not converge: {}", h.len());
}

/// A maximum on a bound (t = 1) is reached: the transform holds it.
#[test]
fn analytic_lane_reaches_a_bound_maximum() {
    let f = |t: &[f64]| Some(t[0] + 0.5 * (1.0 - (t[1] - 0.4).powi(2)));
    let s = LaneSettings {
        evaluations: 200,
        ..LaneSettings::default()
    };
    let h = drive(1, 2, &s, &f, &|_| 0.0);
    let b = best(&h);
    assert!(b.unit[0] > 1.0 - 1e-4, "{b:?}");
    assert!((b.unit[1] - 0.4).abs() < 2e-3, "{b:?}");
}

/// Resuming from any prefix of a lane's history asks for the same next
/// design as the uninterrupted run did.
#[test]
fn prop_replay_from_any_prefix_follows_the_same_path() {
    // Its maximum has t1 on its bound 0, which the refinement freezes.
    let f = |t: &[f64]| Some((3.0 * t[0]).sin() * (2.0 * t[1] + 0.3).cos() + 2.0);
    let s = LaneSettings {
        evaluations: 60,
        ..LaneSettings::default()
    };
    let h = drive(2, 2, &s, &f, &|_| 0.0);
    for k in 0..h.len() {
        match next(2, 2, &s, &h[..k], &|_| 0.0).unwrap() {
            Next::Evaluate { unit, .. } => assert!(replay::same(&unit, &h[k].unit), "at {k}"),
            Next::Done { .. } => panic!("done early at {k}"),
        }
    }
}

/// A history with a design the replay does not ask for is refused.
#[test]
fn regress_a_tampered_history_is_an_error() {
    let f = |t: &[f64]| Some(1.0 - (t[0] - 0.5).powi(2));
    let s = LaneSettings::default();
    let mut h = drive(0, 1, &s, &f, &|_| 0.0);
    let k = s.samples + 2;
    h[k].unit[0] += 1e-6;
    let e = next(0, 1, &s, &h[..k + 1], &|_| 0.0).unwrap_err();
    assert!(e.to_string().contains("history"), "{e}");
}

/// With a cap t0 <= 0.4 on an objective that grows with t0, the lane's
/// best meets the cap and sits on it.
#[test]
fn analytic_constrained_lane_sits_on_its_cap() {
    let f = |t: &[f64]| Some(t[0] + 0.1 * (1.0 - (t[1] - 0.5).powi(2)));
    let cap = |t: &[f64]| (t[0] - 0.4).max(0.0);
    let s = LaneSettings {
        evaluations: 200,
        ..LaneSettings::default()
    };
    let h = drive(0, 2, &s, &f, &cap);
    let b = h
        .iter()
        .filter(|e| cap(&e.unit) == 0.0)
        .max_by(|a, b| a.objective.unwrap().total_cmp(&b.objective.unwrap()))
        .unwrap();
    assert!((b.unit[0] - 0.4).abs() < 1e-3, "{b:?}");
}

/// A constraint known only after the evaluation (t0 + t1 <= 0.9, as a
/// design's limits are) on an objective that grows past it: the lane's
/// best design that meets it sits on the boundary, where the objective
/// is 0.9 - 0.5 (t1 - 0.3)^2, to 2e-3 of its maximum 0.9 (t1 = 0.3).
#[test]
fn analytic_lane_stays_inside_a_constraint_known_after_evaluation() {
    let f = |t: &[f64]| Some(t[0] + t[1] - 0.5 * (t[1] - 0.3).powi(2));
    let excess = |t: &[f64]| (t[0] + t[1] - 0.9).max(0.0);
    let s = LaneSettings {
        evaluations: 200,
        ..LaneSettings::default()
    };
    let h = drive_with_excess(0, 2, &s, &f, &|_| 0.0, &excess);
    let b = h
        .iter()
        .filter(|e| e.excess == 0.0)
        .max_by(|a, b| a.objective.unwrap().total_cmp(&b.objective.unwrap()))
        .unwrap();
    assert!((b.objective.unwrap() - 0.9).abs() < 2e-3, "{b:?}");
    assert!((b.unit[1] - 0.3).abs() < 0.05, "{b:?}");
}

/// Four variables, two of them best on a bound (t0 = 1, t1 = 0) and two
/// on a curved ridge with its top at (t2, t3) = (0.4, 0.6): as in the
/// site example, where the hull radius and the offset fraction end on
/// their upper bounds. The lane converges (the bound coordinates held
/// there) to 1e-5 of the maximum 1.5 in under 100 evaluations (84 when
/// written; the search without the freezing took 150 and ended 2e-6
/// short, off the bounds).
#[test]
fn analytic_lane_converges_with_two_variables_on_bounds() {
    let f = |t: &[f64]| {
        let ridge = t[3] - 0.6 - 0.8 * (t[2] - 0.4);
        Some(1.0 + 0.3 * t[0] + 0.2 * (1.0 - t[1]) - (t[2] - 0.4).powi(2) - 5.0 * ridge * ridge)
    };
    let s = LaneSettings {
        samples: 10,
        evaluations: 150,
        ..LaneSettings::default()
    };
    let h = drive(0, 4, &s, &f, &|_| 0.0);
    let b = best(&h);
    assert!(
        (b.objective.unwrap() - 1.5).abs() < 1e-5,
        "{b:?} after {}",
        h.len()
    );
    assert!(b.unit[0] == 1.0 && b.unit[1] == 0.0, "{b:?}");
    assert!(h.len() < 100, "did not converge: {}", h.len());
}
