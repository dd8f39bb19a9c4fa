//! A disturbance state in the Kalman filter (docs/estimation.md, "The disturbance state"): the
//! block `x' = A x + b u` augmented by one scalar `d`, constant but for its own process noise,
//!
//! ```text
//! [x; d]' = [[A, g], [0, 0]] [x; d] + [b; 0] u + w,   y_i = c_i^T x + c_{d,i} d + v_i,
//! ```
//!
//! `g = b`, `c_d = 0` for a constant input disturbance (a fin offset that trims a current or a
//! buoyancy error: the "disturbance model" of offset-free estimation, Pannocchia & Rawlings
//! 2003, "Disturbance models for offset-free model-predictive control", AIChE J. 49(2); Franklin,
//! Powell & Workman 1998, "Digital Control of Dynamic Systems", sec. 8.5, the "estimating a
//! constant disturbance" augmentation). The augmented block is designed as any block: its
//! zero-order hold, Van Loan's process noise with `d`'s density on the new diagonal entry, the
//! DARE or the periodic steady state, by [`Kalman`] at order `N + 1`; its detectability is
//! checked by [`check_detectable`] (a constant `d` is observable when the block has no
//! transmission zero at `s = 0` from the fin to what is measured, Pannocchia & Rawlings'
//! Lemma 1). The runtime filter holds the result partitioned
//! (`frsmc_law::estimator::Kalman::with_disturbance`), so the law still reads the block's `N`
//! states. Const generics cannot name `N + 1`: the design is dispatched on the block's order
//! (`augmented_order!`, blocks of order 1 to [`MAX_AUGMENTED`] - 1).

use nalgebra::{SMatrix, SVector};

use super::{check_detectable, Kalman, KalmanGain, Measurement};
use crate::error::{non_negative, Error, Result};

/// The largest augmented order designed (the single loop's largest plant, 12, plus `d`).
pub const MAX_AUGMENTED: usize = 13;

/// How the disturbance state enters the block and its measurements.
#[derive(Debug, Clone, PartialEq)]
pub struct DisturbanceModel<const N: usize> {
    /// `g`: how `d` enters the block's dynamics (`b` for an input disturbance).
    pub g: SVector<f64, N>,
    /// `c_{d,i}`: how `d` enters each measurement (0 for an input disturbance).
    pub c: Vec<f64>,
    /// The spectral density of `d`'s random walk (its unit^2 / s, >= 0).
    pub noise: f64,
}

impl<const N: usize> DisturbanceModel<N> {
    /// A constant disturbance on the block's input (the fin): `g = b`, `c_d = 0`, for `m`
    /// measurements.
    #[must_use]
    pub fn input(b: &SVector<f64, N>, m: usize, noise: f64) -> Self {
        DisturbanceModel { g: *b, c: vec![0.0; m], noise }
    }
}

/// Names for the augmented block's detectability check (the block's own and `d`'s).
#[derive(Debug, Clone, Copy)]
pub struct AugmentedNames<'a> {
    pub names: &'a [&'a str],
    pub measured: &'a [&'a str],
    pub hints: &'a [&'a str],
    pub min_decay: f64,
}

/// The disturbance state's design: its part of the augmented filter.
#[derive(Debug, Clone, PartialEq)]
pub struct DisturbanceDesign<const N: usize> {
    pub model: DisturbanceModel<N>,
    /// `g` discretised: the augmented `Phi`'s last column above its diagonal.
    pub g_d: SVector<f64, N>,
    /// The discrete process noise's `x`-`d` column and `d`-`d` entry.
    pub q_xd: SVector<f64, N>,
    pub q_dd: f64,
    /// The a-priori covariance's `x`-`d` column and `d`-`d` entry at the pattern's start.
    pub p0_xd: SVector<f64, N>,
    pub p0_dd: f64,
    /// The steady gains' `d` entries, `gains[phase * m + i]` (empty when time-varying).
    pub gains: Vec<f64>,
    /// The augmented filter's error statistics (`Kalman::error_statistics`), block part.
    pub statistics: (SMatrix<f64, N, N>, SMatrix<f64, N, N>),
}

/// What the order-`M` design hands back, partitioned.
struct Parts<const N: usize> {
    phi: SMatrix<f64, N, N>,
    gamma: SVector<f64, N>,
    q: SMatrix<f64, N, N>,
    p0: SMatrix<f64, N, N>,
    gains: Vec<SVector<f64, N>>,
    dist: DisturbanceDesign<N>,
}

/// The augmented filter designed at order `M` (= `N + 1`) and partitioned.
#[allow(clippy::too_many_arguments)]
fn design<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    q_c: &SMatrix<f64, N, N>,
    meas: &[Measurement<N>],
    t: f64,
    gain: KalmanGain,
    dist: &DisturbanceModel<N>,
    names: Option<&AugmentedNames<'_>>,
    field: &str,
) -> Result<Parts<N>> {
    let a_m = SMatrix::<f64, M, M>::from_fn(|i, j| match (i < N, j < N) {
        (true, true) => a[(i, j)],
        (true, false) => dist.g[i],
        _ => 0.0,
    });
    let b_m = SVector::<f64, M>::from_fn(|i, _| if i < N { b[i] } else { 0.0 });
    let q_m = SMatrix::<f64, M, M>::from_fn(|i, j| match (i < N, j < N) {
        (true, true) => q_c[(i, j)],
        (false, false) => dist.noise,
        _ => 0.0,
    });
    let meas_m: Vec<Measurement<M>> = meas
        .iter()
        .zip(&dist.c)
        .map(|(m, c_d)| Measurement {
            c: SVector::<f64, M>::from_fn(|i, _| if i < N { m.c[i] } else { *c_d }),
            var: m.var,
            period: m.period,
        })
        .collect();
    if let Some(n) = names {
        let rows: Vec<SVector<f64, M>> = meas_m.iter().map(|m| m.c).collect();
        let mut all: Vec<&str> = n.names.to_vec();
        all.resize(N, "?");
        all.push("d (the disturbance state)");
        let mut hints: Vec<&str> = n.hints.to_vec();
        hints.resize(N, "");
        hints.push("");
        check_detectable(&a_m, &rows, &all, n.measured, &hints, n.min_decay, &format!("{field}.disturbance"))?;
    }
    let f = Kalman::<M>::try_new(&a_m, &b_m, &q_m, &meas_m, t, gain, None, field)?;
    let (phi_m, gamma_m, qd_m) = f.discrete();
    let p_m = f.prior_covariance();
    let top = |m: &SMatrix<f64, M, M>| SMatrix::<f64, N, N>::from_fn(|i, j| m[(i, j)]);
    let col = |m: &SMatrix<f64, M, M>| SVector::<f64, N>::from_fn(|i, _| m[(i, N)]);
    let len = f.schedule().len();
    let mut gains = Vec::new();
    let mut gains_d = Vec::new();
    if gain == KalmanGain::Steady {
        for phase in 0..len {
            for i in 0..meas.len() {
                let k = f.steady_gain(phase, i).unwrap_or_else(SVector::zeros);
                gains.push(SVector::<f64, N>::from_fn(|j, _| k[j]));
                gains_d.push(k[N]);
            }
        }
    }
    let (p_post, d_inc) = f.error_statistics();
    Ok(Parts {
        phi: top(phi_m),
        gamma: SVector::<f64, N>::from_fn(|i, _| gamma_m[i]),
        q: top(qd_m),
        p0: top(p_m),
        gains,
        dist: DisturbanceDesign {
            model: dist.clone(),
            g_d: col(phi_m),
            q_xd: col(qd_m),
            q_dd: qd_m[(N, N)],
            p0_xd: col(p_m),
            p0_dd: p_m[(N, N)],
            gains: gains_d,
            statistics: (top(&p_post), top(&d_inc)),
        },
    })
}

/// Dispatches [`design`] on the augmented order `N + 1`.
macro_rules! augmented_order {
    ($n:expr, $call:ident; $($m:literal)*) => {
        match $n + 1 {
            $($m => $call!($m),)*
            _ => None,
        }
    };
}

impl<const N: usize> Kalman<N> {
    /// The filter of [`Kalman::try_new`] with the disturbance state `dist` (its augmented
    /// block checked detectable when `names` are given, refused naming `{field}.disturbance`).
    ///
    /// # Errors
    /// As [`Kalman::try_new`]; a disturbance noise negative or not finite, not one `c_d` per
    /// measurement, an augmented block that cannot be estimated, a block of order
    /// [`MAX_AUGMENTED`] or more.
    #[allow(clippy::too_many_arguments)]
    pub fn try_new_with_disturbance(
        a: &SMatrix<f64, N, N>,
        b: &SVector<f64, N>,
        q_c: &SMatrix<f64, N, N>,
        meas: &[Measurement<N>],
        t: f64,
        gain: KalmanGain,
        dist: &DisturbanceModel<N>,
        names: Option<&AugmentedNames<'_>>,
        field: &str,
    ) -> Result<Self> {
        non_negative(&format!("{field}.disturbance_noise"), dist.noise)?;
        if dist.c.len() != meas.len() {
            return Err(Error::shape(
                format!("{field}.disturbance"),
                format!("one c_d per measurement ({})", meas.len()),
                dist.c.len().to_string(),
            ));
        }
        // The block alone first: its own errors (process noise, variances, periods) name the
        // block's fields, and its runtime is the one the disturbance is added to.
        let mut f = Kalman::try_new(a, b, q_c, meas, t, gain, None, field)?;
        macro_rules! call {
            ($m:literal) => {
                Some(design::<N, $m>(a, b, q_c, meas, t, gain, dist, names, field))
            };
        }
        let Some(parts) = augmented_order!(N, call; 2 3 4 5 6 7 8 9 10 11 12 13) else {
            return Err(Error::invalid(
                format!("{field}.disturbance"),
                format!("a block of order {N}"),
                &format!("a disturbance state is designed on blocks of order below {MAX_AUGMENTED}"),
            ));
        };
        let p = parts?;
        let schedule = f.schedule.clone();
        let m = meas.len();
        let arrived = |k: &usize| schedule.arrives(k / m.max(1), k % m.max(1));
        let compact: Vec<SVector<f64, N>> = (0..p.gains.len()).filter(|k| arrived(k)).map(|k| p.gains[k]).collect();
        let compact_d: Vec<f64> = (0..p.dist.gains.len()).filter(|k| arrived(k)).map(|k| p.dist.gains[k]).collect();
        let rows: Vec<SVector<f64, N>> = meas.iter().map(|m| m.c).collect();
        let vars: Vec<f64> = meas.iter().map(|m| m.var).collect();
        let arrivals = schedule.arrivals(&format!("{field}.periods"))?;
        let steady = gain == KalmanGain::Steady;
        let run = frsmc_law::estimator::Kalman::new(&frsmc_law::estimator::KalmanParts {
            phi: p.phi,
            gamma: p.gamma,
            q: p.q,
            rows: &rows,
            vars: &vars,
            arrivals,
            gains: steady.then_some(compact.as_slice()),
            p0: p.p0,
        })
        .and_then(|k| {
            k.with_disturbance(&frsmc_law::estimator::DisturbanceParts {
                g: p.dist.g_d,
                c: &dist.c,
                q_xd: p.dist.q_xd,
                q_dd: p.dist.q_dd,
                gains: steady.then_some(compact_d.as_slice()),
                p0_xd: p.dist.p0_xd,
                p0_dd: p.dist.p0_dd,
            })
        })
        .map_err(|e| super::runtime_error(field, e))?;
        (f.q, f.p0, f.gains, f.run, f.dist) = (p.q, p.p0, p.gains, run, Some(Box::new(p.dist)));
        if !steady {
            f.gains.clear();
        }
        Ok(f)
    }

    /// The disturbance state's design, if the filter has one.
    #[must_use]
    pub fn disturbance(&self) -> Option<&DisturbanceDesign<N>> {
        self.dist.as_deref()
    }

    /// The disturbance state's current estimate, if the filter has one.
    #[must_use]
    pub fn disturbance_estimate(&self) -> Option<f64> {
        self.run.disturbance()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    use crate::estimator::kalman::tests::steering;

    #[test]
    fn the_partitioned_runtime_steps_as_the_augmented_filter() {
        // The same record through the partitioned runtime (order 3 + d) and through the
        // order-4 filter of the augmented block: the same estimate to rounding, steady and
        // time-varying (the runtime's block-wise Joseph update and prediction).
        let (a, b, meas) = steering();
        let q = SMatrix::<f64, 3, 3>::from_diagonal(&SVector::<f64, 3>::new(1e-4, 1e-4, 1e-8));
        let g = SVector::<f64, 3>::new(1.0, 0.2, 0.0);
        let dist = DisturbanceModel { g, c: vec![0.0; 3], noise: 1e-5 };
        let a4 = SMatrix::<f64, 4, 4>::from_fn(|i, j| match (i < 3, j < 3) {
            (true, true) => a[(i, j)],
            (true, false) => g[i],
            _ => 0.0,
        });
        let b4 = SVector::<f64, 4>::new(b[0], b[1], b[2], 0.0);
        let q4 = SMatrix::<f64, 4, 4>::from_fn(|i, j| match (i < 3, j < 3) {
            (true, true) => q[(i, j)],
            (false, false) => 1e-5,
            _ => 0.0,
        });
        let meas4: Vec<Measurement<4>> = meas
            .iter()
            .map(|m| Measurement {
                c: SVector::<f64, 4>::new(m.c[0], m.c[1], m.c[2], 0.0),
                var: m.var,
                period: m.period,
            })
            .collect();
        for gain in [KalmanGain::Steady, KalmanGain::TimeVarying] {
            let mut f = Kalman::try_new_with_disturbance(&a, &b, &q, &meas, 0.02, gain, &dist, None, "e").unwrap();
            let mut f4 = Kalman::<4>::try_new(&a4, &b4, &q4, &meas4, 0.02, gain, None, "e").unwrap();
            f.reset(&SVector::zeros());
            f4.reset(&SVector::zeros());
            let mut rng = Rng::for_channel(5, 0);
            for k in 0..3000 {
                for i in 0..3 {
                    assert_eq!(f.due(i), f4.due(i));
                    if f.due(i) {
                        let y = 0.01 * rng.normal() + 0.3;
                        f.update(i, y);
                        f4.update(i, y);
                    }
                }
                let (x, x4) = (f.estimate(), f4.estimate());
                let d = f.disturbance_estimate().unwrap();
                let err = (0..3).map(|j| (x[j] - x4[j]).abs()).fold((d - x4[3]).abs(), f64::max);
                assert!(err <= 1e-12 * x4.amax().max(1.0), "{gain:?} sample {k}: {x} {d} vs {x4}");
                let u = 0.05 * (f64::from(k) * 0.01).sin();
                f.predict(u);
                f4.predict(u);
            }
        }
    }

    #[test]
    fn a_disturbance_that_the_instruments_cannot_see_is_refused() {
        // y = x2 of s / (s + 1)^2: a constant input never shows in it.
        let a = SMatrix::<f64, 2, 2>::new(-1.0, 0.0, -1.0, -1.0);
        let b = SVector::<f64, 2>::new(1.0, 1.0);
        let meas = [Measurement { c: SVector::<f64, 2>::new(0.0, 1.0), var: 1e-4, period: 0.02 }];
        let q = SMatrix::<f64, 2, 2>::identity() * 1e-4;
        let names = AugmentedNames { names: &["x1", "x2"], measured: &["x2"], hints: &[], min_decay: 0.01 };
        let dist = DisturbanceModel::input(&b, 1, 1e-6);
        let e = Kalman::try_new_with_disturbance(&a, &b, &q, &meas, 0.02, KalmanGain::Steady, &dist, Some(&names), "k")
            .unwrap_err();
        assert_eq!(e.field(), Some("k.disturbance"));
        let bad = DisturbanceModel { noise: -1.0, ..dist.clone() };
        let e =
            Kalman::try_new_with_disturbance(&a, &b, &q, &meas, 0.02, KalmanGain::Steady, &bad, None, "k").unwrap_err();
        assert_eq!(e.field(), Some("k.disturbance_noise"));
        let bad = DisturbanceModel { c: vec![], ..dist };
        let e =
            Kalman::try_new_with_disturbance(&a, &b, &q, &meas, 0.02, KalmanGain::Steady, &bad, None, "k").unwrap_err();
        assert_eq!(e.field(), Some("k.disturbance"));
    }
}
