//! Proof of identity (issue 23): the autopilot `design_autopilot()` builds for the REMUS 100
//! (its configuration in tests/data/autopilot.json, written by `VehicleScenario.to_config`)
//! is run by the simulator for the whole 200 s reference manoeuvre, exported, and replayed
//! through the C ABI by tests/c/replay.c from the run's recorded measurements and references:
//! every fin command of both channels equals the simulator's, bit for bit.
//!
//! The recorded measurements are the plant states the law read at each sample: the run has
//! no sensor model (noise, quantisation, delay), so the law's input at a sample is the state
//! itself, and the run records at every sample (`record.every` steps = T).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::cast_precision_loss)]

mod common;

use std::path::Path;
use std::process::Command;

use frsmc_core::{simulate_system, RunContext, SystemChannel, SystemConfig};

fn config() -> SystemConfig {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/autopilot.json");
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// The recording replay.c reads: S, C, then per sample t, 3 C measurements, C references and
/// the C commands the simulator applied (little-endian binary64).
fn recording(cfg: &SystemConfig, t_final: f64) -> (Vec<u8>, usize) {
    let mut cfg = cfg.clone();
    cfg.solver.t_final = t_final;
    let out = simulate_system(&cfg, &RunContext::default()).unwrap();
    let tr = out.trajectory.unwrap();
    let len = tr.len();
    let states: Vec<Vec<usize>> = cfg
        .channels
        .iter()
        .map(|c| match c {
            SystemChannel::Frsmc(f) => f.states.clone(),
            _ => unreachable!("the autopilot's channels are FRSMC"),
        })
        .collect();
    let c = states.len();
    let mut v = vec![len as f64, c as f64];
    for i in 0..len {
        v.push(tr.t[i]);
        for s in &states {
            for &k in s {
                v.push(tr.x[k * len + i]);
            }
        }
        for j in 0..c {
            v.push(tr.y_ref[j * len + i]);
        }
        for j in 0..c {
            v.push(tr.u[j * len + i]);
        }
    }
    (v.iter().flat_map(|x| x.to_le_bytes()).collect(), len)
}

#[test]
fn the_c_replay_of_the_reference_manoeuvre_is_bit_identical() {
    let cfg = config();
    assert_eq!(cfg.solver.t_final, 200.0, "the reference manoeuvre is 200 s");
    assert_eq!(cfg.record.every, 2, "recorded at every sample");
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    let (rec, samples) = recording(&cfg, cfg.solver.t_final);
    assert_eq!(samples, 10_001);
    let dir = common::scratch("replay");
    std::fs::write(dir.join("autopilot.frsmc"), &bytes).unwrap();
    std::fs::write(dir.join("run.rec"), &rec).unwrap();
    let exe = common::build_c("replay", &dir);
    let out = Command::new(&exe).arg(dir.join("autopilot.frsmc")).arg(dir.join("run.rec")).output().unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "replay failed:\n{text}");
    assert!(text.contains("replayed 10001 samples of 2 channels: every command bit-identical"), "{text}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_changed_command_is_caught_by_the_replay() {
    // The replay's comparison can fail: one recorded command moved by one ulp is reported.
    let cfg = config();
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    let (mut rec, samples) = recording(&cfg, 2.0);
    let width = 1 + 6 + 2 + 2;
    let at = 8 * (2 + (samples / 2) * width + width - 1);
    let v = f64::from_le_bytes(rec[at..at + 8].try_into().unwrap());
    rec[at..at + 8].copy_from_slice(&f64::from_bits(v.to_bits() + 1).to_le_bytes());
    let dir = common::scratch("replay_bad");
    std::fs::write(dir.join("autopilot.frsmc"), &bytes).unwrap();
    std::fs::write(dir.join("run.rec"), &rec).unwrap();
    let exe = common::build_c("replay", &dir);
    let out = Command::new(&exe).arg(dir.join("autopilot.frsmc")).arg(dir.join("run.rec")).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("1 of 202 commands differ"), "{out:?}");
    std::fs::remove_dir_all(&dir).ok();
}
