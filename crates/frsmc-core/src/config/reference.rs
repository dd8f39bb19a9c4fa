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
    /// A step demand from `initial` to `value` at `time`, shaped by Fossen's (2021, sec. 12.1)
    /// third-order reference model `x''' + (2 zeta + 1) omega x'' + (2 zeta + 1) omega^2 x' +
    /// omega^3 x = omega^3 r` with the velocity and the acceleration saturated. The model is
    /// integrated once when the run is built (RK4 at `dt` over `t_final` from `time`, from
    /// rest at `initial`) and read as the piecewise-linear table of its values: `initial`
    /// before `time`, the last value after the table. `frsmc.ReferenceModel` is this variant.
    ReferenceModel {
        /// The demand r reached after `time` (a heading's shortest turn is the caller's).
        value: f64,
        /// y_d before `time`, and the model's state at rest.
        #[serde(default)]
        initial: f64,
        /// When the demand steps (s).
        #[serde(default)]
        time: f64,
        /// Bandwidth (rad/s), > 0.
        omega: f64,
        /// Relative damping, > 0.
        zeta: f64,
        /// Saturation of dy_d/dt (none when absent).
        #[serde(default)]
        max_rate: Option<f64>,
        /// Saturation of d^2y_d/dt^2 (none when absent).
        #[serde(default)]
        max_accel: Option<f64>,
        /// How long the model runs from `time` (s).
        t_final: f64,
        /// The model's integration step (s).
        dt: f64,
    },
    /// Linear interpolation in a table, held constant outside it.
    Table {
        /// Strictly increasing times.
        t: Vec<f64>,
        /// Values at those times.
        y: Vec<f64>,
    },
}
