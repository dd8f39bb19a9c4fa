//! One step of the two-channel autopilot's controller through the C ABI (issue 23's budget:
//! <= 2 us on the development machine). Not run in CI: `cargo bench -p frsmc-law-ffi`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../../frsmc-law/tests/common/mod.rs"]
mod example;

use criterion::{criterion_group, criterion_main, Criterion};
use frsmc_law_ffi::{frsmc_law_create, frsmc_law_destroy, frsmc_law_step, FrsmcLaw, FrsmcLawStatus};

fn step(c: &mut Criterion) {
    let bytes = example::example_bytes();
    let mut law: *mut FrsmcLaw = std::ptr::null_mut();
    // SAFETY: a live slice and a writable pointer.
    assert_eq!(unsafe { frsmc_law_create(bytes.as_ptr(), bytes.len(), &mut law) }, FrsmcLawStatus::Ok);
    let mut t = 0.0f64;
    let mut u = [0.0f64; 2];
    let r = [0.2, -0.1];
    let f = [0.0, 0.0];
    c.bench_function("frsmc_law_step, two fuzzy digital channels", |b| {
        b.iter(|| {
            t += 0.02;
            let x = [0.1 * t.sin(), -0.05, 0.02, 0.01, -0.03, 0.4];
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
            std::hint::black_box((s, u))
        });
    });
    // SAFETY: made by frsmc_law_create, freed once.
    unsafe { frsmc_law_destroy(law) };
}

criterion_group!(benches, step);
criterion_main!(benches);
