#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Property tests of the engine's robustness (issue 6).
//!
//! - Random stable third-order plants (companion form with random stable poles, moved to random
//!   coordinates) with integral surfaces placed by Ackermann's formula and the general
//!   route (`[A^T c; b^T 0] [g; lambda] = [K^T; 1]`), random laws, references and disturbances:
//!   no panic, no divergence, finite signals, finite metrics (settling time may be `+inf`),
//!   the fuzzy gain within `[k_min, k_max]` along the trajectory.
//! - Random perturbations of the paper's two plants with the paper's exact surfaces.
//! - The fuzzy tuner: its output stays in `[-1, 1]` for any `f64` input, NaN and infinities
//!   included, for the paper's tuner and for random valid tuners.
//! - An unstable plant under a design made for a stable nominal model stops with
//!   [`Error::Diverged`] carrying a finite time and the state.
//! - `SimConfig` deserialisation from random JSON values and strings never panics.
//!
//! Case counts follow proptest's `PROPTEST_CASES` (default 256); each run is a few seconds of
//! simulated time, so the whole file takes well under a minute in release mode.

mod common;

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use frsmc_core::sim::Stepping;
use frsmc_core::{
    simulate, ActuatorConfig, Defuzzifier, Disturbance, Error, FuzzyTuner, GainConfig, LawConfig, MetricsConfig,
    PlantConfig, Profile, RecordConfig, Reference, RunOutput, SimConfig, SolverConfig, SurfaceConfig, SurfaceKind,
    Switching, TunerConfig, MAX_SETS,
};
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use proptest::prelude::*;
use proptest::test_runner::Config;

/// proptest's defaults (`PROPTEST_CASES` honoured) without regression files written into the
/// source tree.
fn config() -> Config {
    Config { failure_persistence: None, ..Config::default() }
}

// ------------------------------------------------------------------ plants and designs

/// Three stable poles: all real, or one real and a complex pair. Returned as the monic cubic
/// `s^3 + p[2] s^2 + p[1] s + p[0]`.
fn stable_cubic() -> impl Strategy<Value = [f64; 3]> {
    prop_oneof![
        (-6.0..-0.2f64, -6.0..-0.2f64, -6.0..-0.2f64).prop_map(|(r1, r2, r3)| {
            // (s - r1)(s - r2)(s - r3)
            [-r1 * r2 * r3, r1 * r2 + r1 * r3 + r2 * r3, -(r1 + r2 + r3)]
        }),
        (-6.0..-0.2f64, -4.0..-0.2f64, 0.1..4.0f64).prop_map(|(r, re, im)| {
            // (s - r)(s^2 - 2 re s + re^2 + im^2)
            let (a1, a0) = (-2.0 * re, re * re + im * im);
            [-r * a0, a0 - r * a1, a1 - r]
        }),
    ]
}

fn companion(p: [f64; 3]) -> Matrix3<f64> {
    Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -p[0], -p[1], -p[2])
}

fn rows(m: &Matrix3<f64>) -> Vec<Vec<f64>> {
    (0..3).map(|i| (0..3).map(|j| m[(i, j)]).collect()).collect()
}

/// The general route of the paper notes (section 3): Ackermann's `K` for the characteristic
/// polynomial `p`, then `[A^T c; b^T 0] [g; lambda] = [K^T; 1]`, so `g^T b = 1` and
/// `A_eq = A - b K` (eq. 8).
fn place(a: &Matrix3<f64>, b: &Vector3<f64>, c: &Vector3<f64>, p: [f64; 3]) -> Option<(Vector3<f64>, f64)> {
    let ctrb = Matrix3::from_columns(&[*b, a * b, a * a * b]);
    let phi = a * a * a + a * a * p[2] + a * p[1] + Matrix3::identity() * p[0];
    let k = (Vector3::new(0.0, 0.0, 1.0).transpose() * ctrb.try_inverse()? * phi).transpose();
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&a.transpose());
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(c);
    m.fixed_view_mut::<1, 3>(3, 0).copy_from(&b.transpose());
    let sol = m.lu().solve(&Vector4::new(k[0], k[1], k[2], 1.0))?;
    Some((Vector3::new(sol[0], sol[1], sol[2]), sol[3]))
}

/// A random stable plant in random coordinates, its nominal model, and a placed surface.
#[derive(Debug, Clone)]
struct Designed {
    a_true: Vec<Vec<f64>>,
    a_nominal: Vec<Vec<f64>>,
    b: Vec<f64>,
    c: Vec<f64>,
    g: Vec<f64>,
    lambda: f64,
}

fn designed_plant() -> impl Strategy<Value = Designed> {
    (
        stable_cubic(),
        stable_cubic(),
        // c = [c0, c1, c2] in companion coordinates; c0 != 0 keeps the plant's zero off the origin
        // (where [A^T c; b^T 0] is singular).
        (0.3..2.0f64, -1.0..1.0f64, -0.5..0.5f64),
        // a well-conditioned change of coordinates T = I + 0.3 E
        prop::array::uniform9(-0.3..0.3f64),
        // model error delta A (true = nominal + delta)
        prop::array::uniform9(-0.02..0.02f64),
    )
        .prop_filter_map("design must exist", |(plant_poly, sliding_poly, (c0, c1, c2), e, da)| {
            let t = Matrix3::identity() + Matrix3::from_row_slice(&e);
            let t_inv = t.try_inverse()?;
            let a = t * companion(plant_poly) * t_inv;
            let b = t * Vector3::new(0.0, 0.0, 1.0);
            let c = t_inv.transpose() * Vector3::new(c0, c1, c2);
            let (g, lambda) = place(&a, &b, &c, sliding_poly)?;
            if !(g.iter().all(|v| v.is_finite() && v.abs() < 1e4) && lambda.is_finite() && lambda.abs() < 1e4) {
                return None;
            }
            let a_true = a + Matrix3::from_row_slice(&da);
            Some(Designed {
                a_true: rows(&a_true),
                a_nominal: rows(&a),
                b: b.iter().copied().collect(),
                c: c.iter().copied().collect(),
                g: g.iter().copied().collect(),
                lambda,
            })
        })
}

// ------------------------------------------------------------------ laws, references, disturbances

fn tuner_config() -> impl Strategy<Value = TunerConfig> {
    (any::<bool>(), 0.2..5.0f64, 0.01..0.5f64, 0.05..2.0f64).prop_map(|(centroid, s, ds, dk)| TunerConfig {
        defuzzifier: if centroid { Defuzzifier::Centroid } else { Defuzzifier::CenterAverage },
        sigma_scale: s,
        dsigma_scale: ds,
        dk_scale: dk,
        ..TunerConfig::default()
    })
}

/// Switching gains bounded so that `k / Phi * dt` stays well inside RK4's stability region.
fn gain() -> impl Strategy<Value = GainConfig> {
    prop_oneof![
        (0.0..10.0f64).prop_map(|k| GainConfig::Fixed { k }),
        (prop::array::uniform3(0.0..1.0f64), 0.0..1.0f64, 0.0..1.0f64)
            .prop_map(|(alpha, alpha_w, alpha_0)| { GainConfig::Bound { alpha: alpha.to_vec(), alpha_w, alpha_0 } }),
        (tuner_config(), 0.0..5.0f64, 0.0..15.0f64, 0.0..=1.0f64).prop_map(|(tuner, k_min, span, f)| {
            GainConfig::Fuzzy { tuner, k0: k_min + f * span, k_min, k_max: k_min + span, dead_zone: 0.0 }
        }),
    ]
}

fn law() -> impl Strategy<Value = LawConfig> {
    (
        gain(),
        prop_oneof![Just(Switching::Sign), (0.05..1.0f64).prop_map(|p| Switching::Saturation { boundary_layer: p })],
        1usize..=20,
        any::<bool>(),
        prop::option::of(5.0..100.0f64),
        prop::option::of(10.0..1000.0f64),
    )
        .prop_map(|(gain, switching, steps_per_sample, sampled, max_abs, max_rate)| LawConfig {
            gain,
            switching,
            #[allow(clippy::cast_precision_loss)]
            sample_time: steps_per_sample as f64 * DT,
            sampled,
            actuator: ActuatorConfig { max_abs, max_rate, lag: None },
            discretization: frsmc_core::Discretization::Digital,
            anti_windup: None,
            tracking_time: 1.0,
            schedule: None,
            sensor: frsmc_core::SensorConfig::default(),
            estimator: frsmc_core::EstimatorConfig::default(),
        })
}

fn reference() -> impl Strategy<Value = Reference> {
    prop_oneof![
        (-2.0..2.0f64, 0.5..5.0f64, -1.0..1.0f64).prop_map(|(amplitude, duration, offset)| Reference::RaisedSine {
            amplitude,
            duration,
            switch_time: None,
            hold: None,
            offset
        }),
        (0.0..2.0f64, -2.0..2.0f64).prop_map(|(time, value)| Reference::Step { time, value, initial: 0.0 }),
        (-2.0..2.0f64).prop_map(|value| Reference::Constant { value }),
        prop::collection::vec((0.05..1.0f64, -2.0..2.0f64), 1..6).prop_map(|pts| {
            let mut t = 0.0;
            let (mut ts, mut ys) = (Vec::new(), Vec::new());
            for (dt, y) in pts {
                ts.push(t);
                ys.push(y);
                t += dt;
            }
            Reference::Table { t: ts, y: ys }
        }),
    ]
}

fn profile() -> impl Strategy<Value = Profile> {
    prop_oneof![
        (-1.0..1.0f64).prop_map(|value| Profile::Constant { value }),
        (0.0..3.0f64, -1.0..1.0f64).prop_map(|(time, value)| Profile::Step { time, value }),
        (0.0..2.0f64, 0.0..2.0f64, -1.0..1.0f64).prop_map(|(start, len, value)| Profile::Pulse {
            start,
            end: start + len,
            value
        }),
        (-1.0..1.0f64, 0.0..20.0f64, -3.0..3.0f64).prop_map(|(amplitude, omega, phase)| Profile::Sine {
            amplitude,
            omega,
            phase
        }),
    ]
}

fn disturbances() -> impl Strategy<Value = Vec<Disturbance>> {
    let one = prop_oneof![
        prop::array::uniform3(-0.2..0.2f64).prop_map(|v| Disturbance::Constant { vector: v.to_vec() }),
        (prop::array::uniform3(-0.5..0.5f64), 0.0..1.0f64, -3.0..3.0f64, 0usize..3).prop_map(
            |(v, amplitude, phase, state)| Disturbance::StateSine { vector: v.to_vec(), amplitude, phase, state }
        ),
        (prop::array::uniform3(-0.5..0.5f64), profile())
            .prop_map(|(v, profile)| Disturbance::Profile { vector: v.to_vec(), profile }),
    ];
    prop::collection::vec(one, 0..3)
}

const DT: f64 = 1e-3;

#[allow(clippy::too_many_arguments)]
fn sim_config(
    plant: PlantConfig,
    g: Vec<f64>,
    lambda: f64,
    law: LawConfig,
    reference: Reference,
    disturbances: Vec<Disturbance>,
    x0: Option<Vec<f64>>,
    steps: usize,
    every: usize,
) -> SimConfig {
    SimConfig {
        plant,
        surface: SurfaceConfig { g, lambda, kind: SurfaceKind::Integral },
        law,
        reference,
        disturbances,
        #[allow(clippy::cast_precision_loss)]
        solver: SolverConfig { dt: DT, t_final: steps as f64 * DT, divergence_bound: 1e6, stepping: Stepping::Rk4 },
        x0,
        record: RecordConfig { every, ..RecordConfig::default() },
        metrics: MetricsConfig::default(),
        seed: 0,
    }
}

/// Everything a healthy run must satisfy.
fn check_run(cfg: &SimConfig, out: &RunOutput) -> Result<(), TestCaseError> {
    let plan = cfg.validate().unwrap();
    let m = out.metrics;
    for (name, v) in frsmc_core::Metrics::NAMES.iter().zip(m.values()) {
        if *name == "settling_time" {
            prop_assert!(v == f64::INFINITY || (v.is_finite() && v >= 0.0), "settling_time = {v}");
        } else {
            prop_assert!(v.is_finite(), "metric {name} = {v}");
        }
    }
    let tr = out.trajectory.as_ref().unwrap();
    prop_assert_eq!(tr.len(), plan.samples);
    prop_assert_eq!(tr.x.len(), 3 * plan.samples);
    for (name, s) in [
        ("t", &tr.t),
        ("x", &tr.x),
        ("y", &tr.y),
        ("y_ref", &tr.y_ref),
        ("u", &tr.u),
        ("u_nominal", &tr.u_nominal),
        ("u_switch", &tr.u_switch),
        ("sigma", &tr.sigma),
        ("k", &tr.k),
    ] {
        prop_assert!(s.iter().all(|v| v.is_finite()), "{name} has a non-finite sample");
    }
    // sigma(0) = 0: eq. (5) starts on the surface.
    prop_assert_eq!(tr.sigma[0], 0.0);
    if let GainConfig::Fuzzy { k_min, k_max, .. } = &cfg.law.gain {
        prop_assert!(tr.k.iter().all(|k| k >= k_min && k <= k_max), "k left [{k_min}, {k_max}]");
    } else {
        prop_assert!(tr.k.iter().all(|k| *k >= 0.0));
    }
    if let Some(max_abs) = cfg.law.actuator.max_abs {
        prop_assert!(tr.u.iter().all(|u| u.abs() <= max_abs));
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    /// Random stable plants with placed surfaces: a healthy closed loop, whatever the law.
    #[test]
    fn random_stable_designs_run_clean(
        d in designed_plant(),
        law in law(),
        reference in reference(),
        disturbances in disturbances(),
        x0 in prop::option::of(prop::array::uniform3(-1.0..1.0f64)),
        every in 1usize..50,
    ) {
        let plant = PlantConfig { a: d.a_true, a_nominal: Some(d.a_nominal), b: d.b, c: d.c };
        let cfg = sim_config(plant, d.g, d.lambda, law, reference, disturbances, x0.map(|x| x.to_vec()), 3000, every);
        let out = simulate(&cfg);
        prop_assert!(out.is_ok(), "{:?}", out.err());
        check_run(&cfg, &out.unwrap())?;
    }

    /// The paper's plants, perturbed within the paper's ranges (eta in [1, 3], |da11| <= 0.1,
    /// any current, any bounded disturbance), with the paper's exact surfaces.
    #[test]
    fn paper_plants_perturbed_run_clean(
        diving in any::<bool>(),
        eta in 1.0..3.0f64,
        da11 in -0.1..0.1f64,
        vc in 0.0..1.0f64,
        pulse in -2.0..2.0f64,
        law in law(),
        amplitude in -2.0..2.0f64,
    ) {
        let (plant, g, lambda, disturbances) = if diving {
            let a = |eta: f64, da11: f64| {
                vec![vec![-0.7 + da11, -0.3, 0.0], vec![1.0, 0.0, 0.0], vec![0.0, -1.832 * eta, 0.0]]
            };
            (
                PlantConfig { a: a(eta, da11), a_nominal: Some(a(2.0, 0.0)), b: vec![0.035, 0.0, 0.0], c: vec![0.0, 0.0, 1.0] },
                vec![200.0 / 7.0, 9845.0 / 63.0, -218_125.0 / 6412.0],
                -146_875.0 / 16488.0,
                vec![Disturbance::Profile {
                    vector: vec![0.05, 0.0, 0.0],
                    profile: Profile::Pulse { start: 1.0, end: 3.0, value: pulse },
                }],
            )
        } else {
            let a = |eta: f64| vec![vec![-0.27 * eta, 0.40 * eta, 0.0], vec![-0.05 * eta, -0.54 * eta, 0.0], vec![0.0, 1.0, 0.0]];
            (
                PlantConfig { a: a(eta), a_nominal: Some(a(2.0)), b: vec![0.12, -0.15, 0.0], c: vec![0.0, 0.0, 1.0] },
                vec![0.0, -20.0 / 3.0, -266.0 / 3.0],
                -980.0 / 3.0,
                vec![Disturbance::StateSine {
                    vector: vec![0.27 * eta, 0.05 * eta, 0.0],
                    amplitude: vc,
                    phase: FRAC_PI_2,
                    state: 2,
                }],
            )
        };
        let reference = Reference::RaisedSine { amplitude: amplitude * FRAC_PI_4, duration: 3.0, switch_time: None, hold: None, offset: 0.0 };
        let cfg = sim_config(plant, g, lambda, law, reference, disturbances, None, 5000, 7);
        let out = simulate(&cfg);
        prop_assert!(out.is_ok(), "{:?}", out.err());
        check_run(&cfg, &out.unwrap())?;
    }

    /// An unstable true plant (nominal + 20 I) under the nominal law (k = 0): with u = u_o the
    /// state obeys x' = (A_eq + 20 I) x + ..., so the run must stop as diverged, with a finite
    /// time inside the run and the state at that time.
    #[test]
    fn unstable_plants_stop_with_the_time_and_state(d in designed_plant(), x0 in prop::array::uniform3(0.05..1.0f64)) {
        let a_true: Vec<Vec<f64>> = d.a_nominal.iter().enumerate()
            .map(|(i, r)| r.iter().enumerate().map(|(j, v)| if i == j { v + 20.0 } else { *v }).collect())
            .collect();
        let plant = PlantConfig { a: a_true, a_nominal: Some(d.a_nominal), b: d.b, c: d.c };
        let law = LawConfig {
            gain: GainConfig::Fixed { k: 0.0 },
            switching: Switching::Saturation { boundary_layer: 0.05 },
            sample_time: 0.01,
            sampled: false,
            actuator: ActuatorConfig::default(),
        discretization: frsmc_core::Discretization::Digital,
        anti_windup: None,
        tracking_time: 1.0,
        schedule: None,
        sensor: frsmc_core::SensorConfig::default(),
        estimator: frsmc_core::EstimatorConfig::default(),
        };
        let cfg = sim_config(plant, d.g, d.lambda, law, Reference::Constant { value: 0.0 }, vec![], Some(x0.to_vec()), 10_000, 1);
        match simulate(&cfg) {
            Err(Error::Diverged { t, state, reason }) => {
                prop_assert!(t.is_finite() && t > 0.0 && t <= cfg.solver.t_final, "t = {t}");
                prop_assert_eq!(state.len(), 3);
                prop_assert!(state.iter().any(|v| !v.is_finite() || v.abs() > cfg.solver.divergence_bound), "{state:?}");
                prop_assert!(!reason.is_empty());
            }
            other => prop_assert!(false, "expected a divergence, got {other:?}"),
        }
    }

    /// The paper's tuner, both defuzzifiers: DK in [-1, 1] for any input, NaN and infinities
    /// included; delta k within +-dk_scale.
    #[test]
    fn paper_tuner_output_is_bounded_for_any_input(g in any::<f64>(), dg in any::<f64>(), centroid in any::<bool>()) {
        let cfg = TunerConfig {
            defuzzifier: if centroid { Defuzzifier::Centroid } else { Defuzzifier::CenterAverage },
            ..TunerConfig::default()
        };
        let t = FuzzyTuner::new(&cfg).unwrap();
        let out = t.evaluate(g, dg);
        prop_assert!((-1.0..=1.0).contains(&out), "evaluate({g}, {dg}) = {out}");
        let dk = t.delta_k(g, dg);
        prop_assert!(dk.abs() <= cfg.dk_scale, "delta_k({g}, {dg}) = {dk}");
    }

    /// Random valid tuners: the output stays within the DK universe (and, for the centre
    /// average, within the span of the DK centres) for any input.
    #[test]
    fn random_tuner_output_is_bounded(
        (ng, ndg, ndk) in (1usize..=MAX_SETS, 1usize..=MAX_SETS, 1usize..=MAX_SETS),
        cuts in prop::collection::vec(0.0..1.0f64, 3 * MAX_SETS),
        widths in prop::collection::vec(0.05..1.5f64, 3 * MAX_SETS),
        rule_seed in prop::collection::vec(0usize..MAX_SETS, MAX_SETS * MAX_SETS),
        (lo, span) in (-3.0..1.0f64, 0.1..4.0f64),
        centroid in any::<bool>(),
        inputs in prop::collection::vec((any::<f64>(), any::<f64>()), 1..16),
    ) {
        // Triangles centred inside [lo, lo + span], sorted, with random half-widths.
        let sets = |k: usize, off: usize| -> Vec<[f64; 3]> {
            let mut c: Vec<f64> = cuts[off..off + k].iter().map(|u| lo + u * span).collect();
            c.sort_by(f64::total_cmp);
            c.iter().enumerate().map(|(i, &m)| {
                let w = widths[off + i] * span;
                [m - w, m, m + w]
            }).collect()
        };
        let hi = lo + span;
        let cfg = TunerConfig {
            g_sets: sets(ng, 0),
            g_universe: [lo, hi],
            dg_sets: sets(ndg, MAX_SETS),
            dg_universe: [lo, hi],
            dk_sets: sets(ndk, 2 * MAX_SETS),
            dk_universe: [lo, hi],
            rules: (0..ng).map(|i| (0..ndg).map(|j| rule_seed[i * MAX_SETS + j] % ndk).collect()).collect(),
            defuzzifier: if centroid { Defuzzifier::Centroid } else { Defuzzifier::CenterAverage },
            ..TunerConfig::default()
        };
        let t = FuzzyTuner::new(&cfg).unwrap();
        let centres: Vec<f64> = cfg.dk_sets.iter().map(|s| s[1]).collect();
        let (cmin, cmax) = (centres.iter().copied().fold(f64::INFINITY, f64::min), centres.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        for (g, dg) in inputs {
            let out = t.evaluate(g, dg);
            prop_assert!(out.is_finite(), "evaluate({g}, {dg}) = {out}");
            // 0 is the "no rule fired" answer.
            let tol = 1e-12 * (1.0 + lo.abs() + hi.abs());
            prop_assert!(out == 0.0 || (out >= lo - tol && out <= hi + tol), "evaluate({g}, {dg}) = {out} outside [{lo}, {hi}]");
            if !centroid {
                prop_assert!(out == 0.0 || (out >= cmin - tol && out <= cmax + tol), "{out} outside the centres [{cmin}, {cmax}]");
            }
        }
    }

    /// Deserialising arbitrary JSON values as a configuration never panics, nor does validating
    /// whatever is accepted (the fuzz harness `fuzz_config.rs` also runs them).
    #[test]
    fn sim_config_from_random_json_values_never_panics(v in json_value()) {
        if let Ok(cfg) = serde_json::from_value::<SimConfig>(v) {
            let _ = cfg.validate();
        }
    }

    /// Arbitrary text as a configuration never panics the parser.
    #[test]
    fn sim_config_from_random_strings_never_panics(s in "\\PC{0,200}") {
        let _ = serde_json::from_str::<SimConfig>(&s);
    }
}

/// Random JSON trees whose keys are mostly real field names and tags of the schema, so that the
/// deserialiser gets past the top level often.
fn json_value() -> impl Strategy<Value = serde_json::Value> {
    use serde_json::Value;
    const KEYS: &[&str] = &[
        "plant",
        "a",
        "a_nominal",
        "b",
        "c",
        "surface",
        "g",
        "lambda",
        "kind",
        "law",
        "gain",
        "type",
        "k",
        "alpha",
        "alpha_w",
        "alpha_0",
        "tuner",
        "k0",
        "k_min",
        "k_max",
        "switching",
        "boundary_layer",
        "sample_time",
        "sampled",
        "actuator",
        "max_abs",
        "max_rate",
        "reference",
        "amplitude",
        "duration",
        "switch_time",
        "hold",
        "offset",
        "value",
        "time",
        "initial",
        "t",
        "y",
        "disturbances",
        "vector",
        "profile",
        "phase",
        "state",
        "solver",
        "dt",
        "t_final",
        "divergence_bound",
        "x0",
        "record",
        "every",
        "trajectory",
        "max_bytes",
        "metrics",
        "settling_band",
        "g_sets",
        "g_universe",
        "dg_sets",
        "dg_universe",
        "dk_sets",
        "dk_universe",
        "rules",
        "defuzzifier",
        "sigma_scale",
        "dsigma_scale",
        "dk_scale",
        "unknown_key",
    ];
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        any::<f64>().prop_map(Value::from), // NaN and infinities become null
        prop::sample::select(vec![0.0, -0.0, 1.0, -1.0, 1e-3, 1e300, -1e300, 5e-324, 0.5]).prop_map(Value::from),
        prop::sample::select(common::SCHEMA_TAGS).prop_map(Value::from),
        "[a-z_]{0,8}".prop_map(Value::String),
    ];
    leaf.prop_recursive(6, 200, 8, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec((prop::sample::select(KEYS), inner), 0..8)
                .prop_map(|kv| { Value::Object(kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect()) }),
        ]
    })
}

// ------------------------------------------------------------------ refusals the properties rely on

fn paper_steering_short() -> SimConfig {
    let a = vec![vec![-0.54, 0.8, 0.0], vec![-0.1, -1.08, 0.0], vec![0.0, 1.0, 0.0]];
    let law = LawConfig {
        gain: GainConfig::Fuzzy { tuner: TunerConfig::default(), k0: 0.0, k_min: 0.0, k_max: 50.0, dead_zone: 0.0 },
        switching: Switching::Saturation { boundary_layer: 0.05 },
        sample_time: 0.01,
        sampled: false,
        actuator: ActuatorConfig::default(),
        discretization: frsmc_core::Discretization::Digital,
        anti_windup: None,
        tracking_time: 1.0,
        schedule: None,
        sensor: frsmc_core::SensorConfig::default(),
        estimator: frsmc_core::EstimatorConfig::default(),
    };
    let plant = PlantConfig { a, a_nominal: None, b: vec![0.12, -0.15, 0.0], c: vec![0.0, 0.0, 1.0] };
    let reference =
        Reference::RaisedSine { amplitude: FRAC_PI_4, duration: 35.0, switch_time: None, hold: None, offset: 0.0 };
    sim_config(plant, vec![0.0, -20.0 / 3.0, -266.0 / 3.0], -980.0 / 3.0, law, reference, vec![], None, 1000, 1)
}

/// A run whose records cannot be held is refused by validation, with the bytes it would need,
/// before anything is allocated (880 GB: an attempt would abort the test process).
#[test]
fn a_run_too_long_to_record_is_refused_with_its_size() {
    let mut cfg = paper_steering_short();
    cfg.solver.t_final = 1e7;
    match simulate(&cfg) {
        Err(e @ Error::TooLarge { .. }) => {
            let Error::TooLarge { samples, bytes, limit, .. } = e else { unreachable!() };
            assert_eq!(samples, 10_000_000_001);
            assert_eq!(bytes, 10_000_000_001 * (1 + 3 + 8) * 8);
            assert_eq!(limit, 4 << 30);
            assert!(e.to_string().contains("960000000096"), "{e}");
        }
        other => panic!("expected TooLarge, got {other:?}"),
    }
}

/// Beyond 1e15 steps `t_final / dt` is no longer a whole number in f64; say so, not "not a
/// multiple".
#[test]
fn too_many_steps_is_refused_with_the_count() {
    let mut cfg = paper_steering_short();
    cfg.solver.t_final = 1e12;
    cfg.record.trajectory = false;
    let e = cfg.validate().unwrap_err();
    let msg = e.to_string();
    assert_eq!(e.field(), Some("solver.t_final"));
    assert!(msg.contains("1e15 steps") && msg.contains("1000000000000"), "{msg}");
}

/// serde loses the path inside tagged enums; the state index names itself.
#[test]
fn a_negative_state_index_names_the_field_and_value() {
    let mut v = serde_json::to_value(paper_steering_short()).unwrap();
    v["disturbances"] = serde_json::json!([{"type": "state_sine", "vector": [0.0, 0.0, 0.0], "amplitude": 0.5, "phase": 0.0, "state": -1}]);
    let msg = serde_json::from_value::<SimConfig>(v.clone()).unwrap_err().to_string();
    assert!(msg.contains("state") && msg.contains("-1"), "{msg}");
    v["disturbances"][0]["state"] = serde_json::json!(1.5);
    let msg = serde_json::from_value::<SimConfig>(v.clone()).unwrap_err().to_string();
    assert!(msg.contains("state") && msg.contains("1.5"), "{msg}");
    v["disturbances"][0]["state"] = serde_json::json!(2);
    assert!(serde_json::from_value::<SimConfig>(v).unwrap().validate().is_ok());
}

/// A raised sine so short that pi / duration overflows would give y_d = NaN from t = 0.
#[test]
fn a_vanishing_reference_duration_is_refused() {
    let mut cfg = paper_steering_short();
    cfg.reference =
        Reference::RaisedSine { amplitude: 1.0, duration: 5e-324, switch_time: None, hold: None, offset: 0.0 };
    let e = cfg.validate().unwrap_err();
    assert_eq!(e.field(), Some("reference.duration"));
    assert!(e.to_string().contains("5e-324"), "{e}");
}

/// A badly scaled input vector (b ~ 1e-188, wrong units) makes 1/(g^T b) ~ 1e186: u would be
/// ~1e186 while b u stays moderate, so the run would "succeed" with control_energy = inf. The
/// surface's validation refuses it, naming g and the coefficient.
#[test]
fn a_badly_scaled_law_is_refused() {
    let mut cfg = paper_steering_short();
    cfg.plant.b = vec![0.0, 0.0, 1.7e-188];
    let e = cfg.validate().unwrap_err();
    assert_eq!(e.field(), Some("surface.g"));
    let msg = e.to_string();
    assert!(msg.contains("badly scaled") && msg.contains("e-186"), "{msg}");
    // The same plant with a sensible scale is fine.
    cfg.plant.b = vec![0.0, 0.0, 1.7];
    assert!(simulate(&cfg).is_ok());
}
