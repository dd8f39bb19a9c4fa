//! The discrete Kalman filter of a channel's block, multi-rate, with sequential scalar
//! updates (Anderson & Moore 1979, "Optimal Filtering", sec. 3.4 and 6.1; Simon 2006, "Optimal
//! State Estimation", sec. 5.1 and 6.1 for the Joseph form and the sequential update).
//!
//! At filter sample `k`, for each measurement `i` that arrived (in the order of the
//! measurements):
//!
//! ```text
//! s = c_i^T P c_i + r_i,   k_i = P c_i / s,   x^ += k_i (y_i - c_i^T x^),
//! P = (I - k_i c_i^T) P (I - k_i c_i^T)^T + r_i k_i k_i^T          (Joseph form)
//! ```
//!
//! then the law reads `x^`, and the prediction over the period uses the fin applied over it:
//! `x^ = Phi x^ + Gamma u`, `P = Phi P Phi^T + Q_d` (`Q_d` from the continuous process noise
//! by Van Loan's method). Sequential scalar updates give the same posterior as the joint
//! update when `R` is diagonal (independent instruments), and need no matrix inverse.
//!
//! With [`KalmanGain::Steady`] (the default) `P` is not propagated: each `k_i` is the one of
//! the filter's periodic steady state, computed once at construction. When every measurement
//! arrives at every sample that is the DARE's solution ([`super::dare`]); with several rates the
//! pattern of arrivals repeats every [`Schedule::len`] samples and the gains are the fixed
//! point of the recursion over one pattern (found by Newton's method, `Kalman::newton`, until
//! `P` at the pattern's start moves by less than 1e-13 of its size over one pattern; the plain
//! recursion if Newton's steps do not settle). The runtime step is `frsmc-law`'s
//! (`frsmc_law::estimator::Kalman`): this type designs it and steps it. A measurement that drops out (a DVL without bottom
//! lock) is skipped; its gain is not re-derived. [`KalmanGain::TimeVarying`] propagates `P`.

use nalgebra::{SMatrix, SVector};

use super::dare::solve_filter_dare;
use super::{check_psd, van_loan, Measurement, Schedule};
use crate::error::{Error, Result};

/// How the filter's gain is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KalmanGain {
    /// The periodic steady state, computed once (no covariance propagated during a run).
    #[default]
    Steady,
    /// The covariance propagated and the gain recomputed at each update.
    TimeVarying,
}

/// Filter samples over which the periodic steady state is sought before it is refused.
const MAX_SETTLING_SAMPLES: usize = 2_000_000;
/// Relative change of `P` over one pattern at which the periodic steady state is taken.
const PERIODIC_TOL: f64 = 1e-13;
/// Plain patterns of the recursion before Newton's steps.
const PLAIN_PATTERNS: usize = 20;
/// Newton's steps before the plain recursion takes over.
const MAX_NEWTON_STEPS: usize = 30;
/// Smith's doublings of a Newton step (each doubles the horizon: 2^60 patterns).
const MAX_DOUBLINGS: usize = 60;

/// A validated Kalman filter of an `N`-state block and its running state.
#[derive(Debug, Clone)]
pub struct Kalman<const N: usize> {
    pub(super) phi: SMatrix<f64, N, N>,
    pub(super) gamma: SVector<f64, N>,
    pub(super) q: SMatrix<f64, N, N>,
    pub(super) meas: Vec<Measurement<N>>,
    pub(super) schedule: Schedule,
    /// Steady gains, `gains[phase * m + i]` (empty when time-varying); with a disturbance
    /// state, their block part.
    pub(super) gains: Vec<SVector<f64, N>>,
    /// The a-priori covariance at the pattern's first sample: the steady one, or the initial
    /// one of a time-varying filter (with a disturbance state, its block part).
    pub(super) p0: SMatrix<f64, N, N>,
    /// The runtime filter (`frsmc-law`): what a run steps.
    pub(super) run: frsmc_law::estimator::Kalman<N>,
    /// The disturbance state's design, when the filter has one ([`super::disturbance`]).
    pub(super) dist: Option<Box<super::disturbance::DisturbanceDesign<N>>>,
}

/// One sequential scalar update of `(x, P)` by measurement `m` (value `y`); returns the gain.
#[cfg(test)]
fn scalar_update<const N: usize>(
    x: &mut SVector<f64, N>,
    p: &mut SMatrix<f64, N, N>,
    m: &Measurement<N>,
    y: Option<f64>,
) -> SVector<f64, N> {
    frsmc_law::estimator::scalar_update(x, p, &m.c, m.var, y)
}

impl<const N: usize> Kalman<N> {
    /// The filter of the block `x' = a x + b u` at period `t`, with the continuous process
    /// noise's spectral density `q_c` (positive semi-definite) and the measurements `meas`
    /// (variances > 0); `p0` the initial a-priori covariance of a time-varying filter
    /// (default: the steady one). `field` names the estimator in errors.
    ///
    /// # Errors
    /// A process noise that is not a covariance, a variance that is not > 0, periods that do
    /// not repeat together, or no steady state (a mode that the measurements do not see and
    /// that does not decay).
    #[allow(clippy::too_many_arguments)]
    pub fn try_new(
        a: &SMatrix<f64, N, N>,
        b: &SVector<f64, N>,
        q_c: &SMatrix<f64, N, N>,
        meas: &[Measurement<N>],
        t: f64,
        gain: KalmanGain,
        p0: Option<SMatrix<f64, N, N>>,
        field: &str,
    ) -> Result<Self> {
        check_psd(&format!("{field}.process_noise"), q_c)?;
        for (i, m) in meas.iter().enumerate() {
            if !(m.var.is_finite() && m.var > 0.0) {
                return Err(Error::invalid(
                    format!("{field}.measurements[{i}].variance"),
                    m.var,
                    "must be a finite number > 0 for the Kalman filter (a perfect instrument needs no filter)",
                ));
            }
            if let Some(j) = m.c.iter().position(|v| !v.is_finite()) {
                return Err(Error::invalid(format!("{field}.measurements[{i}].c[{j}]"), m.c[j], "must be finite"));
            }
        }
        if let Some(p0) = &p0 {
            check_psd(&format!("{field}.initial_covariance"), p0)?;
        }
        let periods: Vec<f64> = meas.iter().map(|m| m.period).collect();
        let schedule = Schedule::try_new(t, &periods, &format!("{field}.periods"))?;
        let (phi, gamma) = crate::model::digital::zoh(a, b, t).map_err(|norm| {
            Error::invalid(
                format!("{field}.sample_time"),
                t,
                &format!("makes the block's zero-order hold overflow (the 1-norm of [A b] T is {norm:e})"),
            )
        })?;
        let (_, q) = van_loan(a, q_c, t);
        let arrivals = schedule.arrivals(&format!("{field}.periods"))?;
        // The steady state is searched on the design's own fields; the runtime filter is
        // made from its result, below.
        let placeholder = frsmc_law::estimator::KalmanParts {
            phi,
            gamma,
            q,
            rows: &[],
            vars: &[],
            arrivals: frsmc_law::estimator::Arrivals::new(1, 0, |_, _| false)
                .map_err(|e| super::runtime_error(field, e))?,
            gains: None,
            p0: SMatrix::zeros(),
        };
        let run = frsmc_law::estimator::Kalman::new(&placeholder).map_err(|e| super::runtime_error(field, e))?;
        let mut f = Kalman {
            phi,
            gamma,
            q,
            meas: meas.to_vec(),
            schedule,
            gains: Vec::new(),
            p0: SMatrix::zeros(),
            run,
            dist: None,
        };
        match (gain, p0) {
            (KalmanGain::TimeVarying, Some(p0)) => f.p0 = p0,
            (KalmanGain::TimeVarying, None) => f.p0 = f.periodic_steady_state(field)?.0,
            (KalmanGain::Steady, _) => (f.p0, f.gains) = f.periodic_steady_state(field)?,
        }
        let rows: Vec<SVector<f64, N>> = f.meas.iter().map(|m| m.c).collect();
        let vars: Vec<f64> = f.meas.iter().map(|m| m.var).collect();
        let m = f.meas.len();
        // The runtime holds one gain per arrival, in order of phase and measurement.
        let schedule = &f.schedule;
        let compact: Vec<SVector<f64, N>> = (0..schedule.len())
            .flat_map(|phase| (0..m).filter(move |&i| schedule.arrives(phase, i)).map(move |i| phase * m + i))
            .filter_map(|k| f.gains.get(k).copied())
            .collect();
        let parts = frsmc_law::estimator::KalmanParts {
            phi,
            gamma,
            q,
            rows: &rows,
            vars: &vars,
            arrivals,
            gains: (!f.gains.is_empty()).then_some(compact.as_slice()),
            p0: f.p0,
        };
        f.run = frsmc_law::estimator::Kalman::new(&parts).map_err(|e| super::runtime_error(field, e))?;
        Ok(f)
    }

    /// The runtime filter (`frsmc-law`), what the estimator stage steps.
    #[must_use]
    pub fn runtime(&self) -> &frsmc_law::estimator::Kalman<N> {
        &self.run
    }

    /// One pattern of the recursion from the a-priori `p` at its first sample: the gains of
    /// each phase, and `p` at the next pattern's start. Returns the pattern's error
    /// transition `A = Phi M_{L-1} ... Phi M_0` (`M` a phase's product of `I - k_i c_i^T`):
    /// the recursion's derivative at `p` is `X -> A X A^T` (the gains are optimal, so their
    /// own change is of second order).
    fn pattern(&self, p: &mut SMatrix<f64, N, N>, gains: &mut [SVector<f64, N>]) -> SMatrix<f64, N, N> {
        let m = self.meas.len();
        let eye = SMatrix::<f64, N, N>::identity();
        let mut a = eye;
        for phase in 0..self.schedule.len() {
            for (i, meas) in self.meas.iter().enumerate() {
                if self.schedule.arrives(phase, i) {
                    // The optimal gain's update in its short form, P - k (P c)^T (equal to
                    // Joseph's for this gain; symmetrised below): a third of the work.
                    let pc = *p * meas.c;
                    let k = pc / (meas.c.dot(&pc) + meas.var);
                    *p -= k * pc.transpose();
                    gains[phase * m + i] = k;
                    a = (eye - k * meas.c.transpose()) * a;
                }
            }
            *p = self.phi * *p * self.phi.transpose() + self.q;
            *p = (*p + p.transpose()) * 0.5;
            a = self.phi * a;
        }
        a
    }

    /// The pattern's steady state by Newton's method on the fixed point of one pattern of the
    /// recursion (Hewer 1971, "An iterative technique for the computation of the steady state
    /// gains for the discrete optimal regulator", IEEE Trans. Autom. Control 16(4), here on
    /// the filter's periodic form): from `P`, with `F(P)` one pattern on and `A` its error
    /// transition, the step `S` solves the Stein equation `S - A S A^T = F(P) - P`, by
    /// Smith's doubling `S = sum_j A^j (F(P) - P) A^{j T}`. The plain recursion converges
    /// as `rho(A)^2` per pattern, slowly when the gains are small (10^4 patterns for the
    /// REMUS 100's heading suite); Newton's in a few steps. `None` when a step does not
    /// settle (the caller then runs the plain recursion).
    fn newton(&self, p: &mut SMatrix<f64, N, N>, gains: &mut [SVector<f64, N>]) -> Option<()> {
        for _ in 0..MAX_NEWTON_STEPS {
            let start = *p;
            let a = self.pattern(p, gains);
            if !p.iter().all(|v| v.is_finite()) {
                return None;
            }
            let d = *p - start;
            if d.amax() <= PERIODIC_TOL * p.amax() {
                return Some(());
            }
            let (mut s, mut ak) = (d, a);
            let mut settled = false;
            for _ in 0..MAX_DOUBLINGS {
                let next = ak * s * ak.transpose();
                s += next;
                ak *= ak;
                if !(s.iter().all(|v| v.is_finite()) && ak.iter().all(|v| v.is_finite())) {
                    return None;
                }
                if next.amax() <= f64::EPSILON * 1e-2 * s.amax() && ak.amax() < 1.0 {
                    settled = true;
                    break;
                }
            }
            if !settled {
                return None;
            }
            let q = start + s;
            *p = (q + q.transpose()) * 0.5;
            if (0..N).any(|i| p[(i, i)].is_nan() || p[(i, i)] < 0.0) {
                return None;
            }
        }
        None
    }

    /// The a-priori covariance at the pattern's start and the gains of the periodic steady state.
    fn periodic_steady_state(&self, field: &str) -> Result<(SMatrix<f64, N, N>, Vec<SVector<f64, N>>)> {
        let m = self.meas.len();
        let len = self.schedule.len();
        let mut gains = vec![SVector::<f64, N>::zeros(); len * m];
        let mut p = if len == 1 { solve_filter_dare(&self.phi, &self.q, &self.meas, field)? } else { self.q };
        if len > 1 {
            // A few plain patterns first: Newton's steps need gains that stabilise the loop.
            for _ in 0..PLAIN_PATTERNS {
                self.pattern(&mut p, &mut gains);
            }
            let mut q = p;
            if self.newton(&mut q, &mut gains).is_some() {
                return Ok((q, gains));
            }
        }
        for _ in 0..MAX_SETTLING_SAMPLES / len {
            let start = p;
            self.pattern(&mut p, &mut gains);
            if !p.iter().all(|v| v.is_finite()) {
                break;
            }
            if len == 1 || (p - start).amax() <= PERIODIC_TOL * p.amax() {
                // The DARE's fixed point is returned as solved, not as moved by one more step.
                return Ok((if len == 1 { start } else { p }, gains));
            }
        }
        Err(Error::invalid(
            field,
            "the steady-state gain",
            &format!(
                "has no solution: the filter's covariance did not settle within {MAX_SETTLING_SAMPLES} samples (a mode \
                 that the measurements do not see and that does not decay); give the measurements that observe it or \
                 estimator = time-varying with an initial covariance"
            ),
        ))
    }

    /// The steady filter's error statistics over one pattern, for the noise-aware design:
    /// the mean a-posteriori covariance `P+` (what the law's estimate is off by) and the mean
    /// covariance of the estimate error's increment from one sample to the next, `D =
    /// E[(e_{k+1} - e_k)(e_{k+1} - e_k)^T]` (what moves the command from sample to sample).
    /// With `e+_{k+1} = M_{k+1} (Phi e+_k + w_k) - (the new measurements' noise)`, `M` the
    /// product of the updates' `I - k_i c_i^T`, the lag-one covariance is `M_{k+1} Phi P+_k`,
    /// so `D_k = P+_{k+1} + P+_k - M_{k+1} Phi P+_k - (M_{k+1} Phi P+_k)^T`.
    #[must_use]
    pub fn error_statistics(&self) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        if let Some(d) = &self.dist {
            // The augmented filter's statistics, computed at its design: their block part.
            return d.statistics;
        }
        let len = self.schedule.len();
        let eye = SMatrix::<f64, N, N>::identity();
        let m = self.meas.len();
        // Posteriors and update products of phases 0..=len (the last is phase 0 again).
        let mut p = self.p0;
        let mut post = Vec::with_capacity(len + 1);
        let mut prod = Vec::with_capacity(len + 1);
        for phase in 0..=len {
            let mut mp = eye;
            for (i, meas) in self.meas.iter().enumerate() {
                if !self.schedule.arrives(phase, i) {
                    continue;
                }
                let k = if self.gains.is_empty() {
                    let pc = p * meas.c;
                    pc / (meas.c.dot(&pc) + meas.var)
                } else {
                    self.gains[(phase % len) * m + i]
                };
                let i_kc = eye - k * meas.c.transpose();
                p = i_kc * p * i_kc.transpose() + k * k.transpose() * meas.var;
                mp = i_kc * mp;
            }
            post.push(p);
            prod.push(mp);
            p = self.phi * p * self.phi.transpose() + self.q;
        }
        let mut p_mean = SMatrix::<f64, N, N>::zeros();
        let mut d_mean = SMatrix::<f64, N, N>::zeros();
        for k in 0..len {
            let lag = prod[k + 1] * self.phi * post[k];
            p_mean += post[k];
            d_mean += post[k + 1] + post[k] - lag - lag.transpose();
        }
        #[allow(clippy::cast_precision_loss)]
        let n = len as f64;
        (p_mean / n, d_mean / n)
    }

    /// Starts a run from the estimate `x0` and the initial covariance.
    pub fn reset(&mut self, x0: &SVector<f64, N>) {
        self.run.reset(x0);
    }

    /// Whether measurement `i` is due at the current sample (before a dropout).
    #[inline]
    #[must_use]
    pub fn due(&self, i: usize) -> bool {
        self.run.due(i)
    }

    /// Corrects the estimate with measurement `i`'s value `y` at the current sample.
    #[inline]
    pub fn update(&mut self, i: usize, y: f64) {
        self.run.update(i, y);
    }

    /// Predicts the next sample with the fin `u` applied over the period.
    #[inline]
    pub fn predict(&mut self, u: f64) {
        self.run.predict(u);
    }

    /// The current estimate.
    #[inline]
    #[must_use]
    pub fn estimate(&self) -> &SVector<f64, N> {
        self.run.estimate()
    }

    /// The current covariance (time-varying), or the steady prior at the pattern's start.
    #[must_use]
    pub fn covariance(&self) -> &SMatrix<f64, N, N> {
        self.run.covariance()
    }

    /// The steady a-priori covariance at the pattern's first sample (or the initial one).
    #[must_use]
    pub fn prior_covariance(&self) -> &SMatrix<f64, N, N> {
        &self.p0
    }

    /// The steady gain of measurement `i` at `phase` of the pattern, if it arrives there.
    #[must_use]
    pub fn steady_gain(&self, phase: usize, i: usize) -> Option<SVector<f64, N>> {
        (!self.gains.is_empty() && self.schedule.arrives(phase, i))
            .then(|| self.gains[(phase % self.schedule.len()) * self.meas.len() + i])
    }

    /// The pattern of arrivals.
    #[must_use]
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// `(Phi, Gamma, Q_d)`: the block discretised at the filter's period.
    #[must_use]
    pub fn discrete(&self) -> (&SMatrix<f64, N, N>, &SVector<f64, N>, &SMatrix<f64, N, N>) {
        (&self.phi, &self.gamma, &self.q)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
pub(crate) mod tests {
    use super::*;
    use crate::rng::Rng;

    /// The REMUS 100 steering block at 1525 rpm (v, r, psi) with a DVL, gyro and compass.
    pub(crate) fn steering() -> (SMatrix<f64, 3, 3>, SVector<f64, 3>, Vec<Measurement<3>>) {
        let a = SMatrix::<f64, 3, 3>::new(-2.4532e-5, -1.2582, 0.0, 0.0, -1.0, 0.0, 0.0, 0.99984, 0.0);
        let b = SVector::<f64, 3>::new(-0.3834, 2.3876, 0.0);
        let e = |j: usize| SVector::<f64, 3>::from_fn(|i, _| f64::from(u8::from(i == j)));
        let meas = vec![
            Measurement { c: e(2), var: 0.5f64.to_radians().powi(2), period: 0.05 },
            Measurement { c: e(1), var: 0.1f64.to_radians().powi(2), period: 0.02 },
            Measurement { c: e(0), var: 0.01f64.powi(2), period: 0.2 },
        ];
        (a, b, meas)
    }

    fn q_c() -> SMatrix<f64, 3, 3> {
        SMatrix::<f64, 3, 3>::from_diagonal(&SVector::<f64, 3>::new(1e-4, 1e-4, 1e-8))
    }

    #[test]
    fn the_steady_gains_are_the_time_varying_filter_settled() {
        let (a, b, meas) = steering();
        let steady = Kalman::try_new(&a, &b, &q_c(), &meas, 0.02, KalmanGain::Steady, None, "e").unwrap();
        assert_eq!(steady.schedule().len(), 10);
        // A time-varying filter from a far-off covariance, run for a long time, ends on the
        // same periodic gains (its covariance forgets the start).
        let p_far = SMatrix::<f64, 3, 3>::identity();
        let mut tv = Kalman::try_new(&a, &b, &q_c(), &meas, 0.02, KalmanGain::TimeVarying, Some(p_far), "e").unwrap();
        tv.reset(&SVector::zeros());
        for _ in 0..200_000 {
            for i in 0..3 {
                if tv.due(i) {
                    tv.update(i, 0.0);
                }
            }
            tv.predict(0.0);
        }
        // 200000 is a multiple of the pattern: the next sample is phase 0.
        for phase in 0..10 {
            for (i, m) in meas.iter().enumerate() {
                if tv.due(i) {
                    let pc = *tv.covariance() * m.c;
                    let k = pc / (m.c.dot(&pc) + m.var);
                    let ks = steady.steady_gain(phase, i).unwrap();
                    assert!((k - ks).amax() <= 1e-9 * ks.amax(), "phase {phase} i {i}: {k} {ks}");
                    tv.update(i, 0.0);
                } else {
                    assert!(steady.steady_gain(phase, i).is_none());
                }
            }
            tv.predict(0.0);
        }
    }

    #[test]
    fn the_filter_tracks_a_noisy_linear_plant_to_its_predicted_covariance() {
        // The plant is the filter's own model driven by the process noise it assumes: the
        // estimate's error has the steady covariance (checked on psi and r over 10^5 samples).
        let (a, b, meas) = steering();
        let t = 0.02;
        let mut f = Kalman::try_new(&a, &b, &q_c(), &meas, t, KalmanGain::Steady, None, "e").unwrap();
        let (phi, gamma, qd) = (*f.discrete().0, *f.discrete().1, *f.discrete().2);
        let l = qd.cholesky().unwrap().l();
        let mut rng = Rng::for_channel(3, 0);
        let mut x = SVector::<f64, 3>::zeros();
        f.reset(&x);
        let n = 100_000;
        let (mut e_psi, mut e_r) = (0.0, 0.0);
        let (mut want_psi, mut want_r) = (0.0, 0.0);
        // The a-posteriori variances of each phase, by the steady recursion.
        let mut p = *f.prior_covariance();
        let mut post = Vec::new();
        for phase in 0..10 {
            let mut dummy = SVector::zeros();
            for (i, m) in meas.iter().enumerate() {
                if f.schedule().arrives(phase, i) {
                    scalar_update(&mut dummy, &mut p, m, None);
                }
            }
            post.push(p);
            p = phi * p * phi.transpose() + qd;
        }
        for k in 0..n {
            for (i, m) in meas.iter().enumerate() {
                if f.due(i) {
                    f.update(i, m.c.dot(&x) + m.var.sqrt() * rng.normal());
                }
            }
            let e = f.estimate() - x;
            e_psi += e[2] * e[2];
            e_r += e[1] * e[1];
            want_psi += post[k % 10][(2, 2)];
            want_r += post[k % 10][(1, 1)];
            let u = 0.01 * (f64::from(u32::try_from(k).unwrap()) * t * 0.1).sin();
            f.predict(u);
            let w = l * SVector::<f64, 3>::from_fn(|_, _| rng.normal());
            x = phi * x + gamma * u + w;
        }
        for (got, want) in [(e_psi, want_psi), (e_r, want_r)] {
            // The errors are correlated over the filter's time constant: 10 %, not 1 / sqrt(n).
            assert!((got / want - 1.0).abs() < 0.1, "{got} {want}");
        }
    }

    #[test]
    fn the_error_statistics_are_those_of_a_run() {
        // The filter on its own model: the estimate error's covariance and the covariance of
        // its increments, measured over 2 10^5 samples, against the predicted ones.
        let (a, b, meas) = steering();
        let mut f = Kalman::try_new(&a, &b, &q_c(), &meas, 0.02, KalmanGain::Steady, None, "e").unwrap();
        let (p_mean, d_mean) = f.error_statistics();
        let (phi, qd) = (*f.discrete().0, *f.discrete().2);
        let l = qd.cholesky().unwrap().l();
        let mut rng = Rng::for_channel(9, 0);
        let mut x = SVector::<f64, 3>::zeros();
        f.reset(&x);
        let n = 200_000;
        let (mut s_p, mut s_d) = (SMatrix::<f64, 3, 3>::zeros(), SMatrix::<f64, 3, 3>::zeros());
        let mut last: Option<SVector<f64, 3>> = None;
        for _ in 0..n {
            for (i, m) in meas.iter().enumerate() {
                if f.due(i) {
                    f.update(i, m.c.dot(&x) + m.var.sqrt() * rng.normal());
                }
            }
            let e = f.estimate() - x;
            s_p += e * e.transpose();
            if let Some(prev) = last {
                s_d += (e - prev) * (e - prev).transpose();
            }
            last = Some(e);
            f.predict(0.0);
            x = phi * x + l * SVector::<f64, 3>::from_fn(|_, _| rng.normal());
        }
        let nf = f64::from(n);
        for j in 1..3 {
            let got_p = s_p[(j, j)] / nf;
            let got_d = s_d[(j, j)] / (nf - 1.0);
            // psi's error is correlated over about 2 P / D = 430 samples: 2 10^5 samples are
            // some 460 independent ones, a standard error of 7 % on its variance.
            assert!((got_p / p_mean[(j, j)] - 1.0).abs() < 0.2, "P {j}: {got_p} {}", p_mean[(j, j)]);
            assert!((got_d / d_mean[(j, j)] - 1.0).abs() < 0.05, "D {j}: {got_d} {}", d_mean[(j, j)]);
        }
        // The increments are much smaller than white errors of the same size would give.
        assert!(d_mean[(2, 2)] < 0.5 * p_mean[(2, 2)]);
    }

    #[test]
    fn bad_settings_name_their_field() {
        let (a, b, mut meas) = steering();
        let mut q = q_c();
        q[(0, 0)] = -1.0;
        let e =
            Kalman::try_new(&a, &b, &q, &meas, 0.02, KalmanGain::Steady, None, "channels[0].estimator").unwrap_err();
        assert_eq!(e.field(), Some("channels[0].estimator.process_noise"));
        meas[1].var = 0.0;
        let e = Kalman::try_new(&a, &b, &q_c(), &meas, 0.02, KalmanGain::Steady, None, "k").unwrap_err();
        assert_eq!(e.field(), Some("k.measurements[1].variance"));
        // Without the DVL, v's mode (-2.5e-5 1/s) is seen by nothing and barely decays: its
        // steady state is reached in some 10^5 s, which Newton's steps find (the plain
        // recursion gave up); v's variance is then q_v / (2 * 2.5e-5) = 2 (m/s)^2. The stage's
        // detectability check (`min_decay`) is what refuses such a suite.
        let f = Kalman::try_new(&a, &b, &q_c(), &steering().2[..2], 0.02, KalmanGain::Steady, None, "k").unwrap();
        assert!((f.prior_covariance()[(0, 0)] / 2.0 - 1.0).abs() < 0.05, "{}", f.prior_covariance());
        // An unseen integrator has none.
        let mut a0 = a;
        a0[(0, 0)] = 0.0;
        let e = Kalman::try_new(&a0, &b, &q_c(), &steering().2[..2], 0.02, KalmanGain::Steady, None, "k").unwrap_err();
        assert_eq!(e.field(), Some("k"));
    }

    #[test]
    fn newtons_steady_state_is_a_fixed_point_of_the_pattern() {
        // One more pattern of the recursion from the steady prior moves it by rounding only.
        let (a, b, meas) = steering();
        let f = Kalman::try_new(&a, &b, &q_c(), &meas, 0.02, KalmanGain::Steady, None, "e").unwrap();
        let mut p = *f.prior_covariance();
        let mut gains = vec![SVector::<f64, 3>::zeros(); 30];
        f.pattern(&mut p, &mut gains);
        assert!((p - f.prior_covariance()).amax() <= 1e-14 * p.amax(), "{}", p - f.prior_covariance());
    }
}
