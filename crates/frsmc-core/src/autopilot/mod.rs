//! Conventional autopilots for the vehicle, as pure discrete controllers: a gains config
//! (serde, the published values as `Default`, validated at construction), a state struct and
//! `update(&mut self, measured, T) -> command`, with no dependency on any simulator and nothing
//! allocated per sample.
//!
//! [`BaselineAutopilot`] is the autopilot pair of Fossen (2021) as published in his Python
//! Vehicle Simulator (its `depthHeadingAutopilot`): depth by successive loop closure
//! ([`DepthPid`]) on the stern plane, heading by the integral SMC of eq. (16.479)
//! ([`HeadingSmc`]) on the rudder, the propeller on a command profile. It is the baseline
//! that FRSMC autopilots are compared with. It names the vehicle's states and commands
//! through the [`Vehicle`] trait's roles; it flies as the baseline channels of the one stepper
//! (`model/baseline.rs`, `"kind": "baseline_depth"` and `"baseline_heading"`).

pub mod depth_pid;
pub mod heading_smc;
pub mod metrics;
pub mod reference_model;

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

pub use depth_pid::{DepthPid, DepthPidConfig};
pub use heading_smc::{HeadingSmc, HeadingSmcConfig};
pub use metrics::{ChannelAccumulator, ChannelMetrics, ChannelSpec};
pub use reference_model::ReferenceModel3;

use crate::error::Result;
use crate::vehicle::{Roles, Vehicle};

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

impl BaselineConfig {
    /// Checks the gains of both autopilots (errors name `depth.<gain>` or `heading.<gain>`).
    pub fn validate(&self) -> Result<()> {
        DepthPid::new(&self.depth, 0.0, "depth")?;
        HeadingSmc::new(&self.heading, 0.0, "heading")?;
        Ok(())
    }
}

/// The depth and heading autopilots together, driving the rudder and the stern plane.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineAutopilot {
    /// Depth channel.
    pub depth: DepthPid,
    /// Heading channel.
    pub heading: HeadingSmc,
    channels: [ChannelSpec; 2],
    /// The vehicle's states and commands by role.
    roles: Roles,
}

/// Names of the internal signals the baseline records, in order (units m, rad, rad, rad/s,
/// rad/s): the filtered depth demand, the pitch command, the heading reference and its yaw
/// rate, and the heading channel's sliding variable.
pub const BASELINE_SIGNALS: [&str; 5] = ["z_d", "theta_d", "psi_d", "r_d", "sigma_psi"];

impl BaselineAutopilot {
    /// Validated autopilots of the vehicle `V` for the depth `z_ref` (m) and heading `psi_ref`
    /// (rad); gain errors name `depth.<gain>` or `heading.<gain>`.
    pub fn new<V: Vehicle<N, M>, const N: usize, const M: usize>(
        cfg: &BaselineConfig,
        z_ref: f64,
        psi_ref: f64,
    ) -> Result<Self> {
        let depth = DepthPid::new(&cfg.depth, z_ref, "depth")?;
        let heading = HeadingSmc::new(&cfg.heading, psi_ref, "heading")?;
        let roles = V::ROLES;
        let actuator = |input| V::actuator_of(input).unwrap_or(N);
        let (rudder, stern) = (roles.rudder, roles.stern_plane);
        let channels = [
            ChannelSpec {
                name: "heading",
                output: roles.heading,
                input: rudder,
                actuator: actuator(rudder),
                reference: psi_ref,
            },
            ChannelSpec {
                name: "depth",
                output: roles.depth,
                input: stern,
                actuator: actuator(stern),
                reference: z_ref,
            },
        ];
        Ok(BaselineAutopilot { depth, heading, channels, roles })
    }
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
