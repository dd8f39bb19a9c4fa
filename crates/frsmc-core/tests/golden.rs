//! The golden metrics: every run `frsmc reproduce` makes (`tests/data/golden_reproduce.json`,
//! recorded through the Python package by `scripts/record_golden.py`) and a set of core runs
//! covering each mode of the law (`tests/data/golden_core.json`, recorded by the ignored test
//! below), replayed through the core and compared bit for bit. The fixtures were recorded on
//! the tree before the core's restructuring into config / model / sim; a change that moves a
//! single bit of any metric fails here.
//!
//! Re-record the core set (only on a tree whose numbers are known good):
//! `cargo test -p frsmc-core --profile fasttest --test golden -- --ignored record_golden_core`

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::path::PathBuf;

use common::{diving, fixed_law, steering};
use frsmc_core::{
    simulate, AntiWindup, Defuzzifier, Discretization, GainConfig, Metrics, SimConfig, SurfaceKind, Switching,
    TunerConfig,
};
use serde_json::{json, Value};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

fn bits(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

/// The core runs of the fixture: each paper scenario and each mode of the law once.
fn core_runs() -> Vec<(String, SimConfig)> {
    let mut runs = Vec::new();
    for eta in [1.0, 2.0, 3.0] {
        runs.push((format!("steering eta={eta}"), steering(eta)));
    }
    for eta in [1.0, 2.0, 3.0] {
        for da11 in [-0.1, 0.1] {
            runs.push((format!("diving eta={eta} da11={da11}"), diving(eta, da11, true)));
        }
    }
    let mut c = steering(2.0);
    c.law.sampled = true;
    // Recorded before the digital law and anti-windup existed: the law of that time.
    c.law.discretization = Discretization::Held;
    runs.push(("steering sampled".into(), c));
    let mut c = steering(3.0);
    c.solver.t_final = 40.0;
    c.law.actuator.max_rate = Some(0.5);
    c.law.anti_windup = Some(AntiWindup::None);
    runs.push(("steering rate limit".into(), c.clone()));
    c.law.sampled = true;
    c.law.discretization = Discretization::Held;
    runs.push(("steering sampled rate limit".into(), c));
    let mut c = steering(3.0);
    c.law.actuator.max_abs = Some(0.3);
    c.law.anti_windup = Some(AntiWindup::None);
    runs.push(("steering magnitude limit".into(), c));
    let mut c = steering(3.0);
    c.law.gain = GainConfig::Bound { alpha: vec![0.3, 0.4, 0.0], alpha_w: 0.05, alpha_0: 0.1 };
    runs.push(("steering bound gain".into(), c.clone()));
    c.law.switching = Switching::Sign;
    runs.push(("steering bound gain sign".into(), c));
    let mut c = steering(2.0);
    c.surface.kind = SurfaceKind::Classic;
    c.surface.lambda = 0.0;
    c.law = fixed_law(0.0);
    runs.push(("steering classic nominal".into(), c.clone()));
    c.law = common::fuzzy_law();
    runs.push(("steering classic fuzzy".into(), c));
    let mut c = diving(2.0, 0.1, true);
    c.law.gain = GainConfig::Fuzzy {
        tuner: TunerConfig { defuzzifier: Defuzzifier::Centroid, ..TunerConfig::default() },
        k0: 1.0,
        k_min: 0.5,
        k_max: 20.0,
        dead_zone: 0.0,
    };
    c.x0 = Some(vec![0.01, -0.02, 0.5]);
    runs.push(("diving centroid x0".into(), c));
    for r in &mut runs {
        r.1.record.trajectory = false;
    }
    runs
}

/// The metrics the fixtures were recorded with (later ones are newer than the fixtures).
const RECORDED: usize = 11;

fn check(file: &str) -> usize {
    let text = std::fs::read_to_string(data(file)).unwrap();
    let doc: Value = serde_json::from_str(&text).unwrap();
    let runs = doc["runs"].as_array().unwrap();
    assert!(!runs.is_empty(), "{file}: no runs");
    let mut failures = Vec::new();
    for run in runs {
        let name = run["name"].as_str().unwrap();
        let cfg: SimConfig = serde_json::from_value(run["config"].clone()).unwrap();
        let out = simulate(&cfg).unwrap_or_else(|e| panic!("{file} {name}: {e}"));
        for (metric, value) in Metrics::NAMES.iter().zip(out.metrics.values()).take(RECORDED) {
            let want = run["metrics"][metric].as_str().unwrap_or_else(|| panic!("{name}: no {metric}"));
            if bits(value) != want {
                failures.push(format!("{name} {metric}: {value:e} ({}) vs {want}", bits(value)));
            }
        }
    }
    assert!(failures.is_empty(), "{file}: {} metrics differ:\n{}", failures.len(), failures.join("\n"));
    runs.len()
}

#[test]
fn reproduce_runs_are_bit_identical() {
    assert!(check("golden_reproduce.json") >= 10);
}

#[test]
fn core_runs_are_bit_identical() {
    assert_eq!(check("golden_core.json"), core_runs().len());
}

#[test]
#[ignore = "writes the fixture; run by hand on a known-good tree"]
fn record_golden_core() {
    let runs: Vec<Value> = core_runs()
        .into_iter()
        .map(|(name, cfg)| {
            let m = simulate(&cfg).unwrap_or_else(|e| panic!("{name}: {e}")).metrics;
            let metrics: serde_json::Map<String, Value> =
                Metrics::NAMES.iter().zip(m.values()).map(|(k, v)| ((*k).to_string(), json!(bits(v)))).collect();
            let decimal: serde_json::Map<String, Value> = Metrics::NAMES
                .iter()
                .zip(m.values())
                .map(|(k, v)| ((*k).to_string(), json!(format!("{v:e}"))))
                .collect();
            json!({"name": name, "config": serde_json::to_value(&cfg).unwrap(), "metrics": metrics, "decimal": decimal})
        })
        .collect();
    let doc =
        json!({"about": "core runs of each law mode; written by tests/golden.rs record_golden_core", "runs": runs});
    std::fs::write(data("golden_core.json"), serde_json::to_string_pretty(&doc).unwrap() + "\n").unwrap();
}
