//! Metrics of one autopilot channel (an output state driven by one fin) on a closed-loop
//! vehicle run, accumulated at every integration step so that they do not depend on the
//! recording's decimation. SI units and radians; integrals by the trapezoidal rule.

use serde::{Deserialize, Serialize};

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

/// The metrics of one channel.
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
    /// Sum of |changes| of the fin command (rad).
    pub fin_total_variation: f64,
    /// Time during which the fin command was held at its limit (s).
    pub saturation_time: f64,
    /// The output at the end of the run (output units).
    pub final_value: f64,
}

/// The settling band as a fraction of the travel.
pub const SETTLING_BAND: f64 = 0.02;

/// On-line accumulator of [`ChannelMetrics`].
#[derive(Debug, Clone)]
pub struct ChannelAccumulator {
    spec: ChannelSpec,
    h: f64,
    direction: f64,
    band: f64,
    first: bool,
    prev_abs_e: f64,
    prev_u: f64,
    last_outside: Option<f64>,
    m: ChannelMetrics,
}

impl ChannelAccumulator {
    /// An accumulator on a grid of step `h`, the output starting at `y0`.
    #[must_use]
    pub fn new(spec: ChannelSpec, h: f64, y0: f64) -> Self {
        let travel = spec.reference - y0;
        // Without travel, the band is 2 % of one output unit (as for the linear runs).
        let band = if travel == 0.0 { SETTLING_BAND } else { SETTLING_BAND * travel.abs() };
        ChannelAccumulator {
            spec,
            h,
            direction: if travel >= 0.0 { 1.0 } else { -1.0 },
            band,
            first: true,
            prev_abs_e: 0.0,
            prev_u: 0.0,
            last_outside: None,
            m: ChannelMetrics {
                settling_time: 0.0,
                overshoot: 0.0,
                iae: 0.0,
                max_abs_fin: 0.0,
                fin_total_variation: 0.0,
                saturation_time: 0.0,
                final_value: y0,
            },
        }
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
        let e = y - self.spec.reference;
        let ae = e.abs();
        let m = &mut self.m;
        if self.first {
            self.first = false;
        } else {
            m.iae += 0.5 * self.h * (self.prev_abs_e + ae);
            m.fin_total_variation += (u - self.prev_u).abs();
        }
        if limited && !last {
            m.saturation_time += self.h;
        }
        self.prev_abs_e = ae;
        self.prev_u = u;
        m.max_abs_fin = m.max_abs_fin.max(fin.abs());
        m.overshoot = m.overshoot.max(self.direction * e);
        if ae > self.band {
            self.last_outside = Some(t);
        }
        m.final_value = y;
    }

    /// The metrics of a run that ended at `t_final`.
    #[must_use]
    pub fn finish(&self, t_final: f64) -> ChannelMetrics {
        let mut m = self.m;
        m.settling_time = match self.last_outside {
            None => 0.0,
            Some(t) if t >= t_final => f64::INFINITY,
            Some(t) => t + self.h,
        };
        m
    }
}
