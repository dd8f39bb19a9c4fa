//! Issue 23: no heap after construction. The guidance runtime links no allocator at all
//! (`no_std` without `alloc`); this counts, with a counting global allocator, that building it
//! and flying a lawnmower through its switches allocates nothing in the test's own calls
//! either.

// The counting allocator forwards to the system one: unsafe by its trait, in this test only.
#![allow(unsafe_code, clippy::unwrap_used, clippy::cast_precision_loss)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use frsmc_law::guidance::{EstimateOnSwitch, Guidance, GuidanceSpec, MissionStatus, SteeringLaw, SwitchRule, Waypoint};
use frsmc_law::Libm;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, counting the calls that allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` above, with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: as `alloc` and `dealloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn building_and_flying_the_guidance_allocates_nothing() {
    // A test that cannot fail is a defect: the counter sees an allocation.
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    drop(std::hint::black_box(Vec::<u8>::with_capacity(64)));
    assert!(ALLOCATIONS.load(Ordering::Relaxed) > before);

    let mut waypoints = [Waypoint { north: 0.0, east: 0.0, depth: 20.0, rpm: 1525.0 }; 9];
    for (k, w) in waypoints.iter_mut().enumerate() {
        w.north = if matches!(k % 4, 1 | 2) { 200.0 } else { 0.0 };
        w.east = (k / 2) as f64 * 50.0;
    }
    let spec = GuidanceSpec {
        law: SteeringLaw::Alos,
        lookahead: 20.0,
        gain: 0.001,
        switching: SwitchRule::NormalPlane,
        acceptance_radius: 5.0,
        observer_gain: 1.0,
        max_rate: 0.087,
        max_depth_rate: 0.5,
        estimate_on_switch: EstimateOnSwitch::Project,
        adapt_in_band: true,
        acquire_band: 10.0,
        acquire_time: 600.0,
    };
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let mut g = Guidance::new::<Libm>(&waypoints, &spec).unwrap();
    g.start(0.0, 0.0, 20.0);
    let (mut n, mut e, mut psi) = (0.0f64, 0.0f64, 0.0f64);
    let mut status = MissionStatus::Running;
    for k in 0..20_000u32 {
        let o = g.update::<Libm>(f64::from(k) * 0.05, n, e, 20.0, 0.05);
        status = o.status;
        psi += 0.05 * (o.psi_d - psi);
        n += 0.05 * 2.5 * libm::cos(psi);
        e += 0.05 * 2.5 * libm::sin(psi);
    }
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(status, MissionStatus::Completed, "the lawnmower was flown through its switches");
    assert_eq!(allocations, 0, "allocations building and flying the guidance");
}
