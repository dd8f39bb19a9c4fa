//! Issue 22, item 1: building a run's model makes a bounded number of allocations, whatever
//! the length of its tables (a check that formatted each entry's name made two an entry: ~80 000
//! for the reference manoeuvre's two 10 001-point tables). Counted by `stats_alloc`'s
//! instrumented system allocator.

#![allow(clippy::unwrap_used)]

#[path = "common/mod.rs"]
mod common;

use std::alloc::System;

use frsmc_core::{Reference, SimConfig};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Allocations made by building (and checking) `cfg`'s model.
///
/// The counts are the process's: the harness's own threads may allocate meanwhile (seen once
/// in a loaded run, +2), which only adds, so the least of a few builds is the build's.
fn build_allocations(cfg: &SimConfig) -> usize {
    (0..5)
        .map(|_| {
            let region = Region::new(GLOBAL);
            cfg.validate().unwrap();
            let stats = region.change();
            stats.allocations + stats.reallocations
        })
        .min()
        .unwrap()
}

fn with_table(points: u32) -> SimConfig {
    let mut cfg = common::steering(2.0);
    let t: Vec<f64> = (0..points).map(|i| f64::from(i) * 60.0 / f64::from(points - 1)).collect();
    let y = t.iter().map(|t| (0.1 * t).sin()).collect();
    cfg.reference = Reference::Table { t, y };
    cfg
}

fn with_model(t_final: f64) -> SimConfig {
    let mut cfg = common::steering(2.0);
    cfg.reference = Reference::ReferenceModel {
        value: 0.5,
        initial: 0.0,
        time: 2.0,
        omega: 0.2,
        zeta: 1.0,
        max_rate: Some(0.02),
        max_accel: None,
        t_final,
        dt: 0.01,
    };
    cfg
}

// One test: the allocator's counts are global, and the harness runs tests in parallel.
#[test]
fn building_a_model_makes_a_bounded_number_of_allocations() {
    // A test that cannot fail is a defect: the counter must see an allocation.
    let region = Region::new(GLOBAL);
    drop(std::hint::black_box(Vec::<u8>::with_capacity(64)));
    assert!(region.change().allocations >= 1);

    let (small, large) = (build_allocations(&with_table(11)), build_allocations(&with_table(10_001)));
    assert_eq!(small, large, "allocations with an 11-point table: {small}, with 10 001 points: {large}");
    // The checks' field names and the tuner's tables: a few hundred at most.
    assert!(large < 300, "{large} allocations to build the model");

    // 100 s and 10 000 s of reference model (10^4 and 10^6 steps): the same few vectors,
    // each sized once.
    let (short, long) = (build_allocations(&with_model(100.0)), build_allocations(&with_model(10_000.0)));
    assert_eq!(short, long, "allocations for 10^4 steps of the model: {short}, for 10^6: {long}");
    assert!(long < 300, "{long} allocations to build the model");
}
