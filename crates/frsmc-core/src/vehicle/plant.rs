//! The vehicle as a plant of the general simulator (`{"type": "remus100"}` in
//! [`crate::PlantSpec`]): the REMUS 100 of [`Remus100`] seen from an operating point.
//!
//! The channels' laws are designed on a linearisation about a trim (eq. 12 on the block's
//! `A_o`), so they must see deviations from that trim and their commands are deviations too.
//! The channel layer knows nothing of operating points; instead this plant is written in
//! deviation coordinates: its state is `x - x_trim` and its input `u - u_trim`, and its
//! derivative is the vehicle's at `(x_trim + dx, u_trim + du)` (a constant shift, so the
//! derivative itself is unchanged). Without a trim both shifts are zero and it is the vehicle.
//!
//! The commands reaching the vehicle are clamped to the actuators' travel (the fins' 15 deg,
//! the propeller's rpm limit), as in the closed-loop runs of [`super::run`]: the servo cannot
//! be commanded beyond its stops whatever a channel asks for.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::params::VehicleConfig;
use super::remus100::{Remus100, COMMANDS, COMMAND_NAMES, STATES};
use crate::dynamics::Dynamics;
use crate::error::{finite_vec, Error, Result};

/// The operating point a run is written about: the trim state and the command holding it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingPoint {
    /// The trim state (15, the vehicle's state order).
    pub state: Vec<f64>,
    /// The trim command (3: delta_r_c, delta_s_c, n_c).
    pub command: Vec<f64>,
}

/// The `remus100` plant of the general form.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehiclePlantConfig {
    /// The vehicle (REMUS 100 when omitted).
    #[serde(default)]
    pub vehicle: VehicleConfig,
    /// The operating point; the run's states, inputs, `x0` and the channels' measurements are
    /// then deviations from it. `None`: absolute coordinates.
    #[serde(default)]
    pub trim: Option<OperatingPoint>,
}

/// The vehicle in deviation coordinates about an operating point, commands clamped to the
/// actuators' travel.
#[derive(Debug, Clone)]
pub struct VehiclePlant {
    vehicle: Remus100,
    /// `None`: no shift (absolute coordinates), so that a run without a trim is the vehicle to
    /// the bit.
    trim: Option<(SVector<f64, STATES>, SVector<f64, COMMANDS>)>,
    limits: [f64; COMMANDS],
}

/// The vehicle model's rule at a stop: at or beyond the limit, the limit.
#[inline(always)]
fn clamp_to(v: f64, max: f64) -> f64 {
    if v.abs() >= max {
        max.copysign(v)
    } else {
        v
    }
}

impl VehiclePlant {
    /// Validates the vehicle (errors name `plant.vehicle.<field>`) and the operating point
    /// (`plant.trim.state`, `plant.trim.command`).
    pub fn try_new(cfg: &VehiclePlantConfig) -> Result<Self> {
        let vehicle = Remus100::with_prefix(&cfg.vehicle, "plant.vehicle")?;
        let limits = vehicle.limits();
        let trim = match &cfg.trim {
            None => None,
            Some(op) => {
                finite_vec("plant.trim.state", &op.state, STATES)?;
                finite_vec("plant.trim.command", &op.command, COMMANDS)?;
                for (k, &v) in op.command.iter().enumerate() {
                    if v.abs() > limits[k] {
                        return Err(Error::invalid(
                            format!("plant.trim.command[{k}]"),
                            v,
                            &format!("{} must lie within its limit +-{}", COMMAND_NAMES[k], limits[k]),
                        ));
                    }
                }
                let x = SVector::<f64, STATES>::from_column_slice(&op.state);
                if let Some(reason) = vehicle.domain_error(&x) {
                    return Err(Error::invalid("plant.trim.state[4]", x[4], &reason));
                }
                Some((x, SVector::<f64, COMMANDS>::from_column_slice(&op.command)))
            }
        };
        Ok(VehiclePlant { vehicle, trim, limits })
    }

    /// The vehicle.
    #[must_use]
    pub fn vehicle(&self) -> &Remus100 {
        &self.vehicle
    }

    /// Actuator limits [rudder (rad), stern plane (rad), propeller (rpm)].
    #[must_use]
    pub fn limits(&self) -> [f64; COMMANDS] {
        self.limits
    }

    /// The absolute state of a state in the plant's coordinates.
    #[inline(always)]
    #[must_use]
    pub fn absolute(&self, x: &SVector<f64, STATES>) -> SVector<f64, STATES> {
        match &self.trim {
            Some((x_op, _)) => x + x_op,
            None => *x,
        }
    }

    /// The command the vehicle's servos receive for an input in the plant's coordinates: the
    /// trim added back, then clamped to each actuator's travel.
    #[inline(always)]
    #[must_use]
    pub fn command(&self, u: &SVector<f64, COMMANDS>) -> SVector<f64, COMMANDS> {
        let u = match &self.trim {
            Some((_, u_op)) => u + u_op,
            None => *u,
        };
        SVector::<f64, COMMANDS>::new(
            clamp_to(u[0], self.limits[0]),
            clamp_to(u[1], self.limits[1]),
            clamp_to(u[2], self.limits[2]),
        )
    }

    /// The trim command (zeros without an operating point).
    #[must_use]
    pub fn command_offset(&self) -> SVector<f64, COMMANDS> {
        self.trim.as_ref().map_or_else(SVector::zeros, |(_, u_op)| *u_op)
    }

    /// Checks the inputs no channel drives (`driven[k]` false) against the actuator limits,
    /// naming `inputs[k]`: a held command beyond a stop is a mistake, not a saturation.
    pub(crate) fn check_held(&self, inputs: Option<&[f64]>, driven: [bool; COMMANDS]) -> Result<()> {
        let Some(u) = inputs else { return Ok(()) };
        finite_vec("inputs", u, COMMANDS)?;
        for k in 0..COMMANDS {
            let abs = u[k] + self.trim.as_ref().map_or(0.0, |(_, u_op)| u_op[k]);
            if !driven[k] && abs.abs() > self.limits[k] {
                return Err(Error::invalid(
                    format!("inputs[{k}]"),
                    u[k],
                    &format!(
                        "holds {} = {abs} (with the trim's command), beyond its limit +-{}",
                        COMMAND_NAMES[k], self.limits[k]
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl Dynamics<STATES, COMMANDS> for VehiclePlant {
    #[inline]
    fn deriv(&self, t: f64, x: &SVector<f64, STATES>, u: &SVector<f64, COMMANDS>) -> SVector<f64, STATES> {
        self.vehicle.deriv(t, &self.absolute(x), &self.command(u))
    }

    fn domain_error(&self, x: &SVector<f64, STATES>) -> Option<String> {
        self.vehicle.domain_error(&self.absolute(x))
    }

    fn state_offset(&self) -> SVector<f64, STATES> {
        self.trim.as_ref().map_or_else(SVector::zeros, |(x_op, _)| *x_op)
    }

    /// The servos' states: rudder 12, stern plane 13, propeller 14.
    fn actuator_state(&self, input: usize) -> Option<usize> {
        (input < COMMANDS).then_some(12 + input)
    }
}
