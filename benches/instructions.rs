//! Workloads whose instructions `valgrind --tool=callgrind` counts (benches/README.md,
//! "Issue 22, items 4-5"): the count does not depend on the machine's load, so it compares
//! builds and the C loop on a shared machine. No timing here.
//!
//! - `paper [runs]`: the paper's steering run (`tests/common`'s `steering(2.0)`: 60 s,
//!   h = 1 ms, 60 000 steps, every metric, no trajectory), `runs` times (1 by default), then
//!   its metrics printed; the C loop `benches/c_baseline/steering.c` does the same work.
//! - `remus100 [evaluations]`: the REMUS 100 derivative at the vehicle bench's state,
//!   `evaluations` times (100 000 by default), each at a state moved by the last result so
//!   that no evaluation can be hoisted.
//! - `remus100_lanes [evaluations]`: the same in lanes of four (`Remus100::deriv_lanes` on
//!   `F64x4`, four states a call), `evaluations / 4` calls.
//! - `rk4 [steps]`, `rk4_lanes [steps]`: RK4 steps of 10 ms of one vehicle
//!   (`vehicle::run::rk4_step`, held commands), or of four at a time
//!   (`vehicle::lanes::rk4_step_lanes`, `steps / 4` calls): the per-vehicle step of the two.
//!   `rk4_lanes` takes the AVX2 copy on a processor with AVX2, which valgrind 3.19 cannot
//!   decode (time it with the criterion bench `vehicle`); `rk4_lanes_baseline` the SSE2 copy.
//! - `fly [runs]`, `fly_all [runs]`: the reference manoeuvre as `vehicles.fly` configures it
//!   with `stepping = "reference"` (the baseline autopilot's two channels, forward Euler at
//!   50 Hz, 200 s, every sample recorded) through `simulate_system`, `runs` times (1 by
//!   default): `fly` with the seven metrics `fly` reports (`metrics.select`), `fly_all` with
//!   every metric. The count of `runs = 5` less that of `runs = 0` is five runs' work (the
//!   old runner's 347.7 M, benches/README.md).
//! - `manoeuvre [runs]`: the reference manoeuvre (`benches/data/reference_manoeuvre.json`,
//!   `frsmc.vehicles.design_autopilot().to_config(trajectory=False)`: 200 s, two digital FRSMC
//!   channels at 50 Hz, RK4 at h = 0.01 s, 0.5 m/s current) through `simulate_system`, `runs`
//!   times (1 by default); `runs = 0` counts the parse alone.
//! - `manoeuvre_batch [runs]`, `manoeuvre_batch_scalar [runs]`: `runs` copies of it (4 by
//!   default), each in its own current, through the batch (`run_system_batch_with`, one
//!   worker): in lanes of four, or with the lanes off (`FRSMC_LANES=0`'s path).
//!
//! ```text
//! cargo bench -p frsmc-core --bench instructions --no-run     # fat LTO, as shipped
//! valgrind --tool=callgrind target/release/deps/instructions-* paper 1
//! ```

#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../crates/frsmc-core/tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use frsmc_core::vehicle::{Remus100, VehicleConfig};
use frsmc_core::Dynamics;
use frsmc_law::elementary::{F64x4, Real};
use nalgebra::{SVector, Vector3};

fn main() {
    let mut args = std::env::args().skip(1);
    let mode = args.next().unwrap_or_else(|| "paper".to_string());
    let count: Option<usize> = args.next().and_then(|a| a.parse().ok());
    match mode.as_str() {
        "paper" => {
            let mut cfg = common::steering(2.0);
            cfg.record.trajectory = false;
            let mut last = None;
            for _ in 0..count.unwrap_or(1) {
                last = Some(frsmc_core::simulate(black_box(&cfg)).unwrap());
            }
            let out = last.expect("at least one run");
            for (name, v) in frsmc_core::Metrics::NAMES.iter().zip(out.metrics.values()) {
                println!("{name} {v:.17e}");
            }
        }
        "remus100" | "remus100_lanes" => {
            let v = Remus100::new(&VehicleConfig {
                current_speed: 0.5,
                current_direction: 170f64.to_radians(),
                ..Default::default()
            })
            .unwrap();
            let x0 = SVector::<f64, 15>::from_column_slice(&[
                3.0, -1.0, 20.0, 0.02, -0.05, 0.6, 2.3, 0.1, -0.05, 0.01, 0.02, 0.08, 0.05, -0.03, 1450.0,
            ]);
            let u = Vector3::new(0.1, -0.05, 1500.0);
            let n = count.unwrap_or(100_000);
            let mut sum = 0.0;
            if mode == "remus100" {
                let mut x = x0;
                for _ in 0..n {
                    let d = v.deriv(0.0, black_box(&x), black_box(&u));
                    // A tiny dependent step keeps the states moving without drifting far.
                    x = x0 + d * 1e-9;
                    sum += d[6];
                }
            } else {
                let x0l: [F64x4; 15] = std::array::from_fn(|i| F64x4::splat(x0[i]));
                let ul: [F64x4; 3] = std::array::from_fn(|i| F64x4::splat(u[i]));
                let mut x = x0l;
                for _ in 0..n / 4 {
                    let d = v.deriv_lanes(black_box(&x), black_box(&ul));
                    x = std::array::from_fn(|i| x0l[i] + d[i] * F64x4::splat(1e-9));
                    sum += d[6].0[0];
                }
            }
            println!("sum {sum:.17e}");
        }
        "rk4" | "rk4_lanes" | "rk4_lanes_baseline" => {
            let v = Remus100::new(&VehicleConfig::default()).unwrap();
            let mut x = SVector::<f64, 15>::from_column_slice(&[
                0.0, 0.0, 5.0, 0.0, 0.0, 0.3, 1.8, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1200.0,
            ]);
            let u = Vector3::new(0.05, -0.05, 1525.0);
            let n = count.unwrap_or(100_000);
            if mode == "rk4" {
                for k in 0..n {
                    x = frsmc_core::vehicle::run::rk4_step(&v, k as f64 * 0.01, 0.01, black_box(&x), |_| u);
                }
                println!("x {:.17e}", x[2]);
            } else {
                let mut xl: [F64x4; 15] = std::array::from_fn(|i| F64x4::splat(x[i]));
                let ul: [F64x4; 3] = std::array::from_fn(|i| F64x4::splat(u[i]));
                let step = if mode == "rk4_lanes" {
                    frsmc_core::vehicle::lanes::rk4_step_lanes
                } else {
                    frsmc_core::vehicle::lanes::rk4_step_lanes_baseline
                };
                for _ in 0..n / 4 {
                    xl = step(&v, 0.01, black_box(&xl), &ul);
                }
                println!("x {:.17e}", xl[2].0[0]);
            }
        }
        "fly" | "fly_all" => {
            let mut v = serde_json::json!({
                "plant": {"type": "remus100", "vehicle": {"current_speed": 0.5, "current_direction": 170.0_f64.to_radians()}},
                "channels": [
                    {"kind": "baseline_heading", "setpoint": 50.0_f64.to_radians(), "sample_time": 0.02},
                    {"kind": "baseline_depth", "setpoint": 30.0, "sample_time": 0.02},
                ],
                "profiles": [null, null, {"type": "constant", "value": 1525.0}],
                "solver": {"dt": 0.02, "t_final": 200.0, "stepping": "reference", "divergence_bound": f64::MAX},
                "record": {"every": 1, "last": true},
            });
            if mode == "fly" {
                v["metrics"] = serde_json::json!({"select": [
                    "settling_time", "overshoot", "iae", "max_abs_fin", "fin_total_variation", "saturation_time",
                    "final_value",
                ]});
            }
            let cfg: frsmc_core::SystemConfig = serde_json::from_value(v).unwrap();
            let ctx = frsmc_core::RunContext::default();
            let mut sum = 0.0;
            for _ in 0..count.unwrap_or(1) {
                let out = frsmc_core::simulate_system(black_box(&cfg), &ctx).unwrap();
                sum += out.channel_metrics[1].final_value;
            }
            println!("final depth sum {sum:.17e}");
        }
        "manoeuvre" => {
            let cfg = manoeuvre();
            let ctx = frsmc_core::RunContext::default();
            let mut sum = 0.0;
            for _ in 0..count.unwrap_or(1) {
                let out = frsmc_core::simulate_system(black_box(&cfg), &ctx).unwrap();
                sum += out.channel_metrics[1].iae;
            }
            println!("depth iae sum {sum:.17e}");
        }
        "manoeuvre_batch" | "manoeuvre_batch_scalar" => {
            let cfgs: Vec<frsmc_core::SystemConfig> = (0..count.unwrap_or(4))
                .map(|i| {
                    let mut cfg = manoeuvre();
                    #[allow(clippy::cast_precision_loss)]
                    let f = i as f64;
                    cfg_current(&mut cfg, 0.1 + 0.05 * (f % 10.0), 0.3 * f);
                    cfg
                })
                .collect();
            let ctx = frsmc_core::RunContext::default();
            let run = if mode == "manoeuvre_batch" {
                frsmc_core::batch::run_system_batch_with
            } else {
                frsmc_core::batch::run_system_batch_scalar
            };
            let out = run(black_box(&cfgs), Some(1), &ctx).unwrap();
            let sum: f64 = out.iter().map(|o| o.as_ref().unwrap().channel_metrics[1].iae).sum();
            println!("depth iae sum {sum:.17e}");
        }
        other => {
            eprintln!(
                "unknown workload {other:?}: paper, remus100, remus100_lanes, rk4, rk4_lanes, rk4_lanes_baseline, fly, \
                 fly_all, manoeuvre, manoeuvre_batch or manoeuvre_batch_scalar"
            );
            std::process::exit(2);
        }
    }
}

/// The reference manoeuvre's configuration.
fn manoeuvre() -> frsmc_core::SystemConfig {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../benches/data/reference_manoeuvre.json");
    let text = std::fs::read_to_string(path).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Sets the manoeuvre's current (m/s, rad).
fn cfg_current(cfg: &mut frsmc_core::SystemConfig, speed: f64, direction: f64) {
    let mut v = serde_json::to_value(&*cfg).unwrap();
    v["plant"]["vehicle"]["current_speed"] = serde_json::json!(speed);
    v["plant"]["vehicle"]["current_direction"] = serde_json::json!(direction);
    *cfg = serde_json::from_value(v).unwrap();
}
