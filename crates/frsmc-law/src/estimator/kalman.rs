//! The Kalman filter's runtime step, multi-rate with sequential scalar updates (Anderson &
//! Moore 1979, "Optimal Filtering", sec. 3.4 and 6.1; Simon 2006, "Optimal State Estimation",
//! sec. 5.1 and 6.1 for the Joseph form and the sequential update). At a sample, for each
//! measurement `i` that arrived:
//!
//! ```text
//! x^ += k_i (y_i - c_i^T x^)
//! ```
//!
//! with `k_i` the steady gain of the sample's phase (designed by `frsmc-core`), or, for the
//! time-varying filter, `s = c_i^T P c_i + r_i, k_i = P c_i / s` and Joseph's
//! `P = (I - k_i c_i^T) P (I - k_i c_i^T)^T + r_i k_i k_i^T`; then the law reads `x^`, and the
//! prediction over the period is `x^ = Phi x^ + Gamma u` (`P = Phi P Phi^T + Q_d`).

use nalgebra::{SMatrix, SVector};

use super::{Arrivals, EstimatorError, MAX_GAINS, MAX_INSTRUMENTS};

/// One sequential scalar update of `(x, P)` by the measurement row `c` of variance `var`
/// (value `y`, or none to propagate `P` only); returns the gain.
#[inline]
pub fn scalar_update<const N: usize>(
    x: &mut SVector<f64, N>,
    p: &mut SMatrix<f64, N, N>,
    c: &SVector<f64, N>,
    var: f64,
    y: Option<f64>,
) -> SVector<f64, N> {
    let pc = *p * c;
    let s = c.dot(&pc) + var;
    let k = pc / s;
    if let Some(y) = y {
        *x += k * (y - c.dot(x));
    }
    let i_kc = SMatrix::<f64, N, N>::identity() - k * c.transpose();
    *p = i_kc * *p * i_kc.transpose() + k * k.transpose() * var;
    k
}

/// What the design hands the runtime filter.
#[derive(Debug, Clone, Copy)]
pub struct KalmanParts<'a, const N: usize> {
    /// The block's zero-order hold at the filter's period.
    pub phi: SMatrix<f64, N, N>,
    pub gamma: SVector<f64, N>,
    /// The discrete process noise (time-varying filter).
    pub q: SMatrix<f64, N, N>,
    /// Each measurement's row and variance.
    pub rows: &'a [SVector<f64, N>],
    pub vars: &'a [f64],
    pub arrivals: Arrivals,
    /// The steady gains, one per arrival of the pattern in order of phase and measurement;
    /// `None`: time-varying.
    pub gains: Option<&'a [SVector<f64, N>]>,
    /// The a-priori covariance at the pattern's first sample.
    pub p0: SMatrix<f64, N, N>,
}

/// The runtime Kalman filter of an `N`-state block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kalman<const N: usize> {
    pub(crate) phi: SMatrix<f64, N, N>,
    pub(crate) gamma: SVector<f64, N>,
    pub(crate) q: SMatrix<f64, N, N>,
    pub(crate) c: [SVector<f64, N>; MAX_INSTRUMENTS],
    pub(crate) var: [f64; MAX_INSTRUMENTS],
    pub(crate) arrivals: Arrivals,
    pub(crate) steady: bool,
    pub(crate) gains: [SVector<f64, N>; MAX_GAINS],
    pub(crate) p0: SMatrix<f64, N, N>,
    pub(crate) x: SVector<f64, N>,
    pub(crate) p: SMatrix<f64, N, N>,
    pub(crate) phase: usize,
}

impl<const N: usize> Kalman<N> {
    /// The filter of `parts`.
    ///
    /// # Errors
    /// More measurements than [`MAX_INSTRUMENTS`] or than the pattern has, more arrivals than
    /// [`MAX_GAINS`], or not one steady gain per arrival.
    pub fn new(parts: &KalmanParts<'_, N>) -> Result<Self, EstimatorError> {
        let m = parts.rows.len();
        if m > MAX_INSTRUMENTS || parts.vars.len() != m || parts.arrivals.measurements() != m {
            return Err(EstimatorError::Instruments { count: m });
        }
        let mut f = Kalman {
            phi: parts.phi,
            gamma: parts.gamma,
            q: parts.q,
            c: [SVector::zeros(); MAX_INSTRUMENTS],
            var: [0.0; MAX_INSTRUMENTS],
            arrivals: parts.arrivals,
            steady: parts.gains.is_some(),
            gains: [SVector::zeros(); MAX_GAINS],
            p0: parts.p0,
            x: SVector::zeros(),
            p: parts.p0,
            phase: 0,
        };
        f.c[..m].copy_from_slice(parts.rows);
        f.var[..m].copy_from_slice(parts.vars);
        if let Some(gains) = parts.gains {
            let arrivals = parts.arrivals.count();
            if arrivals > MAX_GAINS {
                return Err(EstimatorError::Gains { count: arrivals });
            }
            if gains.len() != arrivals {
                return Err(EstimatorError::GainCount { given: gains.len(), arrivals });
            }
            f.gains[..arrivals].copy_from_slice(gains);
        }
        Ok(f)
    }

    /// Starts a run from the estimate `x0` and the initial covariance.
    pub fn reset(&mut self, x0: &SVector<f64, N>) {
        self.x = *x0;
        self.p = self.p0;
        self.phase = 0;
    }

    /// Whether measurement `i` is due at the current sample.
    #[inline]
    #[must_use]
    pub fn due(&self, i: usize) -> bool {
        self.arrivals.at(self.phase, i)
    }

    /// Corrects the estimate with measurement `i`'s value `y`; false (ignored) when the
    /// steady filter has no gain for it at this sample.
    #[inline]
    pub fn update(&mut self, i: usize, y: f64) -> bool {
        let (Some(c), Some(&var)) = (self.c.get(i), self.var.get(i)) else { return false };
        if self.steady {
            if !self.due(i) {
                return false;
            }
            let Some(k) = self.gains.get(self.arrivals.index(self.phase, i)) else { return false };
            self.x += k * (y - c.dot(&self.x));
        } else {
            scalar_update(&mut self.x, &mut self.p, c, var, Some(y));
        }
        true
    }

    /// Predicts the next sample with the fin `u` applied over the period.
    #[inline]
    pub fn predict(&mut self, u: f64) {
        self.x = self.phi * self.x + self.gamma * u;
        if !self.steady {
            self.p = self.phi * self.p * self.phi.transpose() + self.q;
        }
        self.phase = self.arrivals.next(self.phase);
    }

    /// The current estimate.
    #[inline]
    #[must_use]
    pub fn estimate(&self) -> &SVector<f64, N> {
        &self.x
    }

    /// The current covariance (time-varying), or the steady prior at the pattern's start.
    #[must_use]
    pub fn covariance(&self) -> &SMatrix<f64, N, N> {
        if self.steady {
            &self.p0
        } else {
            &self.p
        }
    }

    /// Whether the gain is steady.
    #[must_use]
    pub fn is_steady(&self) -> bool {
        self.steady
    }
}
