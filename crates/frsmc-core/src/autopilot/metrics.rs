//! Metrics of one autopilot channel (an output state driven by one fin) on a closed-loop
//! vehicle run. They are the general simulator's metrics ([`crate::sim::metrics`]), from the
//! same accumulator, so that every channel is measured alike; [`ChannelMetrics`] is the subset
//! a vehicle autopilot is compared on. SI units and radians; integrals by the trapezoidal
//! rule at every integration step.

use serde::{Deserialize, Serialize};

use crate::sim::metrics::{Accumulator, MetricSet, Metrics};

/// What a channel is: the state it controls, the command it drives, its set point and band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelSpec {
    /// The channel's name ("heading", "depth").
    pub name: &'static str,
    /// Index of the controlled state.
    pub output: usize,
    /// Index of the command it drives (the fin).
    pub input: usize,
    /// Index of the actual fin state.
    pub actuator: usize,
    /// The set point (output units).
    pub reference: f64,
}

/// The metrics of one channel (the fields of [`Metrics`] of the same names).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChannelMetrics {
    /// Time after which the output stays within 2 % of its travel `|reference - y(0)|` of the
    /// set point (s); infinite when it is outside at the end, 0 when it never leaves the band.
    pub settling_time: f64,
    /// Largest excursion beyond the set point in the direction of travel (output units), >= 0.
    pub overshoot: f64,
    /// Integral of `|y - reference|` (output units times s).
    pub iae: f64,
    /// Largest |actual fin angle| (rad).
    pub max_abs_fin: f64,
    /// Sum of |changes| of the actual fin angle (rad).
    pub fin_total_variation: f64,
    /// Time during which the fin command was held at its limit (s).
    pub saturation_time: f64,
    /// The output at the end of the run (output units).
    pub final_value: f64,
}

impl From<&Metrics> for ChannelMetrics {
    fn from(m: &Metrics) -> Self {
        ChannelMetrics {
            settling_time: m.settling_time,
            overshoot: m.overshoot,
            iae: m.iae,
            max_abs_fin: m.max_abs_fin,
            fin_total_variation: m.fin_total_variation,
            saturation_time: m.saturation_time,
            final_value: m.final_value,
        }
    }
}

/// The settling band as a fraction of the travel.
pub const SETTLING_BAND: f64 = 0.02;

/// On-line accumulator of [`ChannelMetrics`].
#[derive(Debug, Clone)]
pub struct ChannelAccumulator {
    spec: ChannelSpec,
    acc: Accumulator,
}

impl ChannelAccumulator {
    /// An accumulator on a grid of step `h`, the output starting at `y0`.
    #[must_use]
    pub fn new(spec: ChannelSpec, h: f64, y0: f64) -> Self {
        // Without travel, the band is 2 % of one output unit (as for the linear runs).
        ChannelAccumulator { spec, acc: Accumulator::new(h, spec.reference, y0, SETTLING_BAND, 0.0, MetricSet::ALL) }
    }

    /// The channel.
    #[must_use]
    pub fn spec(&self) -> &ChannelSpec {
        &self.spec
    }

    /// Adds the grid point at time `t`: output `y`, actual fin `fin`, the fin command `u` in
    /// force from `t` on and whether it is held at the limit; `last` for the final point.
    #[inline]
    pub fn push(&mut self, t: f64, y: f64, fin: f64, u: f64, limited: bool, last: bool) {
        self.acc.push(t, y, self.spec.reference, u, fin, 0.0, limited, last);
    }

    /// The metrics of a run that ended at `t_final`.
    #[must_use]
    pub fn finish(&self, t_final: f64) -> ChannelMetrics {
        ChannelMetrics::from(&self.acc.clone().finish(t_final, false))
    }
}
