//! A fixed number of controller steps through the C ABI, for an instruction count: run it under
//! `valgrind --tool=callgrind --toggle-collect=frsmc_law_step` and divide `frsmc_law_step`'s
//! inclusive count by the steps printed (the machine's load does not move the figure, as it
//! moves a time). `cargo run --profile fasttest -p frsmc-law-ffi --example step_instructions
//! -- CASE` with CASE one of `plain` (the law crate's two fuzzy digital channels reading their
//! states), `kalman` (`tests/data/autopilot_kalman_scheduled.json`: two channels with the
//! Kalman filter and the speed schedule, on its own run's first 20 s of samples) or
//! `envelope` (`tests/data/autopilot_envelope.json`: the heading channel beside the 4-state
//! depth channel of `ENVELOPE_DEPTH_DESIGN`, on its own run's samples).

#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../../frsmc-law/tests/common/mod.rs"]
#[allow(dead_code)]
mod example;
#[path = "../tests/common/recording.rs"]
mod recording;

use frsmc_law_ffi::{frsmc_law_create, frsmc_law_destroy, frsmc_law_reset, frsmc_law_step, FrsmcLaw, FrsmcLawStatus};

const STEPS: usize = 10_000;

fn create(bytes: &[u8]) -> *mut FrsmcLaw {
    let mut law: *mut FrsmcLaw = std::ptr::null_mut();
    // SAFETY: a live slice and a writable pointer.
    assert_eq!(unsafe { frsmc_law_create(bytes.as_ptr(), bytes.len(), &mut law) }, FrsmcLawStatus::Ok);
    law
}

fn main() {
    let case = std::env::args().nth(1).unwrap_or_else(|| "plain".into());
    let mut u = [0.0f64; 2];
    let steps = if case == "plain" {
        let law = create(&example::example_bytes());
        let (r, f) = ([0.2, -0.1], [0.0, 0.0]);
        for k in 0..STEPS {
            let t = 0.02 * (k + 1) as f64;
            let x = [0.1 * t.sin(), -0.05, 0.02, 0.01, -0.03, 0.4];
            // SAFETY: a live controller and arrays of the lengths given.
            let s = unsafe {
                frsmc_law_step(law, t, x.as_ptr(), example::ALL.as_ptr(), 6, r.as_ptr(), 2, f.as_ptr(), 2, 1.5, u.as_mut_ptr(), 2)
            };
            std::hint::black_box((s, u));
        }
        // SAFETY: made by frsmc_law_create, freed once.
        unsafe { frsmc_law_destroy(law) };
        STEPS
    } else {
        let file = match case.as_str() {
            "kalman" => "autopilot_kalman_scheduled.json",
            "envelope" => "autopilot_envelope.json",
            other => panic!("unknown case {other}: plain, kalman or envelope"),
        };
        let cfg = recording::config(file);
        let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
        let samples = recording::samples(&cfg, &bytes, 20.0);
        let law = create(&bytes);
        let mut k = 0;
        for _ in 0..STEPS {
            if k == samples.len() {
                k = 0;
                // SAFETY: a live controller.
                unsafe { frsmc_law_reset(law) };
            }
            let s = &samples[k];
            k += 1;
            // SAFETY: a live controller and arrays of the lengths given.
            let status = unsafe {
                frsmc_law_step(
                    law,
                    s.t,
                    s.measurements.as_ptr(),
                    s.arrived.as_ptr(),
                    s.measurements.len(),
                    s.references.as_ptr(),
                    s.references.len(),
                    s.fins.as_ptr(),
                    s.fins.len(),
                    s.speed,
                    u.as_mut_ptr(),
                    2,
                )
            };
            assert_eq!(status, FrsmcLawStatus::Ok);
            std::hint::black_box(u);
        }
        // SAFETY: made by frsmc_law_create, freed once.
        unsafe { frsmc_law_destroy(law) };
        STEPS
    };
    println!("{case}: {steps} steps");
}
