//! The runtime step of a channel's state estimator (docs/estimation.md): what the law reads
//! of the measured states, from the measurements that arrived at a sample. The design (the
//! zero-order hold, the process noise's discretisation, the DARE or the periodic steady state,
//! the observability check) is `frsmc-core`'s `estimator` module; it hands the numbers to
//! [`Kalman::new`] or [`Complementary::new`], and the simulator steps the same code that flies.
//!
//! A sample of the estimator, in order (the simulator's `estimator/stage.rs` and the
//! controller's step): [`Estimator::begin`] predicts over the last period with the mean of
//! the fin applied over it ([`Estimator::applied`]), then [`Estimator::update`] for each
//! measurement that arrived, in the order of the instruments, then [`Estimator::finish`].
//!
//! Fixed-size state: at most [`MAX_INSTRUMENTS`] scalar measurements per channel, a pattern
//! of arrivals of at most [`MAX_PHASES`] samples and, for the steady Kalman gain, at most
//! [`MAX_GAINS`] arrivals in the pattern (one gain vector each).

mod complementary;
mod kalman;

pub use complementary::Complementary;
pub use kalman::{scalar_update, DisturbanceParts, Kalman, KalmanParts};

use nalgebra::SVector;

/// The most scalar measurements (instrument readings) one channel's estimator reads.
pub const MAX_INSTRUMENTS: usize = 8;
/// The longest pattern of arrivals, in samples (the REMUS 100's suite at 50 Hz repeats every 10).
pub const MAX_PHASES: usize = 100;
/// The most arrivals in one pattern (the steady Kalman filter holds one gain per arrival).
pub const MAX_GAINS: usize = 128;

/// Why numbers do not make a runtime estimator (the builder names the configuration's field).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EstimatorError {
    /// More than [`MAX_INSTRUMENTS`] measurements.
    Instruments { count: usize },
    /// A pattern longer than [`MAX_PHASES`] samples (or empty).
    Phases { len: usize },
    /// More than [`MAX_GAINS`] arrivals in the pattern of a steady Kalman filter.
    Gains { count: usize },
    /// A measurement reads a state out of range.
    State { instrument: usize },
    /// A steady gain missing for an arrival, or one given for a sample where none arrives.
    GainCount { given: usize, arrivals: usize },
}

/// Which measurements arrive at which sample of the pattern: bit `i` of `mask[phase]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrivals {
    pub(crate) mask: [u16; MAX_PHASES],
    /// Arrivals before each phase (the steady gains' index).
    pub(crate) first: [u16; MAX_PHASES],
    pub(crate) len: usize,
    pub(crate) m: usize,
}

impl Arrivals {
    /// The pattern of `m` measurements over `len` samples, `arrives(phase, i)`.
    ///
    /// # Errors
    /// `m` above [`MAX_INSTRUMENTS`], `len` 0 or above [`MAX_PHASES`].
    pub fn new(len: usize, m: usize, arrives: impl Fn(usize, usize) -> bool) -> Result<Self, EstimatorError> {
        if m > MAX_INSTRUMENTS {
            return Err(EstimatorError::Instruments { count: m });
        }
        if len == 0 || len > MAX_PHASES {
            return Err(EstimatorError::Phases { len });
        }
        let mut a = Arrivals { mask: [0; MAX_PHASES], first: [0; MAX_PHASES], len, m };
        let mut count: u16 = 0;
        for phase in 0..len {
            a.first[phase] = count;
            for i in 0..m {
                if arrives(phase, i) {
                    a.mask[phase] |= 1 << i;
                    count = count.saturating_add(1);
                }
            }
        }
        Ok(a)
    }

    /// Samples in the pattern.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the pattern has no measurement.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.m == 0
    }

    /// Measurements in the pattern.
    #[must_use]
    pub fn measurements(&self) -> usize {
        self.m
    }

    /// Arrivals over the whole pattern.
    #[must_use]
    pub fn count(&self) -> usize {
        (0..self.len).map(|p| self.mask[p].count_ones() as usize).sum()
    }

    /// Whether measurement `i` arrives at `phase`.
    #[inline]
    #[must_use]
    pub fn at(&self, phase: usize, i: usize) -> bool {
        i < self.m && self.mask.get(phase).is_some_and(|m| m & (1 << i) != 0)
    }

    /// The index of measurement `i`'s arrival at `phase` among the pattern's arrivals.
    #[inline]
    fn index(&self, phase: usize, i: usize) -> usize {
        let (Some(mask), Some(first)) = (self.mask.get(phase), self.first.get(phase)) else { return usize::MAX };
        usize::from(*first) + (mask & ((1u16 << i) - 1)).count_ones() as usize
    }

    /// The phase after `phase`.
    #[inline]
    #[must_use]
    pub fn next(&self, phase: usize) -> usize {
        if phase + 1 >= self.len {
            0
        } else {
            phase + 1
        }
    }
}

/// What turns the measurements into the estimate.
// No Box in a no_std crate without alloc; the filter is built once per run, not per sample.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Filter<const N: usize> {
    /// The latest reading of each measured state, held (each instrument reads one state).
    Raw(Arrivals),
    /// The Kalman filter.
    Kalman(Kalman<N>),
    /// The complementary filter.
    Complementary(Complementary<N>),
}

/// A channel's runtime estimator: its filter, the state each instrument reads (for the raw
/// hold), the estimate, and the fin applied over the current period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimator<const N: usize> {
    pub(crate) filter: Filter<N>,
    pub(crate) states: [usize; MAX_INSTRUMENTS],
    pub(crate) m: usize,
    pub(crate) x_hat: SVector<f64, N>,
    pub(crate) fin_sum: f64,
    pub(crate) fin_steps: u32,
    /// Samples so far (0 at the first); the raw hold's phase in its pattern.
    pub(crate) k: usize,
}

impl<const N: usize> Estimator<N> {
    /// The estimator of `filter` whose instrument `i` reads measured state `states[i]`.
    ///
    /// # Errors
    /// More than [`MAX_INSTRUMENTS`] instruments, a state out of range.
    pub fn new(filter: Filter<N>, states: &[usize]) -> Result<Self, EstimatorError> {
        if states.len() > MAX_INSTRUMENTS {
            return Err(EstimatorError::Instruments { count: states.len() });
        }
        let mut s = [0; MAX_INSTRUMENTS];
        for (i, (dst, src)) in s.iter_mut().zip(states).enumerate() {
            if *src >= N {
                return Err(EstimatorError::State { instrument: i });
            }
            *dst = *src;
        }
        Ok(Estimator { filter, states: s, m: states.len(), x_hat: SVector::zeros(), fin_sum: 0.0, fin_steps: 0, k: 0 })
    }

    /// Starts a run from the estimate `x0`.
    pub fn reset(&mut self, x0: &SVector<f64, N>) {
        self.x_hat = *x0;
        self.fin_sum = 0.0;
        self.fin_steps = 0;
        self.k = 0;
        match &mut self.filter {
            Filter::Raw(_) => {}
            Filter::Kalman(f) => f.reset(x0),
            Filter::Complementary(f) => f.reset(x0),
        }
    }

    /// The fin applied at an integration step (or once per sample on a vehicle: the fin over
    /// the period is their mean).
    #[inline]
    pub fn applied(&mut self, fin: f64) {
        self.fin_sum += fin;
        self.fin_steps += 1;
    }

    /// The fin over the period so far: the mean of the fins [`Estimator::applied`] since the
    /// last [`Estimator::begin`] (0 before any), what the next prediction reads. (A SIL
    /// simulator sends it to a controller that runs this estimator elsewhere.)
    #[inline]
    #[must_use]
    pub fn fin_over_period(&self) -> f64 {
        if self.fin_steps > 0 {
            self.fin_sum / f64::from(self.fin_steps)
        } else {
            0.0
        }
    }

    /// Opens a sample: predicts over the last period (not at the first sample).
    #[inline]
    pub fn begin(&mut self) {
        if self.k > 0 {
            let fin = self.fin_over_period();
            match &mut self.filter {
                Filter::Raw(_) => {}
                Filter::Kalman(f) => f.predict(fin),
                Filter::Complementary(f) => f.predict(fin),
            }
        }
        self.fin_sum = 0.0;
        self.fin_steps = 0;
    }

    /// Whether instrument `i` is due at this sample (an instrument at its own rate).
    #[inline]
    #[must_use]
    pub fn due(&self, i: usize) -> bool {
        match &self.filter {
            Filter::Raw(s) => s.at(self.k, i),
            Filter::Kalman(f) => f.due(i),
            Filter::Complementary(f) => f.due(i),
        }
    }

    /// Whether instrument `i` is due at the sample the next [`Estimator::begin`] opens (what
    /// the controller's step checks a caller's arrival flags against before it changes
    /// anything).
    #[inline]
    #[must_use]
    pub fn due_next(&self, i: usize) -> bool {
        // begin() predicts, and so moves a filter's phase on, from the second sample on
        let after = |a: &Arrivals, phase: usize| if self.k > 0 { a.next(phase) } else { phase };
        match &self.filter {
            Filter::Raw(s) => s.at(self.k, i),
            Filter::Kalman(f) => f.arrivals.at(after(&f.arrivals, f.phase), i),
            Filter::Complementary(f) => f.arrivals.at(after(&f.arrivals, f.phase), i),
        }
    }

    /// The state each instrument reads.
    #[must_use]
    pub fn instrument_states(&self) -> &[usize] {
        &self.states[..self.m.min(MAX_INSTRUMENTS)]
    }

    /// Corrects the estimate with instrument `i`'s reading `y`. Ignored (false) for an
    /// instrument out of range, or by the steady Kalman filter for one not due at this sample
    /// (it has no gain there).
    #[inline]
    pub fn update(&mut self, i: usize, y: f64) -> bool {
        if i >= self.m {
            return false;
        }
        match &mut self.filter {
            Filter::Raw(_) => {
                if let Some(x) = self.states.get(i).and_then(|&j| self.x_hat.get_mut(j)) {
                    *x = y;
                }
                true
            }
            Filter::Kalman(f) => f.update(i, y),
            Filter::Complementary(f) => f.update(i, y),
        }
    }

    /// Closes the sample; returns the estimate the law reads.
    #[inline]
    pub fn finish(&mut self) -> &SVector<f64, N> {
        match &mut self.filter {
            Filter::Raw(s) => self.k = s.next(self.k),
            Filter::Kalman(f) => {
                self.x_hat = *f.estimate();
                self.k = self.k.saturating_add(1);
            }
            Filter::Complementary(f) => {
                self.x_hat = *f.estimate();
                self.k = self.k.saturating_add(1);
            }
        }
        &self.x_hat
    }

    /// The current estimate (the latest readings when raw).
    #[inline]
    #[must_use]
    pub fn estimate(&self) -> &SVector<f64, N> {
        &self.x_hat
    }

    /// The number of instruments.
    #[must_use]
    pub fn instruments(&self) -> usize {
        self.m
    }

    /// The filter.
    #[must_use]
    pub fn filter(&self) -> &Filter<N> {
        &self.filter
    }
}
