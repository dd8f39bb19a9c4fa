//! The sliding function. FRSMC's eq. (5), `sigma = g^T (x - x0) + lambda * int_0^t (y - y_d)`,
//! is zero at t = 0 so the loop starts in the sliding mode, and its equivalent dynamics (eq. 8)
//! place all n poles. The classic surface of eq. (4), here in its tracking form
//! `sigma = g^T x - (g^T c) y_d`, keeps one pole at the origin and is kept for comparison.

use serde::{Deserialize, Serialize};

use crate::error::{finite, finite_vec, Error, Result};
use crate::plant::PlantConfig;

/// Largest magnitude allowed for a coefficient of the control law (eqs. 12-13).
pub const MAX_LAW_GAIN: f64 = 1e100;

/// Which sliding function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceKind {
    /// eq. (5), with the running integral of the tracking error.
    #[default]
    Integral,
    /// eq. (4), `sigma = g^T x` (tracking form `g^T x - (g^T c) y_d`).
    Classic,
}

/// Coefficients of the sliding function.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceConfig {
    /// g (n).
    pub g: Vec<f64>,
    /// lambda of eq. (5); must be 0 for the classic surface.
    #[serde(default)]
    pub lambda: f64,
    /// Which sliding function.
    #[serde(default)]
    pub kind: SurfaceKind,
}

impl SurfaceConfig {
    /// Validates against the plant; the law divides by `g^T b`, which must not vanish.
    pub fn validate(&self, n: usize, plant: &PlantConfig) -> Result<()> {
        finite_vec("surface.g", &self.g, n)?;
        finite("surface.lambda", self.lambda)?;
        if self.kind == SurfaceKind::Classic && self.lambda != 0.0 {
            return Err(Error::invalid("surface.lambda", self.lambda, "must be 0 for the classic surface (eq. 4)"));
        }
        let gb: f64 = self.g.iter().zip(&plant.b).map(|(g, b)| g * b).sum();
        let scale: f64 = self.g.iter().map(|v| v.abs()).sum::<f64>() * plant.b.iter().map(|v| v.abs()).sum::<f64>();
        if gb.abs() <= 1e-12 * scale || gb == 0.0 {
            return Err(Error::invalid(
                "surface.g",
                format!("{:?} (g^T b = {gb:e})", self.g),
                "g^T b must be non-zero: the control law (eqs. 12-13) divides by it",
            ));
        }
        // eq. (12)-(13): u_o = -(g^T A_o x + lambda (y - y_d)) / (g^T b), u_s = -k s(sigma) / (g^T b).
        // Coefficients beyond MAX_LAW_GAIN are a badly scaled b or g (wrong units): u would
        // overflow (u^2 in the metrics first) while b u stays moderate.
        let inv = 1.0 / gb;
        let nominal = plant.nominal();
        let coefficients: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|i| self.g[i] * nominal[i][j]).sum::<f64>() * inv)
            .chain([self.lambda * inv, inv])
            .collect();
        if coefficients.iter().any(|v| v.is_nan() || v.abs() > MAX_LAW_GAIN) {
            let worst = if coefficients.iter().any(|v| v.is_nan()) {
                f64::NAN
            } else {
                coefficients.iter().map(|v| v.abs()).fold(0.0, f64::max)
            };
            return Err(Error::invalid(
                "surface.g",
                format!("{:?} (g^T b = {gb:e})", self.g),
                &format!(
                    "the control law's coefficients (g^T A_o, lambda and 1 over g^T b) reach {worst:e}, more \
                     than {MAX_LAW_GAIN:e}: b or g is badly scaled"
                ),
            ));
        }
        Ok(())
    }
}
