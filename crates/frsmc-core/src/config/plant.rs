//! The plant `x' = A x + b u + w(t, x)`, `y = c^T x` of eq. (3), with the true `A` apart from
//! the nominal `A_o` the controller is designed on (`A = A_o + delta A`).

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::config::MAX_ORDER;
use crate::error::{finite, finite_vec, Error, Result};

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

fn check_square(field: &str, a: &[Vec<f64>], n: usize) -> Result<()> {
    if a.len() != n {
        return Err(Error::shape(field, format!("{n}x{n}"), format!("{} rows", a.len())));
    }
    for (i, row) in a.iter().enumerate() {
        if row.len() != n {
            return Err(Error::shape(field, format!("{n}x{n}"), format!("row {i} of length {}", row.len())));
        }
        for (j, v) in row.iter().enumerate() {
            finite(&format!("{field}[{i}][{j}]"), *v)?;
        }
    }
    Ok(())
}

impl PlantConfig {
    /// Validates the shapes and values; returns the order n.
    pub fn validate(&self) -> Result<usize> {
        let n = self.a.len();
        if n == 0 || n > MAX_ORDER {
            return Err(Error::shape("plant.a", format!("n x n with 1 <= n <= {MAX_ORDER}"), format!("{n} rows")));
        }
        check_square("plant.a", &self.a, n)?;
        if let Some(ao) = &self.a_nominal {
            check_square("plant.a_nominal", ao, n)?;
        }
        finite_vec("plant.b", &self.b, n)?;
        finite_vec("plant.c", &self.c, n)?;
        if self.b.iter().all(|v| *v == 0.0) {
            return Err(Error::invalid("plant.b", format!("{:?}", self.b), "must not be all zeros (no input)"));
        }
        Ok(n)
    }

    /// The nominal matrix A_o.
    #[must_use]
    pub fn nominal(&self) -> &[Vec<f64>] {
        self.a_nominal.as_deref().unwrap_or(&self.a)
    }
}

/// Copies rows into a fixed-size matrix; the caller has validated the shape.
pub(crate) fn matrix<const N: usize>(rows: &[Vec<f64>]) -> SMatrix<f64, N, N> {
    SMatrix::from_fn(|i, j| rows[i][j])
}

/// Copies a slice into a fixed-size vector; the caller has validated the length.
pub(crate) fn vector<const N: usize>(v: &[f64]) -> SVector<f64, N> {
    SVector::from_fn(|i, _| v[i])
}
