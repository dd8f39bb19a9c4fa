//! Conventional autopilots for the vehicle, as pure discrete controllers: a gains config
//! (serde, the published values as `Default`, validated at construction), a state struct and
//! `update(&mut self, measured, T) -> command`, with no dependency on any simulator and nothing
//! allocated per sample.
//!
//! [`BaselineAutopilot`] is the REMUS 100 autopilot pair of Fossen (2021) as published in his
//! Python Vehicle Simulator (`remus100.depthHeadingAutopilot`): depth by successive loop
//! closure ([`DepthPid`]) on the stern plane, heading by the integral SMC of eq. (16.479)
//! ([`HeadingSmc`]) on the rudder, the propeller on a command profile. It is the baseline
//! that FRSMC autopilots are compared with.

pub mod depth_pid;
pub mod heading_smc;
pub mod metrics;
pub mod reference_model;

use std::f64::consts::PI;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

pub use depth_pid::{DepthPid, DepthPidConfig};
pub use heading_smc::{HeadingSmc, HeadingSmcConfig};
pub use metrics::{ChannelAccumulator, ChannelMetrics, ChannelSpec};
pub use reference_model::ReferenceModel3;

use crate::error::Result;
use crate::sim::RunContext;
use crate::vehicle::run::{run_closed_loop_with, ClosedLoopConfig, ClosedLoopOutput, SampledController};
use crate::vehicle::{Remus100, Vehicle, COMMANDS, STATES};

/// The REMUS 100's states and commands by role: this closed-loop runner flies it only.
const ROLES: crate::vehicle::Roles = <Remus100 as Vehicle<STATES, COMMANDS>>::ROLES;

/// The smallest signed angle: `angle` wrapped to [-pi, pi) (Fossen 2021; the `ssa` of
/// his toolboxes, with the same floor-modulo arithmetic, so that the bits agree).
#[inline]
#[must_use]
pub fn ssa(angle: f64) -> f64 {
    (angle + PI).rem_euclid(2.0 * PI) - PI
}

/// Gains of the two baseline channels.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BaselineConfig {
    /// The depth autopilot (stern plane).
    pub depth: DepthPidConfig,
    /// The heading autopilot (rudder).
    pub heading: HeadingSmcConfig,
}

/// The depth and heading autopilots together, driving the rudder and the stern plane.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineAutopilot {
    /// Depth channel.
    pub depth: DepthPid,
    /// Heading channel.
    pub heading: HeadingSmc,
    channels: [ChannelSpec; 2],
}

/// Names of the internal signals the baseline records, in order (units m, rad, rad, rad/s,
/// rad/s): the filtered depth demand, the pitch command, the heading reference and its yaw
/// rate, and the heading channel's sliding variable.
pub const BASELINE_SIGNALS: [&str; 5] = ["z_d", "theta_d", "psi_d", "r_d", "sigma_psi"];

impl BaselineAutopilot {
    /// Validated autopilots for the depth `z_ref` (m) and heading `psi_ref` (rad); gain errors
    /// name `depth.<gain>` or `heading.<gain>`.
    pub fn new(cfg: &BaselineConfig, z_ref: f64, psi_ref: f64) -> Result<Self> {
        let depth = DepthPid::new(&cfg.depth, z_ref, "depth")?;
        let heading = HeadingSmc::new(&cfg.heading, psi_ref, "heading")?;
        let actuator = |input| <Remus100 as Vehicle<STATES, COMMANDS>>::actuator_of(input).unwrap_or(STATES);
        let (rudder, stern) = (ROLES.rudder, ROLES.stern_plane);
        let channels = [
            ChannelSpec {
                name: "heading",
                output: ROLES.heading,
                input: rudder,
                actuator: actuator(rudder),
                reference: psi_ref,
            },
            ChannelSpec {
                name: "depth",
                output: ROLES.depth,
                input: stern,
                actuator: actuator(stern),
                reference: z_ref,
            },
        ];
        Ok(BaselineAutopilot { depth, heading, channels })
    }
}

impl SampledController for BaselineAutopilot {
    fn drives(&self) -> [bool; COMMANDS] {
        std::array::from_fn(|k| k == ROLES.rudder || k == ROLES.stern_plane)
    }

    fn channels(&self) -> &[ChannelSpec] {
        &self.channels
    }

    #[inline]
    fn update(&mut self, x: &SVector<f64, STATES>, dt: f64) -> SVector<f64, COMMANDS> {
        let delta_s = self.depth.update(x, &ROLES, dt);
        let delta_r = self.heading.update(x, &ROLES, dt);
        let mut u = SVector::<f64, COMMANDS>::zeros();
        u[ROLES.rudder] = delta_r;
        u[ROLES.stern_plane] = delta_s;
        u
    }

    fn signal_names(&self) -> &[&'static str] {
        &BASELINE_SIGNALS
    }

    fn signals(&self, out: &mut [f64]) {
        let values =
            [self.depth.z_filtered, self.depth.theta_d, self.heading.psi_d, self.heading.r_d, self.heading.sigma];
        for (o, v) in out.iter_mut().zip(values) {
            *o = v;
        }
    }
}

/// A closed-loop run of the vehicle with the baseline autopilot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaselineRunConfig {
    /// The run: vehicle, initial state, the propeller profile, sampling and stepping.
    pub run: ClosedLoopConfig,
    /// The gains (the published ones when omitted).
    #[serde(default)]
    pub autopilot: BaselineConfig,
    /// Depth set point (m, positive down).
    pub z_ref: f64,
    /// Heading set point (rad).
    pub psi_ref: f64,
}

/// Runs the vehicle with the baseline autopilot.
pub fn run_baseline(cfg: &BaselineRunConfig) -> Result<ClosedLoopOutput> {
    run_baseline_with(cfg, &RunContext::default())
}

/// As [`run_baseline`], with an interrupt hook (see [`run_closed_loop_with`]).
pub fn run_baseline_with(cfg: &BaselineRunConfig, ctx: &RunContext<'_>) -> Result<ClosedLoopOutput> {
    let mut autopilot = BaselineAutopilot::new(&cfg.autopilot, cfg.z_ref, cfg.psi_ref)?;
    run_closed_loop_with(&cfg.run, &mut autopilot, ctx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ssa_wraps_to_the_half_open_interval() {
        assert_eq!(ssa(0.0), 0.0);
        assert!((ssa(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((ssa(-3.0 * PI / 2.0) - PI / 2.0).abs() < 1e-15);
        assert!((ssa(PI) + PI).abs() < 1e-15, "pi maps to -pi");
        assert!((ssa(0.3 + 8.0 * PI) - 0.3).abs() < 1e-14);
    }
}
