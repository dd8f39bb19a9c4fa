//! The one stepper runs what the vehicle runners ran: an open-loop run is a `SystemConfig`
//! with zero channels and command profiles on its inputs, the zigzag a one-channel run of the
//! relay law (`"kind": "zigzag"`), the baseline autopilot's flight with the reference
//! implementation's forward Euler `solver.stepping = "reference"`. Checked on both vehicles,
//! with the bad inputs named by their field.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::needless_range_loop)]

use frsmc_core::{simulate_system, Error, RunContext, RunOutput, SystemConfig};
use serde_json::{json, Value};

fn run(v: &Value) -> RunOutput {
    let cfg: SystemConfig = serde_json::from_value(v.clone()).unwrap();
    simulate_system(&cfg, &RunContext::default()).unwrap()
}

fn field_of(v: &Value) -> String {
    let cfg: SystemConfig = serde_json::from_value(v.clone()).unwrap();
    match simulate_system(&cfg, &RunContext::default()) {
        Err(e) => e.field().unwrap_or_default().to_string(),
        Ok(_) => panic!("accepted {v}"),
    }
}

/// A turn of the REMUS 100 from 2 m/s: rudder 10 deg, the stern plane on steps, the
/// propeller on a table.
fn remus_turn(t_final: f64) -> Value {
    let mut x0 = vec![0.0; 15];
    x0[6] = 2.0;
    x0[14] = 1400.0;
    json!({
        "plant": {"type": "remus100", "vehicle": {"current_speed": 0.2}},
        "channels": [],
        "profiles": [
            {"type": "constant", "value": 10f64.to_radians()},
            {"type": "steps", "initial": 0.0, "times": [5.0], "values": [0.02]},
            {"type": "table", "t": [0.0, 10.0], "y": [1400.0, 1525.0]},
        ],
        "x0": x0,
        "solver": {"dt": 0.01, "t_final": t_final},
    })
}

#[test]
fn an_open_loop_run_is_zero_channels_and_profiles() {
    let out = run(&remus_turn(40.0));
    assert_eq!(out.steps, 4000);
    assert!(out.channel_metrics.is_empty() && out.switches.is_empty());
    let tr = out.trajectory.unwrap();
    let s = tr.len();
    assert_eq!((s, tr.m, tr.inputs.len()), (4001, 3, 3 * s));
    // The profiles as applied: the rudder constant, the step at 5 s, the table interpolated
    // (1462.5 rpm at 5 s).
    assert!(tr.inputs[..s].iter().all(|v| *v == 10f64.to_radians()));
    assert_eq!((tr.inputs[s + 499], tr.inputs[s + 500]), (0.0, 0.02));
    assert!((tr.inputs[2 * s + 500] - 1462.5).abs() < 1e-9);
    // It turns to starboard.
    assert!(tr.x[5 * s + s - 1] > 1.0, "psi {}", tr.x[5 * s + s - 1]);
}

/// RK4 of the open-loop run against an independent one written here (the plant's derivative
/// from the general simulator's single-state call, u held as the profile at each stage).
#[test]
fn the_open_loop_run_is_classic_rk4_of_the_vehicle() {
    use frsmc_core::vehicle::{Remus100, VehicleConfig};
    use frsmc_core::Dynamics;
    use nalgebra::SVector;
    let out = run(&remus_turn(2.0));
    let tr = out.trajectory.unwrap();
    let v = Remus100::new(&VehicleConfig { current_speed: 0.2, ..VehicleConfig::default() }).unwrap();
    let u = |t: f64| SVector::<f64, 3>::new(10f64.to_radians(), 0.0, 1400.0 + 12.5 * t);
    let mut x = SVector::<f64, 15>::zeros();
    x[6] = 2.0;
    x[14] = 1400.0;
    let h = 0.01;
    for k in 0..200 {
        let t = f64::from(k) * h;
        let k1 = v.deriv(t, &x, &u(t));
        let k2 = v.deriv(t, &(x + k1 * (h / 2.0)), &u(t + h / 2.0));
        let k3 = v.deriv(t, &(x + k2 * (h / 2.0)), &u(t + h / 2.0));
        let k4 = v.deriv(t, &(x + k3 * h), &u(t + h));
        x += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
    }
    let s = tr.len();
    for i in 0..15 {
        let got = tr.x[i * s + s - 1];
        assert!((got - x[i]).abs() <= 1e-12 * x[i].abs().max(1.0), "state {i}: {got} vs {}", x[i]);
    }
}

fn zigzag(plant: Value, x0: Vec<f64>, profiles: Value) -> Value {
    json!({
        "plant": plant,
        "channels": [{"kind": "zigzag", "rudder": 10f64.to_radians(), "check": 10f64.to_radians()}],
        "profiles": profiles,
        "x0": x0,
        "solver": {"dt": 0.01, "t_final": 60.0},
    })
}

/// The relay: the rudder at +-rudder, switched at the grid point where the heading change
/// passes the check angle, and the heading's peaks beyond it.
fn check_zigzag(out: RunOutput, rudder_state_of_heading: usize) {
    let sw = out.switches.clone();
    assert!(sw.len() >= 3, "switches {sw:?}");
    let tr = out.trajectory.unwrap();
    let s = tr.len();
    let check = 10f64.to_radians();
    let psi = &tr.x[rudder_state_of_heading * s..(rudder_state_of_heading + 1) * s];
    for (n, &t) in sw.iter().enumerate() {
        let k = (t / 0.01).round() as usize;
        // The first switch on the side the heading turned to, then alternating.
        let first = (psi[(sw[0] / 0.01).round() as usize] - psi[0]).signum();
        let side = if n % 2 == 0 { first } else { -first };
        let rudder = if n % 2 == 0 { 1.0 } else { -1.0 };
        // At the switch the change has passed the check, one step earlier it had not.
        assert!(side * (psi[k] - psi[0]) >= check && side * (psi[k - 1] - psi[0]) < check, "switch {n} at {t}");
        // The rudder (the channel's u) changes side there.
        assert_eq!(tr.u[k - 1], rudder * 10f64.to_radians());
        assert_eq!(tr.u[k], -rudder * 10f64.to_radians());
    }
}

#[test]
fn the_zigzag_is_a_relay_channel_on_both_vehicles() {
    let mut x0 = vec![0.0; 15];
    x0[6] = 2.0;
    x0[14] = 1400.0;
    let remus = zigzag(
        json!({"type": "remus100"}),
        x0,
        json!([null, {"type": "constant", "value": 0.0}, {"type": "constant", "value": 1400.0}]),
    );
    let out = run(&remus);
    // The REMUS 100 turns to starboard under a positive rudder.
    assert!(out.trajectory.as_ref().unwrap().x[5 * 6001 + 100] > 0.0);
    check_zigzag(out, 5);
    let mut x0 = vec![0.0; 17];
    x0[6] = 2.0;
    x0[16] = 1000.0;
    let c = |v: f64| json!({"type": "constant", "value": v});
    let nps = zigzag(json!({"type": "nps_auv2"}), x0, json!([null, c(0.0), c(0.0), c(0.0), c(1000.0)]));
    check_zigzag(run(&nps), 5);
}

#[test]
fn an_nps_auv2_turn_runs_open_loop() {
    let mut x0 = vec![0.0; 17];
    x0[6] = 2.0;
    x0[16] = 1000.0;
    let c = |v: f64| json!({"type": "constant", "value": v});
    let out = run(&json!({
        "plant": {"type": "nps_auv2"},
        "channels": [],
        "profiles": [c(0.2), c(0.0), c(0.0), c(0.0), c(1000.0)],
        "x0": x0,
        "solver": {"dt": 0.01, "t_final": 30.0},
    }));
    let tr = out.trajectory.unwrap();
    let s = tr.len();
    assert_eq!((tr.m, tr.n), (5, 17));
    assert!(tr.x[5 * s + s - 1].abs() > 0.5, "psi {}", tr.x[5 * s + s - 1]);
}

#[test]
fn bad_profiles_and_steppings_are_named() {
    let mut v = remus_turn(1.0);
    v["profiles"][0]["value"] = json!(1.0);
    assert_eq!(field_of(&v), "profiles[0].value");
    let mut v = remus_turn(1.0);
    v["profiles"] = json!([null]);
    assert_eq!(field_of(&v), "profiles");
    let mut v = remus_turn(1.0);
    v["profiles"][1] = json!({"type": "steps", "times": [2.0, 1.0], "values": [0.0, 0.0]});
    assert_eq!(field_of(&v), "profiles[1].times[1]");
    // A profile on an input a channel drives.
    let mut v = remus_turn(1.0);
    v["channels"] = json!([{"kind": "zigzag", "rudder": 0.1, "check": 0.1}]);
    assert_eq!(field_of(&v), "profiles[0]");
    v["profiles"][0] = Value::Null;
    v["channels"][0]["rudder"] = json!(0.5);
    assert_eq!(field_of(&v), "channels[0].rudder");
    v["channels"][0]["rudder"] = json!(0.1);
    v["channels"][0]["check"] = json!(0.0);
    assert_eq!(field_of(&v), "channels[0].check");
    // The reference stepping: Euler at the sample time, on a vehicle only.
    let mut v = remus_turn(1.0);
    v["solver"]["stepping"] = json!("reference");
    assert!(run(&v).trajectory.is_some());
    v["channels"] = json!([{"kind": "baseline_depth", "setpoint": 5.0, "sample_time": 0.02}]);
    v["profiles"][1] = Value::Null;
    assert_eq!(field_of(&v), "solver.dt");
    let lti = json!({
        "plant": {"type": "lti", "a": [[0.0]], "b": [[1.0]]},
        "channels": [{"input": 0, "states": [0], "nominal": {"a": [[0.0]], "b": [1.0], "c": [1.0]},
            "surface": {"g": [1.0], "kind": "integral", "phi": 1.0}, "law": {"k": 1.0},
            "reference": {"type": "step", "value": 1.0}}],
        "solver": {"dt": 0.01, "t_final": 1.0, "stepping": "reference"},
    });
    let cfg: Result<SystemConfig, _> = serde_json::from_value(lti.clone());
    if let Ok(cfg) = cfg {
        match simulate_system(&cfg, &RunContext::default()) {
            Err(Error::Invalid { .. }) => {}
            other => panic!("{:?}", other.map(|o| o.steps)),
        }
    }
}
