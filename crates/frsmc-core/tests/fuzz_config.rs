#![allow(clippy::unwrap_used, clippy::expect_used)]
//! A fuzz harness for the configuration entry point: JSON text -> `SimConfig` (serde) ->
//! `SimConfig::validate` -> `simulate`, with the run shortened to at most [`MAX_STEPS`] steps.
//!
//! Inputs are valid configurations of many shapes (both paper scenarios, every gain, switching,
//! reference, profile and disturbance variant) mutated structurally (a value replaced by an
//! "interesting" one, a key deleted or added, an array shortened or grown, a number scaled) and
//! textually (bytes deleted, inserted, replaced), plus arbitrary text. Properties:
//!
//! - nothing panics;
//! - a configuration that `validate` accepts runs: `simulate` may only stop it as diverged,
//!   with a finite time and the state;
//! - every refusal names a field, and a run that finishes has no NaN metric (a silent NaN
//!   result would be a bug: it must be reported as a divergence instead).
//!
//! It is a proptest harness so that it runs in `cargo test` (short by default: proptest's
//! `PROPTEST_CASES`, 256 cases). A long run:
//!
//! ```text
//! PROPTEST_CASES=100000 cargo test --profile fasttest -p frsmc-core --test fuzz_config
//! ```
//!
//! Scale factors include subnormals and the largest float, so mutated seeds reach the extreme
//! valid values of issue 15 (1/Phi overflowing, gain sums past the largest float).
//!
//! The vehicle's configurations are fuzzed the same way (issue 25): the general form on the
//! `remus100` plant (every field of its `VehicleConfig`, the trim, FRSMC channels with their
//! sensors and baseline channels, solver, record, seed), the open-loop run (profiles and the
//! zigzag) and the closed-loop run of the baseline autopilot (RK4 and the reference stepping).
//! Their seeds are `tests/data/vehicle_fuzz_seeds.json`, written by the Python layer's own
//! `to_config`/`run_config`/`fly` (so they are what users send). The extra "interesting" values
//! are the issue's extremes (4294967295 strips, 2^63 - 1, a mass of 1e-300, a gain of 1e308, a
//! noise level of 1e308, 1e12 steps). Besides the properties above: a finished vehicle run has
//! every recorded value and every metric finite (settling time aside, which is infinite when
//! unsettled), and no allocation aborts (the records and the cross-flow strips are sized from
//! the input; a refusal is an error naming the field).

mod common;

use std::f64::consts::FRAC_PI_2;
use std::sync::OnceLock;

use frsmc_core::vehicle::STATES;
use frsmc_core::{simulate, simulate_system, Error, RunContext, SimConfig, SystemConfig};
use proptest::prelude::*;
use proptest::test_runner::Config;
use serde_json::{json, Value};

/// Longest run the harness simulates.
const MAX_STEPS: usize = 2000;
/// Longest vehicle run (its step costs about 100 of the linear plant's).
const MAX_VEHICLE_STEPS: usize = 200;

fn config() -> Config {
    Config { failure_persistence: None, ..Config::default() }
}

const STEER_A: [[f64; 3]; 3] = [[-0.54, 0.8, 0.0], [-0.1, -1.08, 0.0], [0.0, 1.0, 0.0]];
const DIVE_A: [[f64; 3]; 3] = [[-0.7, -0.3, 0.0], [1.0, 0.0, 0.0], [0.0, -3.664, 0.0]];

/// Valid configurations covering every variant of the schema.
fn seeds() -> Vec<Value> {
    let tuner = json!({
        "g_sets": [[-0.333, 0.0, 0.333], [0.0, 0.333, 0.667], [0.333, 0.667, 1.0], [0.667, 1.0, 1.333]],
        "g_universe": [0.0, 1.0],
        "dg_sets": [[-1.5, -1.0, -0.5], [-1.0, -0.5, 0.0], [-0.5, 0.0, 0.5], [0.0, 0.5, 1.0], [0.5, 1.0, 1.5]],
        "dg_universe": [-1.0, 1.0],
        "dk_sets": [[-1.333, -1.0, -0.667], [-1.0, -0.667, -0.333], [-0.667, -0.333, 0.0], [-0.333, 0.0, 0.333],
                    [0.0, 0.333, 0.667], [0.333, 0.667, 1.0], [0.667, 1.0, 1.333]],
        "dk_universe": [-1.0, 1.0],
        "rules": [[1, 2, 3, 4, 4], [2, 3, 4, 4, 5], [3, 4, 5, 5, 6], [4, 5, 5, 5, 6]],
        "defuzzifier": "centroid",
        "sigma_scale": 1.0, "dsigma_scale": 0.05, "dk_scale": 0.5
    });
    let steering = json!({
        "plant": {"a": STEER_A, "a_nominal": STEER_A, "b": [0.12, -0.15, 0.0], "c": [0.0, 0.0, 1.0]},
        "surface": {"g": [0.0, -20.0 / 3.0, -266.0 / 3.0], "lambda": -980.0 / 3.0},
        "law": {
            "gain": {"type": "fuzzy", "k0": 0.0, "k_min": 0.0, "k_max": 50.0},
            "switching": {"type": "saturation", "boundary_layer": 0.05},
            "sample_time": 0.01
        },
        "reference": {"type": "raised_sine", "amplitude": 0.785, "duration": 35.0, "hold": FRAC_PI_2},
        "disturbances": [{"type": "state_sine", "vector": [0.54, 0.1, 0.0], "amplitude": 0.5,
                          "phase": FRAC_PI_2, "state": 2}],
        "solver": {"dt": 0.001, "t_final": 2.0},
        "record": {"every": 10}
    });
    let diving = json!({
        "plant": {"a": DIVE_A, "b": [0.035, 0.0, 0.0], "c": [0.0, 0.0, 1.0]},
        "surface": {"g": [200.0 / 7.0, 9845.0 / 63.0, -218_125.0 / 6412.0], "lambda": -146_875.0 / 16488.0,
                    "kind": "integral"},
        "law": {
            "gain": {"type": "fuzzy", "tuner": tuner, "k0": 1.0, "k_min": 0.5, "k_max": 20.0},
            "switching": {"type": "sign"},
            "sample_time": 0.005,
            "sampled": true,
            "actuator": {"max_abs": 0.6, "max_rate": 2.0}
        },
        "reference": {"type": "raised_sine", "amplitude": 5.3, "duration": 55.0, "switch_time": 85.0, "hold": 10.6},
        "disturbances": [{"type": "profile", "vector": [0.05, 0.0, 0.0],
                          "profile": {"type": "pulse", "start": 0.5, "end": 1.0, "value": 1.0}}],
        "solver": {"dt": 0.001, "t_final": 2.0, "divergence_bound": 1e4},
        "x0": [0.01, 0.0, 0.1],
        "record": {"every": 1, "trajectory": true, "max_bytes": 1_000_000},
        "metrics": {"settling_band": 0.05}
    });
    let bound = json!({
        "plant": {"a": STEER_A, "b": [0.12, -0.15, 0.0], "c": [0.0, 0.0, 1.0]},
        "surface": {"g": [0.0, -20.0 / 3.0, -266.0 / 3.0], "lambda": -980.0 / 3.0},
        "law": {
            "gain": {"type": "bound", "alpha": [0.1, 0.2, 0.0], "alpha_w": 0.3, "alpha_0": 0.1},
            "switching": {"type": "saturation", "boundary_layer": 0.1}
        },
        "reference": {"type": "table", "t": [0.0, 0.5, 1.5], "y": [0.0, 0.2, 0.1]},
        "disturbances": [
            {"type": "constant", "vector": [0.01, 0.0, 0.0]},
            {"type": "profile", "vector": [0.0, 0.1, 0.0],
             "profile": {"type": "sum_of_sines", "amplitudes": [1.0, 0.5], "omegas": [1.0, 3.0], "phases": [0.0, 1.0]}},
            {"type": "profile", "vector": [0.1, 0.0, 0.0], "profile": {"type": "table", "t": [0.0, 1.0], "y": [0.0, 1.0]}}
        ],
        "solver": {"dt": 0.002, "t_final": 1.0},
        "record": {"trajectory": false}
    });
    let classic = json!({
        "plant": {"a": STEER_A, "b": [0.12, -0.15, 0.0], "c": [0.0, 0.0, 1.0]},
        "surface": {"g": [1.0, 0.0, 0.0], "lambda": 0.0, "kind": "classic"},
        "law": {
            "gain": {"type": "fixed", "k": 2.0},
            "switching": {"type": "sign"}
        },
        "reference": {"type": "step", "time": 0.5, "value": 1.0, "initial": 0.0},
        "disturbances": [
            {"type": "profile", "vector": [0.1, 0.0, 0.0], "profile": {"type": "sine", "amplitude": 1.0, "omega": 2.0}},
            {"type": "profile", "vector": [0.1, 0.0, 0.0], "profile": {"type": "step", "time": 1.0, "value": -1.0}},
            {"type": "profile", "vector": [0.1, 0.0, 0.0], "profile": {"type": "constant", "value": 0.2}}
        ],
        "solver": {"dt": 0.001, "t_final": 1.0},
        "record": {"every": 3}
    });
    let first_order = json!({
        "plant": {"a": [[-1.0]], "b": [1.0], "c": [1.0]},
        "surface": {"g": [1.0], "lambda": 2.0},
        "law": {"gain": {"type": "fixed", "k": 0.5}, "switching": {"type": "saturation", "boundary_layer": 0.2}},
        "reference": {"type": "constant", "value": 1.0},
        "solver": {"dt": 0.01, "t_final": 3.0}
    });
    let seeds = vec![steering, diving, bound, classic, first_order];
    for s in &seeds {
        let cfg: SimConfig = serde_json::from_value(s.clone()).expect("seed deserialises");
        cfg.validate().expect("seed is valid");
    }
    seeds
}

/// Numbers and values that break naive code.
fn interesting() -> impl Strategy<Value = Value> {
    prop_oneof![
        prop::sample::select(vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            2.0,
            3.0,
            0.5,
            1e-3,
            1e-9,
            1e-300,
            5e-324,
            1e15,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            12.0,
            13.0,
            255.0,
            256.0,
            4_294_967_296.0,
            // Issue 25's extremes of the vehicle path.
            9e307,
            1e308,
            1.7e308,
            1e12,
            1e-300,
            1e6,
            1001.0,
        ])
        .prop_map(Value::from),
        prop::sample::select(vec![
            0i64,
            1,
            -1,
            2,
            3,
            8,
            9,
            10,
            12,
            13,
            14,
            15,
            255,
            256,
            1000,
            1001,
            4_294_967_295,
            1_000_000_000_000,
            i64::MAX,
            i64::MIN
        ])
        .prop_map(Value::from),
        Just(Value::from(u64::MAX)),
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<f64>().prop_map(Value::from),
        // The schema's tags, plus strings that must not parse as numbers.
        prop::sample::select(
            common::SCHEMA_TAGS.iter().copied().chain(["", "NaN", "inf", "1e999"]).collect::<Vec<_>>()
        )
        .prop_map(Value::from),
        Just(json!([])),
        Just(json!({})),
        Just(json!([[]])),
        Just(json!([1.0, 2.0, 3.0])),
        Just(json!([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])),
    ]
}

/// Every path (sequence of object keys / array indices) in `v`.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

fn paths(v: &Value, prefix: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    out.push(prefix.clone());
    match v {
        Value::Object(m) => {
            for (k, child) in m {
                prefix.push(Step::Key(k.clone()));
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            for (i, child) in a.iter().enumerate() {
                prefix.push(Step::Index(i));
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[Step]) -> &'a mut Value {
    path.iter().fold(v, |v, s| match s {
        Step::Key(k) => &mut v[k.as_str()],
        Step::Index(i) => &mut v[*i],
    })
}

/// One structural edit, chosen by `op`, at the node chosen by `pick`.
fn mutate(v: &mut Value, pick: usize, op: u8, new: Value, factor: f64) {
    let mut all = Vec::new();
    paths(v, &mut Vec::new(), &mut all);
    let path = &all[pick % all.len()];
    let node = at(v, path);
    match op % 7 {
        0 => *node = new,
        1 => {
            // delete this node from its parent
            if let Some((last, parent)) = path.split_last() {
                match (at(v, parent), last) {
                    (Value::Object(m), Step::Key(k)) => {
                        m.remove(k);
                    }
                    (Value::Array(a), Step::Index(i)) => {
                        a.remove(*i);
                    }
                    _ => {}
                }
            }
        }
        2 => {
            if let Value::Object(m) = node {
                m.insert("unknown_field".to_string(), new);
            } else {
                *node = new;
            }
        }
        3 => match node {
            Value::Array(a) if !a.is_empty() => {
                let first = a[0].clone();
                a.push(first);
            }
            Value::Array(a) => a.push(new),
            other => *other = json!([other.clone()]),
        },
        4 => {
            if let Value::Array(a) = node {
                a.truncate(a.len() / 2);
            } else {
                *node = new;
            }
        }
        5 => {
            if let Some(x) = node.as_f64() {
                *node = Value::from(x * factor);
            } else {
                *node = new;
            }
        }
        _ => {
            if let Some(x) = node.as_f64() {
                *node = Value::from(-x);
            } else if let Value::Bool(b) = node {
                *node = Value::Bool(!*b);
            } else {
                *node = new;
            }
        }
    }
}

/// One textual edit of the JSON text.
fn mutate_text(s: &mut String, pos: usize, op: u8, insert: &str) {
    let mut cut = pos % (s.len() + 1);
    while !s.is_char_boundary(cut) {
        cut -= 1;
    }
    match op % 3 {
        0 => {
            let mut end = (cut + 1 + pos % 7).min(s.len());
            while !s.is_char_boundary(end) {
                end += 1;
            }
            s.replace_range(cut..end, "");
        }
        1 => s.insert_str(cut, insert),
        _ => {
            let mut end = (cut + 1).min(s.len());
            while !s.is_char_boundary(end) {
                end += 1;
            }
            s.replace_range(cut..end, insert);
        }
    }
}

/// The harness body: parse, validate, run (shortened); check the properties of the module doc.
fn exercise(text: &str) -> Result<(), TestCaseError> {
    let Ok(mut cfg) = serde_json::from_str::<SimConfig>(text) else {
        return Ok(());
    };
    let plan = match cfg.validate() {
        Ok(plan) => plan,
        Err(e) => {
            check_refusal(&e)?;
            return Ok(());
        }
    };
    if plan.steps > MAX_STEPS {
        #[allow(clippy::cast_precision_loss)]
        let t_final = cfg.solver.dt * MAX_STEPS as f64;
        cfg.solver.t_final = t_final;
        if let Err(e) = cfg.validate() {
            check_refusal(&e)?;
            return Ok(());
        }
    }
    match simulate(&cfg) {
        Ok(out) => {
            for (name, v) in frsmc_core::Metrics::NAMES.iter().zip(out.metrics.values()) {
                prop_assert!(!v.is_nan(), "metric {name} is NaN for a finished run of {text}");
            }
            if let Some(tr) = out.trajectory {
                prop_assert_eq!(tr.len(), cfg.validate().unwrap().samples);
            }
        }
        Err(Error::Diverged { t, state, .. }) => {
            // t = 0 when a signal of the law is already non-finite at the start (a gain that
            // overflows at x0): reported as divergence naming the signal, not run into NaN.
            prop_assert!(t.is_finite() && t >= 0.0, "divergence at t = {t}");
            prop_assert_eq!(state.len(), plan.n);
        }
        Err(e) => prop_assert!(false, "validate accepted a configuration that simulate refused: {e}\n{text}"),
    }
    Ok(())
}

fn check_refusal(e: &Error) -> Result<(), TestCaseError> {
    let field = e.field();
    prop_assert!(field.is_some_and(|f| !f.is_empty()), "a refusal without a field: {e}");
    prop_assert!(!e.to_string().is_empty());
    Ok(())
}

/// The vehicle seeds, by kind (`system`, `open_loop`, `closed_loop`), each valid.
fn vehicle_seeds(kind: &str) -> Vec<Value> {
    static ALL: OnceLock<Value> = OnceLock::new();
    let all = ALL.get_or_init(|| {
        let all: Value = serde_json::from_str(include_str!("data/vehicle_fuzz_seeds.json")).expect("seed file");
        for kind in ["system", "open_loop", "closed_loop"] {
            check_vehicle_seeds(kind, &all);
        }
        all
    });
    all[kind].as_object().expect("a table of seeds").values().cloned().collect()
}

fn check_vehicle_seeds(kind: &str, all: &Value) {
    let seeds: Vec<Value> = all[kind].as_object().expect("a table of seeds").values().cloned().collect();
    assert!(!seeds.is_empty());
    for s in &seeds {
        let text = s.to_string();
        match kind {
            "system" => {
                let cfg: SystemConfig = serde_json::from_str(&text).expect("seed deserialises");
                cfg.validate().expect("seed is valid");
            }
            _ => {
                // The vehicle runs are systems of the one stepper (zero channels or the
                // zigzag's, or the baseline's channels).
                let cfg: SystemConfig = serde_json::from_str(&text).expect("seed deserialises");
                simulate_system(&cfg, &RunContext::default()).expect("seed runs");
            }
        }
    }
}

/// Every value finite (a silent inf or NaN in a finished run's records is the bug).
fn all_finite(name: &str, v: &[f64], text: &str) -> Result<(), TestCaseError> {
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        prop_assert!(false, "{name}[{i}] = {} in a finished run of {text}", v[i]);
    }
    Ok(())
}

/// A refusal or a divergence of a vehicle run; anything else fails the property.
fn vehicle_error(e: &Error) -> Result<(), TestCaseError> {
    match e {
        Error::Diverged { t, state, .. } => {
            prop_assert!(t.is_finite() && *t >= 0.0, "divergence at t = {t}");
            prop_assert_eq!(state.len(), STATES);
            Ok(())
        }
        Error::Interrupted { .. } => {
            prop_assert!(false, "interrupted without a hook");
            Ok(())
        }
        other => check_refusal(other),
    }
}

/// The general form on the vehicle: parse, validate, run (shortened).
fn exercise_system(text: &str) -> Result<(), TestCaseError> {
    let Ok(mut cfg) = serde_json::from_str::<SystemConfig>(text) else {
        return Ok(());
    };
    let plan = match cfg.validate() {
        Ok(plan) => plan,
        Err(e) => return check_refusal(&e),
    };
    if plan.steps > MAX_VEHICLE_STEPS {
        // Shortened to whole samples of every channel (the steps per sample divide it).
        #[allow(clippy::cast_precision_loss)]
        let t_final = cfg.solver.dt * (MAX_VEHICLE_STEPS - MAX_VEHICLE_STEPS % plan.steps_per_sample.max(1)) as f64;
        cfg.solver.t_final = t_final;
        if let Err(e) = cfg.validate() {
            return check_refusal(&e);
        }
    }
    match simulate_system(&cfg, &RunContext::default()) {
        Ok(out) => {
            for m in &out.channel_metrics {
                for (name, v) in frsmc_core::Metrics::NAMES.iter().zip(m.values()) {
                    prop_assert!(
                        v.is_finite() || (*name == "settling_time" && v == f64::INFINITY),
                        "metric {name} = {v} for a finished run of {text}"
                    );
                }
            }
            if let Some(tr) = out.trajectory {
                all_finite("x", &tr.x, text)?;
                for (name, series) in tr.channel_signals() {
                    all_finite(name, series, text)?;
                }
            }
        }
        Err(e @ Error::Diverged { .. }) => vehicle_error(&e)?,
        Err(e) => prop_assert!(false, "validate accepted a configuration that simulate refused: {e}\n{text}"),
    }
    Ok(())
}

/// A vehicle run of the one stepper (open loop, the zigzag, the baseline's flight): parse,
/// run (shortened), every recorded value and metric finite.
fn exercise_vehicle_run(text: &str) -> Result<(), TestCaseError> {
    let Ok(mut cfg) = serde_json::from_str::<SystemConfig>(text) else {
        return Ok(());
    };
    #[allow(clippy::cast_precision_loss)]
    let longest = cfg.solver.dt * MAX_VEHICLE_STEPS as f64;
    if cfg.solver.dt.is_finite() && cfg.solver.dt > 0.0 && cfg.solver.t_final > longest {
        cfg.solver.t_final = longest;
    }
    match simulate_system(&cfg, &RunContext::default()) {
        Ok(out) => {
            if let Some(tr) = &out.trajectory {
                all_finite("t", &tr.t, text)?;
                all_finite("x", &tr.x, text)?;
                all_finite("inputs", &tr.inputs, text)?;
                all_finite("law_signals", &tr.law_signals, text)?;
                prop_assert_eq!(tr.x.len(), STATES * tr.t.len());
            }
            all_finite("switches", &out.switches, text)?;
            for m in &out.channel_metrics {
                for (name, v) in frsmc_core::Metrics::NAMES.iter().zip(m.values()) {
                    prop_assert!(v.is_finite() || *name == "settling_time", "{name} = {v} in {text}");
                }
            }
        }
        Err(e) => vehicle_error(&e)?,
    }
    Ok(())
}

fn exercise_open_loop(text: &str) -> Result<(), TestCaseError> {
    exercise_vehicle_run(text)
}

fn exercise_closed_loop(text: &str) -> Result<(), TestCaseError> {
    exercise_vehicle_run(text)
}

fn mutation() -> impl Strategy<Value = (usize, u8, Value, f64)> {
    (
        any::<usize>(),
        any::<u8>(),
        interesting(),
        prop::sample::select(vec![
            0.0,
            -1.0,
            1e-12,
            1e12,
            1e300,
            0.5,
            3.0,
            5e-324,
            1e-310,
            f64::MAX,
            f64::MIN_POSITIVE,
        ]),
    )
}

proptest! {
    #![proptest_config(config())]

    /// The seeds themselves (each once per case; cheap) and structurally mutated seeds.
    #[test]
    fn structural_mutations(seed in 0usize..5, edits in prop::collection::vec(mutation(), 1..5)) {
        let mut v = seeds().swap_remove(seed);
        for (pick, op, new, factor) in edits {
            mutate(&mut v, pick, op, new, factor);
        }
        exercise(&v.to_string())?;
    }

    /// Byte-level edits of the seeds' JSON text (mostly invalid JSON, sometimes a changed number
    /// or key), after an optional structural edit.
    #[test]
    fn textual_mutations(
        seed in 0usize..5,
        structural in prop::option::of(mutation()),
        edits in prop::collection::vec((any::<usize>(), any::<u8>(), "[-+.eE0-9a-z\"{}\\[\\],:]{0,4}"), 1..5),
    ) {
        let mut v = seeds().swap_remove(seed);
        if let Some((pick, op, new, factor)) = structural {
            mutate(&mut v, pick, op, new, factor);
        }
        let mut s = v.to_string();
        for (pos, op, ins) in edits {
            mutate_text(&mut s, pos, op, &ins);
        }
        exercise(&s)?;
    }

    /// Arbitrary text.
    #[test]
    fn arbitrary_text(s in "\\PC{0,300}") {
        exercise(&s)?;
    }

    /// Structurally mutated vehicle configurations of the general form.
    #[test]
    fn vehicle_system_mutations(seed in any::<prop::sample::Index>(), edits in prop::collection::vec(mutation(), 1..5)) {
        let mut seeds = vehicle_seeds("system");
        let mut v = seeds.swap_remove(seed.index(seeds.len()));
        for (pick, op, new, factor) in edits {
            mutate(&mut v, pick, op, new, factor);
        }
        exercise_system(&v.to_string())?;
    }

    /// Structurally mutated open-loop and closed-loop (baseline autopilot) vehicle runs.
    #[test]
    fn vehicle_run_mutations(
        closed in any::<bool>(),
        seed in any::<prop::sample::Index>(),
        edits in prop::collection::vec(mutation(), 1..5),
    ) {
        let mut seeds = vehicle_seeds(if closed { "closed_loop" } else { "open_loop" });
        let mut v = seeds.swap_remove(seed.index(seeds.len()));
        for (pick, op, new, factor) in edits {
            mutate(&mut v, pick, op, new, factor);
        }
        if closed {
            exercise_closed_loop(&v.to_string())?;
        } else {
            exercise_open_loop(&v.to_string())?;
        }
    }
}
