//! Evaluation and checks of the references y_d(t) of [`crate::config::Reference`]: each gives
//! its value and its exact time derivative (the classic surface of eq. 4 feeds it forward).

use crate::config::Reference;
use crate::error::{finite, finite_nonempty, positive, Error, Result};

impl Reference {
    /// Checks every field; `field` is the path of this value in the configuration.
    pub(crate) fn check(&self, field: &str) -> Result<()> {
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
