//! Reference trajectories y_d(t): the raised-sine ramp-and-hold of eqs. (19) and (25), steps,
//! constants and piecewise-linear tables. Each one also gives its exact time derivative, which
//! the classic surface (eq. 4) uses as feed-forward.

use serde::{Deserialize, Serialize};

use crate::error::{finite, finite_nonempty, positive, Error, Result};

/// A desired output path y_d(t).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Reference {
    /// `offset + A sin(pi t / duration + 1.5 pi) + A` for `0 <= t <= switch_time`, then `hold`
    /// (eqs. 19 and 25). `switch_time` defaults to `duration` and `hold` to `offset + 2 A`, the
    /// continuous form. The paper's literal eq. (19) is `A = 0.785, duration = 35, hold = pi/2`;
    /// its literal eq. (25) is `A = 5.3, duration = 55, switch_time = 85, hold = 10.6`.
    RaisedSine {
        /// Half the travel, A.
        amplitude: f64,
        /// D in `pi t / D`: the time the raised sine takes to go from bottom to top.
        duration: f64,
        /// Time at which the sine is replaced by `hold`.
        #[serde(default)]
        switch_time: Option<f64>,
        /// Value held after `switch_time`.
        #[serde(default)]
        hold: Option<f64>,
        /// Starting value.
        #[serde(default)]
        offset: f64,
    },
    /// `initial` before `time`, `value` from `time` on.
    Step {
        /// Switching time (s).
        time: f64,
        /// Final value.
        value: f64,
        /// Value before the step.
        #[serde(default)]
        initial: f64,
    },
    /// A constant set point.
    Constant {
        /// The set point.
        value: f64,
    },
    /// Linear interpolation in a table, held constant outside it.
    Table {
        /// Strictly increasing times.
        t: Vec<f64>,
        /// Values at those times.
        y: Vec<f64>,
    },
}

impl Reference {
    /// Validates every field; `field` is the path of this value in the configuration.
    pub fn validate(&self, field: &str) -> Result<()> {
        match self {
            Reference::RaisedSine { amplitude, duration, switch_time, hold, offset } => {
                finite(&format!("{field}.amplitude"), *amplitude)?;
                positive(&format!("{field}.duration"), *duration)?;
                if !(std::f64::consts::PI / duration).is_finite() {
                    // pi / duration overflows: y_d would be NaN from t = 0.
                    return Err(Error::invalid(
                        format!("{field}.duration"),
                        format!("{duration:e}"),
                        "is too small (pi / duration overflows)",
                    ));
                }
                if let Some(ts) = switch_time {
                    if !(ts.is_finite() && *ts >= 0.0) {
                        return Err(Error::invalid(format!("{field}.switch_time"), ts, "must be a finite number >= 0"));
                    }
                }
                if let Some(h) = hold {
                    finite(&format!("{field}.hold"), *h)?;
                }
                finite(&format!("{field}.offset"), *offset)?;
            }
            Reference::Step { time, value, initial } => {
                finite(&format!("{field}.time"), *time)?;
                finite(&format!("{field}.value"), *value)?;
                finite(&format!("{field}.initial"), *initial)?;
            }
            Reference::Constant { value } => {
                finite(&format!("{field}.value"), *value)?;
            }
            Reference::Table { t, y } => validate_table(field, t, y)?,
        }
        Ok(())
    }

    /// y_d(t) alone, as [`Reference::eval`] computes it but without the slope (the integral
    /// surface of eq. 5 needs none, and the raised sine's cosine is then not evaluated).
    #[inline]
    #[must_use]
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Reference::RaisedSine { amplitude, duration, switch_time, hold, offset } => {
                if t <= switch_time.unwrap_or(*duration) {
                    let w = std::f64::consts::PI / duration;
                    offset + amplitude * (w * t + 1.5 * std::f64::consts::PI).sin() + amplitude
                } else {
                    hold.unwrap_or(offset + 2.0 * amplitude)
                }
            }
            _ => self.eval(t).0,
        }
    }

    /// y_d(t) and dy_d/dt(t). At a switching instant the left value is used for `t <= switch`.
    #[inline]
    #[must_use]
    pub fn eval(&self, t: f64) -> (f64, f64) {
        match self {
            Reference::RaisedSine { amplitude, duration, switch_time, hold, offset } => {
                let ts = switch_time.unwrap_or(*duration);
                if t <= ts {
                    let w = std::f64::consts::PI / duration;
                    let (s, c) = (w * t + 1.5 * std::f64::consts::PI).sin_cos();
                    (offset + amplitude * s + amplitude, amplitude * w * c)
                } else {
                    (hold.unwrap_or(offset + 2.0 * amplitude), 0.0)
                }
            }
            Reference::Step { time, value, initial } => {
                if t < *time {
                    (*initial, 0.0)
                } else {
                    (*value, 0.0)
                }
            }
            Reference::Constant { value } => (*value, 0.0),
            Reference::Table { t: ts, y } => table_eval(ts, y, t),
        }
    }
}

/// Checks a piecewise-linear table: equal non-zero lengths, finite, strictly increasing times.
pub(crate) fn validate_table(field: &str, t: &[f64], y: &[f64]) -> Result<()> {
    let n = finite_nonempty(&format!("{field}.t"), t)?;
    if y.len() != n {
        return Err(Error::shape(
            format!("{field}.y"),
            format!("length {n} (as {field}.t)"),
            format!("length {}", y.len()),
        ));
    }
    finite_nonempty(&format!("{field}.y"), y)?;
    for i in 1..n {
        if t[i] <= t[i - 1] {
            return Err(Error::invalid(format!("{field}.t[{i}]"), t[i], "times must be strictly increasing"));
        }
    }
    Ok(())
}

/// Linear interpolation (value, slope), held flat outside the table.
#[inline]
pub(crate) fn table_eval(ts: &[f64], y: &[f64], t: f64) -> (f64, f64) {
    let n = ts.len();
    if t <= ts[0] {
        return (y[0], 0.0);
    }
    if t >= ts[n - 1] {
        return (y[n - 1], 0.0);
    }
    // First index with ts[i] > t; 1 <= i <= n-1 here.
    let i = ts.partition_point(|&x| x <= t);
    let (t0, t1, y0, y1) = (ts[i - 1], ts[i], y[i - 1], y[i]);
    let slope = (y1 - y0) / (t1 - t0);
    (y0 + slope * (t - t0), slope)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn raised_sine_literal_eq19_has_the_printed_step() {
        let r = Reference::RaisedSine {
            amplitude: 0.785,
            duration: 35.0,
            switch_time: None,
            hold: Some(PI / 2.0),
            offset: 0.0,
        };
        assert!(r.eval(0.0).0.abs() < 1e-15);
        assert!((r.eval(35.0).0 - 1.57).abs() < 1e-12);
        assert!((r.eval(35.0 + 1e-9).0 - PI / 2.0).abs() < 1e-15);
        let (_, d) = r.eval(17.5);
        assert!((d - 0.785 * PI / 35.0).abs() < 1e-12);
    }

    #[test]
    fn raised_sine_continuous_form() {
        let r =
            Reference::RaisedSine { amplitude: PI / 4.0, duration: 35.0, switch_time: None, hold: None, offset: 0.0 };
        assert!((r.eval(35.0).0 - r.eval(35.0 + 1e-9).0).abs() < 1e-14);
    }

    #[test]
    fn literal_eq25_jumps_at_85() {
        let r = Reference::RaisedSine {
            amplitude: 5.3,
            duration: 55.0,
            switch_time: Some(85.0),
            hold: Some(10.6),
            offset: 0.0,
        };
        let before = r.eval(85.0).0;
        assert!((before - 4.55).abs() < 0.01, "{before}");
        assert!((r.eval(85.1).0 - 10.6).abs() < 1e-15);
    }

    #[test]
    fn table_interpolates_and_holds() {
        let t = vec![0.0, 1.0, 3.0];
        let y = vec![0.0, 2.0, 0.0];
        assert_eq!(table_eval(&t, &y, -1.0), (0.0, 0.0));
        assert_eq!(table_eval(&t, &y, 0.5), (1.0, 2.0));
        assert_eq!(table_eval(&t, &y, 2.0), (1.0, -1.0));
        assert_eq!(table_eval(&t, &y, 5.0), (0.0, 0.0));
        assert!(validate_table("r", &[0.0, 0.0], &[1.0, 2.0]).is_err());
        assert!(validate_table("r", &[0.0, 1.0], &[1.0]).is_err());
        assert!(validate_table("r", &[], &[]).is_err());
    }
}
