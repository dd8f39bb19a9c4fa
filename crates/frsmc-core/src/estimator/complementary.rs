//! The first-order complementary filter of a channel's block: the cheap alternative to the
//! Kalman filter, with hand-set crossover frequencies instead of noise statistics.
//!
//! The heading filter of an AHRS blends the gyro's integral (good at high frequency, drifting
//! with its bias) with the compass (noisy, good on average): `psi^(s) = w/(s + w) psi_c(s) +
//! s/(s + w) (r(s)/s)`, crossover `w` (Higgins 1975, "A comparison of complementary and Kalman
//! filtering", IEEE Trans. Aerosp. Electron. Syst. 11(3); Fossen 2021, "Handbook of Marine
//! Craft Hydrodynamics and Motion Control", sec. 13.1). On a block this is, at each sample:
//!
//! ```text
//! x^ = Phi x^ + Gamma u                       (the block integrates the rates into angles)
//! x^_j = y_i                                  (a rate read as it is: crossover infinite)
//! x^_j += alpha_i (y_i - x^_j),  alpha_i = 1 - e^{-w_i T_i}   (an angle or depth pulled back)
//! ```
//!
//! where `T_i` is the instrument's period (at least the filter's): the error of the corrected
//! state then decays as `e^{-w_i t}`, the continuous filter's. Depth is the same with pitch
//! (read from the AHRS) driving `z' = A_zθ theta`. A state nobody measures is the block's
//! open-loop prediction; [`super::check_detectable`] decides whether that is acceptable.

use nalgebra::{SMatrix, SVector};

use super::{Measurement, Schedule};
use crate::error::{positive, Error, Result};

/// A validated complementary filter and its running estimate.
#[derive(Debug, Clone)]
pub struct Complementary<const N: usize> {
    /// The runtime filter (`frsmc-law`), with the blending factors.
    run: frsmc_law::estimator::Complementary<N>,
}

impl<const N: usize> Complementary<N> {
    /// The filter of the block `(a, b)` at period `t`. Each measurement reads one state (its
    /// row a unit vector); `crossover[i]` is its crossover frequency (rad/s, > 0;
    /// `f64::INFINITY` takes the reading as the state). `field` names the estimator.
    ///
    /// # Errors
    /// A row that is not a unit vector, a crossover that is not > 0, periods that do not
    /// repeat together, a zero-order hold that overflows.
    pub fn try_new(
        a: &SMatrix<f64, N, N>,
        b: &SVector<f64, N>,
        meas: &[Measurement<N>],
        crossover: &[f64],
        t: f64,
        field: &str,
    ) -> Result<Self> {
        if crossover.len() != meas.len() {
            return Err(Error::shape(
                format!("{field}.crossover"),
                format!("length {} (one per measurement)", meas.len()),
                format!("length {}", crossover.len()),
            ));
        }
        positive(&format!("{field}.sample_time"), t)?;
        let mut blend = Vec::with_capacity(meas.len());
        for (i, (m, w)) in meas.iter().zip(crossover).enumerate() {
            let j = m.c.iter().position(|v| *v == 1.0);
            let unit = j.is_some() && m.c.iter().filter(|v| **v != 0.0).count() == 1;
            let Some(j) = j.filter(|_| unit) else {
                return Err(Error::invalid(
                    format!("{field}.measurements[{i}].c"),
                    format!("{:?}", m.c.as_slice()),
                    "must read one state (a unit row) for the complementary filter",
                ));
            };
            if w.is_nan() || *w <= 0.0 {
                return Err(Error::invalid(format!("{field}.crossover[{i}]"), w, "must be > 0 (rad/s)"));
            }
            let alpha = if w.is_infinite() { 1.0 } else { 1.0 - (-w * m.period.max(t)).exp() };
            blend.push((j, alpha));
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
        let arrivals = schedule.arrivals(&format!("{field}.periods"))?;
        let run = frsmc_law::estimator::Complementary::new(phi, gamma, &blend, arrivals)
            .map_err(|e| super::runtime_error(field, e))?;
        Ok(Complementary { run })
    }

    /// The runtime filter (`frsmc-law`), what the estimator stage steps.
    #[must_use]
    pub fn runtime(&self) -> &frsmc_law::estimator::Complementary<N> {
        &self.run
    }

    /// Starts a run from the estimate `x0`.
    pub fn reset(&mut self, x0: &SVector<f64, N>) {
        self.run.reset(x0);
    }

    /// Whether measurement `i` is due at the current sample.
    #[inline]
    #[must_use]
    pub fn due(&self, i: usize) -> bool {
        self.run.due(i)
    }

    /// Blends measurement `i`'s value `y` into the estimate.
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
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn heading() -> (SMatrix<f64, 2, 2>, SVector<f64, 2>, Vec<Measurement<2>>) {
        // (r, psi): r' = -r + 2.39 delta, psi' = r.
        let a = SMatrix::<f64, 2, 2>::new(-1.0, 0.0, 1.0, 0.0);
        let b = SVector::<f64, 2>::new(2.3876, 0.0);
        let meas = vec![
            Measurement { c: SVector::<f64, 2>::new(1.0, 0.0), var: 3e-6, period: 0.02 },
            Measurement { c: SVector::<f64, 2>::new(0.0, 1.0), var: 7.6e-5, period: 0.05 },
        ];
        (a, b, meas)
    }

    #[test]
    fn a_compass_offset_decays_at_the_crossover() {
        // A constant error of the heading estimate decays as e^{-w t} (the compass's samples
        // every 0.05 s, each pulling by 1 - e^{-w 0.05}).
        let (a, b, meas) = heading();
        let w = 0.2;
        let mut f = Complementary::try_new(&a, &b, &meas, &[f64::INFINITY, w], 0.02, "e").unwrap();
        f.reset(&SVector::<f64, 2>::new(0.0, 1.0));
        for _ in 0..500 {
            for i in 0..2 {
                if f.due(i) {
                    f.update(i, 0.0);
                }
            }
            f.predict(0.0);
        }
        // 500 samples = 10 s = 200 compass samples.
        assert!((f.estimate()[1] - (-w * 10.0f64).exp()).abs() < 1e-12, "{}", f.estimate()[1]);
    }

    #[test]
    fn the_gyro_carries_the_turn_and_the_compass_noise_is_filtered() {
        // A steady turn at 0.02 rad/s, read with the REMUS figures: the estimate's error is far
        // below the compass's 0.5 deg.
        let (a, b, meas) = heading();
        let mut f = Complementary::try_new(&a, &b, &meas, &[f64::INFINITY, 0.1], 0.02, "e").unwrap();
        let mut rng = Rng::for_channel(1, 0);
        f.reset(&SVector::zeros());
        let (mut s2, mut n) = (0.0, 0.0);
        for k in 0..50_000 {
            let t = f64::from(k) * 0.02;
            let x = SVector::<f64, 2>::new(0.02, 0.02 * t);
            for (i, m) in meas.iter().enumerate() {
                if f.due(i) {
                    f.update(i, x[i] + m.var.sqrt() * rng.normal());
                }
            }
            if k > 5000 {
                s2 += (f.estimate()[1] - x[1]).powi(2);
                n += 1.0;
            }
            f.predict(0.02 / 2.3876);
        }
        let rms = (s2 / n).sqrt();
        assert!(rms < 0.25 * 0.5f64.to_radians(), "{}", rms.to_degrees());
    }

    #[test]
    fn bad_settings_name_their_field() {
        let (a, b, mut meas) = heading();
        let e = Complementary::try_new(&a, &b, &meas, &[1.0, 0.0], 0.02, "est").unwrap_err();
        assert_eq!(e.field(), Some("est.crossover[1]"));
        let e = Complementary::try_new(&a, &b, &meas, &[1.0], 0.02, "est").unwrap_err();
        assert_eq!(e.field(), Some("est.crossover"));
        meas[0].c = SVector::<f64, 2>::new(1.0, 1.0);
        let e = Complementary::try_new(&a, &b, &meas, &[1.0, 1.0], 0.02, "est").unwrap_err();
        assert_eq!(e.field(), Some("est.measurements[0].c"));
    }
}
