//! The replay (`frsmc_sil::replay`) of runs recorded in process at every integration step
//! (their states made absolute, the trim added as `frsmc run`'s files have them), for the
//! three autopilots of frsmc-law-ffi's tests/data (noise-free, Kalman on the REMUS
//! 100's sensors, and that one scheduled on the speed): every command bit-identical over the
//! whole 200 s; a command or a reading one ulp off is caught at its sample; records that do
//! not fit the controller are named. (The Python path from `frsmc run`'s files is
//! tests/test_replay.py.)

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use frsmc_core::{simulate_system, RunContext, SystemConfig, Trajectory};
use frsmc_sil::replay::{replay, ChannelReplay, RecordedChannel, Recording};

/// A configuration and its plant's trim state.
fn config(name: &str, t_final: f64) -> (SystemConfig, Vec<f64>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../frsmc-law-ffi/tests/data").join(name);
    let bytes = std::fs::read(path).unwrap();
    let mut cfg: SystemConfig = serde_json::from_slice(&bytes).unwrap();
    cfg.solver.t_final = t_final;
    cfg.record.every = 1;
    let v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
    let trim = v["plant"]["trim"]["state"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    (cfg, trim)
}

/// The absolute states of a trajectory (the core records deviations from the trim).
fn absolute(tr: &Trajectory, trim: &[f64]) -> Vec<f64> {
    let len = tr.len();
    tr.x.iter().enumerate().map(|(at, x)| x + trim[at / len]).collect()
}

/// The recording of a trajectory with its absolute states `x`.
fn recording<'a>(tr: &'a Trajectory, x: &'a [f64], sps: usize) -> Recording<'a> {
    let len = tr.len();
    let mut row = 0;
    let channels = (0..tr.channels)
        .map(|j| {
            let m = tr.measurement_counts.get(j).copied().unwrap_or(0);
            let measurements = (m > 0).then(|| {
                let r = row * len..(row + m) * len;
                (&tr.measurements[r.clone()], &tr.measured[r])
            });
            row += m;
            RecordedChannel { y_ref: &tr.y_ref[j * len..(j + 1) * len], u: &tr.u[j * len..(j + 1) * len], measurements }
        })
        .collect();
    Recording {
        t: &tr.t,
        x,
        n_states: tr.n,
        n_commands: frsmc_core::vehicle::remus100::COMMANDS,
        steps_per_sample: sps,
        channels,
    }
}

fn replayed(name: &str, t_final: f64) -> (Vec<ChannelReplay>, Trajectory, Vec<f64>, Vec<u8>, usize) {
    let (cfg, trim) = config(name, t_final);
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    let tr = simulate_system(&cfg, &RunContext::default()).unwrap().trajectory.unwrap();
    let sps = 2;
    assert!((tr.t[sps] - 0.02).abs() < 1e-12, "the autopilots sample every 2 steps of 0.01 s");
    let x = absolute(&tr, &trim);
    let out = replay(&bytes, &recording(&tr, &x, sps)).unwrap();
    (out, tr, x, bytes, sps)
}

fn bit_identical(name: &str) {
    let (out, ..) = replayed(name, 200.0);
    for c in &out {
        assert_eq!(c.samples, 10_001, "{name}");
        assert!(c.identical(), "{name}: {c:?}");
        assert_eq!(c.max_difference, 0.0);
    }
}

#[test]
fn the_replay_of_the_noise_free_autopilot_is_bit_identical() {
    bit_identical("autopilot.json");
}

#[test]
fn the_replay_of_the_kalman_autopilot_is_bit_identical() {
    bit_identical("autopilot_kalman.json");
}

#[test]
fn the_replay_of_the_scheduled_kalman_autopilot_is_bit_identical() {
    bit_identical("autopilot_kalman_scheduled.json");
}

#[test]
fn the_replay_of_the_envelope_autopilots_is_bit_identical() {
    // design_autopilot(depth=ENVELOPE_DEPTH_DESIGN), plain and schedule="speed": 4 states per
    // channel, the heading channel padded
    bit_identical("autopilot_envelope.json");
    bit_identical("autopilot_envelope_scheduled.json");
}

#[test]
fn a_command_or_a_reading_one_ulp_off_is_caught() {
    let (_, tr, x, bytes, sps) = replayed("autopilot_kalman.json", 10.0);
    let len = tr.len();
    // the depth channel's command at sample 100
    let mut off = tr.clone();
    let at = len + 100 * sps;
    off.u[at] = f64::from_bits(off.u[at].to_bits() + 1);
    let out = replay(&bytes, &recording(&off, &x, sps)).unwrap();
    assert!(out[0].identical());
    assert_eq!(out[1].first_difference, Some(100));
    assert_eq!(out[1].max_difference, (off.u[at] - tr.u[at]).abs());
    // the heading channel's first reading that arrived at a sample from sample 100 on
    let mut off = tr.clone();
    let k = (100 * sps..len).step_by(sps).find(|&i| off.measured[i]).unwrap();
    off.measurements[k] += 1e-3;
    let out = replay(&bytes, &recording(&off, &x, sps)).unwrap();
    assert!(out[1].identical());
    assert_eq!(out[0].first_difference, Some(k / sps));
}

#[test]
fn records_that_do_not_fit_are_named() {
    let (_, tr, x, bytes, sps) = replayed("autopilot_kalman.json", 1.0);
    let mut rec = recording(&tr, &x, sps);
    rec.channels[1].measurements = None;
    let e = replay(&bytes, &rec).unwrap_err();
    assert!(e.starts_with("channels[1].measurements: the controller's channel filters 3 readings"), "{e}");
    let mut rec = recording(&tr, &x, sps);
    rec.channels.pop();
    assert_eq!(replay(&bytes, &rec).unwrap_err(), "channels: the run records 1 channels, the controller file has 2");
    let rec = recording(&tr, &x, sps);
    let e = replay(&bytes[..bytes.len() - 1], &rec).unwrap_err();
    assert!(e.contains("controller file"), "{e}");
    // every other step recorded, read as every step: the readings' arrivals fall where the
    // controller's instruments are not due, and the runtime refuses them
    let rec = Recording { steps_per_sample: 1, ..recording(&tr, &x, sps) };
    let e = replay(&bytes, &rec).unwrap_err();
    assert!(e.contains("(t = 0.06 s): the controller refused it: measurement 0 is flagged arrived at a sample"), "{e}");
}
