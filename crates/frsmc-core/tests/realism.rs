//! The actuator's servo lag and the sensors' delay on open-loop-equivalent runs (a true plant
//! with B = 0, so that u never changes the state and each run's u is a known function of
//! time): the lag against the analytic first-order step response, the one-sample delay as an
//! exact shift of the undelayed u, and the refusals.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use frsmc_core::{simulate_system, Error, RunContext, SystemConfig};
use serde_json::{json, Value};

/// A channel designed on a nominal double integrator with damping, on a true plant `a` that
/// its input does not reach.
fn open_loop(a: Value, law: Value) -> SystemConfig {
    serde_json::from_value(json!({
        "plant": {"type": "lti", "a": a, "b": [[0.0], [0.0]]},
        "channels": [{
            "input": 0, "states": [0, 1],
            "nominal": {"a": [[0.0, 1.0], [-1.0, -1.0]], "b": [0.0, 1.0], "c": [1.0, 0.0]},
            "surface": {"g": [1.0, 1.0], "lambda": 0.5},
            "law": law,
            "reference": {"type": "constant", "value": 1.0}
        }],
        "solver": {"dt": 0.001, "t_final": 2.0},
        "x0": [0.3, -0.2]
    }))
    .unwrap()
}

fn u_of(cfg: &SystemConfig) -> (Vec<f64>, Vec<f64>) {
    let out = simulate_system(cfg, &RunContext::default()).unwrap();
    let tr = out.trajectory.unwrap();
    (tr.u, tr.u_command)
}

#[test]
fn servo_lag_is_the_analytic_first_order_step_response() {
    // A = 0: the state stays at x0, so the continuous law's command is a constant u_c from
    // t = 0 and the servo (at rest at 0) answers u_c (1 - e^{-t / lag}).
    let tau = 0.05;
    let law = json!({"gain": {"type": "fixed", "k": 0.0}, "switching": {"type": "sign"},
                     "actuator": {"lag": tau}});
    let cfg = open_loop(json!([[0.0, 0.0], [0.0, 0.0]]), law);
    let (u, cmd) = u_of(&cfg);
    let uc = cmd[0];
    assert!(uc.abs() > 0.1, "{uc}");
    assert!(cmd.iter().all(|c| *c == uc));
    let mut worst = 0.0f64;
    for (i, ui) in u.iter().enumerate() {
        let t = i as f64 * 0.001;
        worst = worst.max((ui - uc * (1.0 - (-t / tau).exp())).abs());
    }
    // RK4's global error on u' = (u_c - u) / tau is ~ (h / tau)^4 / 120 * |u_c| = 1.3e-9 |u_c|.
    assert!(worst < 2e-9 * uc.abs(), "worst {worst:e} of {uc}");
    assert!(worst > 0.0, "a test that cannot fail");
}

#[test]
fn one_sample_delay_shifts_u_by_exactly_one_sample() {
    let a = json!([[-0.5, 0.3], [-0.2, -0.4]]);
    for discretization in ["digital", "held"] {
        let law = |delay: u32| {
            json!({"gain": {"type": "fixed", "k": 0.5},
                   "switching": {"type": "saturation", "boundary_layer": 0.05},
                   "sample_time": 0.01, "sampled": true, "discretization": discretization,
                   "sensor": {"delay": delay}})
        };
        let (plain, _) = u_of(&open_loop(a.clone(), law(0)));
        let (late, _) = u_of(&open_loop(a.clone(), law(1)));
        let every = 10;
        assert!(late[..every].iter().all(|v| *v == 0.0));
        assert_eq!(&late[every..], &plain[..plain.len() - every], "{discretization}");
        assert!(plain[0] != plain[every], "u must change for the shift to be seen");
    }
}

#[test]
fn refusals_name_the_field() {
    let a = json!([[0.0, 0.0], [0.0, 0.0]]);
    let check = |law: Value, field: &str| {
        let err = simulate_system(&open_loop(a.clone(), law), &RunContext::default()).unwrap_err();
        assert!(matches!(&err, Error::Invalid { .. } | Error::Shape { .. }), "{err}");
        assert_eq!(err.field(), Some(field), "{err}");
    };
    let base = |extra: Value| {
        let mut law = json!({"gain": {"type": "fixed", "k": 0.0}, "switching": {"type": "sign"}, "sampled": true});
        for (k, v) in extra.as_object().unwrap() {
            law[k] = v.clone();
        }
        law
    };
    check(base(json!({"actuator": {"lag": 0.0}})), "channels[0].law.actuator.lag");
    check(base(json!({"sensor": {"noise_std": [0.1, -1.0]}})), "channels[0].law.sensor.noise_std[1]");
    check(base(json!({"sensor": {"noise_std": [0.1]}})), "channels[0].law.sensor.noise_std");
    check(base(json!({"sensor": {"quantization": [0.1, -1.0]}})), "channels[0].law.sensor.quantization[1]");
    check(base(json!({"sensor": {"delay": 2}})), "channels[0].law.sensor.delay");
    check(base(json!({"sampled": false, "sensor": {"noise_std": [0.1, 0.0]}})), "channels[0].law.sensor.noise_std");
}
