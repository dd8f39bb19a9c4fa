//! The paper's steering run (`tests/common`'s `steering(2.0)`: 60 s, h = 1 ms, 60 000 steps,
//! metrics only), run a given number of times (the first argument; 1 by default) and its
//! final metrics printed: the workload whose instructions `valgrind --tool=callgrind` counts
//! against the C loop of `benches/c_baseline/steering.c` (benches/README.md, "The paper loop
//! against the C loop"). No timing here: the count does not depend on the machine's load.
//!
//!     cargo bench -p frsmc-core --profile fasttest --bench paper_count --no-run
//!     valgrind --tool=callgrind target/fasttest/deps/paper_count-* 1

#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../crates/frsmc-core/tests/common/mod.rs"]
mod common;

use std::hint::black_box;

fn main() {
    let runs: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let mut cfg = common::steering(2.0);
    cfg.record.trajectory = false;
    let mut last = None;
    for _ in 0..runs {
        last = Some(frsmc_core::simulate(black_box(&cfg)).unwrap());
    }
    let out = last.expect("at least one run");
    for (name, v) in frsmc_core::Metrics::NAMES.iter().zip(out.metrics.values()) {
        println!("{name} {v:.17e}");
    }
}
