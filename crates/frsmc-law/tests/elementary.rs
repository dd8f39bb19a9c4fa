//! The elementary functions of `frsmc_law::elementary` against the platform's libm (glibc's
//! `sin`, `cos`, `exp`, `atan2` through `std`, each within one ulp of the exact value) over
//! their ranges, at a few hundred thousand arguments each: the largest distance in ulp is
//! printed (`cargo test -p frsmc-law --test elementary -- --nocapture`) and bounded. The
//! bounds are those the module documents.

#![allow(clippy::unwrap_used, clippy::cast_precision_loss)]

use frsmc_law::elementary::{atan2, cos, exp, sin, sin_cos, F64x4};

/// The distance in ulp between two doubles (the same number: 0; across zero it counts the
/// doubles between them).
fn ulp(a: f64, b: f64) -> u64 {
    if a == b || (a.is_nan() && b.is_nan()) {
        return 0;
    }
    let key = |v: f64| {
        let i = v.to_bits() as i64;
        if i < 0 {
            i64::MIN - i
        } else {
            i
        }
    };
    key(a).abs_diff(key(b))
}

/// A reproducible stream in [0, 1).
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Arguments spread uniformly over [-a, a] and log-uniformly in magnitude down to `tiny`.
fn arguments(a: f64, tiny: f64, n: usize, seed: u64) -> Vec<f64> {
    let mut s = Stream(seed);
    let (lo, hi) = (tiny.ln(), a.ln());
    let mut out = Vec::with_capacity(2 * n);
    for _ in 0..n {
        let sign = if s.next() < 0.5 { -1.0 } else { 1.0 };
        out.push(sign * a * s.next());
        out.push(sign * (lo + (hi - lo) * s.next()).exp());
    }
    out
}

fn worst(xs: &[f64], ours: impl Fn(f64) -> f64, theirs: impl Fn(f64) -> f64) -> (u64, f64) {
    xs.iter().map(|&x| (ulp(ours(x), theirs(x)), x)).max_by_key(|p| p.0).unwrap()
}

#[test]
fn sin_and_cos_within_one_ulp_of_libm() {
    for (range, bound) in [(1.0, 1), (10.0, 1), (1e3, 1), (1.6e6, 1), (1e12, 1)] {
        let xs = arguments(range, 1e-300, 100_000, 0x5EED ^ range.to_bits());
        let (ws, xs_) = worst(&xs, sin, f64::sin);
        let (wc, xc) = worst(&xs, cos, f64::cos);
        println!("|x| <= {range:e}: sin {ws} ulp (at {xs_:e}), cos {wc} ulp (at {xc:e})");
        assert!(ws <= bound && wc <= bound, "sin {ws} at {xs_}, cos {wc} at {xc}");
    }
    // Near the multiples of pi/2, where the reduction cancels.
    for k in 1..2000 {
        let x = f64::from(k) * core::f64::consts::FRAC_PI_2;
        for x in [x, f64::from_bits(x.to_bits() + 1), f64::from_bits(x.to_bits() - 1)] {
            assert!(ulp(sin(x), x.sin()) <= 1 && ulp(cos(x), x.cos()) <= 1, "at {x:e}");
        }
    }
}

#[test]
fn exp_within_one_ulp_of_libm() {
    let mut s = Stream(0xE4F);
    let xs: Vec<f64> = (0..400_000).map(|_| -745.0 + (709.78 + 745.0) * s.next()).collect();
    let (w, at) = worst(&xs, exp, f64::exp);
    let small = arguments(1.0, 1e-300, 100_000, 0xE4E);
    let (w2, at2) = worst(&small, exp, f64::exp);
    println!("exp: {w} ulp over [-745, 709.78] (at {at}), {w2} ulp on |x| <= 1 (at {at2:e})");
    assert!(w <= 1 && w2 <= 1, "exp {w} at {at}, {w2} at {at2}");
}

#[test]
fn atan2_within_two_ulp_of_libm() {
    let mut s = Stream(0xA7A2);
    let mut worst_seen = (0, 0.0, 0.0);
    for _ in 0..400_000 {
        // Both coordinates of either sign, magnitudes from 1e-12 to 1e12 (ratios 1e-24 to 1e24).
        let m = |s: &mut Stream| {
            let sign = if s.next() < 0.5 { -1.0 } else { 1.0 };
            sign * (10.0_f64).powf(24.0 * s.next() - 12.0)
        };
        let (y, x) = (m(&mut s), m(&mut s));
        let d = ulp(atan2(y, x), y.atan2(x));
        if d > worst_seen.0 {
            worst_seen = (d, y, x);
        }
    }
    println!("atan2: {} ulp (at y = {:e}, x = {:e})", worst_seen.0, worst_seen.1, worst_seen.2);
    assert!(worst_seen.0 <= 2, "{worst_seen:?}");
}

#[test]
fn a_lane_of_four_gives_the_scalar_bits() {
    let xs = arguments(50.0, 1e-30, 20_000, 0x1A4E);
    for c in xs.chunks_exact(4) {
        let l = F64x4([c[0], c[1], c[2], c[3]]);
        let (sl, cl) = sin_cos(l);
        let el = exp(l);
        let al = atan2(l, F64x4([c[3], c[2], c[1], c[0]]));
        for i in 0..4 {
            let (sv, cv) = sin_cos(c[i]);
            assert_eq!(sl.0[i].to_bits(), sv.to_bits());
            assert_eq!(cl.0[i].to_bits(), cv.to_bits());
            assert_eq!(el.0[i].to_bits(), exp(c[i]).to_bits());
            assert_eq!(al.0[i].to_bits(), atan2(c[i], c[3 - i]).to_bits());
        }
    }
}
