//! The complementary filter's runtime step (Higgins 1975, "A comparison of complementary and
//! Kalman filtering", IEEE Trans. Aerosp. Electron. Syst. 11(3); Fossen 2021, sec. 13.1): at a
//! sample each arrived reading pulls its state back, `x^_j += alpha_i (y_i - x^_j)`
//! (`alpha_i = 1`: taken as is), and the prediction is the block's, `x^ = Phi x^ + Gamma u`.
//! The blending factors `alpha_i = 1 - e^{-w_i T_i}` are the design's (`frsmc-core`).

use nalgebra::{SMatrix, SVector};

use super::{Arrivals, EstimatorError, MAX_INSTRUMENTS};

/// The runtime complementary filter of an `N`-state block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Complementary<const N: usize> {
    pub(crate) phi: SMatrix<f64, N, N>,
    pub(crate) gamma: SVector<f64, N>,
    /// Per measurement: the state it reads and its blending factor.
    pub(crate) blend: [(usize, f64); MAX_INSTRUMENTS],
    pub(crate) m: usize,
    pub(crate) arrivals: Arrivals,
    pub(crate) x: SVector<f64, N>,
    pub(crate) phase: usize,
}

impl<const N: usize> Complementary<N> {
    /// The filter on the block's zero-order hold `(phi, gamma)` whose measurement `i` reads
    /// state `blend[i].0` with the factor `blend[i].1`.
    ///
    /// # Errors
    /// More than [`MAX_INSTRUMENTS`] measurements or not the pattern's count, a state out of range.
    pub fn new(
        phi: SMatrix<f64, N, N>,
        gamma: SVector<f64, N>,
        blend: &[(usize, f64)],
        arrivals: Arrivals,
    ) -> Result<Self, EstimatorError> {
        let m = blend.len();
        if m > MAX_INSTRUMENTS || arrivals.measurements() != m {
            return Err(EstimatorError::Instruments { count: m });
        }
        if let Some(i) = blend.iter().position(|b| b.0 >= N) {
            return Err(EstimatorError::State { instrument: i });
        }
        let mut b = [(0, 0.0); MAX_INSTRUMENTS];
        b[..m].copy_from_slice(blend);
        Ok(Complementary { phi, gamma, blend: b, m, arrivals, x: SVector::zeros(), phase: 0 })
    }

    /// Starts a run from the estimate `x0`.
    pub fn reset(&mut self, x0: &SVector<f64, N>) {
        self.x = *x0;
        self.phase = 0;
    }

    /// Whether measurement `i` is due at the current sample.
    #[inline]
    #[must_use]
    pub fn due(&self, i: usize) -> bool {
        self.arrivals.at(self.phase, i)
    }

    /// Blends measurement `i`'s value `y` into the estimate (false: no such measurement).
    #[inline]
    pub fn update(&mut self, i: usize, y: f64) -> bool {
        if i >= self.m {
            return false;
        }
        let Some(&(j, alpha)) = self.blend.get(i) else { return false };
        if let Some(x) = self.x.get_mut(j) {
            *x += alpha * (y - *x);
        }
        true
    }

    /// Predicts the next sample with the fin `u` applied over the period.
    #[inline]
    pub fn predict(&mut self, u: f64) {
        self.x = self.phi * self.x + self.gamma * u;
        self.phase = self.arrivals.next(self.phase);
    }

    /// The current estimate.
    #[inline]
    #[must_use]
    pub fn estimate(&self) -> &SVector<f64, N> {
        &self.x
    }
}
