//! The loops of a run, by kind: an FRSMC [`Channel`] or a channel of the baseline autopilot
//! ([`BaselineLoop`]). The stepper treats both alike where they are alike (input, reference,
//! output, metrics, recording) and asks each kind for its own law.

use nalgebra::SVector;

use crate::error::Result;
use crate::model::baseline::BaselineLoop;
use crate::model::Channel;

/// One control loop of a model.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub(crate) enum Loop<'a, const NC: usize> {
    Frsmc(Channel<'a, NC>),
    Baseline(BaselineLoop),
}

impl<const NC: usize> Loop<'_, NC> {
    /// The plant input it drives.
    #[inline(always)]
    pub(crate) fn input(&self) -> usize {
        match self {
            Loop::Frsmc(c) => c.input,
            Loop::Baseline(b) => b.input,
        }
    }

    /// Its reference at t (y_d and, for the classic surface, dy_d/dt).
    #[inline(always)]
    pub(crate) fn reference_at(&self, t: f64, cursor: &mut usize) -> (f64, f64) {
        match self {
            Loop::Frsmc(c) => c.reference_at(t, cursor),
            Loop::Baseline(b) => (b.setpoint(), 0.0),
        }
    }

    /// The final reference, the target of the settling band and the overshoot.
    pub(crate) fn final_reference(&self, t_final: f64) -> f64 {
        match self {
            Loop::Frsmc(c) => c.reference.eval(t_final).0,
            Loop::Baseline(b) => b.setpoint(),
        }
    }

    /// Its output at the plant state x.
    pub(crate) fn output_at<const N: usize>(&self, x: &SVector<f64, N>) -> f64 {
        match self {
            Loop::Frsmc(c) => c.output(&c.measure::<N, false>(x)),
            Loop::Baseline(b) => b.output(x),
        }
    }

    /// What makes its output absolute, for a plant about the operating point `x_op`.
    pub(crate) fn output_offset<const N: usize>(&self, x_op: &SVector<f64, N>) -> f64 {
        match self {
            Loop::Frsmc(c) => c.output(&c.measure::<N, false>(x_op)),
            Loop::Baseline(b) => b.output_offset(),
        }
    }

    /// Ties the loop to the integration step.
    pub(crate) fn bind_step(&mut self, h: f64, ratio: fn(f64, f64) -> Option<usize>) -> Result<()> {
        match self {
            Loop::Frsmc(c) => c.bind_step(h, ratio),
            Loop::Baseline(b) => b.bind_step(h, ratio),
        }
    }

    /// Records the plant's initial state.
    pub(crate) fn set_start<const N: usize>(&mut self, x0: &SVector<f64, N>) {
        if let Loop::Frsmc(c) = self {
            c.set_start(x0);
        }
    }

    /// `1 / lag` of its actuator servo (a baseline loop drives the vehicle's own servo).
    #[inline(always)]
    pub(crate) fn inv_lag(&self) -> Option<f64> {
        match self {
            Loop::Frsmc(c) => c.inv_lag,
            Loop::Baseline(_) => None,
        }
    }

    /// Integration steps per sample.
    pub(crate) fn steps_per_sample(&self) -> usize {
        match self {
            Loop::Frsmc(c) => c.steps_per_sample,
            Loop::Baseline(b) => b.steps_per_sample,
        }
    }

    /// Whether the loop measures `0..NC` in order (a baseline loop measures nothing through
    /// the channel's path, so it does not stand in the way).
    pub(crate) fn is_identity(&self) -> bool {
        match self {
            Loop::Frsmc(c) => c.is_identity(),
            Loop::Baseline(_) => true,
        }
    }
}
