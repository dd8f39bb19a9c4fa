//! FRSMC channels on the REMUS 100 through the general simulator (`{"type": "remus100"}`):
//! the same RK4 steps as the open-loop runs (to the bit), determinism and batches on 1 and 2
//! workers, and bad channel configurations named by their field.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use frsmc_core::{run_system_batch_with, simulate_system, Error, RunContext, SystemConfig};
use serde_json::{json, Value};

/// A start away from rest, so that every term of the derivative is exercised.
const X0: [f64; 15] = [3.0, -1.0, 20.0, 0.02, -0.05, 0.6, 2.3, 0.1, -0.05, 0.01, 0.02, 0.08, 0.05, -0.03, 1450.0];

fn config(v: &Value) -> SystemConfig {
    serde_json::from_value(v.clone()).unwrap()
}

/// A channel whose law is identically zero (A_o = 0, lambda = 0, k = 0): the rudder command
/// stays 0, so the run is the open-loop vehicle with held inputs.
fn inert_channel() -> Value {
    json!({
        "input": 0, "states": [7, 11, 5],
        "nominal": {"a": [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]], "b": [1.0, 0.0, 0.0], "c": [0.0, 0.0, 1.0]},
        "surface": {"g": [1.0, 0.0, 0.0], "lambda": 0.0},
        "law": {"gain": {"type": "fixed", "k": 0.0}, "switching": {"type": "sign"}},
        "reference": {"type": "constant", "value": 0.0}
    })
}

/// The heading channel on (v, r, psi): the linearised steering block at 1525 rpm as its
/// nominal model and a surface of that block's root-locus design (docs/vehicles.md), the
/// fuzzy gain and the fin's 15 deg.
fn heading_channel() -> Value {
    json!({
        "input": 0, "states": [7, 11, 5],
        "nominal": {"a": [[-2.45e-5, -1.2582, 0.0], [0.0, -1.0, 0.0], [0.0, 0.9998, 0.0]],
                    "b": [-0.3834, 2.3876, 0.0], "c": [0.0, 0.0, 1.0]},
        "surface": {"g": [0.0, 0.419, 0.377], "lambda": 0.105},
        "law": {"gain": {"type": "fuzzy", "k_max": 0.5},
                "switching": {"type": "saturation", "boundary_layer": 0.05},
                "sample_time": 0.02, "actuator": {"max_abs": 0.26}},
        "reference": {"type": "raised_sine", "amplitude": 0.436, "duration": 25.0}
    })
}

/// The depth channel on (q, theta, z) with the diving block as its nominal model.
fn depth_channel() -> Value {
    json!({
        "input": 1, "states": [10, 4, 2],
        "nominal": {"a": [[-1.4471, -0.8167, 0.0], [0.9998, 0.0, 0.0], [0.0, -2.5536, 0.0]],
                    "b": [-3.3425, 0.0, 0.0], "c": [0.0, 0.0, 1.0]},
        "surface": {"g": [-0.3, -1.2, -0.4], "lambda": -0.05},
        "law": {"gain": {"type": "fixed", "k": 0.05},
                "switching": {"type": "saturation", "boundary_layer": 0.1},
                "sample_time": 0.02, "actuator": {"max_abs": 0.26}},
        "reference": {"type": "step", "time": 5.0, "value": 2.0}
    })
}

fn vehicle_run(channels: Vec<Value>, t_final: f64) -> Value {
    json!({
        "plant": {"type": "remus100", "vehicle": {"current_speed": 0.3, "current_direction": 1.0}},
        "channels": channels,
        "inputs": [0.0, 0.0, 1525.0],
        "solver": {"dt": 0.01, "t_final": t_final},
        "x0": X0,
    })
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn an_inert_channel_on_the_vehicle_is_the_open_loop_run_to_the_bit() {
    let mut general = vehicle_run(vec![inert_channel()], 20.0);
    general["inputs"] = json!([0.0, 0.04, 1200.0]);
    let out = simulate_system(&config(&general), &RunContext::default()).unwrap();
    let tr = out.trajectory.unwrap();
    // The same vehicle open loop: zero channels, the inputs on constant profiles.
    let c = |v: f64| json!({"type": "constant", "value": v});
    let open = json!({
        "plant": general["plant"].clone(),
        "channels": [],
        "profiles": [c(0.0), c(0.04), c(1200.0)],
        "x0": X0.to_vec(),
        "solver": {"dt": 0.01, "t_final": 20.0},
    });
    let reference = simulate_system(&config(&open), &RunContext::default()).unwrap().trajectory.unwrap();
    assert_eq!(tr.t.len(), reference.t.len());
    assert_eq!(bits(&tr.t), bits(&reference.t));
    // Both are (15, S) row-major. A test that can fail: the vehicle moved.
    assert_eq!(bits(&tr.x), bits(&reference.x));
    let s = reference.t.len();
    assert!((reference.x[5 * s + s - 1] - X0[5]).abs() > 0.01, "the heading changed over the run");
    assert_eq!(reference.inputs[s..2 * s].iter().filter(|v| **v == 0.04).count(), s);
    assert!(tr.u.iter().all(|u| *u == 0.0));
}

#[test]
fn a_trim_shifts_coordinates_without_changing_the_motion() {
    // The same run written about an operating point: states and held inputs as deviations.
    let mut absolute = vehicle_run(vec![inert_channel()], 10.0);
    absolute["inputs"] = json!([0.0, 0.04, 1200.0]);
    let x_op: Vec<f64> = X0.iter().map(|v| 0.5 * v).collect();
    let u_op = [0.0, 0.02, 1000.0];
    let mut shifted = absolute.clone();
    shifted["plant"]["trim"] = json!({"state": x_op, "command": u_op});
    shifted["x0"] = json!(X0.iter().zip(&x_op).map(|(a, b)| a - b).collect::<Vec<_>>());
    shifted["inputs"] = json!([0.0, 0.02, 200.0]);
    let a = simulate_system(&config(&absolute), &RunContext::default()).unwrap().trajectory.unwrap();
    let b = simulate_system(&config(&shifted), &RunContext::default()).unwrap().trajectory.unwrap();
    let s = a.t.len();
    let mut worst: f64 = 0.0;
    for (i, op) in x_op.iter().enumerate() {
        let (ra, rb) = (&a.x[i * s..(i + 1) * s], &b.x[i * s..(i + 1) * s]);
        let scale = ra.iter().fold(1.0, |m: f64, v| m.max(v.abs()));
        for (va, vb) in ra.iter().zip(rb) {
            worst = worst.max((va - (vb + op)).abs() / scale);
        }
    }
    // Round-off of the shift only (the deviations are added back in every stage).
    assert!(worst < 1e-12, "worst relative difference {worst:e}");
}

#[test]
fn two_channels_on_the_vehicle_are_deterministic_and_the_same_on_1_and_2_workers() {
    let two = config(&vehicle_run(vec![heading_channel(), depth_channel()], 30.0));
    let a = simulate_system(&two, &RunContext::default()).unwrap();
    let b = simulate_system(&two, &RunContext::default()).unwrap();
    assert_eq!(a, b);
    let ta = a.trajectory.as_ref().unwrap();
    assert_eq!(ta.channels, 2);
    // The loops act (no trim here, so y is the absolute heading, starting at 0.6 rad): the
    // heading reaches its set point of 0.872 rad to within a tenth of the travel.
    let s = ta.t.len();
    let psi_end = ta.x[5 * s + s - 1];
    assert!((psi_end - 0.872).abs() < 0.087, "psi(30 s) = {psi_end}");

    let mut runs = Vec::new();
    for k in 0..4 {
        let mut v = vehicle_run(vec![heading_channel(), depth_channel()], 10.0);
        v["plant"]["vehicle"]["current_speed"] = json!(0.2 * f64::from(k));
        v["record"] = json!({"trajectory": k % 2 == 0});
        runs.push(config(&v));
    }
    let one = run_system_batch_with(&runs, Some(1), &RunContext::default()).unwrap();
    let two = run_system_batch_with(&runs, Some(2), &RunContext::default()).unwrap();
    for (i, (x, y)) in one.iter().zip(&two).enumerate() {
        let (x, y) = (x.as_ref().unwrap(), y.as_ref().unwrap());
        assert_eq!(x, y, "run {i}");
        let alone = simulate_system(&runs[i], &RunContext::default()).unwrap();
        assert_eq!(&alone, x, "run {i} alone");
    }
    // The currents differ, so do the runs.
    assert_ne!(one[0].as_ref().unwrap().channel_metrics, one[1].as_ref().unwrap().channel_metrics);
}

fn error_field(v: &Value) -> String {
    match simulate_system(&config(v), &RunContext::default()) {
        Err(Error::Invalid { field, .. } | Error::Shape { field, .. }) => field,
        other => panic!("expected a configuration error, got {other:?}"),
    }
}

#[test]
fn bad_vehicle_channels_name_their_field() {
    let mut v = vehicle_run(vec![heading_channel()], 1.0);
    v["channels"][0]["states"] = json!([7, 11, 15]);
    assert_eq!(error_field(&v), "channels[0].states[2]");

    let mut v = vehicle_run(vec![heading_channel(), depth_channel()], 1.0);
    v["channels"][1]["input"] = json!(0);
    assert_eq!(error_field(&v), "channels[1].input");

    let mut v = vehicle_run(vec![heading_channel(), depth_channel()], 1.0);
    v["channels"][1]["states"] = json!([10, 4]);
    assert_eq!(error_field(&v), "channels[1].states");

    let mut v = vehicle_run(vec![heading_channel()], 1.0);
    v["channels"][0]["states"] = json!([11, 5]);
    assert_eq!(error_field(&v), "channels");

    let mut v = vehicle_run(vec![heading_channel()], 1.0);
    v["channels"][0]["input"] = json!(3);
    assert_eq!(error_field(&v), "channels[0].input");

    let mut v = vehicle_run(vec![heading_channel()], 1.0);
    v["inputs"] = json!([0.0, 0.0, 2000.0]);
    assert_eq!(error_field(&v), "inputs[2]");

    let mut v = vehicle_run(vec![heading_channel()], 1.0);
    v["plant"]["vehicle"]["mass"] = json!(-1.0);
    assert_eq!(error_field(&v), "plant.vehicle.mass");

    let mut v = vehicle_run(vec![heading_channel()], 1.0);
    v["plant"]["trim"] = json!({"state": vec![0.0; 15], "command": [0.0, 0.5, 1525.0]});
    assert_eq!(error_field(&v), "plant.trim.command[1]");

    let mut v = vehicle_run(vec![heading_channel()], 1.0);
    v["x0"][4] = json!(std::f64::consts::FRAC_PI_2);
    assert_eq!(error_field(&v), "x0[4]");
}
