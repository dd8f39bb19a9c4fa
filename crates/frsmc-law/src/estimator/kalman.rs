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
//!
//! With a disturbance state ([`Kalman::with_disturbance`]) the filter runs on the block
//! augmented by one scalar `d` (a constant input disturbance or an output bias, `d' = 0` plus
//! its own process noise): `[x; d]_{k+1} = [[Phi, g_d], [0, 1]] [x; d]_k + [Gamma; 0] u`,
//! `y_i = c_i^T x + c_{d,i} d + v_i`. The augmented state is held partitioned (`x` the block's
//! `N` states, `d` beside it, the covariance as `P_xx`, `p_xd`, `p_dd`) so that the block's
//! order stays the const generic `N` the law reads; the equations are the augmented filter's,
//! written by blocks (the Joseph form as `B = (I - k c^T) P`, `P+ = B - (B c) k^T + r k k^T`).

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
    /// The disturbance state, when the filter has one.
    pub(crate) dist: Option<Disturbance<N>>,
}

/// What the design hands the runtime filter for its disturbance state `d` (the augmented
/// block's last row and column, see the module's doc).
#[derive(Debug, Clone, Copy)]
pub struct DisturbanceParts<'a, const N: usize> {
    /// How `d` enters the block's prediction (`g_d`: the discretised input column for an
    /// input disturbance, zero for an output bias).
    pub g: SVector<f64, N>,
    /// How `d` enters each measurement (`c_{d,i}`: 0 for an input disturbance, 1 for a bias
    /// on that instrument's reading).
    pub c: &'a [f64],
    /// The discrete process noise's `x`-`d` column and `d`-`d` entry.
    pub q_xd: SVector<f64, N>,
    pub q_dd: f64,
    /// The steady gains' `d` entries, one per arrival as `KalmanParts::gains` (`None`: time-varying).
    pub gains: Option<&'a [f64]>,
    /// The a-priori covariance's `x`-`d` column and `d`-`d` entry at the pattern's first sample.
    pub p0_xd: SVector<f64, N>,
    pub p0_dd: f64,
}

/// The runtime disturbance state: its parts, estimate and (time-varying) covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Disturbance<const N: usize> {
    pub(crate) g: SVector<f64, N>,
    pub(crate) c: [f64; MAX_INSTRUMENTS],
    pub(crate) q_xd: SVector<f64, N>,
    pub(crate) q_dd: f64,
    pub(crate) gains: [f64; MAX_GAINS],
    pub(crate) p0_xd: SVector<f64, N>,
    pub(crate) p0_dd: f64,
    pub(crate) d: f64,
    pub(crate) p_xd: SVector<f64, N>,
    pub(crate) p_dd: f64,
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
            dist: None,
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

    /// The filter with a disturbance state (`self` made from the augmented design's `x`
    /// partition).
    ///
    /// # Errors
    /// Not one `c_d` per measurement, or (steady) not one `d` gain per arrival.
    pub fn with_disturbance(mut self, parts: &DisturbanceParts<'_, N>) -> Result<Self, EstimatorError> {
        let m = self.arrivals.measurements();
        if parts.c.len() != m {
            return Err(EstimatorError::Instruments { count: parts.c.len() });
        }
        let mut dist = Disturbance {
            g: parts.g,
            c: [0.0; MAX_INSTRUMENTS],
            q_xd: parts.q_xd,
            q_dd: parts.q_dd,
            gains: [0.0; MAX_GAINS],
            p0_xd: parts.p0_xd,
            p0_dd: parts.p0_dd,
            d: 0.0,
            p_xd: parts.p0_xd,
            p_dd: parts.p0_dd,
        };
        dist.c[..m].copy_from_slice(parts.c);
        match (self.steady, parts.gains) {
            (true, Some(gains)) => {
                let arrivals = self.arrivals.count();
                if gains.len() != arrivals {
                    return Err(EstimatorError::GainCount { given: gains.len(), arrivals });
                }
                dist.gains[..arrivals].copy_from_slice(gains);
            }
            (false, None) => {}
            (_, g) => {
                return Err(EstimatorError::GainCount {
                    given: g.map_or(0, <[f64]>::len),
                    arrivals: if self.steady { self.arrivals.count() } else { 0 },
                })
            }
        }
        self.dist = Some(dist);
        Ok(self)
    }

    /// Starts a run from the estimate `x0` and the initial covariance (the disturbance's
    /// estimate from 0).
    pub fn reset(&mut self, x0: &SVector<f64, N>) {
        self.x = *x0;
        self.p = self.p0;
        self.phase = 0;
        if let Some(d) = &mut self.dist {
            (d.d, d.p_xd, d.p_dd) = (0.0, d.p0_xd, d.p0_dd);
        }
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
        if let Some(dist) = &mut self.dist {
            let Some(&c_d) = dist.c.get(i) else { return false };
            let innovation = y - c.dot(&self.x) - c_d * dist.d;
            if self.steady {
                if !self.arrivals.at(self.phase, i) {
                    return false;
                }
                let j = self.arrivals.index(self.phase, i);
                let (Some(k), Some(k_d)) = (self.gains.get(j), dist.gains.get(j)) else { return false };
                self.x += k * innovation;
                dist.d += k_d * innovation;
            } else {
                // The augmented Joseph update by blocks: pc = P [c; c_d], s = [c; c_d]^T pc + r.
                let pc_x = self.p * c + dist.p_xd * c_d;
                let pc_d = dist.p_xd.dot(c) + dist.p_dd * c_d;
                let s = c.dot(&pc_x) + c_d * pc_d + var;
                let (k, k_d) = (pc_x / s, pc_d / s);
                self.x += k * innovation;
                dist.d += k_d * innovation;
                // B = P - k pc^T (the rows of (I - k c^T) P), then P+ = B - (B c) k^T + r k k^T.
                let b_xx = self.p - k * pc_x.transpose();
                let b_xd = dist.p_xd - k * pc_d;
                let b_dx = dist.p_xd - pc_x * k_d;
                let b_dd = dist.p_dd - k_d * pc_d;
                let bc_x = b_xx * c + b_xd * c_d;
                let bc_d = b_dx.dot(c) + b_dd * c_d;
                let p = b_xx - bc_x * k.transpose() + k * k.transpose() * var;
                self.p = (p + p.transpose()) * 0.5;
                dist.p_xd = b_xd - bc_x * k_d + k * (k_d * var);
                dist.p_dd = b_dd - bc_d * k_d + k_d * k_d * var;
            }
            return true;
        }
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
        if let Some(dist) = &mut self.dist {
            self.x = self.phi * self.x + self.gamma * u + dist.g * dist.d;
            if !self.steady {
                // [[Phi, g], [0, 1]] P [[Phi, g], [0, 1]]^T + Q, by blocks.
                let phi_pxd = self.phi * dist.p_xd;
                let p = self.phi * self.p * self.phi.transpose()
                    + phi_pxd * dist.g.transpose()
                    + dist.g * phi_pxd.transpose()
                    + dist.g * dist.g.transpose() * dist.p_dd
                    + self.q;
                self.p = (p + p.transpose()) * 0.5;
                dist.p_xd = phi_pxd + dist.g * dist.p_dd + dist.q_xd;
                dist.p_dd += dist.q_dd;
            }
            self.phase = self.arrivals.next(self.phase);
            return;
        }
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

    /// The disturbance state's estimate, if the filter has one.
    #[inline]
    #[must_use]
    pub fn disturbance(&self) -> Option<f64> {
        self.dist.as_ref().map(|d| d.d)
    }

    /// The disturbance's (time-varying) covariance with the block's states and its variance.
    #[must_use]
    pub fn disturbance_covariance(&self) -> Option<(&SVector<f64, N>, f64)> {
        self.dist.as_ref().map(|d| (&d.p_xd, d.p_dd))
    }

    /// Whether the gain is steady.
    #[must_use]
    pub fn is_steady(&self) -> bool {
        self.steady
    }
}
