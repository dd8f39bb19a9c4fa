//! Fixed-step classic Runge-Kutta (RK4) on the augmented state `(x, z, a)`: the plant state x,
//! the channels' own states z (each channel's running integral of its tracking error, eq. 5)
//! and the actuators' servo states a (L = 0 when no channel has a servo lag, so that part
//! costs nothing), advanced together because the law couples them. Or, as an option of the
//! same stepper ([`Stepping::Reference`]), the reference implementation's forward Euler.
//!
//! Extend here: a new integrator is a variant of [`Stepping`] and its arm in the stepper's
//! `advance` (`sim/stepper.rs`); a step that needs the plant's structure (which states are
//! positions, which actuators) asks it through [`crate::Dynamics`].

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// How the stepper advances the augmented state over one step (`solver.stepping`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stepping {
    /// Classic RK4 at `solver.dt`, the channels and the command profiles in every stage.
    #[default]
    Rk4,
    /// Forward Euler at the sample time (`solver.dt` equal to every channel's sample time),
    /// in the reference implementation's order (Fossen's Python Vehicle Simulator): the laws
    /// from the state at t_k, then the velocities and actuators advanced (each actuator from
    /// its value clamped to its travel), then the positions and angles with the new
    /// velocities ([`crate::Dynamics::reference_step`]). For checking against that
    /// implementation to round-off; the plant must offer the step (the vehicles do).
    Reference,
}

/// One forward-Euler step of the channels' own states (the surfaces' integrals z and the servo
/// states a) from their rates at the step's start: the reference stepping's part beside the
/// plant's.
#[inline(always)]
pub(crate) fn euler_step<const C: usize, const L: usize>(
    h: f64,
    z: &mut SVector<f64, C>,
    a: &mut SVector<f64, L>,
    dz: &SVector<f64, C>,
    da: &SVector<f64, L>,
) {
    *z += dz * h;
    if L > 0 {
        *a += da * h;
    }
}

/// The augmented state's derivative at one stage.
pub(crate) type Deriv<const N: usize, const C: usize, const L: usize> =
    (SVector<f64, N>, SVector<f64, C>, SVector<f64, L>);

/// Where an RK4 stage is taken inside the step `[t, t + h]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StageAt {
    /// t + h/2 (stages 2 and 3).
    Mid,
    /// t + h (stage 4).
    End,
}

/// One RK4 step. `k1` is the derivative at the step's start, already evaluated by the caller
/// (which records the signals of that evaluation); `f` evaluates the other three stages, told
/// where each one lies so that it can reuse time-only terms (the reference) between stages.
#[inline(always)]
pub(crate) fn rk4_step<const N: usize, const C: usize, const L: usize>(
    h: f64,
    x: &mut SVector<f64, N>,
    z: &mut SVector<f64, C>,
    a: &mut SVector<f64, L>,
    k1: Deriv<N, C, L>,
    mut f: impl FnMut(StageAt, &SVector<f64, N>, &SVector<f64, C>, &SVector<f64, L>) -> Deriv<N, C, L>,
) {
    let hh = 0.5 * h;
    let (d1, e1, a1) = k1;
    let (d2, e2, a2) = f(StageAt::Mid, &(*x + d1 * hh), &(*z + e1 * hh), &(*a + a1 * hh));
    let (d3, e3, a3) = f(StageAt::Mid, &(*x + d2 * hh), &(*z + e2 * hh), &(*a + a2 * hh));
    let (d4, e4, a4) = f(StageAt::End, &(*x + d3 * h), &(*z + e3 * h), &(*a + a3 * h));
    let h6 = h / 6.0;
    *x += (d1 + (d2 + d3) * 2.0 + d4) * h6;
    *z += (e1 + (e2 + e3) * 2.0 + e4) * h6;
    if L > 0 {
        *a += (a1 + (a2 + a3) * 2.0 + a4) * h6;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{SVector, Vector1, Vector2};

    /// Harmonic oscillator x'' = -x over [0, 1]; returns the error at t = 1.
    fn oscillator_error(steps: u32) -> f64 {
        let h = 1.0 / f64::from(steps);
        let mut x = Vector2::new(1.0, 0.0);
        let mut z = Vector1::new(0.0);
        let mut a = SVector::<f64, 0>::zeros();
        let f = |x: &Vector2<f64>, _z: &Vector1<f64>| {
            (Vector2::new(x[1], -x[0]), Vector1::new(x[0]), SVector::<f64, 0>::zeros())
        };
        for _ in 0..steps {
            let k1 = f(&x, &z);
            rk4_step(h, &mut x, &mut z, &mut a, k1, |_, x, z, _| f(x, z));
        }
        let exact = Vector2::new(1f64.cos(), -1f64.sin());
        // z = int cos = sin(1)
        (x - exact).norm() + (z[0] - 1f64.sin()).abs()
    }

    #[test]
    fn fourth_order() {
        let e1 = oscillator_error(20);
        let e2 = oscillator_error(40);
        let ratio = e1 / e2;
        assert!((14.0..18.0).contains(&ratio), "error ratio {ratio}");
    }
}
