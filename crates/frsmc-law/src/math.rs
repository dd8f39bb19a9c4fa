//! The elementary functions the law needs (`exp` in the digital reaching law, `ln` and `exp`
//! in a gain schedule's power-law interpolation), behind a
//! trait so that each build uses the one its platform has.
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
}
