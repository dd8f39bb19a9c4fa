//! Disturbance terms w(t, x) of eq. (3a), composable by summation: a vector times a time
//! profile, the ocean current of eq. (1) (a vector times `Vc sin(phase - x_i)`), constants.

use serde::{Deserialize, Serialize};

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
