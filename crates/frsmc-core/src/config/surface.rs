//! The sliding function. FRSMC's eq. (5), `sigma = g^T (x - x0) + lambda * int_0^t (y - y_d)`,
//! is zero at t = 0 so the loop starts in the sliding mode, and its equivalent dynamics (eq. 8)
//! place all n poles. The classic surface of eq. (4), here in its tracking form
//! `sigma = g^T x - (g^T c) y_d`, keeps one pole at the origin and is kept for comparison.

use serde::{Deserialize, Serialize};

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
