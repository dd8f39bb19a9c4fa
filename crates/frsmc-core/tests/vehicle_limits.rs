//! The vehicle path's limits (issue 25): the cross-flow strip count and the mass are bounded
//! (a vehicle is never built from numbers that abort the process or break its trim), a run's
//! length is bounded and its records' limit is named in the run's own fields, and every
//! vehicle run stops at its interrupt hook as the general simulator does.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::atomic::{AtomicUsize, Ordering};

use frsmc_core::vehicle::{check_run_length, Remus100, VehicleConfig, MAX_CROSSFLOW_STRIPS, MAX_VEHICLE_STEPS};
use frsmc_core::{run_system_batch_with, simulate_system, Error, RunContext, RunOutput, SystemConfig};
use serde_json::{json, Value};

fn system(v: &Value) -> SystemConfig {
    serde_json::from_value(v.clone()).unwrap()
}

fn run_with(v: &Value, ctx: &RunContext<'_>) -> Result<RunOutput, Error> {
    simulate_system(&system(v), ctx)
}

fn refused_field(cfg: &VehicleConfig) -> String {
    match Remus100::new(cfg) {
        Err(e @ Error::Invalid { .. }) => e.field().unwrap().to_string(),
        other => panic!("expected a refusal, got {:?}", other.map(|v| v.config().crossflow_strips)),
    }
}

#[test]
fn crossflow_strips_are_bounded_before_anything_is_allocated() {
    // u32::MAX passed "a whole number >= 1" and aborted allocating 137 GB.
    for strips in [MAX_CROSSFLOW_STRIPS + 1, u64::from(u32::MAX), i64::MAX as u64, u64::MAX] {
        let cfg = VehicleConfig { crossflow_strips: strips, ..VehicleConfig::default() };
        assert_eq!(refused_field(&cfg), "vehicle.crossflow_strips", "{strips}");
    }
    let most = VehicleConfig { crossflow_strips: MAX_CROSSFLOW_STRIPS, ..VehicleConfig::default() };
    assert!(Remus100::new(&most).is_ok());
}

#[test]
fn a_mass_three_orders_from_the_hulls_water_is_refused() {
    // 31.03 kg of water for the REMUS hull; 1e-300 kg was accepted and the trim blamed rpm.
    for m in [1e-300, 0.03, 3.2e4] {
        let cfg = VehicleConfig { mass: Some(m), ..VehicleConfig::default() };
        assert_eq!(refused_field(&cfg), "vehicle.mass", "{m}");
    }
    for m in [0.04, 31.0, 3.0e4] {
        assert!(Remus100::new(&VehicleConfig { mass: Some(m), ..VehicleConfig::default() }).is_ok(), "{m}");
    }
}

/// An open-loop run of the one stepper: zero channels, the propeller on a profile.
fn open_loop(t_final: f64, record_every: u64) -> Value {
    let mut x0 = vec![0.0; 15];
    x0[6] = 2.0;
    x0[14] = 1400.0;
    json!({
        "plant": {"type": "remus100"},
        "channels": [],
        "profiles": [null, null, {"type": "constant", "value": 1400.0}],
        "x0": x0,
        "solver": {"dt": 0.01, "t_final": t_final},
        "record": {"every": record_every, "last": true},
    })
}

#[test]
fn a_run_longer_than_the_step_bound_is_refused_by_t_final() {
    #[allow(clippy::cast_precision_loss)]
    let too_long = (MAX_VEHICLE_STEPS + 1000) as f64 * 0.01;
    match check_run_length(too_long, 0.01, "dt", 0.01) {
        Err(e @ Error::Invalid { .. }) => {
            assert_eq!(e.field(), Some("t_final"));
            assert!(e.to_string().contains("1e9"), "{e}");
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    assert!(check_run_length(1000.0, 0.01, "dt", 0.01).is_ok());
}

#[test]
fn the_record_limit_is_the_stepper_s_one_limit() {
    let mut v = open_loop(1.0, 1);
    v["record"]["max_bytes"] = json!(1000);
    let e = run_with(&v, &RunContext::default()).unwrap_err();
    assert!(matches!(e, Error::TooLarge { .. }), "{e}");
    let text = e.to_string();
    assert!(text.contains("record.max_bytes = 1000"), "{text}");
    // 101 samples of t, 15 states and 3 inputs: 15352 bytes, under the default 4 GiB.
    assert!(run_with(&open_loop(1.0, 1), &RunContext::default()).is_ok());
}

/// A hook that asks to stop from its `after`-th call on, counting its calls.
struct Stopper {
    calls: AtomicUsize,
    after: usize,
}

impl Stopper {
    fn new(after: usize) -> Self {
        Stopper { calls: AtomicUsize::new(0), after }
    }
    fn ask(&self) -> bool {
        self.calls.fetch_add(1, Ordering::Relaxed) + 1 >= self.after
    }
}

fn interrupted_at(r: Result<impl Sized, Error>, t_final: f64) -> f64 {
    match r {
        Err(Error::Interrupted { t }) => {
            assert!(t > 0.0 && t < t_final, "stopped at t = {t}");
            t
        }
        Err(e) => panic!("expected an interrupt, got {e}"),
        Ok(_) => panic!("the run ignored its interrupt hook"),
    }
}

#[test]
fn an_open_loop_run_stops_at_its_interrupt_hook() {
    let cfg = open_loop(1000.0, 1000);
    let stop = Stopper::new(3);
    let hook = || stop.ask();
    let t = interrupted_at(run_with(&cfg, &RunContext { interrupt: Some(&hook) }), 1000.0);
    // Polled at the first step and every POLL_STEPS (4096) steps of 0.01 s after it.
    assert!((t - 2.0 * 4096.0 * 0.01).abs() < 1e-9, "{t}");
}

#[test]
fn every_run_of_an_open_loop_batch_stops_at_the_shared_hook() {
    let configs = vec![system(&open_loop(1000.0, 1000)); 3];
    let stop = Stopper::new(1);
    let hook = || stop.ask();
    let out = run_system_batch_with(&configs, Some(2), &RunContext { interrupt: Some(&hook) }).unwrap();
    for r in out {
        assert!(matches!(r, Err(Error::Interrupted { .. })), "{:?}", r.map(|o| o.steps));
    }
}

/// The baseline autopilot's flight: its two channels, the propeller on a profile.
fn baseline(z_ref: f64, psi_ref: f64, t_final: f64, stepping: &str) -> Value {
    let dt = if stepping == "rk4" { 0.01 } else { 0.02 };
    json!({
        "plant": {"type": "remus100"},
        "channels": [
            {"kind": "baseline_heading", "setpoint": psi_ref, "sample_time": 0.02},
            {"kind": "baseline_depth", "setpoint": z_ref, "sample_time": 0.02},
        ],
        "profiles": [null, null, {"type": "constant", "value": 1000.0}],
        "solver": {"dt": dt, "t_final": t_final, "stepping": stepping},
        "record": {"every": 1000, "last": true},
    })
}

#[test]
fn a_closed_loop_run_stops_at_its_interrupt_hook() {
    let cfg = baseline(1.0, 0.0, 1000.0, "rk4");
    let stop = Stopper::new(2);
    let hook = || stop.ask();
    interrupted_at(run_with(&cfg, &RunContext { interrupt: Some(&hook) }), 1000.0);
    // Without a hook the same run finishes.
    assert!(run_with(&baseline(1.0, 0.0, 1.0, "rk4"), &RunContext::default()).is_ok());
}

#[test]
fn a_baseline_set_point_near_the_float_limit_is_refused_or_diverges_never_inf() {
    // Found by the vehicle fuzz harness: z_ref = 9e307 finished with depth.iae = inf.
    let run = |z_ref: f64, psi_ref: f64| run_with(&baseline(z_ref, psi_ref, 0.2, "reference"), &RunContext::default());
    let e = run(9e307, 0.3).unwrap_err();
    assert_eq!(e.field(), Some("channels[1].setpoint"), "{e}");
    assert!(run(11_000.0, 0.3).is_ok());
    match run(2.0, 1e308) {
        Err(Error::Diverged { .. } | Error::Invalid { .. }) => {}
        Err(e) => panic!("{e}"),
        Ok(out) => panic!("finished with {:?}", out.channel_metrics),
    }
}
