//! Disturbance terms w(t, x) of eq. (3a), composable by summation: a vector times a time
//! profile, the ocean current of eq. (1) (a vector times `Vc sin(phase - x_i)`), constants.

use serde::{Deserialize, Serialize};

use crate::error::{finite, finite_nonempty, finite_vec, non_negative, Error, Result};
use crate::reference::{table_eval, validate_table};

/// A scalar time profile d(t).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Profile {
    /// d(t) = value.
    Constant {
        /// The value.
        value: f64,
    },
    /// d(t) = 0 before `time`, `value` from `time` on.
    Step {
        /// Switching time (s).
        time: f64,
        /// Value after the step.
        value: f64,
    },
    /// d(t) = `value` for `start <= t <= end`, else 0 (Fig. 14's bounded disturbance).
    Pulse {
        /// Start time (s).
        start: f64,
        /// End time (s).
        end: f64,
        /// Height.
        value: f64,
    },
    /// d(t) = amplitude sin(omega t + phase), omega in rad/s.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Angular frequency (rad/s).
        omega: f64,
        /// Phase (rad).
        #[serde(default)]
        phase: f64,
    },
    /// A sum of sines, all arrays of one length.
    SumOfSines {
        /// Amplitudes.
        amplitudes: Vec<f64>,
        /// Angular frequencies (rad/s).
        omegas: Vec<f64>,
        /// Phases (rad); zeros when omitted.
        #[serde(default)]
        phases: Option<Vec<f64>>,
    },
    /// Piecewise-linear table, held constant outside.
    Table {
        /// Strictly increasing times.
        t: Vec<f64>,
        /// Values.
        y: Vec<f64>,
    },
}

impl Profile {
    /// Validates every field.
    pub fn validate(&self, field: &str) -> Result<()> {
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

/// One additive term of w(t, x).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Disturbance {
    /// `vector * d(t)`, as the `[0.05, 0, 0]^T d` of eq. (2).
    Profile {
        /// Direction, length n.
        vector: Vec<f64>,
        /// The scalar profile d(t).
        profile: Profile,
    },
    /// `vector * amplitude * sin(phase - x[state])`: the ocean current of eq. (1), where the
    /// vector is `-[-0.27 eta, -0.05 eta, 0]`, the amplitude `Vc`, the phase `pi/2` and the
    /// state the heading psi (index 2).
    StateSine {
        /// Direction, length n.
        vector: Vec<f64>,
        /// Amplitude (the current speed Vc).
        amplitude: f64,
        /// Phase (rad).
        phase: f64,
        /// Index of the state in the sine.
        #[serde(deserialize_with = "state_index")]
        state: usize,
    },
    /// A constant vector.
    Constant {
        /// The vector, length n.
        vector: Vec<f64>,
    },
}

/// A state index. Inside an internally tagged enum serde loses the field's path, so the message
/// names the field itself and shows the value.
fn state_index<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<usize, D::Error> {
    struct V;
    impl serde::de::Visitor<'_> for V {
        type Value = usize;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("state: a state index (a whole number >= 0)")
        }
        fn visit_u64<E: serde::de::Error>(self, v: u64) -> std::result::Result<usize, E> {
            usize::try_from(v).map_err(|_| E::custom(format!("state: must be a state index, got {v}")))
        }
        fn visit_i64<E: serde::de::Error>(self, v: i64) -> std::result::Result<usize, E> {
            usize::try_from(v).map_err(|_| E::custom(format!("state: must be a state index (>= 0), got {v}")))
        }
        fn visit_f64<E: serde::de::Error>(self, v: f64) -> std::result::Result<usize, E> {
            Err(E::custom(format!("state: must be a state index (a whole number >= 0), got {v}")))
        }
    }
    d.deserialize_any(V)
}

impl Disturbance {
    /// Validates against a plant of order `n`.
    pub fn validate(&self, field: &str, n: usize) -> Result<()> {
        match self {
            Disturbance::Profile { vector, profile } => {
                finite_vec(&format!("{field}.vector"), vector, n)?;
                profile.validate(&format!("{field}.profile"))?;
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
        assert!(Profile::Pulse { start: 2.0, end: 1.0, value: 1.0 }.validate("d").is_err());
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
        assert!(d.validate("w", 2).is_err());
        assert!(d.validate("w", 3).is_ok());
    }
}
