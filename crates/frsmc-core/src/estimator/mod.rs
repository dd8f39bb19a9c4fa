//! State estimators of a channel's linear block (docs/estimation.md): what the law sees when
//! the vehicle measures only some states, each at its own rate and with noise.
//!
//! The block is the channel's design model `x' = A_o x + b u` (eq. 12's nominal model). A filter
//! runs at its own period `T` on its zero-order-hold discretisation `x_{k+1} = Phi x_k + Gamma
//! u_k` (`Phi = e^{A_o T}`, as the digital law, `model/digital.rs`), predicted with the fin that
//! was applied over the period and corrected, at each sample, by the measurements that arrived
//! since the last one. A measurement is one scalar `y = c^T x + v`, `v` white with variance
//! `r`, taken every `period` seconds; several rates make a periodic pattern of arrivals
//! ([`Schedule`]).
//!
//! - [`kalman`]: the discrete Kalman filter, its gain steady-state (the periodic fixed point of
//!   the Riccati recursion, the DARE of [`dare`] when every measurement arrives at every sample)
//!   or time-varying;
//! - [`complementary`]: the first-order complementary filter (a gyro integrated through the
//!   block, a compass or depth sensor pulling it back at a crossover frequency);
//! - [`disturbance`]: the Kalman filter's block augmented by a constant disturbance state;
//! - [`observability`]: which states the measurements can estimate, refused with the state's
//!   name when an unobservable mode does not decay.

pub mod complementary;
pub mod dare;
pub mod disturbance;
pub mod kalman;
pub mod observability;
pub mod stage;

use nalgebra::{DMatrix, SMatrix, SVector};

use crate::error::{Error, Result};

pub use complementary::Complementary;
pub use dare::solve_filter_dare;
pub use disturbance::{AugmentedNames, DisturbanceDesign, DisturbanceModel};
pub use kalman::{Kalman, KalmanGain};
pub use observability::check_detectable;
pub use stage::EstimatorStage;

/// One scalar measurement of the block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<const N: usize> {
    /// The row `c` of `y = c^T x + v`.
    pub c: SVector<f64, N>,
    /// The variance `r` of the white noise `v` (the instrument's standard deviation squared).
    pub var: f64,
    /// The instrument's sample period (s).
    pub period: f64,
}

/// The longest pattern of arrivals, in filter samples, that [`Schedule::try_new`] accepts: the
/// runtime's fixed-size pattern (`frsmc_law::estimator::MAX_PHASES`).
pub const MAX_HYPERPERIOD: usize = frsmc_law::estimator::MAX_PHASES;

/// Which measurements arrive at which filter sample: the instrument's sample taken at `j
/// period` is available at the first filter sample `k T >= j period` (within rounding), so
/// one sample period of an instrument slower than the filter spans whole filter periods.
/// The pattern repeats every `len` filter samples; an instrument faster than the filter is
/// read at each filter sample (its latest sample).
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// `arrives[phase * m + i]`: measurement `i` arrives at that phase.
    arrives: Vec<bool>,
    m: usize,
    /// Filter samples in the pattern.
    len: usize,
}

/// Relative tolerance for two sample instants to be the same one (the periods are decimal
/// numbers that are not exact in binary: 0.05 / 0.01 is 5.000000000000001).
const SAME_INSTANT: f64 = 1e-9;

/// How many samples of `period` were taken in `[0, t]`, less one (`-1` before the first).
fn samples_taken(t: f64, period: f64) -> i64 {
    #[allow(clippy::cast_possible_truncation)]
    let n = (t / period + SAME_INSTANT).floor() as i64;
    n
}

impl Schedule {
    /// The pattern of `periods` (s) read by a filter of period `t` (s); `field` names the
    /// periods (`field[i]`) in errors. Refused: a period not finite and > 0, or a pattern that
    /// does not repeat within [`MAX_HYPERPERIOD`] filter samples.
    pub fn try_new(t: f64, periods: &[f64], field: &str) -> Result<Self> {
        crate::error::positive(&format!("{field}.sample_time"), t)?;
        for (i, p) in periods.iter().enumerate() {
            crate::error::positive(&format!("{field}[{i}]"), *p)?;
        }
        let repeats = |h: usize| {
            #[allow(clippy::cast_precision_loss)]
            let span = h as f64 * t;
            periods.iter().all(|p| {
                let r = span / p;
                p <= &t || (r - r.round()).abs() <= SAME_INSTANT * r.max(1.0)
            })
        };
        let Some(len) = (1..=MAX_HYPERPERIOD).find(|h| repeats(*h)) else {
            return Err(Error::invalid(
                field,
                format!("{periods:?} s against a filter period of {t} s"),
                &format!(
                    "the instruments' sample periods must repeat together within {MAX_HYPERPERIOD} filter periods \
                     (make each period a multiple of a common step)"
                ),
            ));
        };
        let m = periods.len();
        let mut arrives = vec![false; len * m];
        for phase in 0..len {
            #[allow(clippy::cast_precision_loss)]
            let now = phase as f64 * t;
            for (i, p) in periods.iter().enumerate() {
                let before = if phase == 0 { -1 } else { samples_taken(now - t, *p) };
                arrives[phase * m + i] = *p <= t || samples_taken(now, *p) > before;
            }
        }
        Ok(Schedule { arrives, m, len })
    }

    /// Filter samples after which the pattern repeats.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the pattern is empty (no measurement at all).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.m == 0
    }

    /// Whether measurement `i` arrives at filter sample `k`.
    #[inline]
    #[must_use]
    pub fn arrives(&self, k: usize, i: usize) -> bool {
        self.at_phase(k % self.len, i)
    }

    /// Whether measurement `i` arrives at `phase` (< [`Self::len`]) of the pattern: the run's
    /// form, with the phase counted, not divided out, at each sample.
    #[inline]
    #[must_use]
    pub fn at_phase(&self, phase: usize, i: usize) -> bool {
        self.arrives.get(phase * self.m + i).copied().unwrap_or(false)
    }

    /// The phase after `phase`.
    #[inline]
    #[must_use]
    pub fn next_phase(&self, phase: usize) -> usize {
        if phase + 1 >= self.len {
            0
        } else {
            phase + 1
        }
    }
}

impl Schedule {
    /// The runtime's fixed-size form of the pattern; `field` names the instruments in errors.
    ///
    /// # Errors
    /// More measurements than the runtime holds (`frsmc_law::estimator::MAX_INSTRUMENTS`).
    pub fn arrivals(&self, field: &str) -> Result<frsmc_law::estimator::Arrivals> {
        frsmc_law::estimator::Arrivals::new(self.len, self.m, |phase, i| self.at_phase(phase, i))
            .map_err(|e| runtime_error(field, e))
    }
}

/// A runtime estimator's refusal of a design, naming `field`.
pub(crate) fn runtime_error(field: &str, e: frsmc_law::estimator::EstimatorError) -> Error {
    use frsmc_law::estimator::{EstimatorError as E, MAX_GAINS, MAX_INSTRUMENTS, MAX_PHASES};
    let (value, why) = match e {
        E::Instruments { count } => {
            (format!("{count} measurements"), format!("the runtime reads at most {MAX_INSTRUMENTS} per channel"))
        }
        E::Phases { len } => (format!("a pattern of {len} samples"), format!("the runtime holds at most {MAX_PHASES}")),
        E::Gains { count } => (
            format!("{count} arrivals in the pattern"),
            format!("the steady Kalman filter holds at most {MAX_GAINS} gains (fewer or slower instruments, or a time-varying gain)"),
        ),
        E::State { instrument } => (format!("measurement {instrument}"), "reads no state of the block".into()),
        E::GainCount { given, arrivals } => {
            (format!("{given} gains"), format!("the pattern has {arrivals} arrivals (internal: one gain each)"))
        }
    };
    Error::invalid(field, value, &why)
}

/// Checks that `q` (the continuous process noise's spectral density, `field`) is finite,
/// symmetric and positive semi-definite, to within rounding of its largest entry.
pub fn check_psd<const N: usize>(field: &str, q: &SMatrix<f64, N, N>) -> Result<()> {
    if let Some(k) = q.iter().position(|v| !v.is_finite()) {
        return Err(Error::invalid(format!("{field}[{}][{}]", k % N, k / N), q[k], "must be a finite number"));
    }
    let scale = q.amax();
    for i in 0..N {
        for j in 0..i {
            if (q[(i, j)] - q[(j, i)]).abs() > 1e-12 * scale {
                return Err(Error::invalid(
                    format!("{field}[{i}][{j}]"),
                    q[(i, j)],
                    &format!("must equal {field}[{j}][{i}] = {} (a covariance is symmetric)", q[(j, i)]),
                ));
            }
        }
    }
    let low = DMatrix::from_fn(N, N, |i, j| q[(i, j)]).symmetric_eigenvalues().min();
    if low < -1e-12 * scale {
        return Err(Error::invalid(
            field,
            format!("{:?}", q.row_iter().map(|r| r.iter().copied().collect::<Vec<_>>()).collect::<Vec<_>>()),
            &format!(
                "must be positive semi-definite (a covariance), its smallest eigenvalue is {low:e}: a process noise \
                 with negative variance along some direction has no meaning"
            ),
        ));
    }
    Ok(())
}

/// `(Phi, Q_d)` of the continuous process noise `q_c` over `t`, by Van Loan's method (Van
/// Loan 1978, "Computing integrals involving the matrix exponential", IEEE Trans. Autom.
/// Control 23(3)): with `M = [[-A, Q_c], [0, A^T]] t` and `e^M = [[., E12], [0, E22]]`,
/// `Phi = E22^T` and `Q_d = int_0^t e^{A s} Q_c e^{A^T s} ds = Phi E12`. Symmetrised (the
/// product is symmetric only to rounding). The 1-norm is bounded by the caller's ZOH check.
#[must_use]
pub fn van_loan<const N: usize>(
    a: &SMatrix<f64, N, N>,
    q_c: &SMatrix<f64, N, N>,
    t: f64,
) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    let mut m = DMatrix::<f64>::zeros(2 * N, 2 * N);
    for i in 0..N {
        for j in 0..N {
            m[(i, j)] = -a[(i, j)] * t;
            m[(i, N + j)] = q_c[(i, j)] * t;
            m[(N + i, N + j)] = a[(j, i)] * t;
        }
    }
    let e = m.exp();
    let phi = SMatrix::<f64, N, N>::from_fn(|i, j| e[(N + j, N + i)]);
    let e12 = SMatrix::<f64, N, N>::from_fn(|i, j| e[(i, N + j)]);
    let q = phi * e12;
    (phi, (q + q.transpose()) * 0.5)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn the_remus_suite_repeats_every_tenth_of_a_second_pair() {
        // Compass 20 Hz, gyro 50 Hz, depth 10 Hz, DVL 5 Hz read by a 50 Hz filter.
        let s = Schedule::try_new(0.02, &[0.05, 0.02, 0.1, 0.2], "sensors").unwrap();
        assert_eq!(s.len(), 10);
        let compass: Vec<usize> = (0..10).filter(|k| s.arrives(*k, 0)).collect();
        // Samples at 0, 0.05, 0.10, 0.15 are available at 0, 0.06, 0.10, 0.16.
        assert_eq!(compass, vec![0, 3, 5, 8]);
        assert!((0..10).all(|k| s.arrives(k, 1)));
        assert_eq!((0..10).filter(|k| s.arrives(*k, 2)).collect::<Vec<_>>(), vec![0, 5]);
        assert_eq!((0..10).filter(|k| s.arrives(*k, 3)).collect::<Vec<_>>(), vec![0]);
        assert!(s.arrives(10, 3) && s.arrives(13, 0));
    }

    #[test]
    fn periods_that_never_meet_are_refused_with_the_field() {
        let e = Schedule::try_new(0.02, &[0.05, std::f64::consts::PI], "sensors").unwrap_err();
        assert_eq!(e.field(), Some("sensors"));
        let e = Schedule::try_new(0.02, &[0.05, 0.0], "sensors").unwrap_err();
        assert_eq!(e.field(), Some("sensors[1]"));
    }

    #[test]
    fn van_loan_of_a_scalar_lag_is_the_closed_form() {
        // int_0^t e^{2 a s} q ds = q (e^{2 a t} - 1) / (2 a).
        let (a, q, t) = (-0.7, 2.0, 0.3);
        let (phi, qd) = van_loan(&SMatrix::<f64, 1, 1>::new(a), &SMatrix::<f64, 1, 1>::new(q), t);
        assert!((phi[0] - (a * t).exp()).abs() < 1e-15);
        assert!((qd[0] - q * ((2.0 * a * t).exp() - 1.0) / (2.0 * a)).abs() < 1e-15);
    }

    #[test]
    fn van_loan_of_a_double_integrator_is_the_closed_form() {
        // A random acceleration of density q: Q_d = q [[t^3/3, t^2/2], [t^2/2, t]].
        let a = SMatrix::<f64, 2, 2>::new(0.0, 1.0, 0.0, 0.0);
        let qc = SMatrix::<f64, 2, 2>::new(0.0, 0.0, 0.0, 3.0);
        let t = 0.5;
        let (_, qd) = van_loan(&a, &qc, t);
        let want = SMatrix::<f64, 2, 2>::new(t.powi(3) / 3.0, t * t / 2.0, t * t / 2.0, t) * 3.0;
        assert!((qd - want).amax() < 1e-14, "{qd}");
    }

    #[test]
    fn a_process_noise_that_is_not_a_covariance_is_refused() {
        let q = SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 1.0);
        let e = check_psd("estimator.process_noise", &q).unwrap_err();
        assert_eq!(e.field(), Some("estimator.process_noise"));
        assert!(e.to_string().contains("-1e0"), "{e}");
        let e = check_psd("q", &SMatrix::<f64, 2, 2>::new(1.0, 0.5, 0.0, 1.0)).unwrap_err();
        assert_eq!(e.field(), Some("q[1][0]"));
        let e = check_psd("q", &SMatrix::<f64, 2, 2>::new(1.0, 0.0, 0.0, f64::NAN)).unwrap_err();
        assert_eq!(e.field(), Some("q[1][1]"));
        check_psd("q", &SMatrix::<f64, 2, 2>::new(1.0, 1.0, 1.0, 1.0)).unwrap();
    }
}
