//! Issue 15's findings in the core, each a configuration that passed validation and then
//! panicked, overflowed silently or aborted; now refused at construction naming the field, or
//! stopped as a divergence naming the signal and the time. And the interrupt hook.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::sync::atomic::{AtomicUsize, Ordering};

use common::steering;
use frsmc_core::{
    run_batch_with, simulate, simulate_with, Defuzzifier, Error, FuzzyTuner, GainConfig, RunContext, SimConfig,
    Switching, TunerConfig, POLL_STEPS,
};

fn short() -> SimConfig {
    let mut cfg = steering(2.0);
    cfg.solver.t_final = 2.0;
    cfg
}

fn refused_naming(cfg: &SimConfig, field: &str) -> String {
    let e = cfg.validate().unwrap_err();
    assert_eq!(e.field(), Some(field), "{e}");
    assert_eq!(simulate(cfg).unwrap_err(), e);
    e.to_string()
}

#[test]
fn a_subnormal_boundary_layer_is_refused() {
    // 1/Phi = inf made sat(sigma/Phi) = 0 * inf = NaN at t = 0, and the rate limit's clamp panicked.
    let mut cfg = short();
    cfg.law.switching = Switching::Saturation { boundary_layer: 5e-324 };
    cfg.law.actuator.max_rate = Some(1.0);
    let msg = refused_naming(&cfg, "law.switching.boundary_layer");
    assert!(msg.contains("overflows"), "{msg}");
    // The smallest normal float is fine: 1/Phi exists.
    cfg.law.switching = Switching::Saturation { boundary_layer: f64::MIN_POSITIVE };
    assert!(cfg.validate().is_ok());
}

#[test]
fn a_bound_gain_whose_parts_overflow_is_refused() {
    let mut cfg = short();
    cfg.law.gain = GainConfig::Bound { alpha: vec![0.0; 3], alpha_w: 1e308, alpha_0: 1e308 };
    cfg.law.actuator.max_rate = Some(1.0);
    let msg = refused_naming(&cfg, "law.gain.alpha_0");
    assert!(msg.contains("alpha_w + alpha_0 overflows"), "{msg}");
    // A finite k whose switching coefficient k / (g^T b) overflows: refused too (g^T b = 0.01).
    cfg.surface.g = cfg.surface.g.iter().map(|g| g * 0.01).collect();
    cfg.surface.lambda *= 0.01;
    cfg.law.gain = GainConfig::Fixed { k: f64::MAX };
    let msg = refused_naming(&cfg, "law.gain.k");
    assert!(msg.contains("k / (g^T b)"), "{msg}");
}

#[test]
fn a_gain_that_overflows_in_the_loop_is_divergence_naming_the_signal() {
    // k = alpha^T |x| overflows at t = 0 (|x0| = 1e10): u = NaN reached the rate limit's clamp.
    let mut cfg = short();
    cfg.law.gain = GainConfig::Bound { alpha: vec![1e300; 3], alpha_w: 0.0, alpha_0: 0.0 };
    cfg.law.actuator.max_rate = Some(1.0);
    cfg.x0 = Some(vec![1e10, 0.0, 0.0]);
    cfg.solver.divergence_bound = 1e300;
    match simulate(&cfg) {
        Err(Error::Diverged { t, reason, state }) => {
            assert_eq!(t, 0.0);
            assert!(reason.contains("is not finite"), "{reason}");
            assert_eq!(state, vec![1e10, 0.0, 0.0]);
        }
        other => panic!("expected divergence, got {other:?}"),
    }
}

#[test]
fn rate_limit_products_that_overflow_are_refused() {
    let mut cfg = short();
    cfg.law.sample_time = 2.0;
    cfg.law.actuator.max_rate = Some(f64::MAX);
    let msg = refused_naming(&cfg, "law.actuator.max_rate");
    assert!(msg.contains("overflows"), "{msg}");
}

#[test]
fn the_centroid_stays_finite_for_huge_universes() {
    let paper = TunerConfig { defuzzifier: Defuzzifier::Centroid, ..TunerConfig::default() };
    let scaled = |s: f64| {
        let mut c = paper.clone();
        for t in &mut c.dk_sets {
            for v in t.iter_mut() {
                *v *= s;
            }
        }
        c.dk_universe = [-s, s];
        FuzzyTuner::new(&c).unwrap()
    };
    let base = FuzzyTuner::new(&paper).unwrap();
    for s in [1e155, 1e300, 1e308] {
        let t = scaled(s);
        for (g, dg) in [(0.1, -0.7), (0.5, 0.0), (0.9, 0.9), (1.0, 1.0), (0.0, -1.0)] {
            let out = t.evaluate(g, dg);
            assert!(out.is_finite() && out.abs() <= s, "scale {s:e}: evaluate({g}, {dg}) = {out}");
            let want = base.evaluate(g, dg) * s;
            assert!((out - want).abs() <= 1e-12 * s, "scale {s:e}: {out:e} vs {want:e}");
        }
    }
    // A power-of-two scale is exact.
    let t = scaled(2f64.powi(1000));
    assert_eq!(t.evaluate(0.3, 0.2), base.evaluate(0.3, 0.2) * 2f64.powi(1000));
}

#[test]
fn a_dk_scale_that_overflows_the_universe_is_refused() {
    let mut c = TunerConfig::default();
    c.dk_universe = [-1e300, 1e300];
    c.dk_sets = c.dk_sets.iter().map(|t| t.map(|v| v * 1e300)).collect();
    c.dk_scale = 1e10;
    let e = FuzzyTuner::new(&c).unwrap_err();
    assert_eq!(e.field(), Some("tuner.dk_scale"), "{e}");
}

#[test]
fn records_the_machine_cannot_hold_are_an_error_not_an_abort() {
    let mut cfg = steering(2.0);
    cfg.solver.dt = 1e-9;
    cfg.solver.t_final = 1e5; // 1e14 steps: 8.8e15 bytes of records
    cfg.record.max_bytes = u64::MAX;
    let plan = cfg.validate().unwrap();
    assert_eq!(plan.steps, 100_000_000_000_000);
    match simulate(&cfg) {
        Err(e @ Error::OutOfMemory { .. }) => assert_eq!(e.field(), Some("record")),
        other => panic!("expected OutOfMemory, got {:?}", other.map(|o| o.steps)),
    }
}

#[test]
fn the_interrupt_hook_stops_a_run_at_a_poll() {
    let cfg = steering(2.0);
    let calls = AtomicUsize::new(0);
    let hook = || calls.fetch_add(1, Ordering::Relaxed) >= 3;
    match simulate_with(&cfg, &RunContext { interrupt: Some(&hook) }) {
        Err(Error::Interrupted { t }) => {
            #[allow(clippy::cast_precision_loss)]
            let want = (3 * POLL_STEPS) as f64 * cfg.solver.dt;
            assert!((t - want).abs() < 1e-9, "t = {t}, want {want}");
        }
        other => panic!("expected an interrupt, got {other:?}"),
    }
    assert_eq!(calls.load(Ordering::Relaxed), 4);
    // A hook that never fires changes nothing.
    let never = || false;
    let out = simulate_with(&cfg, &RunContext { interrupt: Some(&never) }).unwrap();
    assert_eq!(out, simulate(&cfg).unwrap());
    // A batch: every run stops.
    let stop = || true;
    let runs = run_batch_with(&[cfg.clone(), cfg], Some(2), &RunContext { interrupt: Some(&stop) }).unwrap();
    assert!(runs.iter().all(|r| matches!(r, Err(Error::Interrupted { t }) if *t == 0.0)), "{runs:?}");
}
