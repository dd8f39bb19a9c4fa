//! A command for one plant input as a function of time: constant, a staircase of steps, or a
//! table with linear interpolation. Used by the open-loop vehicle runs, and meant for any
//! simulator input that no controller channel drives.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// u(t) for one input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum CommandProfile {
    /// u(t) = value.
    Constant {
        /// The value.
        value: f64,
    },
    /// u(t) = `initial` before `times[0]`, `values[k]` from `times[k]` on.
    Steps {
        /// Value before the first step.
        #[serde(default)]
        initial: f64,
        /// Strictly increasing step times (s).
        times: Vec<f64>,
        /// Values after each step.
        values: Vec<f64>,
    },
    /// Linear interpolation in (t, y), held flat outside the table.
    Table {
        /// Strictly increasing times (s).
        t: Vec<f64>,
        /// Values.
        y: Vec<f64>,
    },
}

impl Default for CommandProfile {
    fn default() -> Self {
        CommandProfile::Constant { value: 0.0 }
    }
}

fn increasing(field: &str, t: &[f64]) -> Result<()> {
    for (i, v) in t.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::invalid(format!("{field}[{i}]"), v, "must be a finite number"));
        }
        if i > 0 && *v <= t[i - 1] {
            return Err(Error::invalid(format!("{field}[{i}]"), v, "times must be strictly increasing"));
        }
    }
    Ok(())
}

impl CommandProfile {
    /// Checks the profile; every value must lie within `[-limit, limit]`.
    pub fn validate(&self, field: &str, limit: f64) -> Result<()> {
        let check = |name: String, v: f64| -> Result<()> {
            if !v.is_finite() {
                return Err(Error::invalid(name, v, "must be a finite number"));
            }
            if v.abs() > limit {
                return Err(Error::invalid(name, v, &format!("must lie within the actuator limit +-{limit}")));
            }
            Ok(())
        };
        match self {
            CommandProfile::Constant { value } => check(format!("{field}.value"), *value),
            CommandProfile::Steps { initial, times, values } => {
                check(format!("{field}.initial"), *initial)?;
                if times.is_empty() {
                    return Err(Error::shape(format!("{field}.times"), "at least one entry", "an empty array"));
                }
                if values.len() != times.len() {
                    return Err(Error::shape(
                        format!("{field}.values"),
                        format!("length {} (as {field}.times)", times.len()),
                        format!("length {}", values.len()),
                    ));
                }
                increasing(&format!("{field}.times"), times)?;
                for (i, v) in values.iter().enumerate() {
                    check(format!("{field}.values[{i}]"), *v)?;
                }
                Ok(())
            }
            CommandProfile::Table { t, y } => {
                if t.is_empty() {
                    return Err(Error::shape(format!("{field}.t"), "at least one entry", "an empty array"));
                }
                if y.len() != t.len() {
                    return Err(Error::shape(
                        format!("{field}.y"),
                        format!("length {} (as {field}.t)", t.len()),
                        format!("length {}", y.len()),
                    ));
                }
                increasing(&format!("{field}.t"), t)?;
                for (i, v) in y.iter().enumerate() {
                    check(format!("{field}.y[{i}]"), *v)?;
                }
                Ok(())
            }
        }
    }

    /// u(t). The profile must have been validated.
    #[inline]
    #[must_use]
    pub fn eval(&self, t: f64) -> f64 {
        match self {
            CommandProfile::Constant { value } => *value,
            CommandProfile::Steps { initial, times, values } => {
                let k = times.partition_point(|&s| s <= t);
                if k == 0 {
                    *initial
                } else {
                    values[k - 1]
                }
            }
            CommandProfile::Table { t: ts, y } => {
                let n = ts.len();
                if t <= ts[0] {
                    return y[0];
                }
                if t >= ts[n - 1] {
                    return y[n - 1];
                }
                let i = ts.partition_point(|&s| s <= t);
                y[i - 1] + (y[i] - y[i - 1]) * (t - ts[i - 1]) / (ts[i] - ts[i - 1])
            }
        }
    }
}
