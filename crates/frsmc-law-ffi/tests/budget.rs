//! The budget of the controller on a vehicle computer (docs/deploy.md): the bytes of its
//! state and the time of one step of the two-channel autopilot, measured here and printed
//! (`-- --nocapture`); the sizes are held to their documented bound.

#![allow(clippy::unwrap_used, clippy::cast_precision_loss)]

#[path = "../../frsmc-law/tests/common/mod.rs"]
mod example;

use std::time::Instant;

use frsmc_law::controller::{Controller, Runtime};
use frsmc_law_ffi::{frsmc_law_create, frsmc_law_destroy, frsmc_law_step, FrsmcLaw, FrsmcLawStatus};

#[test]
fn the_controller_fits_its_budget() {
    let runtime = std::mem::size_of::<Runtime<3>>();
    let controller = std::mem::size_of::<Controller<3>>();
    let state = runtime - controller;
    println!(
        "budget: runtime {runtime} B: controller (4 channel slots, tuners, estimators and schedules included) \
         {controller} B, the law's running state beside it {state} B"
    );
    assert!(runtime < 48 * 1024, "{runtime} B");
    assert!(state < 2048, "{state} B");

    let bytes = example::example_bytes();
    println!("budget: controller file of the two-channel example {} B", bytes.len());
    let mut law: *mut FrsmcLaw = std::ptr::null_mut();
    // SAFETY: a live slice and a writable pointer.
    assert_eq!(unsafe { frsmc_law_create(bytes.as_ptr(), bytes.len(), &mut law) }, FrsmcLawStatus::Ok);
    let mut u = [0.0f64; 2];
    let r = [0.2, -0.1];
    let f = [0.0, 0.0];
    let n = 200_000;
    let mut best = f64::INFINITY;
    let mut k = 0;
    for _ in 0..5 {
        let start = Instant::now();
        for _ in 0..n {
            let t = f64::from(k) * 0.02;
            k += 1;
            let x = [0.1 * (t * 0.1).sin(), -0.05, 0.02, 0.01, -0.03, 0.4];
            // SAFETY: a live controller and arrays of the lengths given.
            let s = unsafe {
                frsmc_law_step(
                    law,
                    t,
                    x.as_ptr(),
                    example::ALL.as_ptr(),
                    6,
                    r.as_ptr(),
                    2,
                    f.as_ptr(),
                    2,
                    1.5,
                    u.as_mut_ptr(),
                    2,
                )
            };
            assert_eq!(s, FrsmcLawStatus::Ok);
        }
        best = best.min(start.elapsed().as_secs_f64() / f64::from(n) * 1e9);
    }
    // SAFETY: made by frsmc_law_create, freed once.
    unsafe { frsmc_law_destroy(law) };
    println!("budget: one step of two fuzzy digital channels, best of 5 x {n}: {best:.0} ns");
    assert!(best.is_finite() && best > 0.0);
}
