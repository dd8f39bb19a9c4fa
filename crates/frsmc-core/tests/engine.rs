//! The engine's mechanics on the paper's scenarios: RK4's order with the law in every stage,
//! decimation, divergence reports, the sampled-data mode, actuator limits and batch runs.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{diving, fixed_law, state_row, steer_a, steering};
use frsmc_core::{run_batch, simulate, Error, Metrics, RunOutput, SimConfig, Trajectory};

fn run(cfg: &SimConfig) -> RunOutput {
    simulate(cfg).unwrap_or_else(|e| panic!("run failed: {e}"))
}

/// Final state of a run (the last sample is at t_final when `every` divides the steps).
fn final_state(cfg: &SimConfig) -> [f64; 3] {
    let out = run(cfg);
    let tr = out.trajectory.unwrap();
    let n = tr.len();
    assert!((tr.t[n - 1] - cfg.solver.t_final).abs() < 1e-9);
    [state_row(&tr, 0)[n - 1], state_row(&tr, 1)[n - 1], state_row(&tr, 2)[n - 1]]
}

#[test]
fn rk4_is_fourth_order_on_the_smooth_closed_loop() {
    // No switching (k = 0), so the closed loop is smooth even with the current (cos psi); the
    // raised sine is smooth on [0, 10] s. The fourth order also shows that the law is
    // evaluated at every stage: a law held over the step would make the scheme first order.
    for with_current in [true, false] {
        let cfg = |h: f64| {
            let mut c = steering(1.0); // eta != 2: the true plant differs from the nominal one
            if !with_current {
                c.disturbances.clear();
            }
            c.law = fixed_law(0.0);
            c.law.sample_time = 0.04;
            c.solver.dt = h;
            c.solver.t_final = 10.0;
            c.record.every = 1;
            c
        };
        let reference = final_state(&cfg(0.04 / 128.0));
        let err = |h: f64| {
            let x = final_state(&cfg(h));
            (0..3).map(|i| (x[i] - reference[i]).abs()).fold(0.0, f64::max)
        };
        let errors: Vec<f64> = [0.02, 0.01, 0.005].iter().map(|&h| err(h)).collect();
        for w in errors.windows(2) {
            let ratio = w[0] / w[1];
            assert!((12.0..20.0).contains(&ratio), "current {with_current}: errors {errors:?}, ratio {ratio}");
        }
        assert!(errors[2] > 1e-13, "errors at round-off level, the test measures nothing: {errors:?}");
    }
}

fn assert_every_mth(full: &Trajectory, dec: &Trajectory, m: usize) {
    let n = full.len();
    assert_eq!(dec.len(), (n - 1) / m + 1);
    let pick = |v: &[f64]| v.iter().step_by(m).copied().collect::<Vec<f64>>();
    assert_eq!(dec.t, pick(&full.t));
    assert_eq!(dec.y, pick(&full.y));
    assert_eq!(dec.y_ref, pick(&full.y_ref));
    assert_eq!(dec.u, pick(&full.u));
    assert_eq!(dec.u_nominal, pick(&full.u_nominal));
    assert_eq!(dec.u_switch, pick(&full.u_switch));
    assert_eq!(dec.sigma, pick(&full.sigma));
    assert_eq!(dec.k, pick(&full.k));
    for i in 0..3 {
        assert_eq!(state_row(dec, i), pick(state_row(full, i)).as_slice(), "state {i}");
    }
}

#[test]
fn decimation_records_every_mth_sample_and_keeps_the_metrics() {
    let mut cfg = steering(3.0);
    cfg.solver.t_final = 20.0;
    let full = run(&cfg);
    let tr_full = full.trajectory.as_ref().unwrap();
    assert_eq!(tr_full.len(), 20_001);
    for m in [10, 7] {
        let mut c = cfg.clone();
        c.record.every = m;
        let dec = run(&c);
        assert_every_mth(tr_full, dec.trajectory.as_ref().unwrap(), m);
        // Metrics are accumulated on the full step grid, so decimation does not touch them.
        assert_eq!(dec.metrics, full.metrics, "every = {m}");
        assert_eq!(dec.steps, full.steps);
    }
    let mut c = cfg.clone();
    c.record.trajectory = false;
    let bare = run(&c);
    assert!(bare.trajectory.is_none());
    assert_eq!(bare.metrics, full.metrics);
}

#[test]
fn divergence_is_reported_with_time_and_state() {
    // The true plant has an eigenvalue at +20 in the sway equation (the nominal design does not
    // know it); with u = u_o the loop blows up past the divergence bound.
    let mut cfg = steering(2.0);
    cfg.plant.a = steer_a(2.0);
    cfg.plant.a[0][0] = 20.0;
    cfg.law = fixed_law(0.0);
    match simulate(&cfg) {
        Err(Error::Diverged { t, state, reason }) => {
            assert!(t > 0.0 && t <= 60.0 && t.is_finite(), "t = {t}");
            assert_eq!(state.len(), 3);
            assert!(state.iter().all(|v| v.is_finite()), "state {state:?}");
            assert!(state.iter().any(|v| v.abs() > 1e6), "state {state:?} within the bound");
            assert!(reason.contains("solver.divergence_bound"), "{reason}");
            // A step earlier the run was still within the bound: t is the first step past it.
            let mut c = cfg.clone();
            c.solver.t_final = ((t - 0.001) * 1000.0).round() / 1000.0;
            assert!(simulate(&c).is_ok(), "a run stopped just before t = {t} should finish");
        }
        other => panic!("expected Error::Diverged, got {other:?}"),
    }
    let e = simulate(&cfg).unwrap_err();
    assert!(e.to_string().contains("diverged at t ="), "{e}");
    assert_eq!(e.field(), None);

    // With no bound to speak of, the state overflows: still an error with a finite time.
    let mut c = cfg.clone();
    c.solver.divergence_bound = f64::MAX;
    match simulate(&c) {
        Err(Error::Diverged { t, reason, .. }) => {
            assert!(t.is_finite() && t > 0.0);
            assert!(reason.contains("not finite"), "{reason}");
        }
        other => panic!("expected Error::Diverged, got {other:?}"),
    }
}

#[test]
fn a_metric_that_overflows_is_divergence_not_success() {
    // The state stays under a huge bound (~1e170 at the end), but u^2 overflows in the control
    // energy: the run must not come back as a success with an infinite metric.
    let mut cfg = steering(2.0);
    cfg.plant.a[0][0] = 20.0;
    cfg.law = fixed_law(0.0);
    cfg.solver.divergence_bound = 1e300;
    cfg.solver.t_final = 19.5;
    match simulate(&cfg) {
        Err(Error::Diverged { t, state, reason }) => {
            assert!((t - 19.5).abs() < 1e-9, "t = {t}");
            assert!(state.iter().all(|v| v.is_finite()), "state {state:?}");
            assert!(reason.contains("overflowed"), "{reason}");
        }
        other => panic!("expected Error::Diverged, got {other:?}"),
    }
}

#[test]
fn sampled_data_mode_holds_u_over_each_period_and_tracks() {
    for eta in [1.0, 2.0, 3.0] {
        let mut cfg = steering(eta);
        cfg.law.sampled = true;
        let out = run(&cfg);
        let m = out.metrics;
        assert!(m.max_abs_error < 0.05, "eta {eta}: max |e| = {}", m.max_abs_error);
        assert!(m.overshoot < 1e-3, "eta {eta}: overshoot {}", m.overshoot);
        assert!(m.final_error.abs() < 1e-4, "eta {eta}: final error {}", m.final_error);
        // Zero-order hold: u changes only at the sample instants (every 10 steps).
        let tr = out.trajectory.unwrap();
        let mut changes = 0;
        for j in 1..tr.len() {
            if j % 10 != 0 {
                assert_eq!(tr.u[j], tr.u[j - 1], "eta {eta}: u changed inside a period at step {j}");
                assert_eq!(tr.u_switch[j], tr.u_switch[j - 1]);
            } else if tr.u[j] != tr.u[j - 1] {
                changes += 1;
            }
        }
        assert!(changes > 100, "eta {eta}: u barely changes ({changes})");
        // The continuous law differs from the held one.
        assert_ne!(run(&steering(eta)).metrics, m);
    }
}

#[test]
fn actuator_magnitude_limit() {
    let free = run(&steering(3.0)).metrics;
    let limit = 0.9 * free.max_abs_u;
    assert_eq!(free.saturation_time, 0.0);
    let mut cfg = steering(3.0);
    cfg.law.actuator.max_abs = Some(limit);
    let out = run(&cfg);
    assert_eq!(out.metrics.max_abs_u, limit);
    assert!(out.metrics.saturation_time > 0.0);
    let tr = out.trajectory.unwrap();
    assert!(tr.u.iter().all(|u| u.abs() <= limit));
    // The recorded parts are the law's; u is their sum clipped.
    let clipped = tr.u.iter().zip(tr.u_nominal.iter().zip(&tr.u_switch)).filter(|(u, (n, s))| **u != *n + *s).count();
    assert!(clipped > 0);
    #[allow(clippy::cast_precision_loss)]
    let clipped_time = clipped as f64 * cfg.solver.dt;
    assert!(
        (clipped_time - out.metrics.saturation_time).abs() <= 2.0 * cfg.solver.dt,
        "{clipped_time} vs {}",
        out.metrics.saturation_time
    );
}

fn max_step_change(u: &[f64]) -> f64 {
    u.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max)
}

#[test]
fn actuator_rate_limit() {
    let mut cfg = steering(3.0);
    cfg.solver.t_final = 40.0;
    let h = cfg.solver.dt;
    let free = run(&cfg);
    let free_rate = max_step_change(&free.trajectory.unwrap().u) / h;
    let rate = 0.5 * free_rate;
    cfg.law.actuator.max_rate = Some(rate);
    let out = run(&cfg);
    let du = max_step_change(&out.trajectory.as_ref().unwrap().u);
    assert!(du <= rate * h * (1.0 + 1e-9), "max |u_k - u_(k-1)| = {du:e} > {:e}", rate * h);
    assert!(du >= 0.99 * rate * h, "the limit never binds: {du:e} vs {:e}", rate * h);
    assert!(out.metrics.saturation_time > 0.0);

    // Sampled-data mode: the limit applies from one held value to the next, over T.
    cfg.law.actuator.max_rate = None;
    cfg.law.sampled = true;
    let t_s = cfg.law.sample_time;
    let rate = 0.5 * max_step_change(&run(&cfg).trajectory.unwrap().u) / t_s;
    cfg.law.actuator.max_rate = Some(rate);
    let out = run(&cfg);
    let du = max_step_change(&out.trajectory.unwrap().u);
    assert!(du <= rate * t_s * (1.0 + 1e-9), "sampled: max |u_m - u_(m-1)| = {du:e} > {:e}", rate * t_s);
    assert!(du >= 0.99 * rate * t_s, "sampled: the limit never binds: {du:e} vs {:e}", rate * t_s);
    assert!(out.metrics.saturation_time > 0.0);
}

fn metric_bits(m: &Metrics) -> Vec<u64> {
    m.values().iter().map(|v| v.to_bits()).collect()
}

fn traj_bits(t: &Trajectory) -> Vec<u64> {
    [&t.t, &t.x, &t.y, &t.y_ref, &t.u, &t.u_nominal, &t.u_switch, &t.sigma, &t.k]
        .iter()
        .flat_map(|v| v.iter().map(|x| x.to_bits()))
        .collect()
}

fn assert_bit_identical(a: &RunOutput, b: &RunOutput, what: &str) {
    assert_eq!(metric_bits(&a.metrics), metric_bits(&b.metrics), "{what}: metrics");
    assert_eq!(a.steps, b.steps);
    match (&a.trajectory, &b.trajectory) {
        (Some(x), Some(y)) => assert_eq!(traj_bits(x), traj_bits(y), "{what}: trajectory"),
        (None, None) => {}
        _ => panic!("{what}: one run has a trajectory, the other not"),
    }
}

#[test]
fn batch_is_bit_identical_whatever_the_thread_count() {
    let mut cfgs = Vec::new();
    for eta in [1.0, 2.0, 3.0] {
        let mut s = steering(eta);
        s.solver.t_final = 8.0;
        cfgs.push(s);
        let mut d = diving(eta, 0.1, true);
        d.solver.t_final = 8.0;
        d.record.every = 5;
        cfgs.push(d);
    }
    let sequential: Vec<RunOutput> = cfgs.iter().map(run).collect();
    for workers in [Some(1), Some(2), None] {
        let batch = run_batch(&cfgs, workers).unwrap();
        assert_eq!(batch.len(), cfgs.len());
        for (i, (r, s)) in batch.iter().zip(&sequential).enumerate() {
            let r = r.as_ref().unwrap_or_else(|e| panic!("run {i}: {e}"));
            assert_bit_identical(r, s, &format!("workers {workers:?}, run {i}"));
        }
    }
    let e = run_batch(&cfgs, Some(0)).unwrap_err();
    assert_eq!(e.field(), Some("workers"));
}

#[test]
fn batch_with_one_diverging_run_reports_it_alone() {
    let mut cfgs = Vec::new();
    for eta in [1.0, 2.0, 3.0] {
        let mut s = steering(eta);
        s.solver.t_final = 5.0;
        cfgs.push(s);
    }
    let mut bad = cfgs[1].clone();
    bad.plant.a[0][0] = 20.0;
    bad.law = fixed_law(0.0);
    bad.solver.t_final = 60.0;
    cfgs.insert(2, bad);
    let mut invalid = cfgs[0].clone();
    invalid.solver.dt = -1.0;
    cfgs.push(invalid);
    for workers in [Some(1), Some(2)] {
        let out = run_batch(&cfgs, workers).unwrap();
        assert_eq!(out.len(), 5);
        for (i, r) in out.iter().enumerate() {
            match i {
                2 => assert!(matches!(r, Err(Error::Diverged { .. })), "run 2: {r:?}"),
                4 => assert_eq!(r.as_ref().unwrap_err().field(), Some("solver.dt")),
                _ => assert_bit_identical(r.as_ref().unwrap(), &run(&cfgs[i]), &format!("run {i}")),
            }
        }
    }
}

#[test]
fn reference_value_is_evals_value() {
    // The loop uses `Reference::value` (no slope) for the integral surface; it must be the
    // same number as `eval`'s first component, branches and switching instants included.
    use frsmc_core::Reference;
    let refs = [
        Reference::RaisedSine {
            amplitude: std::f64::consts::FRAC_PI_4,
            duration: 35.0,
            switch_time: None,
            hold: None,
            offset: 0.0,
        },
        Reference::RaisedSine { amplitude: 0.785, duration: 35.0, switch_time: None, hold: Some(1.6), offset: 0.1 },
        Reference::RaisedSine {
            amplitude: 5.3,
            duration: 55.0,
            switch_time: Some(85.0),
            hold: Some(10.6),
            offset: 0.0,
        },
        Reference::Step { time: 1.0, value: 2.0, initial: -1.0 },
        Reference::Constant { value: 0.3 },
        Reference::Table { t: vec![0.0, 1.0, 3.0], y: vec![0.0, 2.0, -1.0] },
    ];
    for r in &refs {
        for i in -10..=1000 {
            let t = f64::from(i) * 0.0875;
            assert_eq!(r.value(t).to_bits(), r.eval(t).0.to_bits(), "{r:?} at t = {t}");
        }
        for t in [35.0, 85.0, 1.0, 3.0] {
            assert_eq!(r.value(t).to_bits(), r.eval(t).0.to_bits(), "{r:?} at t = {t}");
        }
    }
}

#[test]
fn classic_surface_runs_with_its_feed_forward() {
    // eq. (4) in tracking form, sigma = g^T x - (g^T c) y_d: one pole of A_eq at the origin, so
    // it still tracks the ramp with the dy_d/dt feed-forward but has no integral action.
    let mut cfg = steering(2.0);
    cfg.disturbances.clear();
    cfg.surface.kind = frsmc_core::SurfaceKind::Classic;
    cfg.surface.lambda = 0.0;
    cfg.law = fixed_law(0.0);
    let out = run(&cfg);
    let tr = out.trajectory.as_ref().unwrap();
    // Nominal plant, u = u_o: sigma stays where it starts (zero) to round-off.
    let max_sigma = tr.sigma.iter().fold(0.0f64, |m, s| m.max(s.abs()));
    assert!(max_sigma < 1e-9, "classic sigma {max_sigma:e}");
    assert!(out.metrics.max_abs_error < 0.05, "max |e| = {}", out.metrics.max_abs_error);
    // With the current the classic surface keeps a steady-state error, the integral one not.
    let mut with_current = cfg.clone();
    with_current.disturbances = vec![common::current(2.0, 0.5)];
    let classic = run(&with_current).metrics.final_error.abs();
    let mut integral = steering(2.0);
    integral.law = fixed_law(0.0);
    let frsmc = run(&integral).metrics.final_error.abs();
    assert!(classic > 100.0 * frsmc.max(1e-12), "classic final error {classic:e} vs integral {frsmc:e}");
}
