//! The NPS AUV II: its derivative against the 60 cases computed by the reference
//! implementation (Fossen's MSS `npsauv.m`, `tests/data/npsauv2_reference.json`, in the
//! reference's state order), the straight run at 1000 rpm, and its domain.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use frsmc_core::vehicle::nps_auv2::{COMMANDS, REFERENCE_ORDER, STATES};
use frsmc_core::vehicle::run::rk4_step;
use frsmc_core::vehicle::{NpsAuv2, NpsAuv2Config};
use frsmc_core::Dynamics;
use nalgebra::SVector;
use serde_json::Value;

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/npsauv2_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// A reference-ordered vector in frsmc's order.
fn ours(reference: &[f64]) -> SVector<f64, STATES> {
    SVector::<f64, STATES>::from_fn(|i, _| reference[REFERENCE_ORDER[i]])
}

fn vehicle_in(speed: f64, direction: f64) -> NpsAuv2 {
    NpsAuv2::new(&NpsAuv2Config { current_speed: speed, current_direction: direction }).unwrap()
}

#[test]
fn derivative_matches_the_reference_implementation() {
    let data = reference();
    let cases = data["derivative_cases"].as_array().unwrap();
    assert_eq!(cases.len(), 60);
    let (mut worst, mut saturated, mut currents) = (0.0f64, 0, 0);
    for (k, case) in cases.iter().enumerate() {
        let (vc, beta) = (case["current_speed"].as_f64().unwrap(), case["current_direction"].as_f64().unwrap());
        currents += usize::from(vc > 0.0);
        let v = vehicle_in(vc, beta);
        let x = ours(&floats(&case["state"]));
        let u = SVector::<f64, COMMANDS>::from_vec(floats(&case["command"]));
        let want = ours(&floats(&case["derivative"]));
        let got = v.deriv(0.0, &x, &u);
        let lim = v.limits();
        if (0..COMMANDS).any(|j| x[12 + j].abs() > lim[j]) {
            saturated += 1;
        }
        assert!(v.domain_error(&x).is_none(), "case {k} is inside the domain");
        // Relative to each component, with a floor at 1e-6 of the case's largest acceleration
        // for components that are zero up to round-off.
        let scale = (6..12).fold(0.0f64, |m, i| m.max(want[i].abs()));
        for i in 0..STATES {
            let err = (got[i] - want[i]).abs() / want[i].abs().max(1e-6 * scale);
            worst = worst.max(err);
            assert!(err <= 1e-10, "case {k} component {i}: got {} want {} (rel {err:e})", got[i], want[i]);
        }
    }
    assert!(saturated >= 1, "the cases should include a saturated actuator, got {saturated}");
    assert!(currents >= 20, "the cases should include currents, got {currents}");
    eprintln!("worst relative error over 60 cases: {worst:e}");
}

#[test]
fn straight_run_at_1000_rpm() {
    let data = reference();
    let want = ours(&floats(&data["straight_run_1000rpm"]["state"]));
    let v = vehicle_in(0.0, 0.0);
    let mut x = SVector::<f64, STATES>::zeros();
    x[6] = 1.5;
    x[16] = 1000.0;
    let u = SVector::<f64, COMMANDS>::from_column_slice(&[0.0, 0.0, 0.0, 0.0, 1000.0]);
    let h = 0.02;
    for k in 0..15_000 {
        x = rk4_step(&v, f64::from(k) * h, h, &x, |_| u);
    }
    assert!((x[6] - 1.25685).abs() < 5e-6, "u = {}", x[6]);
    assert!(x[4].abs() < 2e-6, "theta = {}", x[4]);
    for i in 0..STATES {
        let tol = 1e-9 * (1.0 + want[i].abs());
        assert!((x[i] - want[i]).abs() <= tol, "{}: got {} want {}", i, x[i], want[i]);
    }
}

#[test]
fn domain_refuses_pitch_at_90_deg_and_a_complex_thrust_model() {
    let v = vehicle_in(0.0, 0.0);
    let mut x = SVector::<f64, STATES>::zeros();
    x[6] = 1.0;
    assert!(v.domain_error(&x).is_none());
    x[4] = std::f64::consts::FRAC_PI_2;
    assert!(v.domain_error(&x).unwrap().contains("pitch"));
    x[4] = 0.0;
    // Backing at 0.3 m/s against 1000 rpm: Ct + 1 < 0 in the reference's thrust model.
    x[6] = -0.3;
    x[16] = 1000.0;
    let reason = v.domain_error(&x).unwrap();
    assert!(reason.contains("Ct + 1"), "{reason}");
    x[8] = f64::NAN;
    assert!(v.domain_error(&x).unwrap().contains("not finite"));
}

#[test]
fn bad_current_is_named() {
    let e = NpsAuv2::new(&NpsAuv2Config { current_speed: -1.0, current_direction: 0.0 }).unwrap_err();
    assert_eq!(e.field(), Some("vehicle.current_speed"));
    let e = NpsAuv2::new(&NpsAuv2Config { current_speed: 0.0, current_direction: f64::NAN }).unwrap_err();
    assert_eq!(e.field(), Some("vehicle.current_direction"));
}

#[test]
fn at_rest_with_nothing_commanded_nothing_moves() {
    // At rest, level and neutrally buoyant with nothing commanded, nothing moves.
    let v = vehicle_in(0.0, 0.0);
    let d = v.deriv(0.0, &SVector::zeros(), &SVector::zeros());
    // Q3: at n = 0 and u = 0 the propeller's Xprop = -Cd0 still acts, times u_r^2 = 0.
    assert!(d.iter().all(|c| c.abs() < 1e-300), "{d}");
}

fn system(v: &serde_json::Value) -> frsmc_core::Result<frsmc_core::RunOutput> {
    let cfg: frsmc_core::SystemConfig = serde_json::from_value(v.clone()).unwrap();
    frsmc_core::simulate_system(&cfg, &frsmc_core::RunContext::default())
}

/// The baseline depth and heading channels, written for the REMUS 100, run on the NPS AUV II
/// through the `Vehicle` trait: the plant is registered, the states are named by role (each
/// channel's `final_value` is the vehicle's own depth and heading state). The REMUS gains do
/// not fly the 5.3 m vehicle well (the heading loop spins it); only the seam is tested here.
#[test]
fn baseline_channels_run_on_the_nps_auv2_plant_naming_states_by_role() {
    let v = serde_json::json!({
        "plant": {"type": "nps_auv2", "vehicle": {"current_speed": 0.2, "current_direction": 1.0}},
        "channels": [
            {"kind": "baseline_heading", "setpoint": 30.0_f64.to_radians(), "sample_time": 0.02},
            {"kind": "baseline_depth", "setpoint": 10.0, "sample_time": 0.02},
        ],
        "inputs": [0.0, 0.0, 0.0, 0.0, 1000.0],
        "x0": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1000.0],
        "solver": {"dt": 0.02, "t_final": 60.0},
    });
    let out = system(&v).unwrap();
    let tr = out.trajectory.unwrap();
    let last = |i: usize| tr.x[i * tr.len() + tr.len() - 1];
    assert_eq!(out.channel_metrics.len(), 2);
    assert_eq!(out.channel_metrics[0].final_value, last(5), "heading is state 5");
    assert_eq!(out.channel_metrics[1].final_value, last(2), "depth is state 2");
    assert!(last(2) > 0.5, "the depth autopilot dives: z = {}", last(2));
    // The propeller, input 4, is held at 1000 rpm and its state follows.
    assert!((last(16) - 1000.0).abs() < 1e-9, "n = {}", last(16));
}

#[test]
fn nps_auv2_plant_errors_name_the_field() {
    let base = serde_json::json!({
        "plant": {"type": "nps_auv2"},
        "channels": [{"kind": "baseline_depth", "setpoint": 10.0, "sample_time": 0.02}],
        "solver": {"dt": 0.02, "t_final": 1.0},
    });
    let with = |path: &str, value: serde_json::Value| {
        let mut v = base.clone();
        v[path] = value;
        v
    };
    // Commands of the wrong length.
    let e = system(&with("inputs", serde_json::json!([0.0, 0.0, 1000.0]))).unwrap_err();
    assert_eq!(e.field(), Some("inputs"), "{e}");
    // A held propeller beyond its 1500 rpm.
    let e = system(&with("inputs", serde_json::json!([0.0, 0.0, 0.0, 0.0, 1600.0]))).unwrap_err();
    assert_eq!(e.field(), Some("inputs[4]"), "{e}");
    // A start at 90 deg pitch.
    let mut x0 = vec![0.0; 17];
    x0[4] = std::f64::consts::FRAC_PI_2;
    let e = system(&with("x0", serde_json::json!(x0))).unwrap_err();
    assert_eq!(e.field(), Some("x0[4]"), "{e}");
    // A bad current.
    let mut v = base.clone();
    v["plant"]["vehicle"] = serde_json::json!({"current_speed": -0.1});
    assert_eq!(system(&v).unwrap_err().field(), Some("plant.vehicle.current_speed"));
}
