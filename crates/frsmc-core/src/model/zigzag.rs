//! The zigzag manoeuvre's rudder as a law kind: a relay on the heading. The rudder goes to
//! `+rudder` first and switches to the other side whenever the heading change from the
//! initial heading passes the check angle in the direction the rudder turns the vehicle,
//! decided at each integration step's grid point from the state there and held over the
//! step. The first switch is on whichever side the change reaches `check` first (vehicles
//! differ in the side a positive rudder turns them to), each later one on the other side of
//! the previous one. A zigzag is then a one-channel run of the one stepper, the
//! other inputs on command profiles.

use nalgebra::SVector;

use crate::config::ZigzagConfig;
use crate::error::{Error, Result};
use crate::model::{Signals, VehicleFrame};

/// A validated zigzag rudder on a vehicle.
#[derive(Debug, Clone)]
pub(crate) struct ZigzagLaw {
    /// The rudder's input.
    pub input: usize,
    /// The heading's state.
    heading: usize,
    /// The heading at the start (the plant's coordinates), set when the run's start is known.
    psi0: f64,
    rudder: f64,
    check: f64,
    /// The trim's rudder command (the channel's command is a deviation from it).
    u_trim: f64,
    /// The trim's heading, which makes the output absolute.
    output_trim: f64,
}

/// The relay's state during a run.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ZigzagRun {
    /// +1 or -1: the side the rudder is on.
    sign: f64,
    /// The side of the next switch's heading change: +1, -1, or 0 before the first.
    next: f64,
    /// Whether the last grid point switched it.
    pub switched: bool,
}

impl ZigzagLaw {
    /// Checks `channels[i]` (`channels[i].rudder` within the rudder's travel, `channels[i].check`
    /// > 0) on the vehicle `frame`.
    pub(crate) fn try_new<const N: usize, const M: usize>(
        cfg: &ZigzagConfig,
        i: usize,
        frame: &VehicleFrame<N, M>,
    ) -> Result<Self> {
        let r = &frame.roles;
        let limit = frame.limits[r.rudder];
        if !(cfg.rudder.is_finite() && cfg.rudder > 0.0 && cfg.rudder <= limit) {
            return Err(Error::invalid(
                format!("channels[{i}].rudder"),
                cfg.rudder,
                &format!("must lie in (0, rudder_max = {limit}]"),
            ));
        }
        if !(cfg.check.is_finite() && cfg.check > 0.0) {
            return Err(Error::invalid(format!("channels[{i}].check"), cfg.check, "must be a finite number > 0"));
        }
        Ok(ZigzagLaw {
            input: r.rudder,
            heading: r.heading,
            psi0: 0.0,
            rudder: cfg.rudder,
            check: cfg.check,
            u_trim: frame.command[r.rudder],
            output_trim: frame.state[r.heading],
        })
    }

    /// Records the initial heading.
    pub(crate) fn set_start<const N: usize>(&mut self, x0: &SVector<f64, N>) {
        self.psi0 = x0[self.heading];
    }

    /// The relay before the run: rudder positive.
    pub(crate) fn start(&self) -> ZigzagRun {
        ZigzagRun { sign: 1.0, next: 0.0, switched: false }
    }

    /// The heading in the plant's coordinates.
    #[inline(always)]
    pub(crate) fn output<const N: usize>(&self, x: &SVector<f64, N>) -> f64 {
        x[self.heading]
    }

    /// The offset that makes the output absolute.
    pub(crate) fn output_offset(&self) -> f64 {
        self.output_trim
    }

    /// The grid point at step `step`: the switch decided from the heading there (from the
    /// first step's end on), then the rudder on its side. `u` is the command's deviation from
    /// the trim command; `sigma`, `u_switch` and `k` are 0.
    #[inline]
    pub(crate) fn grid<const N: usize>(&self, run: &mut ZigzagRun, x: &SVector<f64, N>, step: usize) -> Signals {
        let y = x[self.heading];
        let change = y - self.psi0;
        let past = if run.next == 0.0 { change.abs() } else { run.next * change };
        run.switched = step > 0 && past >= self.check;
        if run.switched {
            run.sign = -run.sign;
            run.next = -change.signum();
        }
        let u = run.sign * self.rudder - self.u_trim;
        Signals { y, sigma: 0.0, u, u_command: u, u_nominal: u, u_switch: 0.0, k: 0.0, limited: false }
    }
}
