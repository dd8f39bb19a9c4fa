//! Evaluation and checks of the disturbance terms w(t, x) of [`crate::config::Disturbance`].

use crate::config::{Disturbance, Profile};
use crate::error::{finite, finite_nonempty, finite_vec, non_negative, Error, Result};
use crate::model::reference::{table_eval, validate_table};

impl Profile {
    /// Validates every field.
    pub(crate) fn check(&self, field: &str) -> Result<()> {
        match self {
            Profile::Constant { value } => {
                finite(&format!("{field}.value"), *value)?;
            }
            Profile::Step { time, value } => {
                finite(&format!("{field}.time"), *time)?;
                finite(&format!("{field}.value"), *value)?;
            }
            Profile::Pulse { start, end, value } => {
                finite(&format!("{field}.start"), *start)?;
                finite(&format!("{field}.end"), *end)?;
                finite(&format!("{field}.value"), *value)?;
                if end < start {
                    return Err(Error::invalid(format!("{field}.end"), end, &format!("must be >= start = {start}")));
                }
            }
            Profile::Sine { amplitude, omega, phase } => {
                finite(&format!("{field}.amplitude"), *amplitude)?;
                finite(&format!("{field}.omega"), *omega)?;
                finite(&format!("{field}.phase"), *phase)?;
            }
            Profile::SumOfSines { amplitudes, omegas, phases } => {
                let n = finite_nonempty(&format!("{field}.amplitudes"), amplitudes)?;
                finite_vec(&format!("{field}.omegas"), omegas, n)?;
                if let Some(p) = phases {
                    finite_vec(&format!("{field}.phases"), p, n)?;
                }
            }
            Profile::Table { t, y } => validate_table(field, t, y)?,
        }
        Ok(())
    }

    /// d(t).
    #[inline]
    #[must_use]
    pub fn eval(&self, t: f64) -> f64 {
        match self {
            Profile::Constant { value } => *value,
            Profile::Step { time, value } => {
                if t < *time {
                    0.0
                } else {
                    *value
                }
            }
            Profile::Pulse { start, end, value } => {
                if t >= *start && t <= *end {
                    *value
                } else {
                    0.0
                }
            }
            Profile::Sine { amplitude, omega, phase } => amplitude * (omega * t + phase).sin(),
            Profile::SumOfSines { amplitudes, omegas, phases } => {
                let mut s = 0.0;
                for i in 0..amplitudes.len() {
                    let p = phases.as_ref().map_or(0.0, |p| p[i]);
                    s += amplitudes[i] * (omegas[i] * t + p).sin();
                }
                s
            }
            Profile::Table { t: ts, y } => table_eval(ts, y, t).0,
        }
    }
}

impl Disturbance {
    /// Validates against a plant of order `n`.
    pub(crate) fn check(&self, field: &str, n: usize) -> Result<()> {
        match self {
            Disturbance::Profile { vector, profile } => {
                finite_vec(&format!("{field}.vector"), vector, n)?;
                profile.check(&format!("{field}.profile"))?;
            }
            Disturbance::StateSine { vector, amplitude, phase, state } => {
                finite_vec(&format!("{field}.vector"), vector, n)?;
                non_negative(&format!("{field}.amplitude"), *amplitude)?;
                finite(&format!("{field}.phase"), *phase)?;
                if *state >= n {
                    return Err(Error::invalid(
                        format!("{field}.state"),
                        state,
                        &format!("must be a state index in 0..{n}"),
                    ));
                }
            }
            Disturbance::Constant { vector } => finite_vec(&format!("{field}.vector"), vector, n)?,
        }
        Ok(())
    }

    /// The vector of this term.
    #[must_use]
    pub fn vector(&self) -> &[f64] {
        match self {
            Disturbance::Profile { vector, .. }
            | Disturbance::StateSine { vector, .. }
            | Disturbance::Constant { vector } => vector,
        }
    }

    /// The scalar multiplying the vector at (t, x).
    #[inline]
    #[must_use]
    pub fn scale(&self, t: f64, x: &[f64]) -> f64 {
        match self {
            Disturbance::Profile { profile, .. } => profile.eval(t),
            Disturbance::StateSine { amplitude, phase, state, .. } => amplitude * (phase - x[*state]).sin(),
            Disturbance::Constant { .. } => 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles() {
        let p = Profile::Pulse { start: 100.0, end: 120.0, value: 1.0 };
        assert_eq!(p.eval(99.9), 0.0);
        assert_eq!(p.eval(100.0), 1.0);
        assert_eq!(p.eval(120.0), 1.0);
        assert_eq!(p.eval(120.1), 0.0);
        let s = Profile::SumOfSines { amplitudes: vec![1.0, 2.0], omegas: vec![1.0, 0.5], phases: None };
        assert!((s.eval(1.0) - (1f64.sin() + 2.0 * 0.5f64.sin())).abs() < 1e-15);
        assert!(Profile::Pulse { start: 2.0, end: 1.0, value: 1.0 }.check("d").is_err());
    }

    #[test]
    fn current_is_cos_psi() {
        let d = Disturbance::StateSine {
            vector: vec![0.54, 0.1, 0.0],
            amplitude: 0.5,
            phase: std::f64::consts::FRAC_PI_2,
            state: 2,
        };
        let x = [0.0, 0.0, 0.3];
        assert!((d.scale(0.0, &x) - 0.5 * 0.3f64.cos()).abs() < 1e-15);
        assert!(d.check("w", 2).is_err());
        assert!(d.check("w", 3).is_ok());
    }
}
