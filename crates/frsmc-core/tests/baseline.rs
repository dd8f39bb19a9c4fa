//! The baseline autopilot (Fossen 2021: depth by successive loop closure, heading by the
//! integral SMC of eq. 16.479) on the REMUS 100, against the reference implementation's own
//! run of the same autopilots (`tests/data/remus100_reference.json`, `autopilot_manoeuvre`):
//! dive to 30 m and turn to 50 deg at 1525 rpm in a 0.5 m/s current towards 170 deg,
//! forward Euler at 50 Hz for 200 s.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use frsmc_core::autopilot::{run_baseline, BaselineConfig, BaselineRunConfig, DepthPidConfig, HeadingSmcConfig};
use frsmc_core::vehicle::{ClosedLoopConfig, ClosedLoopOutput, CommandProfile, Commands, Stepping, VehicleConfig};
use frsmc_core::Error;
use serde_json::Value;

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/remus100_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn manoeuvre(stepping: Stepping, dt: Option<f64>, record_every: u64) -> BaselineRunConfig {
    BaselineRunConfig {
        run: ClosedLoopConfig {
            vehicle: VehicleConfig {
                current_speed: 0.5,
                current_direction: 170.0_f64.to_radians(),
                ..VehicleConfig::default()
            },
            x0: None,
            commands: Commands { n: Some(CommandProfile::Constant { value: 1525.0 }), ..Commands::default() },
            sample_time: 0.02,
            dt,
            t_final: 200.0,
            stepping,
            record_every,
            max_record_bytes: 1 << 30,
        },
        autopilot: BaselineConfig::default(),
        z_ref: 30.0,
        psi_ref: 50.0_f64.to_radians(),
    }
}

fn series<'a>(out: &'a ClosedLoopOutput, name: &str) -> &'a [f64] {
    let s = out.t.len();
    let states = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "delta_r", "delta_s", "n"];
    if let Some(i) = states.iter().position(|n| *n == name) {
        return &out.x[i * s..(i + 1) * s];
    }
    let i = ["delta_r_c", "delta_s_c", "n_c"].iter().position(|n| *n == name).unwrap();
    &out.u[i * s..(i + 1) * s]
}

fn metric(out: &ClosedLoopOutput, channel: &str) -> frsmc_core::autopilot::ChannelMetrics {
    out.metrics.iter().find(|(n, _)| *n == channel).unwrap().1
}

#[test]
fn reference_stepping_matches_the_reference_series_to_round_off() {
    let data = reference();
    let m = &data["autopilot_manoeuvre"]["series"];
    // 1 Hz records of a 50 Hz run.
    let out = run_baseline(&manoeuvre(Stepping::Reference, None, 50)).unwrap();
    assert_eq!(out.t, floats(&m["t"]));
    let names = ["z", "theta", "psi", "u", "delta_r_c", "delta_s_c", "delta_r", "delta_s", "n"];
    for name in names {
        let want = floats(&m[name]);
        let got = series(&out, name);
        let scale = want.iter().fold(0.0f64, |a, w| a.max(w.abs()));
        let worst = got.iter().zip(&want).map(|(g, w)| (g - w).abs()).fold(0.0f64, f64::max) / scale;
        eprintln!("{name:>10}: worst |ours - reference| / max|reference| = {worst:.2e}");
        assert!(worst <= 1e-9, "{name}: {worst:e}");
    }
    // The clamp of the commands never acted, so the comparison is of the unclamped laws.
    for (name, mm) in &out.metrics {
        assert_eq!(mm.saturation_time, 0.0, "{name}");
    }
}
