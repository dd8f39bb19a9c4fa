//! The vehicle path's limits (issue 25): the cross-flow strip count and the mass are bounded
//! (a vehicle is never built from numbers that abort the process or break its trim), a run's
//! length is bounded and its records' limit is named in the run's own fields, and every
//! vehicle run stops at its interrupt hook as the general simulator does.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::sync::atomic::{AtomicUsize, Ordering};

use frsmc_core::autopilot::{run_baseline, run_baseline_with, BaselineConfig, BaselineRunConfig};
use frsmc_core::vehicle::{
    run_open_loop, run_open_loop_batch_with, run_open_loop_with, ClosedLoopConfig, CommandProfile, Commands,
    OpenLoopConfig, Remus100, Stepping, VehicleConfig, MAX_CROSSFLOW_STRIPS, MAX_VEHICLE_STEPS,
};
use frsmc_core::{Error, RunContext};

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

fn open_loop(t_final: f64, record_every: u64) -> OpenLoopConfig {
    let mut x0 = vec![0.0; 15];
    x0[6] = 2.0;
    x0[14] = 1400.0;
    OpenLoopConfig {
        vehicle: VehicleConfig::default(),
        x0: Some(x0),
        commands: Commands { n: Some(CommandProfile::Constant { value: 1400.0 }), ..Commands::default() },
        zigzag: None,
        dt: 0.01,
        t_final,
        record_every,
        max_record_bytes: 1 << 30,
    }
}

#[test]
fn a_run_longer_than_the_step_bound_is_refused_by_t_final() {
    #[allow(clippy::cast_precision_loss)]
    let too_long = (MAX_VEHICLE_STEPS + 1000) as f64 * 0.01;
    match run_open_loop(&open_loop(too_long, u64::MAX / 2)) {
        Err(e @ Error::Invalid { .. }) => {
            assert_eq!(e.field(), Some("t_final"));
            assert!(e.to_string().contains("1e9"), "{e}");
        }
        other => panic!("expected a refusal, got {:?}", other.map(|o| o.steps)),
    }
}

#[test]
fn the_record_limit_names_the_vehicle_runs_own_fields() {
    let e = run_open_loop(&OpenLoopConfig { max_record_bytes: 1000, ..open_loop(1.0, 1) }).unwrap_err();
    assert!(matches!(e, Error::TooLarge { .. }), "{e}");
    assert_eq!(e.field(), Some("record_every"));
    let text = e.to_string();
    assert!(text.contains("max_record_bytes = 1000") && !text.contains("record.max_bytes"), "{text}");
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
    let t = interrupted_at(run_open_loop_with(&cfg, &RunContext { interrupt: Some(&hook) }), 1000.0);
    // Polled at the first step and every POLL_STEPS (4096) steps of 0.01 s after it.
    assert!((t - 2.0 * 4096.0 * 0.01).abs() < 1e-9, "{t}");
}

#[test]
fn every_run_of_an_open_loop_batch_stops_at_the_shared_hook() {
    let configs = vec![open_loop(1000.0, 1000); 3];
    let stop = Stopper::new(1);
    let hook = || stop.ask();
    let out = run_open_loop_batch_with(&configs, Some(2), &RunContext { interrupt: Some(&hook) }).unwrap();
    for r in out {
        assert!(matches!(r, Err(Error::Interrupted { .. })), "{:?}", r.map(|o| o.steps));
    }
}

#[test]
fn a_closed_loop_run_stops_at_its_interrupt_hook() {
    let cfg = BaselineRunConfig {
        run: ClosedLoopConfig {
            vehicle: VehicleConfig::default(),
            x0: None,
            commands: Commands { n: Some(CommandProfile::Constant { value: 1000.0 }), ..Commands::default() },
            sample_time: 0.02,
            dt: None,
            t_final: 1000.0,
            stepping: Stepping::Rk4,
            record_every: 1000,
            max_record_bytes: 1 << 30,
        },
        autopilot: BaselineConfig::default(),
        z_ref: 1.0,
        psi_ref: 0.0,
    };
    let stop = Stopper::new(2);
    let hook = || stop.ask();
    interrupted_at(run_baseline_with(&cfg, &RunContext { interrupt: Some(&hook) }), 1000.0);
    // Without a hook the same run finishes.
    assert!(
        run_baseline(&BaselineRunConfig { run: ClosedLoopConfig { t_final: 1.0, ..cfg.run.clone() }, ..cfg }).is_ok()
    );
}

#[test]
fn a_baseline_set_point_near_the_float_limit_is_refused_or_diverges_never_inf() {
    // Found by the vehicle fuzz harness: z_ref = 9e307 finished with depth.iae = inf.
    let cfg = |z_ref: f64, psi_ref: f64| BaselineRunConfig {
        run: ClosedLoopConfig {
            vehicle: VehicleConfig::default(),
            x0: None,
            commands: Commands { n: Some(CommandProfile::Constant { value: 1000.0 }), ..Commands::default() },
            sample_time: 0.02,
            dt: None,
            t_final: 0.2,
            stepping: Stepping::Reference,
            record_every: 1,
            max_record_bytes: 1 << 30,
        },
        autopilot: BaselineConfig::default(),
        z_ref,
        psi_ref,
    };
    let e = run_baseline(&cfg(9e307, 0.3)).unwrap_err();
    assert_eq!(e.field(), Some("z_ref"), "{e}");
    assert!(run_baseline(&cfg(11_000.0, 0.3)).is_ok());
    match run_baseline(&cfg(2.0, 1e308)) {
        Err(Error::Diverged { reason, .. }) => assert!(reason.contains("heading"), "{reason}"),
        Err(e) => panic!("{e}"),
        Ok(out) => panic!("finished with {:?}", out.metrics),
    }
}
