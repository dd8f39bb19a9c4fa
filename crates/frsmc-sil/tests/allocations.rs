//! No allocation a sample: a SIL run's allocations (counted by `stats_alloc`'s instrumented
//! system allocator) do not grow with its length. The in-process link is the seam's whole
//! path in the simulator (the driver's loss draws, its queue of answers under way, the
//! report), without the socket; over UDP the link's exchange adds fixed buffers only.

#![allow(clippy::unwrap_used)]

use std::alloc::System;
use std::path::Path;

use frsmc_core::model::link::{Degradation, SharedLink};
use frsmc_core::sim::simulate_linked;
use frsmc_core::{RunContext, SystemConfig};
use frsmc_sil::InProcess;
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn allocations(name: &str, t_final: f64) -> usize {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../frsmc-law-ffi/tests/data").join(name);
    let mut cfg: SystemConfig = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    cfg.solver.t_final = t_final;
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    // the least of a few runs: the harness's own threads may allocate meanwhile
    (0..3)
        .map(|_| {
            let link = InProcess::new(&bytes).unwrap();
            let deg = Degradation { latency: 2, loss: 0.1, seed: 1 };
            let link = SharedLink::new(Box::new(link), deg).unwrap();
            let region = Region::new(GLOBAL);
            simulate_linked(&cfg, &RunContext::default(), &link).unwrap();
            let s = region.change();
            s.allocations + s.reallocations
        })
        .min()
        .unwrap()
}

#[test]
fn a_sil_run_allocates_nothing_a_sample() {
    // 101 against 1001 samples of two channels, with losses and a latency; reading the
    // states, and filtering the instruments on a schedule
    for name in ["autopilot.json", "autopilot_kalman_scheduled.json"] {
        let short = allocations(name, 2.0);
        let long = allocations(name, 20.0);
        assert_eq!(short, long, "{name}: {short} allocations in 2 s, {long} in 20 s");
    }
}
