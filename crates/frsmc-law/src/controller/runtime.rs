//! A controller running on the vehicle: at each sample, each channel's estimator (predict with
//! the fin applied over the period, update with the readings that arrived), its law's sample
//! at the estimate and the vehicle's speed, and its grid point; the state between samples.
//! No heap; a step is a fixed amount of work.
//!
//! **The fin over the period.** The estimator predicts with the fin the servo applied over the
//! period that ends at this sample (after the limits and the servo's lag), not the command:
//! the step takes it from the caller, per channel (a servo's position feedback, averaged over
//! the period). The simulator's own is the mean of the fin's positions at the period's
//! integration steps, which its run records (the plant's fin states): fed back, the replay is
//! bit for bit. A model of the actuator inside the runtime would have to reproduce the
//! vehicle's integration of its servo lag to the bit, and a real servo's position is what
//! such a model would only approximate.
//!
//! **Non-finite readings** (the documented rule): a NaN or infinite reading flagged arrived on a
//! channel with an estimator is dropped, as a dropout is (the estimator predicts without it),
//! and the step goes on ([`Stepped::dropped`] counts them); on a channel without an estimator
//! (the law reads the states themselves), and for a reference, a fin or the speed, it refuses
//! the step.

use nalgebra::SVector;

use super::{Controller, MAX_CHANNELS};
use crate::law::FrsmcState;
use crate::limits::LimitsState;
use crate::math::Elementary;
use crate::signals::Signals;

/// What a step reads: the time, the measurements that arrived, the references, the fins
/// applied over the period and the vehicle's speed.
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    /// The sample's time (s), after the previous step's.
    pub t: f64,
    /// Each channel's measured quantities in turn ([`super::ChannelSpec::quantities`]): the
    /// readings of its instruments in the file's order (an estimator), or its NC measured
    /// states (none), as deviations from the trim.
    pub measurements: &'a [f64],
    /// Per measurement: 1 it arrived at this sample (its value is read), 0 it did not (its
    /// value is ignored). A channel without an estimator reads all its states every sample.
    pub arrived: &'a [u8],
    /// One reference per channel (deviation from the trim).
    pub references: &'a [f64],
    /// Per channel: the fin the servo applied over the period that ends at this sample
    /// (deviation from the trim; read by a channel with a filter, ignored by the others).
    pub fins: &'a [f64],
    /// The vehicle's speed (m/s) a scheduled channel takes its coefficients at (ignored by the
    /// others).
    pub speed: f64,
}

/// Why a step was refused (nothing changed), or what it could not do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepError {
    /// Not one measurement and one flag per measured quantity, or not one reference and one
    /// fin per channel.
    Count { measurements: usize, arrived: usize, references: usize, fins: usize },
    /// A value is NaN or infinite where the rule refuses it: its index in the measurements,
    /// then the references, the fins and the speed, counted on.
    NonFinite { index: usize },
    /// The flag of measurement `index` is not 0 or 1, says arrived for an instrument the
    /// file's pattern has not due at this sample, or says missing for a state of a channel
    /// without an estimator.
    Arrival { index: usize },
    /// The time is not after the previous step's (or is not finite).
    TimeBackwards,
    /// The law's command is not finite (the previous command is held).
    NonFiniteCommand { channel: usize },
    /// The output arrays are shorter than one value per channel.
    OutputCount { len: usize },
}

/// What an accepted step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stepped {
    /// Non-finite readings dropped (the module's rule).
    pub dropped: usize,
}

/// A controller running: its state between samples.
#[derive(Debug, Clone, Copy)]
pub struct Runtime<const NC: usize> {
    pub controller: Controller<NC>,
    pub states: [FrsmcState; MAX_CHANNELS],
    pub limits: [LimitsState; MAX_CHANNELS],
    /// The last accepted signals of each channel (their command is held when a step is
    /// refused).
    pub held: [Signals; MAX_CHANNELS],
    /// What each channel's law read at the last sample (the estimate, or the states).
    pub x_hat: [SVector<f64, NC>; MAX_CHANNELS],
    pub t_prev: Option<f64>,
    /// Samples taken since the reset.
    pub samples: u64,
}

impl<const NC: usize> Runtime<NC> {
    /// The runtime at rest: every integral 0, every gain at its k0, every command 0, every
    /// estimate at the file's initial one.
    #[must_use]
    pub fn new(controller: Controller<NC>) -> Self {
        let mut rt = Runtime {
            controller,
            states: [controller.channels[0].law.start(); MAX_CHANNELS],
            limits: [LimitsState::default(); MAX_CHANNELS],
            held: [Signals::default(); MAX_CHANNELS],
            x_hat: [SVector::zeros(); MAX_CHANNELS],
            t_prev: None,
            samples: 0,
        };
        rt.reset();
        rt
    }

    /// Back to the state of [`Runtime::new`].
    pub fn reset(&mut self) {
        for (st, ch) in self.states.iter_mut().zip(&self.controller.channels) {
            *st = ch.law.start();
        }
        self.limits = [LimitsState::default(); MAX_CHANNELS];
        for (h, st) in self.held.iter_mut().zip(&self.states) {
            *h = Signals { k: st.k, ..Signals::default() };
        }
        // A channel's estimator runs in place in its spec (its constants and its state are one
        // type): its reset is the state the file describes.
        for (x, ch) in self.x_hat.iter_mut().zip(&mut self.controller.channels) {
            *x = SVector::zeros();
            if let Some(spec) = &mut ch.estimator {
                spec.estimator.reset(&spec.initial);
                *x = spec.initial;
            }
        }
        self.t_prev = None;
        self.samples = 0;
    }

    /// Measurements (and flags) a step takes: each channel's quantities, summed.
    #[must_use]
    pub fn measurement_count(&self) -> usize {
        self.controller.channels().iter().map(super::ChannelSpec::quantities).sum()
    }

    /// Checks a step's inputs against the file before anything changes.
    fn check(&self, i: &Inputs<'_>, out: usize) -> Result<(), StepError> {
        let n = self.controller.channels().len();
        let nm = self.measurement_count();
        if i.measurements.len() != nm || i.arrived.len() != nm || i.references.len() != n || i.fins.len() != n {
            return Err(StepError::Count {
                measurements: i.measurements.len(),
                arrived: i.arrived.len(),
                references: i.references.len(),
                fins: i.fins.len(),
            });
        }
        if out < n {
            return Err(StepError::OutputCount { len: out });
        }
        let mut at = 0;
        for ch in self.controller.channels() {
            let est = ch.estimator.as_ref().map(|e| &e.estimator);
            for q in 0..ch.quantities() {
                let index = at + q;
                let (Some(&flag), Some(&y)) = (i.arrived.get(index), i.measurements.get(index)) else {
                    return Err(StepError::Arrival { index });
                };
                match (est, flag) {
                    (_, 2..) | (None, 0) => return Err(StepError::Arrival { index }),
                    (None, _) if !y.is_finite() => return Err(StepError::NonFinite { index }),
                    (Some(e), 1) if !e.due_next(q) => return Err(StepError::Arrival { index }),
                    _ => {}
                }
            }
            at += ch.quantities();
        }
        // A plain loop, not `position` on a chain: the closure it takes is not always inlined
        // once the runtime is built at two channel sizes (71 instructions a step, callgrind).
        let rest = i.references.iter().chain(i.fins).chain(core::iter::once(&i.speed));
        for (k, v) in rest.enumerate() {
            if !v.is_finite() {
                return Err(StepError::NonFinite { index: nm + k });
            }
        }
        if !i.t.is_finite() || self.t_prev.is_some_and(|p| i.t <= p) {
            return Err(StepError::TimeBackwards);
        }
        Ok(())
    }

    /// One sample: each channel's estimator, then the simulator's own sample and grid point
    /// of its law (`FrsmcLaw::sample`, `FrsmcLaw::grid`) at the estimate; the commands
    /// (deviations; add `u_trim` for the absolute fin angle) into `u`. Refused inputs change
    /// nothing: the state and the held commands stay.
    ///
    /// # Errors
    /// [`StepError`]; on [`StepError::NonFiniteCommand`] the other channels' commands are
    /// written, and that channel's law state and previous command are kept (its estimator
    /// has moved on with the sample).
    pub fn step<E: Elementary>(&mut self, i: &Inputs<'_>, u: &mut [f64]) -> Result<Stepped, StepError> {
        self.check(i, u.len())?;
        let n = self.controller.channels().len();
        let first = self.samples == 0;
        self.t_prev = Some(i.t);
        self.samples += 1;
        let mut bad = None;
        let mut dropped = 0;
        let mut at = 0;
        for (j, ch) in self.controller.channels[..n].iter_mut().enumerate() {
            let (Some(st), Some(lim), Some(held), Some(out), Some(xe)) = (
                self.states.get_mut(j),
                self.limits.get_mut(j),
                self.held.get_mut(j),
                u.get_mut(j),
                self.x_hat.get_mut(j),
            ) else {
                continue;
            };
            let q = ch.quantities();
            let reading = |k: usize| (i.arrived.get(at + k) == Some(&1)).then(|| i.measurements.get(at + k)).flatten();
            match ch.estimator.as_mut().map(|e| &mut e.estimator) {
                Some(e) => {
                    e.applied(i.fins.get(j).copied().unwrap_or(0.0));
                    e.begin();
                    for k in 0..q {
                        match reading(k) {
                            Some(y) if y.is_finite() => {
                                e.update(k, *y);
                            }
                            Some(_) => dropped += 1,
                            None => {}
                        }
                    }
                    *xe = *e.finish();
                }
                None => *xe = SVector::from_fn(|k, _| reading(k).copied().unwrap_or(0.0)),
            }
            at += q;
            let yd = (i.references.get(j).copied().unwrap_or(0.0), 0.0);
            let before = (*st, *lim);
            ch.law.sample::<E>(st, &ch.limits, lim, xe, yd, first, ch.delay, i.speed);
            let s = ch.law.grid(st, &ch.limits, lim, xe, yd);
            lim.limited = s.limited;
            if s.non_finite().is_none() {
                *held = s;
            } else {
                // Keep the state a finite command came from.
                (*st, *lim) = before;
                bad.get_or_insert(j);
            }
            *out = held.u;
        }
        match bad {
            Some(channel) => Err(StepError::NonFiniteCommand { channel }),
            None => Ok(Stepped { dropped }),
        }
    }
}
