//! The estimator stage, between the sensor and the law: what the law takes the measured states
//! to be. A sampled law reads the estimate at its samples; the continuous law (which has no
//! sensors) reads the measured states themselves.
//!
//! Two variants:
//! - [`Estimator::Direct`]: the sensor's reading is the estimate;
//! - [`Estimator::Instruments`]: the channel's instruments (each at its own rate, with noise,
//!   bias and dropouts) read the measured states, and a raw hold, a Kalman filter or a
//!   complementary filter turns what arrived into the estimate ([`EstimatorStage`],
//!   `crate::estimator`, docs/estimation.md). Its per-run state is a copy of the validated
//!   stage, made once at the start of a run (no allocation during it). Its input is the fin
//!   applied at each integration step (the vehicle's servo output where the plant has one).

use nalgebra::{SMatrix, SVector};

use crate::config::EstimatorConfig;
use crate::error::{Error, Result};
use crate::estimator::EstimatorStage;

/// A channel's validated estimator.
#[derive(Debug, Clone)]
pub(crate) enum Estimator<const NC: usize> {
    /// The sensor's reading is the estimate.
    Direct,
    /// The instruments and their estimator, with the initial estimate.
    Instruments(Box<EstimatorStage<NC>>, SVector<f64, NC>),
}

/// An estimator's state during a run.
#[derive(Debug, Clone)]
pub(crate) enum EstimatorState<const NC: usize> {
    Direct,
    Instruments(Box<EstimatorStage<NC>>),
}

impl<const NC: usize> Estimator<NC> {
    /// The estimator of a channel whose design model is `(a, b)`, sampled every `t` when
    /// `sampled`; `law` names its law (the errors name `{law}.estimator...` or the
    /// instruments' own fields).
    pub(crate) fn try_new(
        cfg: &EstimatorConfig,
        a: &SMatrix<f64, NC, NC>,
        b: &SVector<f64, NC>,
        t: f64,
        sampled: bool,
        law: &str,
    ) -> Result<Self> {
        let field = format!("{law}.estimator");
        if !cfg.instruments.is_empty() && !sampled {
            return Err(Error::invalid(
                format!("{field}.instruments"),
                format!("{} instruments", cfg.instruments.len()),
                &format!(
                    "need a sampled law ({law}.sampled = true): the continuous law has no samples to read them at"
                ),
            ));
        }
        Ok(match EstimatorStage::try_new(cfg, a, b, t, &field)? {
            Some(stage) => Estimator::Instruments(Box::new(stage), SVector::zeros()),
            None => Estimator::Direct,
        })
    }

    /// Records the measured part of the plant's initial state (the filter's first estimate).
    pub(crate) fn set_start(&mut self, xs0: &SVector<f64, NC>) {
        if let Estimator::Instruments(_, x0) = self {
            *x0 = *xs0;
        }
    }

    /// The state at the start of a run of channel `j` with the run's `seed`.
    pub(crate) fn start(&self, seed: u64, j: usize) -> EstimatorState<NC> {
        match self {
            Estimator::Direct => EstimatorState::Direct,
            Estimator::Instruments(stage, x0) => {
                let mut s = stage.clone();
                s.reset(x0, seed, j);
                EstimatorState::Instruments(s)
            }
        }
    }

    /// The estimate at a sample, from the sensor's `reading` (for the instruments, the true
    /// measured states they read).
    #[inline(always)]
    pub(crate) fn update(&self, st: &mut EstimatorState<NC>, reading: &SVector<f64, NC>) -> SVector<f64, NC> {
        match st {
            EstimatorState::Direct => *reading,
            EstimatorState::Instruments(s) => *s.sample(reading),
        }
    }

    /// The fin over the period that ends at the coming sample (read before [`Self::update`]);
    /// 0 without instruments.
    #[inline(always)]
    pub(crate) fn fin_over_period(st: &EstimatorState<NC>) -> f64 {
        match st {
            EstimatorState::Direct => 0.0,
            EstimatorState::Instruments(s) => s.fin_over_period(),
        }
    }

    /// The last sample's readings and which arrived at it, when it has instruments (what a SIL
    /// sample carries).
    #[inline(always)]
    pub(crate) fn sample_readings(st: &EstimatorState<NC>) -> Option<(&[f64], &[bool])> {
        match st {
            EstimatorState::Direct => None,
            EstimatorState::Instruments(s) => Some(s.sample_readings()),
        }
    }

    /// The fin applied at an integration step (the prediction's input).
    #[inline(always)]
    pub(crate) fn applied(st: &mut EstimatorState<NC>, fin: f64) {
        if let EstimatorState::Instruments(s) = st {
            s.applied(fin);
        }
    }

    /// The number of instruments whose readings the run records (0 without).
    pub(crate) fn instrument_count(&self) -> usize {
        match self {
            Estimator::Direct => 0,
            Estimator::Instruments(s, _) => s.instrument_count(),
        }
    }

    /// Hands each instrument's latest reading and whether it arrived since the last call to
    /// `each` (the recorder).
    #[inline(always)]
    pub(crate) fn take_readings(st: &mut EstimatorState<NC>, each: impl FnMut(usize, f64, bool)) {
        if let EstimatorState::Instruments(s) = st {
            s.take_readings(each);
        }
    }

    /// Whether an instrument reads measured state `state`: `Some(true)` when the estimate is
    /// its latest reading held (raw), `Some(false)` when a filter's; `None` when no
    /// instrument reads it (or the channel has none).
    pub(crate) fn reading_of(&self, state: usize) -> Option<bool> {
        match self {
            Estimator::Instruments(s, _) if s.reads(state) => Some(s.is_raw()),
            _ => None,
        }
    }

    /// The instruments' latest readings, held between their samples, when it has instruments.
    #[inline(always)]
    pub(crate) fn reading(st: &EstimatorState<NC>) -> Option<&SVector<f64, NC>> {
        match st {
            EstimatorState::Direct => None,
            EstimatorState::Instruments(s) => Some(s.reading()),
        }
    }

    /// Whether the run records an estimate of this channel.
    pub(crate) fn records(&self) -> bool {
        matches!(self, Estimator::Instruments(..))
    }

    /// The estimate to record, for a variant whose estimate differs from the reading.
    #[inline(always)]
    pub(crate) fn recorded(st: &EstimatorState<NC>) -> Option<&SVector<f64, NC>> {
        match st {
            EstimatorState::Direct => None,
            EstimatorState::Instruments(s) => Some(s.estimate()),
        }
    }
}
