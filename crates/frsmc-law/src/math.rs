//! The elementary functions the law needs (`exp` in the digital reaching law, `ln` and `exp`
//! in a gain schedule's power-law interpolation; the guidance's `atan`, `atan2`, `hypot`,
//! `sin`, `asin` and `tan`), behind a trait so that each build uses the one its platform has.
//!
//! The simulator and the C ABI on a hosted target pass the platform's `f64::exp` (glibc's
//! here): that is what the golden runs were recorded with, and the replay through the C ABI
//! then equals the simulation bit for bit. A bare-metal build has no `std` and passes
//! [`Libm`] (the `libm` crate, a port of musl's). The two differ in the last bit on about one
//! input in ten (measured on 2e7 arguments in [-700, 0]), so a flight build on libm follows
//! the simulation to within one rounding of each exponential, not bit for bit.

/// The elementary functions of the law.
pub trait Elementary {
    /// e^x.
    fn exp(x: f64) -> f64;
    /// The natural logarithm.
    fn ln(x: f64) -> f64;
    /// The arc tangent (rad). The guidance's functions default to `libm`'s, so that a type
    /// that only overrides `exp` and `ln` (a probe) still builds; [`Host`] takes the
    /// platform's for all of them.
    #[inline]
    fn atan(x: f64) -> f64 {
        libm::atan(x)
    }
    /// The four-quadrant arc tangent of `y / x` (rad).
    #[inline]
    fn atan2(y: f64, x: f64) -> f64 {
        libm::atan2(y, x)
    }
    /// sqrt(x^2 + y^2) without undue overflow.
    #[inline]
    fn hypot(x: f64, y: f64) -> f64 {
        libm::hypot(x, y)
    }
    /// The sine.
    #[inline]
    fn sin(x: f64) -> f64 {
        libm::sin(x)
    }
    /// The arc sine (rad).
    #[inline]
    fn asin(x: f64) -> f64 {
        libm::asin(x)
    }
    /// The tangent.
    #[inline]
    fn tan(x: f64) -> f64 {
        libm::tan(x)
    }
}

/// `libm`'s functions: for targets without `std`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Libm;

impl Elementary for Libm {
    #[inline]
    fn exp(x: f64) -> f64 {
        libm::exp(x)
    }
    #[inline]
    fn ln(x: f64) -> f64 {
        libm::log(x)
    }
}

#[cfg(feature = "std")]
extern crate std;

/// The platform's functions (`f64::exp`, `f64::ln`: glibc's on Linux), with the `std` feature:
/// what the simulator and the C ABI use, and what the golden runs were recorded with.
#[cfg(feature = "std")]
#[derive(Debug, Clone, Copy, Default)]
pub struct Host;

#[cfg(feature = "std")]
impl Elementary for Host {
    #[inline]
    fn exp(x: f64) -> f64 {
        x.exp()
    }
    #[inline]
    fn ln(x: f64) -> f64 {
        x.ln()
    }
    #[inline]
    fn atan(x: f64) -> f64 {
        x.atan()
    }
    #[inline]
    fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    #[inline]
    fn hypot(x: f64, y: f64) -> f64 {
        x.hypot(y)
    }
    #[inline]
    fn sin(x: f64) -> f64 {
        x.sin()
    }
    #[inline]
    fn asin(x: f64) -> f64 {
        x.asin()
    }
    #[inline]
    fn tan(x: f64) -> f64 {
        x.tan()
    }
}
