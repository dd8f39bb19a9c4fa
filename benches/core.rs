//! Criterion benchmarks of frsmc-core (run with `cargo bench -p frsmc-core --bench core`):
//!
//! - one paper steering run (eta = 2, ocean current, fuzzy tuner, h = 1 ms, 60 s = 60 000
//!   steps), metrics only, metrics only with an interrupt hook polled (the binding's Ctrl-C
//!   path: an atomic load every `POLL_STEPS` steps), and with the full trajectory recorded;
//! - one fuzzy-tuner evaluation for each defuzzifier (a sweep over 16 input points per
//!   iteration);
//! - a batch of 100 steering runs of 10 s (eta spread over [1, 3]) on 1 and 2 worker threads.
//!
//! Measurement times are kept short so that the whole bench takes well under three minutes.
//! The figures, the machine and the comparison with the hand-written C loop of
//! `benches/c_baseline/` are in `benches/README.md`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../crates/frsmc-core/tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::sync::atomic::{AtomicBool, Ordering};

use frsmc_core::{run_batch, simulate, simulate_with, Defuzzifier, FuzzyTuner, RunContext, SimConfig, TunerConfig};

fn steering_run(c: &mut Criterion) {
    let mut group = c.benchmark_group("steering_60s");
    group.sample_size(20).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(6));
    let mut cfg = common::steering(2.0);
    cfg.record.trajectory = false;
    let steps = simulate(&cfg).unwrap().steps as u64;
    assert_eq!(steps, 60_000);
    group.throughput(Throughput::Elements(steps));
    group.bench_function("metrics_only", |b| b.iter(|| simulate(black_box(&cfg)).unwrap()));
    let flag = AtomicBool::new(false);
    let hook = || flag.load(Ordering::Relaxed);
    let ctx = RunContext { interrupt: Some(&hook) };
    group.bench_function("metrics_only_polled", |b| b.iter(|| simulate_with(black_box(&cfg), &ctx).unwrap()));
    let mut rec = cfg.clone();
    rec.record.trajectory = true;
    group.bench_function("with_trajectory", |b| b.iter(|| simulate(black_box(&rec)).unwrap()));
    group.finish();
}

fn tuner_eval(c: &mut Criterion) {
    let mut group = c.benchmark_group("tuner_evaluate");
    group.sample_size(50).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    // 16 (G, DG) points spread over the universes, both inside sets and on their edges.
    let points: Vec<(f64, f64)> = (0..16).map(|i| (f64::from(i % 4) / 3.0 + 0.07, f64::from(i) / 7.5 - 1.0)).collect();
    group.throughput(Throughput::Elements(points.len() as u64));
    for (name, d) in [("center_average", Defuzzifier::CenterAverage), ("centroid", Defuzzifier::Centroid)] {
        let tuner = FuzzyTuner::new(&TunerConfig { defuzzifier: d, ..TunerConfig::default() }).unwrap();
        group.bench_function(BenchmarkId::new(name, "16_points"), |b| {
            b.iter(|| {
                let mut s = 0.0;
                for &(g, dg) in &points {
                    s += tuner.evaluate(black_box(g), black_box(dg));
                }
                s
            });
        });
    }
    group.finish();
}

fn batch(c: &mut Criterion) {
    let mut group = c.benchmark_group("batch_100_steering_10s");
    group.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(8));
    let cfgs: Vec<SimConfig> = (0..100)
        .map(|i| {
            let mut cfg = common::steering(1.0 + 2.0 * f64::from(i) / 99.0);
            cfg.solver.t_final = 10.0;
            cfg.record.trajectory = false;
            cfg
        })
        .collect();
    group.throughput(Throughput::Elements(100 * 10_000));
    for workers in [1usize, 2] {
        group.bench_with_input(BenchmarkId::new("workers", workers), &workers, |b, &w| {
            b.iter(|| run_batch(black_box(&cfgs), Some(w)).unwrap());
        });
    }
    group.finish();
}

criterion_group!(benches, steering_run, tuner_eval, batch);
criterion_main!(benches);
