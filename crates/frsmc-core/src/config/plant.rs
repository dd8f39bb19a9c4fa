//! The plant `x' = A x + b u + w(t, x)`, `y = c^T x` of eq. (3), with the true `A` apart from
//! the nominal `A_o` the controller is designed on (`A = A_o + delta A`).

use serde::{Deserialize, Serialize};

/// Matrices of a single-input single-output LTI plant, rows first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantConfig {
    /// True system matrix A (n x n), a list of rows.
    pub a: Vec<Vec<f64>>,
    /// Nominal A_o used by the control law; `a` when omitted.
    #[serde(default)]
    pub a_nominal: Option<Vec<Vec<f64>>>,
    /// Input vector b (n).
    pub b: Vec<f64>,
    /// Output vector c (n).
    pub c: Vec<f64>,
}

impl PlantConfig {
    /// The nominal matrix A_o.
    #[must_use]
    pub fn nominal(&self) -> &[Vec<f64>] {
        self.a_nominal.as_deref().unwrap_or(&self.a)
    }
}
