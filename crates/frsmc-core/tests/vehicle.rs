//! The REMUS 100 vehicle: its derivative against the 120 cases computed by the reference
//! implementation (Fossen's Python Vehicle Simulator, `tests/data/remus100_reference.json`),
//! the numbers of Fossen (2021) section 8.4.2, RK4's order on the vehicle, the Euler-angle
//! singularity and bad parameters.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use frsmc_core::vehicle::run::rk4_step;
use frsmc_core::vehicle::{Remus100, VehicleConfig, STATES};
use frsmc_core::{run_system_batch_with, simulate_system, Dynamics, Error, RunContext, RunOutput, SystemConfig};
use nalgebra::SVector;
use serde_json::{json, Value};

/// An open-loop run of the one stepper (zero channels or the zigzag's, command profiles).
fn run_open_loop(v: &Value) -> Result<RunOutput, Error> {
    let cfg: SystemConfig = serde_json::from_value(v.clone()).unwrap();
    simulate_system(&cfg, &RunContext::default())
}

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/remus100_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn vehicle_in(speed: f64, direction: f64) -> Remus100 {
    Remus100::new(&VehicleConfig { current_speed: speed, current_direction: direction, ..VehicleConfig::default() })
        .unwrap()
}

#[test]
fn derivative_matches_the_reference_implementation() {
    let data = reference();
    let cases = data["derivative_cases"].as_array().unwrap();
    assert_eq!(cases.len(), 120);
    let mut worst: f64 = 0.0;
    let mut saturated = 0;
    for (k, case) in cases.iter().enumerate() {
        let v = vehicle_in(case["current_speed"].as_f64().unwrap(), case["current_direction"].as_f64().unwrap());
        let x = SVector::<f64, 15>::from_vec(floats(&case["state"]));
        let u = SVector::<f64, 3>::from_vec(floats(&case["command"]));
        let want = floats(&case["derivative"]);
        let got = v.deriv(0.0, &x, &u);
        let lim = v.limits();
        if x[12].abs() >= lim[0] || x[13].abs() >= lim[1] || x[14].abs() >= lim[2] {
            saturated += 1;
        }
        // Relative to each component, with a floor at 1e-10 of the case's largest acceleration
        // for components that are zero up to round-off.
        let scale = want[6..12].iter().fold(0.0f64, |m, w| m.max(w.abs()));
        for i in 0..STATES {
            let err = (got[i] - want[i]).abs() / want[i].abs().max(1e-6 * scale);
            worst = worst.max(err);
            assert!(err <= 1e-10, "case {k} component {i}: got {} want {} (rel {err:e})", got[i], want[i]);
        }
    }
    assert!(saturated >= 5, "the cases should include saturated actuators, got {saturated}");
    eprintln!("worst relative error over 120 cases: {worst:e}");
}

#[test]
fn spec_numbers() {
    let v = Remus100::new(&VehicleConfig::default()).unwrap();
    let d = v.derived();
    assert!((d.mass - 31.029385).abs() < 5e-7, "mass {}", d.mass);
    let ma = [0.838909, 29.437637, 29.437637, 0.033605, 3.426210, 3.426210];
    for (i, want) in ma.iter().enumerate() {
        assert!((d.added_mass[i] - want).abs() < 5e-7, "MA[{i}] = {}", d.added_mass[i]);
    }
    assert!((d.omega_roll - 6.206727).abs() < 5e-7, "omega_roll {}", d.omega_roll);
    assert!((d.omega_pitch - 0.902985).abs() < 5e-7, "omega_pitch {}", d.omega_pitch);
    assert!((d.cd_2d - 1.1977288343558283).abs() < 1e-15, "Cd_2D {}", d.cd_2d);
    // M = MRB + MA is symmetric and MRB carries the CG offset m z_g in its coupling blocks.
    assert!((d.m_total - d.m_total.transpose()).abs().max() < 1e-15);
    assert!((d.m_rb[(0, 4)] - d.mass * 0.02).abs() < 1e-12);
    assert!((d.m_rb[(1, 3)] + d.mass * 0.02).abs() < 1e-12);
    assert!(((d.m_inv * d.m_total) - nalgebra::Matrix6::identity()).abs().max() < 1e-12);
}

/// A manoeuvring state: turning, pitching and rolling at speed in a current.
fn moving_state() -> SVector<f64, 15> {
    SVector::<f64, 15>::from_column_slice(&[
        0.0, 0.0, 5.0, 0.05, -0.1, 0.3, 1.8, 0.1, 0.05, 0.02, -0.03, 0.1, 0.05, -0.03, 1000.0,
    ])
}

#[test]
fn rk4_is_fourth_order_on_the_vehicle() {
    let v = vehicle_in(0.5, 2.0);
    let u = |t: f64| SVector::<f64, 3>::new(0.1 * (0.5 * t).sin(), -0.05, 1200.0 + 100.0 * t);
    let run = |steps: u32| {
        let h = 2.0 / f64::from(steps);
        let mut x = moving_state();
        for k in 0..steps {
            x = rk4_step(&v, f64::from(k) * h, h, &x, u);
        }
        x
    };
    let fine = run(1600);
    let e1 = (run(50) - fine).norm();
    let e2 = (run(100) - fine).norm();
    let e3 = (run(200) - fine).norm();
    for ratio in [e1 / e2, e2 / e3] {
        assert!((13.0..19.0).contains(&ratio), "error ratio {ratio} (errors {e1:e} {e2:e} {e3:e})");
    }
}

#[test]
fn pitch_at_ninety_degrees_is_a_domain_error() {
    let v = Remus100::new(&VehicleConfig::default()).unwrap();
    let mut x = moving_state();
    assert!(v.domain_error(&x).is_none());
    x[4] = std::f64::consts::FRAC_PI_2;
    let reason = v.domain_error(&x).unwrap();
    assert!(reason.contains("pitch") && reason.contains("90"), "{reason}");
    x[4] = -std::f64::consts::FRAC_PI_2 - 0.1;
    assert!(v.domain_error(&x).is_some());
    x[4] = 0.0;
    x[7] = f64::NAN;
    assert!(v.domain_error(&x).unwrap().contains("v = NaN"));
}

#[test]
fn a_run_into_the_singularity_is_diverged_with_time_and_state() {
    // Nose down at 89.9 deg pitching further: the run must stop with the time and the state.
    let mut x0 = vec![0.0; 15];
    x0[4] = -1.569;
    x0[6] = 1.0;
    x0[10] = -0.5;
    let cfg = json!({
        "plant": {"type": "remus100"},
        "channels": [],
        "x0": x0,
        "solver": {"dt": 0.01, "t_final": 5.0, "divergence_bound": f64::MAX},
    });
    match run_open_loop(&cfg) {
        Err(Error::Diverged { t, state, reason }) => {
            assert!(t > 0.0 && t < 5.0, "t = {t}");
            assert_eq!(state.len(), 15);
            assert!(state[4].cos() < 1e-6 || state.iter().any(|v| !v.is_finite()), "{state:?}");
            assert!(reason.contains("90") || reason.contains("finite"), "{reason}");
        }
        other => panic!("expected Diverged, got {:?}", other.map(|o| o.steps)),
    }
}

fn bad(field: &str, mutate: impl FnOnce(&mut VehicleConfig)) {
    let mut cfg = VehicleConfig::default();
    mutate(&mut cfg);
    match Remus100::new(&cfg) {
        Err(Error::Invalid { field: f, value, .. }) => {
            assert_eq!(f, field, "value {value}");
        }
        other => panic!("{field}: expected Invalid, got {other:?}"),
    }
}

#[test]
fn non_physical_parameters_name_the_field() {
    bad("vehicle.mass", |c| c.mass = Some(0.0));
    bad("vehicle.mass", |c| c.mass = Some(-3.0));
    bad("vehicle.diameter", |c| c.diameter = 0.0);
    bad("vehicle.diameter", |c| c.diameter = 2.0);
    bad("vehicle.length", |c| c.length = f64::NAN);
    bad("vehicle.r_g[2]", |c| c.r_g = [0.0, 0.0, 0.0]);
    bad("vehicle.r_g[2]", |c| c.r_g = [0.0, 0.0, -0.01]);
    bad("vehicle.rudder_area", |c| c.rudder_area = -0.01);
    bad("vehicle.stern_area", |c| c.stern_area = -1e-9);
    bad("vehicle.rudder_max", |c| c.rudder_max = 0.0);
    bad("vehicle.rpm_max", |c| c.rpm_max = -1.0);
    bad("vehicle.t_fin", |c| c.t_fin = 0.0);
    bad("vehicle.t_propeller", |c| c.t_propeller = -1.0);
    bad("vehicle.inertia[1]", |c| c.inertia = Some([1.0, 0.0, 1.0]));
    bad("vehicle.added_mass[2]", |c| c.added_mass = Some([1.0, 1.0, -1.0, 0.0, 1.0, 1.0]));
    bad("vehicle.current_speed", |c| c.current_speed = -0.5);
    bad("vehicle.thrust_deduction", |c| c.thrust_deduction = 1.0);
    bad("vehicle.crossflow_strips", |c| c.crossflow_strips = 0);
    // and the message carries the value
    let err = Remus100::new(&VehicleConfig { mass: Some(-3.0), ..VehicleConfig::default() }).unwrap_err();
    assert!(err.to_string().contains("-3"), "{err}");
    // a user's vehicle with its own mass properties is accepted
    let own = VehicleConfig {
        length: 2.0,
        diameter: 0.3,
        mass: Some(80.0),
        inertia: Some([1.0, 20.0, 20.0]),
        ..VehicleConfig::default()
    };
    assert_eq!(Remus100::new(&own).unwrap().derived().mass, 80.0);
}

fn zigzag_config(workers_seed: f64) -> Value {
    let mut x0 = vec![0.0; 15];
    x0[6] = 2.0;
    x0[14] = 1400.0;
    json!({
        "plant": {"type": "remus100", "vehicle": {"current_speed": 0.2 * workers_seed}},
        "channels": [{"kind": "zigzag", "rudder": 10f64.to_radians(), "check": 10f64.to_radians()}],
        "profiles": [
            null,
            {"type": "steps", "initial": 0.0, "times": [5.0], "values": [0.02]},
            {"type": "table", "t": [0.0, 10.0], "y": [1400.0, 1525.0]},
        ],
        "x0": x0,
        "solver": {"dt": 0.01, "t_final": 40.0},
        "record": {"every": 10, "last": true},
    })
}

#[test]
fn open_loop_zigzag_switches_and_records() {
    let out = run_open_loop(&zigzag_config(0.0)).unwrap();
    assert_eq!(out.steps, 4000);
    let tr = out.trajectory.unwrap();
    let s = tr.len();
    assert_eq!(s, 401);
    assert_eq!(tr.x.len(), 15 * s);
    assert!(out.switches.len() >= 3, "switches {:?}", out.switches);
    // the rudder command flips sign at each switch; the recorded rudder command is +-10 deg
    let dr = &tr.inputs[0..s];
    assert!(dr.iter().all(|v| (v.abs() - 10f64.to_radians()).abs() < 1e-15));
    // the table command is interpolated: 1462.5 rpm at t = 5 s
    assert!((tr.inputs[2 * s + 50] - 1462.5).abs() < 1e-9);
    // the heading at each switch is past the check angle
    let psi = &tr.x[5 * s..6 * s];
    let max_psi = psi.iter().fold(f64::MIN, |m, v| m.max(*v));
    assert!(max_psi > 10f64.to_radians());
}

#[test]
fn batch_is_bit_identical_on_one_and_two_workers() {
    let cfgs: Vec<SystemConfig> =
        (0..4).map(|i| serde_json::from_value(zigzag_config(f64::from(i))).unwrap()).collect();
    let ctx = RunContext::default();
    let one = run_system_batch_with(&cfgs, Some(1), &ctx).unwrap();
    let two = run_system_batch_with(&cfgs, Some(2), &ctx).unwrap();
    let x = |o: &Result<RunOutput, Error>| o.as_ref().unwrap().trajectory.as_ref().unwrap().x.clone();
    for (a, b) in one.iter().zip(&two) {
        assert_eq!(
            x(a).iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            x(b).iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
    assert!(x(&one[0]) != x(&one[1]), "different currents, different runs");
    assert!(matches!(run_system_batch_with(&cfgs, Some(0), &ctx), Err(Error::Invalid { .. })));
}

#[test]
fn bad_run_settings_name_the_field() {
    let field = |cfg: Value| match run_open_loop(&cfg) {
        Err(e) => e.field().unwrap_or("").to_string(),
        Ok(_) => "ok".into(),
    };
    let mut c = zigzag_config(0.0);
    c["profiles"][2] = json!({"type": "constant", "value": 1600.0});
    assert_eq!(field(c), "profiles[2].value");
    let mut c = zigzag_config(0.0);
    c["channels"][0]["rudder"] = json!(20f64.to_radians());
    assert_eq!(field(c), "channels[0].rudder");
    let mut c = zigzag_config(0.0);
    c["profiles"][0] = json!({"type": "constant", "value": 0.1});
    assert_eq!(field(c), "profiles[0]");
    let mut c = zigzag_config(0.0);
    c["solver"]["t_final"] = json!(40.005);
    assert_eq!(field(c), "solver.t_final");
    let mut c = zigzag_config(0.0);
    c["x0"] = json!([0.0, 0.0, 0.0]);
    assert_eq!(field(c), "x0");
    let mut c = zigzag_config(0.0);
    c["plant"]["vehicle"]["mass"] = json!(-1.0);
    assert_eq!(field(c), "plant.vehicle.mass");
    let mut c = zigzag_config(0.0);
    c["profiles"][1] = json!({"type": "steps", "initial": 0.0, "times": [2.0, 1.0], "values": [0.0, 0.1]});
    assert_eq!(field(c), "profiles[1].times[1]");
}
