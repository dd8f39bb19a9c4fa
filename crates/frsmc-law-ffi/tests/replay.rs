//! Proof of identity (issue 23): an autopilot `design_autopilot` builds for the REMUS 100 (its
//! configuration in tests/data, written by `VehicleScenario.to_config`) is run by the
//! simulator for the whole 200 s reference manoeuvre, exported, and replayed through the C ABI
//! by tests/c/replay.c from the run's records: every fin command of both channels equals the
//! simulator's, bit for bit. Three autopilots: noise-free reading the states
//! (`autopilot.json`), on the REMUS 100's sensors with the Kalman filter
//! (`autopilot_kalman.json`: `sensors=REMUS100_SENSORS, estimator="kalman", seed=7`), and
//! scheduled on the speed (`autopilot_scheduled.json`: `schedule="speed"`).
//!
//! What the replay feeds, all from the run's records at every integration step
//! (`record.every = 1`), taken at the samples: a channel without an estimator reads its plant
//! states (the run has no sensor model); a channel with one reads its instruments' recorded
//! readings (`Trajectory::measurements`) with their arrived flags (`Trajectory::measured`);
//! the fin over a period is the mean of the fin servo's recorded positions (plant states) at
//! the period's integration steps, summed in their order as the simulator sums them; the
//! speed is the recorded surge state plus the schedule's offset.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::cast_precision_loss)]

mod common;

use std::process::Command;

use common::recording::{config, recording};
use frsmc_law::controller::Controller;

fn replay(name: &str, t_final: f64) -> (std::process::Output, usize) {
    let cfg = config(name);
    assert_eq!(cfg.solver.t_final, 200.0, "the reference manoeuvre is 200 s");
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    let (rec, samples) = recording(&cfg, &bytes, t_final);
    let dir = common::scratch(&format!("replay_{}", name.trim_end_matches(".json")));
    std::fs::write(dir.join("autopilot.frsmc"), &bytes).unwrap();
    std::fs::write(dir.join("run.rec"), &rec).unwrap();
    let exe = common::build_c("replay", &dir);
    let out = Command::new(&exe).arg(dir.join("autopilot.frsmc")).arg(dir.join("run.rec")).output().unwrap();
    std::fs::remove_dir_all(&dir).ok();
    (out, samples)
}

fn assert_bit_identical(name: &str) {
    let (out, samples) = replay(name, 200.0);
    assert_eq!(samples, 10_001);
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "replay of {name} failed:\n{text}");
    assert!(text.contains("replayed 10001 samples of 2 channels: every command bit-identical"), "{text}");
}

#[test]
fn the_c_replay_of_the_reference_manoeuvre_is_bit_identical() {
    assert_bit_identical("autopilot.json");
}

#[test]
fn the_c_replay_on_the_remus_sensors_with_the_kalman_filter_is_bit_identical() {
    let cfg = config("autopilot_kalman.json");
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    let c = Controller::<3>::read(&bytes).unwrap();
    // both channels filter their instruments (what this test is about)
    assert!(c.channels().iter().all(|ch| ch.estimator.is_some()));
    assert_bit_identical("autopilot_kalman.json");
}

#[test]
fn the_c_replay_of_the_scheduled_autopilot_is_bit_identical() {
    let cfg = config("autopilot_scheduled.json");
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    let c = Controller::<3>::read(&bytes).unwrap();
    assert!(c.channels().iter().all(|ch| ch.law.schedule.is_some()));
    assert_bit_identical("autopilot_scheduled.json");
}

fn run_replay(bytes: &[u8], rec: &[u8], name: &str) -> std::process::Output {
    let dir = common::scratch(name);
    std::fs::write(dir.join("autopilot.frsmc"), bytes).unwrap();
    std::fs::write(dir.join("run.rec"), rec).unwrap();
    let exe = common::build_c("replay", &dir);
    let out = Command::new(&exe).arg(dir.join("autopilot.frsmc")).arg(dir.join("run.rec")).output().unwrap();
    std::fs::remove_dir_all(&dir).ok();
    out
}

#[test]
fn the_c_replay_of_the_filtered_scheduled_autopilot_is_bit_identical() {
    // both at once: REMUS100_SENSORS, the Kalman filter and schedule="speed" (the budget's case)
    let cfg = config("autopilot_kalman_scheduled.json");
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    let c = Controller::<3>::read(&bytes).unwrap();
    assert!(c.channels().iter().all(|ch| ch.estimator.is_some() && ch.law.schedule.is_some()));
    assert_bit_identical("autopilot_kalman_scheduled.json");
}

#[test]
fn a_changed_command_or_fin_is_caught_by_the_replay() {
    // The replay's comparison can fail: one recorded command moved by one ulp is reported; and
    // the fin fed back matters: one period's fin off by 1 % moves the filtered channel's
    // commands from there on.
    let cfg = config("autopilot_kalman.json");
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    let (rec, samples) = recording(&cfg, &bytes, 2.0);
    let c = Controller::<3>::read(&bytes).unwrap();
    let m: usize = c.channels().iter().map(|s| s.quantities()).sum();
    let width = 1 + 2 * m + 3 * 2 + 1;
    let value = |rec: &mut Vec<u8>, k: usize, f: &dyn Fn(f64) -> f64| {
        let at = 8 * k;
        let v = f64::from_le_bytes(rec[at..at + 8].try_into().unwrap());
        rec[at..at + 8].copy_from_slice(&f(v).to_le_bytes());
    };
    let record = 3 + (samples / 2) * width;
    let mut bad = rec.clone();
    value(&mut bad, record + width - 1, &|v| f64::from_bits(v.to_bits() + 1));
    let out = run_replay(&bytes, &bad, "replay_bad");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("1 of 202 commands differ"), "{out:?}");
    let mut bad = rec.clone();
    value(&mut bad, record + 1 + 2 * m + 2, &|v| v * 1.01 + 1e-6);
    let out = run_replay(&bytes, &bad, "replay_bad_fin");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("commands differ"), "{out:?}");
}
