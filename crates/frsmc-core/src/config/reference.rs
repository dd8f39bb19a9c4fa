//! Reference trajectories y_d(t): the raised-sine ramp-and-hold of eqs. (19) and (25), steps,
//! constants and piecewise-linear tables. Each one also gives its exact time derivative, which
//! the classic surface (eq. 4) uses as feed-forward.

use serde::{Deserialize, Serialize};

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
