//! Smoothing of the guidance's commands, so that a waypoint switch (a step of the LOS heading
//! by the angle between two legs, 180 deg at a lawnmower's end) reaches the heading channel as
//! a rate-limited ramp rather than a step.
//!
//! The heading filter is the LOS observer of the reference toolbox (MSS `LOSobserver.m`,
//! `psi_hat[k+1] = psi_hat[k] + h (r_hat[k] + K_f ssa(psi_los[k] - psi_hat[k]))`) in its
//! first-order form, without the differentiated rate fed forward (MSS's differentiator, the
//! exact discretisation of T_f s / (T_f s + 1), Fossen 2021 eqs. B.46-B.47, as `LOSobserver.m`
//! cites them: the only book equation MSS gives for the smoothing), and with the turn-rate
//! limit that `SIMremus100.m` puts on its output (5 deg/s). The depth command gets the same
//! filter with a limit on the vertical speed. This first-order, rate-limited form is one of
//! the three departures from MSS (docs/guidance.md).

use core::f64::consts::{PI, TAU};

/// The smallest signed angle of `a` (rad), in [-pi, pi): `(a + pi) mod 2 pi - pi` with the
/// floor modulo of Fossen's toolboxes. Written out as std's `rem_euclid` is (the remainder,
/// then one addition of 2 pi when negative), which `core` does not have: the bits agree.
#[inline]
#[must_use]
pub fn ssa(a: f64) -> f64 {
    let r = (a + PI) % TAU;
    let wrapped = if r < 0.0 { r + TAU } else { r };
    wrapped - PI
}

/// A first-order filter with a rate limit: the command and its rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RateLimited {
    /// The smoothed command.
    pub value: f64,
    /// Its rate over the last step.
    pub rate: f64,
}

impl RateLimited {
    /// One forward-Euler step of `value' = sat(gain * error, max_rate)` over `h`, where
    /// `error` is the target less the value (for an angle, already wrapped by the caller).
    #[inline]
    pub fn step(&mut self, error: f64, gain: f64, max_rate: f64, h: f64) {
        self.rate = (gain * error).clamp(-max_rate, max_rate);
        self.value += h * self.rate;
    }
}
