//! Property tests (proptest) around the paper's scenarios: random perturbations of the two
//! plants, the law's parameters and the solver settings; and random stable third-order plants
//! in companion form with surfaces placed by the general route (docs/paper.md, "Placing any poles").
//!
//! Properties: nothing panics; a valid configuration either runs or stops as
//! `Error::Diverged` with a finite time and the state; the gain stays within
//! `[k_min, k_max]`; every recorded signal and every metric is finite (the settling time may be
//! infinite); the metrics agree with the recorded trajectory; a placed surface puts eig(A_eq) on
//! the requested poles, and with the nominal plant and u = u_o sigma stays at round-off.
//!
//! 48 cases per property unless `PROPTEST_CASES` says otherwise (the runs are short, but
//! `cargo test` builds without optimisation).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{a_eq, charpoly3, design, diving, steer_a, steering};
use frsmc_core::{
    simulate, Defuzzifier, Disturbance, Error, GainConfig, PlantConfig, Reference, RunOutput, SimConfig, SurfaceConfig,
    SurfaceKind, Switching, TunerConfig,
};
use nalgebra::Matrix3;
use proptest::prelude::*;
use proptest::test_runner::Config;

fn config() -> Config {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48);
    Config { cases, failure_persistence: None, ..Config::default() }
}

/// Checks a finished run against its configuration.
fn check_run(cfg: &SimConfig, out: &RunOutput, k_bounds: (f64, f64)) -> Result<(), TestCaseError> {
    let m = &out.metrics;
    for (name, v) in frsmc_core::Metrics::NAMES.iter().zip(m.values()) {
        if *name == "settling_time" {
            prop_assert!(!v.is_nan() && v >= 0.0, "settling_time = {}", v);
        } else {
            prop_assert!(v.is_finite(), "{} = {}", name, v);
        }
    }
    let tr = out.trajectory.as_ref().unwrap();
    prop_assert_eq!(tr.len(), out.steps / cfg.record.every + 1);
    for v in [&tr.t, &tr.x, &tr.y, &tr.y_ref, &tr.u, &tr.u_nominal, &tr.u_switch, &tr.sigma, &tr.k] {
        prop_assert!(v.iter().all(|x| x.is_finite()));
    }
    let (lo, hi) = k_bounds;
    prop_assert!(tr.k.iter().all(|k| *k >= lo && *k <= hi), "k outside [{}, {}]", lo, hi);
    if cfg.record.every == 1 {
        let max = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        prop_assert_eq!(m.max_abs_u, max(&tr.u));
        prop_assert_eq!(m.max_abs_sigma, max(&tr.sigma));
        let e: Vec<f64> = tr.y.iter().zip(&tr.y_ref).map(|(y, r)| y - r).collect();
        prop_assert_eq!(m.max_abs_error, max(&e));
        prop_assert_eq!(m.final_error, e[e.len() - 1]);
    }
    if let Some(limit) = cfg.law.actuator.max_abs {
        prop_assert!(m.max_abs_u <= limit);
    }
    Ok(())
}

/// Runs and checks; `Diverged` is an acceptable outcome if it is reported properly.
fn run_checked(cfg: &SimConfig, k_bounds: (f64, f64)) -> Result<Option<RunOutput>, TestCaseError> {
    prop_assert!(cfg.validate().is_ok(), "generated an invalid config: {:?}", cfg.validate());
    match simulate(cfg) {
        Ok(out) => {
            check_run(cfg, &out, k_bounds)?;
            Ok(Some(out))
        }
        Err(Error::Diverged { t, state, .. }) => {
            prop_assert!(t.is_finite() && t > 0.0 && t <= cfg.solver.t_final + 1e-9);
            prop_assert_eq!(state.len(), 3);
            Ok(None)
        }
        Err(e) => Err(TestCaseError::fail(format!("a valid config was refused: {e}"))),
    }
}

#[derive(Debug, Clone)]
struct LawParams {
    k0_frac: f64,
    k_min_frac: f64,
    k_max: f64,
    phi: f64,
    sigma_scale: f64,
    dsigma_scale: f64,
    dk_scale: f64,
    centroid: bool,
    sampled: bool,
    sign: bool,
    max_abs: Option<f64>,
    max_rate: Option<f64>,
}

fn law_params() -> impl Strategy<Value = LawParams> {
    (
        (0.0..1.0f64, 1.0..100.0f64, 0.01..0.2f64, prop_oneof![Just(0.0), 0.0..0.5f64]),
        (0.1..10.0f64, 0.005..0.5f64, 0.05..5.0f64),
        (any::<bool>(), prop::bool::weighted(0.2), prop::bool::weighted(0.1)),
        (prop::option::weighted(0.2, 0.2..2.0f64), prop::option::weighted(0.2, 0.5..20.0f64)),
    )
        .prop_map(
            |(
                (k0_frac, k_max, phi, k_min_frac),
                (sigma_scale, dsigma_scale, dk_scale),
                (centroid, sampled, sign),
                (max_abs, max_rate),
            )| {
                LawParams {
                    k0_frac,
                    k_min_frac,
                    k_max,
                    phi,
                    sigma_scale,
                    dsigma_scale,
                    dk_scale,
                    centroid,
                    sampled,
                    sign,
                    max_abs,
                    max_rate,
                }
            },
        )
}

fn apply_law(cfg: &mut SimConfig, p: &LawParams) -> (f64, f64) {
    let tuner = TunerConfig {
        sigma_scale: p.sigma_scale,
        dsigma_scale: p.dsigma_scale,
        dk_scale: p.dk_scale,
        defuzzifier: if p.centroid { Defuzzifier::Centroid } else { Defuzzifier::CenterAverage },
        ..TunerConfig::default()
    };
    let k_min = p.k_min_frac * p.k_max;
    let k0 = k_min + p.k0_frac * (p.k_max - k_min);
    cfg.law.gain = GainConfig::Fuzzy { tuner, k0, k_min, k_max: p.k_max, dead_zone: 0.0 };
    cfg.law.switching = if p.sign { Switching::Sign } else { Switching::Saturation { boundary_layer: p.phi } };
    cfg.law.sampled = p.sampled;
    cfg.law.actuator.max_abs = p.max_abs;
    cfg.law.actuator.max_rate = p.max_rate;
    (k_min, p.k_max)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn perturbed_paper_steering_runs_clean(
        eta in 1.0..3.0f64,
        eta_nominal in 1.0..3.0f64,
        vc in 0.0..1.0f64,
        x0 in prop::array::uniform3(-0.2..0.2f64),
        law in law_params(),
        dt_i in 0usize..3,
        every in 1usize..4,
    ) {
        let mut cfg = steering(eta);
        cfg.plant.a_nominal = Some(steer_a(eta_nominal));
        cfg.disturbances = vec![common::current(eta, vc)];
        cfg.x0 = Some(x0.to_vec());
        let bounds = apply_law(&mut cfg, &law);
        cfg.solver.dt = [0.001, 0.002, 0.005][dt_i];
        cfg.law.sample_time = 0.01;
        cfg.solver.t_final = 4.0;
        cfg.record.every = every;
        run_checked(&cfg, bounds)?;
    }

    #[test]
    fn perturbed_paper_diving_runs_clean(
        eta in 1.0..3.0f64,
        da11 in -0.1..0.1f64,
        pulse in -2.0..2.0f64,
        law in law_params(),
        dt_i in 0usize..3,
    ) {
        let mut cfg = diving(eta, da11, true);
        if let Disturbance::Profile { profile: frsmc_core::Profile::Pulse { start, end, value }, .. } = &mut cfg.disturbances[0] {
            *start = 1.0;
            *end = 3.0;
            *value = pulse;
        }
        let bounds = apply_law(&mut cfg, &law);
        cfg.solver.dt = [0.001, 0.002, 0.005][dt_i];
        cfg.solver.t_final = 5.0;
        run_checked(&cfg, bounds)?;
    }

    #[test]
    fn random_stable_designs_place_the_poles_and_run_clean(
        plant_poles in stable_cubic(),
        want in stable_cubic(),
        c_tail in prop::array::uniform2(-2.0..2.0f64),
        c0 in prop_oneof![-2.0..-0.2f64, 0.2..2.0f64],
        amp in -2.0..2.0f64,
        duration in 1.0..10.0f64,
        perturbation in prop::array::uniform3(-0.2..0.2f64),
        law in law_params(),
    ) {
        let a = companion(plant_poles);
        let (b, c) = (vec![0.0, 0.0, 1.0], vec![c0, c_tail[0], c_tail[1]]);
        let (g, lambda) = design(&a, &b, &c, want);
        prop_assume!(g.iter().all(|v| v.is_finite() && v.abs() < 1e6) && lambda.is_finite() && lambda.abs() < 1e6);
        // eq. (8): every eigenvalue of A_eq is placed.
        let p = charpoly3(&a_eq(&a, &b, &c, &g, lambda));
        for i in 0..3 {
            prop_assert!((p[i] - want[i]).abs() <= 1e-6 * (1.0 + want[i].abs()), "charpoly {:?} vs {:?}", p, want);
        }
        let mut cfg = steering(2.0);
        cfg.plant = PlantConfig { a: a.clone(), a_nominal: None, b, c };
        cfg.surface = SurfaceConfig { g: g.to_vec(), lambda, kind: SurfaceKind::Integral };
        cfg.reference = Reference::RaisedSine { amplitude: amp, duration, switch_time: None, hold: None, offset: 0.0 };
        cfg.disturbances.clear();
        cfg.solver.dt = 0.002;
        cfg.solver.t_final = 4.0;
        cfg.law = common::fixed_law(0.0);
        cfg.law.sample_time = 0.01;
        // Nominal plant, u = u_o: sigma stays at round-off relative to the size of its terms.
        if let Some(out) = run_checked(&cfg, (0.0, 0.0))? {
            let tr = out.trajectory.as_ref().unwrap();
            let max = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let scale = g.iter().map(|v| v.abs()).sum::<f64>() * max(&tr.x)
                + lambda.abs() * cfg.solver.t_final * (max(&tr.y) + max(&tr.y_ref));
            prop_assert!(out.metrics.max_abs_sigma <= 1e-10 * scale.max(1e-300) + 1e-300,
                "max |sigma| = {:e}, scale {:e}", out.metrics.max_abs_sigma, scale);
        }
        // A perturbed true plant under the fuzzy law.
        let mut pert = cfg.clone();
        pert.plant.a_nominal = Some(a.clone());
        pert.plant.a[2][0] += perturbation[0];
        pert.plant.a[2][1] += perturbation[1];
        pert.plant.a[2][2] += perturbation[2];
        let bounds = apply_law(&mut pert, &law);
        run_checked(&pert, bounds)?;
    }
}

/// Three stable poles (all real, or a real one and a complex pair) as `[p0, p1, p2]` of the
/// monic cubic `s^3 + p2 s^2 + p1 s + p0`.
fn stable_cubic() -> impl Strategy<Value = [f64; 3]> {
    prop_oneof![
        prop::array::uniform3(0.2..5.0f64).prop_map(|r| {
            let [a, b, c] = r;
            [a * b * c, a * b + b * c + a * c, a + b + c]
        }),
        (0.2..5.0f64, 0.2..3.0f64, 0.1..3.0f64).prop_map(|(r, re, im)| {
            let (q1, q0) = (2.0 * re, re * re + im * im);
            [q0 * r, q1 * r + q0, q1 + r]
        }),
    ]
}

/// Controllable canonical form of `s^3 + p2 s^2 + p1 s + p0` (with b = e3).
fn companion(p: [f64; 3]) -> Vec<Vec<f64>> {
    let m = Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -p[0], -p[1], -p[2]);
    (0..3).map(|i| (0..3).map(|j| m[(i, j)]).collect()).collect()
}

#[test]
fn companion_form_has_the_requested_poles() {
    let p = [6.0, 11.0, 6.0]; // (s+1)(s+2)(s+3)
    let a = companion(p);
    let m = Matrix3::from_fn(|i, j| a[i][j]);
    let got = charpoly3(&m);
    for i in 0..3 {
        assert!((got[i] - p[i]).abs() < 1e-12);
    }
}

/// Extreme values that are valid input: subnormals, scales near the largest float, limits at
/// their edges (issue 15).
fn extreme() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![
        5e-324,
        1e-310,
        f64::MIN_POSITIVE,
        1e-300,
        1e-12,
        1.0,
        1e12,
        1e155,
        1e300,
        1e308,
        f64::MAX,
    ])
}

/// A steering run of 1 s with every law number drawn from [`extreme`]. Whatever is drawn, the
/// core either refuses it naming a field, runs it to finite results, or stops it as a
/// divergence with a finite time and a reason; it never panics and never returns a non-finite
/// signal or metric (the settling time aside).
fn extreme_config(v: &[f64; 12], picks: (u8, bool, bool, bool)) -> SimConfig {
    let (gain, sampled, limit_abs, limit_rate) = picks;
    let mut cfg = steering(2.0);
    cfg.solver.t_final = 1.0;
    cfg.solver.divergence_bound = v[0];
    let tuner = TunerConfig {
        sigma_scale: v[1],
        dsigma_scale: v[2],
        dk_scale: v[3],
        dk_universe: [-v[4], v[4]],
        dk_sets: TunerConfig::default().dk_sets.iter().map(|t| t.map(|c| c * v[4] / 1.34)).collect(),
        defuzzifier: if v[5] > 1.0 { Defuzzifier::Centroid } else { Defuzzifier::CenterAverage },
        ..TunerConfig::default()
    };
    cfg.law.gain = match gain % 3 {
        0 => GainConfig::Fixed { k: v[6] },
        1 => GainConfig::Bound { alpha: vec![v[6], v[7], v[8]], alpha_w: v[9], alpha_0: v[10] },
        _ => GainConfig::Fuzzy { tuner, k0: 0.0, k_min: 0.0, k_max: v[6], dead_zone: 0.0 },
    };
    cfg.law.switching = Switching::Saturation { boundary_layer: v[11] };
    cfg.law.sampled = sampled;
    cfg.law.actuator.max_abs = limit_abs.then_some(v[7]);
    cfg.law.actuator.max_rate = limit_rate.then_some(v[8]);
    cfg.x0 = Some(vec![v[9].min(1e3), 0.0, -v[10].min(1e3)]);
    cfg
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn extreme_valid_values_never_panic_nor_return_non_finite(
        v in prop::array::uniform12(extreme()),
        picks in (any::<u8>(), any::<bool>(), any::<bool>(), any::<bool>()),
    ) {
        let cfg = extreme_config(&v, picks);
        let Err(refusal) = cfg.validate() else {
            match simulate(&cfg) {
                Ok(out) => {
                    for (name, x) in frsmc_core::Metrics::NAMES.iter().zip(out.metrics.values()) {
                        prop_assert!(*name == "settling_time" || x.is_finite(), "{} = {}", name, x);
                    }
                    let tr = out.trajectory.as_ref().unwrap();
                    for (name, s) in tr.channel_signals() {
                        prop_assert!(s.iter().all(|x| x.is_finite()), "{} has a non-finite sample", name);
                    }
                }
                Err(Error::Diverged { t, reason, .. }) => {
                    prop_assert!(t.is_finite() && t >= 0.0 && !reason.is_empty());
                }
                Err(e) => prop_assert!(false, "validate accepted what simulate refused: {}", e),
            }
            return Ok(());
        };
        prop_assert!(refusal.field().is_some_and(|f| !f.is_empty()), "a refusal without a field: {}", refusal);
        prop_assert_eq!(simulate(&cfg).unwrap_err(), refusal);
    }
}
