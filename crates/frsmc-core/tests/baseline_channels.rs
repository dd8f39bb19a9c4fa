//! The baseline autopilot's depth and heading channels as channel kinds of the general
//! simulator (`"kind": "baseline_depth"`, `"baseline_heading"`) on the `remus100` plant:
//! the same run with the propeller held as an input or on a command profile (the stage
//! before the channels, as `fly` drives it), recorded at the samples, the same in
//! deviation coordinates about an operating point, mixed with an FRSMC channel, and bad
//! channels named by their field.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::needless_range_loop)]

use frsmc_core::{simulate_system, Metrics, RunContext, RunOutput, SystemConfig};
use serde_json::{json, Value};

fn config(v: &Value) -> SystemConfig {
    serde_json::from_value(v.clone()).unwrap()
}

fn run(v: &Value) -> RunOutput {
    simulate_system(&config(v), &RunContext::default()).unwrap()
}

fn field_of(v: &Value) -> String {
    let err = simulate_system(&config(v), &RunContext::default()).unwrap_err();
    err.field().unwrap_or_default().to_string()
}

/// The reference manoeuvre: dive to 30 m and turn to 50 deg at 1525 rpm in a 0.5 m/s current
/// towards 170 deg, from rest, 200 s; the autopilot at 50 Hz, RK4 at 100 Hz.
fn channel_run(t_final: f64) -> Value {
    json!({
        "plant": {"type": "remus100", "vehicle": {"current_speed": 0.5, "current_direction": 170.0_f64.to_radians()}},
        "channels": [
            {"kind": "baseline_heading", "setpoint": 50.0_f64.to_radians(), "sample_time": 0.02},
            {"kind": "baseline_depth", "setpoint": 30.0, "gains": {}},
        ],
        "inputs": [0.0, 0.0, 1525.0],
        "solver": {"dt": 0.01, "t_final": t_final},
    })
}

/// The same run with the propeller on a constant profile, recorded at the samples (every
/// second step), as `frsmc.vehicles.fly` runs it.
fn fly_run(t_final: f64) -> Value {
    let mut v = channel_run(t_final);
    v.as_object_mut().unwrap().remove("inputs");
    v["profiles"] = json!([null, null, {"type": "constant", "value": 1525.0}]);
    v["record"] = json!({"every": 2, "last": true});
    v
}

/// The compared metrics of `Metrics` and `ChannelMetrics`, in the same order.
fn compared(m: &Metrics) -> [f64; 7] {
    [m.settling_time, m.overshoot, m.iae, m.max_abs_fin, m.fin_total_variation, m.saturation_time, m.final_value]
}

#[test]
fn the_propeller_held_or_on_a_profile_is_the_same_run_to_the_bit() {
    let out = run(&channel_run(200.0));
    let fly_out = run(&fly_run(200.0));
    let fly = fly_out.trajectory.as_ref().unwrap();
    let tr = out.trajectory.unwrap();
    let (len, samples) = (tr.len(), fly.len());
    assert_eq!(len, 20_001);
    assert_eq!(samples, 10_001);
    // fly records at the samples (every second step).
    for i in 0..15 {
        for k in 0..samples {
            let (a, b) = (tr.x[i * len + 2 * k], fly.x[i * samples + k]);
            assert_eq!(a.to_bits(), b.to_bits(), "state {i} at t = {}: {a} vs {b}", fly.t[k]);
        }
    }
    for (j, name) in ["heading", "depth"].iter().enumerate() {
        assert_eq!(compared(&out.channel_metrics[j]), compared(&fly_out.channel_metrics[j]), "{name}");
    }
    // The profile's input is recorded with the channels' commands.
    assert_eq!(fly.m, 3);
    for k in 0..samples {
        assert_eq!(fly.inputs[2 * samples + k], 1525.0);
        assert_eq!(fly.inputs[samples + k].to_bits(), fly.u[samples + k].to_bits());
    }
    // The published end values of the reference manoeuvre hold in the channel path.
    let (heading, depth) = (&out.channel_metrics[0], &out.channel_metrics[1]);
    assert!((depth.final_value - 29.73).abs() < 5e-3, "{}", depth.final_value);
    assert!((heading.final_value.to_degrees() - 49.999).abs() < 5e-4, "{}", heading.final_value.to_degrees());
    assert_eq!(depth.overshoot, 0.0);
    assert!(depth.max_abs_fin.to_degrees() <= 9.2, "{}", depth.max_abs_fin.to_degrees());
    // The channel's recorded y_ref is the set point; its u is the command sent to the fin.
    for k in [0, 777, len - 1] {
        assert_eq!(tr.y_ref[len + k], 30.0);
        assert_eq!(tr.y[len + k], tr.x[2 * len + k]);
    }
}

#[test]
fn about_an_operating_point_the_run_is_the_same_to_round_off() {
    // Any operating point: the plant's coordinates shift by it, the autopilots add it back.
    let x_op: Vec<f64> =
        (0..15).map(|i| [0.3, -0.2, 4.0, 0.01, -0.02, 0.4][i % 6] * f64::from(i as u8 + 1) / 6.0).collect();
    let u_op = [0.01, -0.02, 1400.0];
    let mut cfg = channel_run(100.0);
    cfg["plant"]["trim"] = json!({"state": x_op, "command": u_op});
    cfg["x0"] = json!(x_op.iter().map(|v| -v).collect::<Vec<_>>());
    cfg["inputs"] = json!([0.0, 0.0, 1525.0 - 1400.0]);
    let shifted = run(&cfg);
    let plain = run(&channel_run(100.0));
    let (a, b) = (shifted.trajectory.clone().unwrap(), plain.trajectory.clone().unwrap());
    let len = a.len();
    let mut worst = 0.0f64;
    for i in 0..15 {
        let scale = (0..len).fold(1e-3f64, |m, k| m.max(b.x[i * len + k].abs()));
        for k in 0..len {
            worst = worst.max((a.x[i * len + k] + x_op[i] - b.x[i * len + k]).abs() / scale);
        }
    }
    eprintln!("about an operating point: worst state difference / peak = {worst:.2e}");
    assert!(worst < 1e-9, "{worst:e}");
    for j in 0..2 {
        let (ma, mb) = (compared(&shifted.channel_metrics[j]), compared(&plain.channel_metrics[j]));
        for (x, y) in ma.iter().zip(mb) {
            assert!(*x == y || (x - y).abs() <= 1e-9 * y.abs().max(1.0), "channel {j}: {ma:?} vs {mb:?}");
        }
    }
}

#[test]
fn an_frsmc_heading_channel_and_the_baseline_depth_channel_run_together() {
    let heading = json!({
        "input": 0, "states": [7, 11, 5],
        "nominal": {"a": [[-2.45e-5, -1.2582, 0.0], [0.0, -1.0, 0.0], [0.0, 0.9998, 0.0]],
                    "b": [-0.3834, 2.3876, 0.0], "c": [0.0, 0.0, 1.0]},
        "surface": {"g": [0.0, 0.419, 0.377], "lambda": 0.105},
        "law": {"gain": {"type": "fuzzy", "k_max": 0.5},
                "switching": {"type": "saturation", "boundary_layer": 0.05},
                "sample_time": 0.02, "actuator": {"max_abs": 0.26}},
        "reference": {"type": "raised_sine", "amplitude": 0.436, "duration": 25.0}
    });
    let mut cfg = channel_run(200.0);
    cfg["channels"][0] = heading;
    let out = run(&cfg);
    let (h, d) = (&out.channel_metrics[0], &out.channel_metrics[1]);
    // The raised sine of amplitude 0.436 rad ends at 0.872 rad (50 deg).
    assert!(h.settling_time < 200.0 && (h.final_value - 0.872).abs() < 0.01, "{h:?}");
    assert!(d.settling_time < 200.0 && (d.final_value - 30.0).abs() < 0.6, "{d:?}");
    // The baseline depth channel alone (heading held) dives the same way to within the
    // coupling with the turn: a check that the mixed run wires the depth channel alike.
    let mut alone = channel_run(200.0);
    alone["channels"] = json!([alone["channels"][1]]);
    let a = run(&alone).channel_metrics[0];
    assert!((a.final_value - d.final_value).abs() < 0.5, "{} vs {}", a.final_value, d.final_value);
}

#[test]
fn bad_baseline_channels_are_named_by_their_field() {
    let mut c = channel_run(10.0);
    c["channels"][1]["gains"] = json!({"kp_z": -1.0});
    assert_eq!(field_of(&c), "channels[1].gains.kp_z");
    let mut c = channel_run(10.0);
    c["channels"][0]["gains"] = json!({"lam": 0.0});
    assert_eq!(field_of(&c), "channels[0].gains.lam");
    let mut c = channel_run(10.0);
    c["channels"][1]["kind"] = json!("baseline_heading");
    assert_eq!(field_of(&c), "channels[1].input");
    let mut c = channel_run(10.0);
    c["channels"][1]["setpoint"] = json!(-3.0);
    assert_eq!(field_of(&c), "channels[1].setpoint");
    let mut c = channel_run(10.0);
    c["channels"][0]["sample_time"] = json!(0.015);
    assert_eq!(field_of(&c), "channels[0].sample_time");
    // On a plant other than the vehicle.
    let lti = json!({
        "plant": {"type": "lti", "a": [[0.0]], "b": [[1.0]]},
        "channels": [{"kind": "baseline_depth", "setpoint": 1.0}],
        "solver": {"dt": 0.01, "t_final": 1.0},
    });
    assert_eq!(field_of(&lti), "channels[0].kind");
    // Keys of the other kind, unknown gains and a missing set point are parse errors.
    for (bad, needle) in [
        (json!({"kind": "baseline_depth", "setpoint": 1.0, "input": 1}), "`input` is a key of an FRSMC channel"),
        (json!({"kind": "baseline_depth", "setpoint": 1.0, "states": [2]}), "`nominal` is missing"),
        (json!({"kind": "baseline_depth", "setpoint": 1.0, "gains": {"lam": 0.1}}), "unknown field `lam`"),
        (json!({"kind": "baseline_heading"}), "missing field `setpoint`"),
        (json!({"kind": "frsmc", "setpoint": 1.0}), "`setpoint` is a key of a baseline channel"),
        (json!({"kind": "pid", "setpoint": 1.0}), "unknown variant `pid`"),
    ] {
        let mut c = channel_run(10.0);
        c["channels"][0] = bad;
        let err = serde_json::from_value::<SystemConfig>(c).unwrap_err().to_string();
        assert!(err.contains(needle), "{err}");
    }
}

#[test]
fn a_configuration_with_baseline_channels_round_trips_through_serde() {
    let mut c = channel_run(10.0);
    c["channels"][1]["gains"] = json!({"kp_z": 0.2, "t_z": 50.0});
    // The depth channel on instruments: a depth sensor on z of the block (q, theta, z).
    c["channels"][1]["states"] = json!([10, 4, 2]);
    c["channels"][1]["nominal"] = json!({"a": [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.5, 0.0]], "b": [-1.0, 0.0, 0.0], "c": [0.0, 0.0, 1.0]});
    c["channels"][1]["estimator"] = json!({"kind": "raw", "instruments": [
        {"name": "sensors.q", "state": 0, "noise_std": 0.0, "rate": 50.0},
        {"name": "sensors.theta", "state": 1, "noise_std": 0.0, "rate": 50.0},
        {"name": "sensors.z", "state": 2, "noise_std": 0.0, "rate": 50.0}]});
    let cfg = config(&c);
    let back: SystemConfig = serde_json::from_str(&serde_json::to_string(&cfg).unwrap()).unwrap();
    assert_eq!(back, cfg);
    assert_eq!(run(&c).channel_metrics, simulate_system(&back, &RunContext::default()).unwrap().channel_metrics);
}
