//! What is left of the vehicle runs beside the one stepper (`crate::sim`, which runs them:
//! an open-loop run is a system of zero channels and command profiles, the zigzag a run of
//! the relay channel, the baseline autopilot's flight a run of its channels with
//! `solver.stepping` RK4 or the reference's Euler): the vehicle runs' own bound on their
//! length ([`check_run_length`]) and the RK4 step of a vehicle alone ([`rk4_step`]), the
//! integrator's own arithmetic, for the tests' oracles and the benches.

use nalgebra::SVector;

use crate::dynamics::Dynamics;
use crate::error::{positive, Error, Result};
use crate::sim::integrator::{self, StageAt};

/// The most integration steps a vehicle run takes: about 20 minutes of one core (the 15-state
/// RK4 step takes about a microsecond) and 115 days of vehicle time at dt = 0.01 s. A longer
/// request is a typo in `t_final` or `dt`, not a run anyone waits for.
pub const MAX_VEHICLE_STEPS: u64 = 1_000_000_000;

/// One classic RK4 step of `x' = f(t, x, u(t))` with the input evaluated at each stage's time:
/// the general simulator's integrator ([`crate::sim`]) with no channel states, so that an
/// open-loop vehicle run and the same vehicle in the general simulator take the same steps.
#[inline]
pub fn rk4_step<const N: usize, const M: usize, D: Dynamics<N, M>>(
    plant: &D,
    t: f64,
    h: f64,
    x: &SVector<f64, N>,
    u: impl Fn(f64) -> SVector<f64, M>,
) -> SVector<f64, N> {
    let hh = 0.5 * h;
    let (um, ue) = (u(t + hh), u(t + h));
    let mut next = *x;
    let mut none = SVector::<f64, 0>::zeros();
    let mut no_servo = SVector::<f64, 0>::zeros();
    let k1 = (plant.deriv(t, x, &u(t)), none, no_servo);
    integrator::rk4_step(h, &mut next, &mut none, &mut no_servo, k1, |at, xs, _, _| match at {
        StageAt::Mid => (plant.deriv(t + hh, xs, &um), SVector::zeros(), SVector::zeros()),
        StageAt::End => (plant.deriv(t + h, xs, &ue), SVector::zeros(), SVector::zeros()),
    });
    next
}

/// `t_final` as a whole number of steps of `step` (named `step_name` in the message).
fn whole_steps(t_final: f64, step: f64, step_name: &str) -> Result<u64> {
    if !(t_final.is_finite() && t_final > 0.0) {
        return Err(Error::invalid("t_final", t_final, "must be a finite number > 0"));
    }
    let ratio = t_final / step;
    #[allow(clippy::cast_precision_loss)]
    if ratio > MAX_VEHICLE_STEPS as f64 {
        return Err(Error::invalid(
            "t_final",
            t_final,
            &format!(
                "needs {ratio:e} steps of {step_name} = {step}, more than the {MAX_VEHICLE_STEPS:e} a vehicle run takes \
                 (about 20 minutes of computing); shorten t_final or lengthen {step_name}"
            ),
        ));
    }
    let steps = ratio.round();
    if steps < 1.0 || (steps - ratio).abs() > 1e-9 * ratio.max(1.0) {
        return Err(Error::invalid(
            "t_final",
            t_final,
            &format!("must be a whole number of steps {step_name} = {step}"),
        ));
    }
    // The float was range-checked above, so the conversion is exact.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    Ok(steps as u64)
}

/// Checks a vehicle run's length before it is built: `step` (named `step_name`) > 0, `t_final`
/// a whole number of it, and at most [`MAX_VEHICLE_STEPS`] integration steps of `dt`. Errors
/// name `t_final` (or `step_name`).
pub fn check_run_length(t_final: f64, step: f64, step_name: &str, dt: f64) -> Result<()> {
    positive(step_name, step)?;
    if dt > 0.0 && dt < step {
        let ratio = step / dt;
        if (ratio - ratio.round()).abs() > 1e-9 * ratio {
            return Err(Error::invalid("dt", dt, &format!("must divide {step_name} = {step} a whole number of times")));
        }
    }
    whole_steps(t_final, step, step_name)?;
    if dt > 0.0 && dt < step {
        let total = t_final / dt;
        #[allow(clippy::cast_precision_loss)]
        if total > MAX_VEHICLE_STEPS as f64 {
            return Err(Error::invalid(
                "t_final",
                t_final,
                &format!(
                    "needs {total:e} steps of dt = {dt}, more than the {MAX_VEHICLE_STEPS:e} a vehicle run takes \
                     (about 20 minutes of computing); shorten t_final or lengthen dt"
                ),
            ));
        }
    }
    Ok(())
}
