//! Criterion benchmarks of the REMUS 100 vehicle (run with `cargo bench -p frsmc-core --bench
//! vehicle`): one derivative evaluation, one RK4 step (four evaluations), one RK4 step of four
//! vehicles in lanes (the AVX2 copy where the processor has it, and the baseline copy), and a 200 s
//! open-loop run at h = 0.01 s (20 000 steps, every state recorded) in a current with a zigzag
//! rudder, and the same 20 000 dependent RK4 steps without recording (what the chain of steps
//! costs; the single-step figure lets the CPU overlap independent iterations); and a 200 s
//! closed-loop run of two FRSMC channels (heading on the rudder, depth on the stern plane) on
//! the vehicle through the general simulator at h = 0.01 s. Figures and the comparison with
//! NumPy (`benches/compare_vehicle.py`) are in `benches/README.md`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use frsmc_core::vehicle::lanes::{rk4_step_lanes, rk4_step_lanes_baseline};
use frsmc_core::vehicle::run::rk4_step;
use frsmc_core::vehicle::{Remus100, VehicleConfig};
use frsmc_core::Dynamics;
use frsmc_law::elementary::{F64x4, Real};
use nalgebra::{SVector, Vector3};

fn vehicle() -> Remus100 {
    Remus100::new(&VehicleConfig { current_speed: 0.5, current_direction: 170f64.to_radians(), ..Default::default() })
        .unwrap()
}

fn state() -> SVector<f64, 15> {
    SVector::<f64, 15>::from_column_slice(&[
        3.0, -1.0, 20.0, 0.02, -0.05, 0.6, 2.3, 0.1, -0.05, 0.01, 0.02, 0.08, 0.05, -0.03, 1450.0,
    ])
}

fn derivative_and_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("remus100");
    group.sample_size(50).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    let v = vehicle();
    let x = state();
    let u = Vector3::new(0.1, -0.05, 1500.0);
    group.bench_function("derivative", |b| b.iter(|| v.deriv(0.0, black_box(&x), black_box(&u))));
    group.bench_function("rk4_step", |b| b.iter(|| rk4_step(&v, 0.0, 0.01, black_box(&x), |_| u)));
    // Four vehicles a step (issue 22, item 4): the per-vehicle figure is a quarter of these.
    let xl: [F64x4; 15] = std::array::from_fn(|i| F64x4::splat(x[i]));
    let ul: [F64x4; 3] = std::array::from_fn(|i| F64x4::splat(u[i]));
    group.bench_function("rk4_step_lanes4", |b| b.iter(|| rk4_step_lanes(&v, 0.01, black_box(&xl), &ul)));
    group.bench_function("rk4_step_lanes4_baseline", |b| {
        b.iter(|| rk4_step_lanes_baseline(&v, 0.01, black_box(&xl), &ul));
    });
    group.finish();
}

fn run_200s(c: &mut Criterion) {
    let mut group = c.benchmark_group("remus100_200s");
    group.sample_size(20).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    // The zigzag on the one stepper: its relay channel on the rudder, the rest on profiles.
    let cfg: frsmc_core::SystemConfig = serde_json::from_value(serde_json::json!({
        "plant": {"type": "remus100", "vehicle": {"current_speed": 0.5, "current_direction": 170f64.to_radians()}},
        "channels": [{"kind": "zigzag", "rudder": 10f64.to_radians(), "check": 10f64.to_radians()}],
        "profiles": [null, {"type": "constant", "value": 0.0}, {"type": "constant", "value": 1525.0}],
        "x0": state().iter().copied().collect::<Vec<f64>>(),
        "solver": {"dt": 0.01, "t_final": 200.0, "divergence_bound": f64::MAX},
    }))
    .unwrap();
    let run = |c: &frsmc_core::SystemConfig| frsmc_core::simulate_system(c, &frsmc_core::RunContext::default());
    assert_eq!(run(&cfg).unwrap().steps, 20_000);
    group.throughput(Throughput::Elements(20_000));
    group.bench_function("rk4_h0.01_recorded", |b| b.iter(|| run(black_box(&cfg)).unwrap()));
    let v = vehicle();
    group.bench_function("rk4_h0.01_unrecorded", |b| {
        b.iter(|| {
            let mut x = state();
            let u = Vector3::new(0.17, 0.0, 1525.0);
            for k in 0..20_000 {
                x = rk4_step(&v, f64::from(k) * 0.01, 0.01, &x, |_| u);
            }
            x
        })
    });
    group.finish();
}

/// Heading on (v, r, psi) and depth on (q, theta, z), the linearised blocks at 1525 rpm as the
/// nominal models, fuzzy gains, laws at every RK4 stage, from the trim.
fn two_channels() -> frsmc_core::SystemConfig {
    let channel = |input: usize, states: [usize; 3], a: [[f64; 3]; 3], b: [f64; 3], g: [f64; 3], lam: f64| {
        serde_json::json!({
            "input": input, "states": states,
            "nominal": {"a": a, "b": b, "c": [0.0, 0.0, 1.0]},
            "surface": {"g": g, "lambda": lam},
            "law": {"gain": {"type": "fuzzy", "k_max": 0.5},
                    "switching": {"type": "saturation", "boundary_layer": 0.05},
                    "sample_time": 0.02, "actuator": {"max_abs": 0.26}},
            "reference": {"type": "raised_sine", "amplitude": 0.436, "duration": 25.0}
        })
    };
    let heading = channel(
        0,
        [7, 11, 5],
        [[-2.45e-5, -1.2582, 0.0], [0.0, -1.0, 0.0], [0.0, 0.9998, 0.0]],
        [-0.3834, 2.3876, 0.0],
        [0.0, 0.4188, 0.3770],
        0.1047,
    );
    let depth = channel(
        1,
        [10, 4, 2],
        [[-1.4471, -0.8167, 0.0], [0.9998, 0.0, 0.0], [0.0, -2.5536, 0.0]],
        [-3.3425, 0.0, 0.0],
        [-0.2992, -0.9820, 0.1840],
        0.0289,
    );
    serde_json::from_value(serde_json::json!({
        "plant": {"type": "remus100", "vehicle": {"current_speed": 0.5, "current_direction": 170f64.to_radians()}},
        "channels": [heading, depth],
        "inputs": [0.0, 0.0, 1525.0],
        "solver": {"dt": 0.01, "t_final": 200.0},
        "x0": [0.0, 0.0, 0.0, 0.0178, 0.0, 0.0, 2.5536, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1525.0],
    }))
    .unwrap()
}

fn closed_loop_200s(c: &mut Criterion) {
    let mut group = c.benchmark_group("remus100_frsmc_200s");
    group.sample_size(20).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    let ctx = frsmc_core::RunContext::default();
    let recorded = two_channels();
    let mut unrecorded = two_channels();
    unrecorded.record.trajectory = false;
    assert_eq!(frsmc_core::simulate_system(&recorded, &ctx).unwrap().steps, 20_000);
    group.throughput(Throughput::Elements(20_000));
    group.bench_function("two_channels_recorded", |b| {
        b.iter(|| frsmc_core::simulate_system(black_box(&recorded), &ctx).unwrap())
    });
    group.bench_function("two_channels_metrics_only", |b| {
        b.iter(|| frsmc_core::simulate_system(black_box(&unrecorded), &ctx).unwrap())
    });
    group.finish();
}

criterion_group!(benches, derivative_and_step, run_200s, closed_loop_200s);
criterion_main!(benches);
