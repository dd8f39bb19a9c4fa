//! A vehicle as a plant of the general simulator (`{"type": "remus100"}` or
//! `{"type": "nps_auv2"}` in [`crate::PlantSpec`]): any [`Vehicle`] seen from an operating point.
//!
//! The channels' laws are designed on a linearisation about a trim (eq. 12 on the block's
//! `A_o`), so they must see deviations from that trim and their commands are deviations too.
//! The channel layer knows nothing of operating points; instead this plant is written in
//! deviation coordinates: its state is `x - x_trim` and its input `u - u_trim`, and its
//! derivative is the vehicle's at `(x_trim + dx, u_trim + du)` (a constant shift, so the
//! derivative itself is unchanged). Without a trim both shifts are zero and it is the vehicle.
//!
//! The commands reaching the vehicle are clamped to the actuators' travel (the fins' stops,
//! the propeller's rpm limit): the servo cannot be commanded beyond its stops whatever a
//! channel or a command profile asks for.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::params::VehicleConfig;
use super::remus100::{Remus100, COMMANDS, STATES};
use super::traits::Vehicle;
use crate::dynamics::Dynamics;
use crate::error::{finite_vec, Error, Result};

/// The operating point a run is written about: the trim state and the command holding it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingPoint {
    /// The trim state (the vehicle's state order).
    pub state: Vec<f64>,
    /// The trim command (the vehicle's command order).
    pub command: Vec<f64>,
}

/// A vehicle plant of the general form: the vehicle's parameters `C` and an operating point.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehiclePlantConfig<C = VehicleConfig> {
    /// The vehicle (its defaults when omitted).
    #[serde(default)]
    pub vehicle: C,
    /// The operating point; the run's states, inputs, `x0` and the channels' measurements are
    /// then deviations from it. `None`: absolute coordinates.
    #[serde(default)]
    pub trim: Option<OperatingPoint>,
}

/// A vehicle in deviation coordinates about an operating point, commands clamped to the
/// actuators' travel. The REMUS 100's when `V` is not given.
#[derive(Debug, Clone)]
pub struct VehiclePlant<V = Remus100, const N: usize = { STATES }, const M: usize = { COMMANDS }> {
    vehicle: V,
    /// `None`: no shift (absolute coordinates), so that a run without a trim is the vehicle to
    /// the bit.
    trim: Option<(SVector<f64, N>, SVector<f64, M>)>,
    limits: [f64; M],
}

/// The vehicle model's rule at a stop: at or beyond the limit, the limit (the one copy: the
/// plant, the baseline law and the closed-loop runs all clamp with it).
#[inline(always)]
pub(crate) fn clamp_to(v: f64, max: f64) -> f64 {
    if v.abs() >= max {
        max.copysign(v)
    } else {
        v
    }
}

impl<V: Vehicle<N, M>, const N: usize, const M: usize> VehiclePlant<V, N, M> {
    /// Validates the vehicle (errors name `plant.vehicle.<field>`) and the operating point
    /// (`plant.trim.state`, `plant.trim.command`).
    pub fn try_new(cfg: &VehiclePlantConfig<V::Config>) -> Result<Self> {
        let vehicle = V::build(&cfg.vehicle, "plant.vehicle")?;
        let limits = vehicle.command_limits();
        let trim = match &cfg.trim {
            None => None,
            Some(op) => {
                finite_vec("plant.trim.state", &op.state, N)?;
                finite_vec("plant.trim.command", &op.command, M)?;
                for (k, &v) in op.command.iter().enumerate() {
                    if v.abs() > limits[k] {
                        return Err(Error::invalid(
                            format!("plant.trim.command[{k}]"),
                            v,
                            &format!("{} must lie within its limit +-{}", V::COMMAND_NAMES[k], limits[k]),
                        ));
                    }
                }
                let x = SVector::<f64, N>::from_column_slice(&op.state);
                if let Some((i, reason)) = vehicle.domain_violation(&x) {
                    return Err(Error::invalid(format!("plant.trim.state[{i}]"), x[i], &reason));
                }
                Some((x, SVector::<f64, M>::from_column_slice(&op.command)))
            }
        };
        Ok(VehiclePlant { vehicle, trim, limits })
    }

    /// The vehicle.
    #[must_use]
    pub fn vehicle(&self) -> &V {
        &self.vehicle
    }

    /// Actuator limits, one per command (rad for a fin, rpm for a propeller).
    #[must_use]
    pub fn limits(&self) -> [f64; M] {
        self.limits
    }

    /// The absolute state of a state in the plant's coordinates.
    #[inline(always)]
    #[must_use]
    pub fn absolute(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        match &self.trim {
            Some((x_op, _)) => x + x_op,
            None => *x,
        }
    }

    /// The command the vehicle's servos receive for an input in the plant's coordinates: the
    /// trim added back, then clamped to each actuator's travel.
    #[inline(always)]
    #[must_use]
    pub fn command(&self, u: &SVector<f64, M>) -> SVector<f64, M> {
        let u = match &self.trim {
            Some((_, u_op)) => u + u_op,
            None => *u,
        };
        SVector::<f64, M>::from_fn(|k, _| clamp_to(u[k], self.limits[k]))
    }

    /// Whether it is written about an operating point (its states deviations from the trim).
    #[must_use]
    pub fn trimmed(&self) -> bool {
        self.trim.is_some()
    }

    /// The trim command (zeros without an operating point).
    #[must_use]
    pub fn command_offset(&self) -> SVector<f64, M> {
        self.trim.as_ref().map_or_else(SVector::zeros, |(_, u_op)| *u_op)
    }

    /// Checks the inputs no channel drives (`driven[k]` false) against the actuator limits,
    /// naming `inputs[k]`: a held command beyond a stop is a mistake, not a saturation.
    pub(crate) fn check_held(&self, inputs: Option<&[f64]>, driven: [bool; M]) -> Result<()> {
        let Some(u) = inputs else { return Ok(()) };
        finite_vec("inputs", u, M)?;
        for k in 0..M {
            let abs = u[k] + self.trim.as_ref().map_or(0.0, |(_, u_op)| u_op[k]);
            if !driven[k] && abs.abs() > self.limits[k] {
                return Err(Error::invalid(
                    format!("inputs[{k}]"),
                    u[k],
                    &format!(
                        "holds {} = {abs} (with the trim's command), beyond its limit +-{}",
                        V::COMMAND_NAMES[k],
                        self.limits[k]
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl<V: Vehicle<N, M>, const N: usize, const M: usize> Dynamics<N, M> for VehiclePlant<V, N, M> {
    #[inline]
    fn deriv(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        // Without a trim the vehicle reads the state itself: no copy of it in the hot loop.
        match &self.trim {
            None => self.vehicle.deriv(t, x, &self.command(u)),
            Some((x_op, _)) => self.vehicle.deriv(t, &(x + x_op), &self.command(u)),
        }
    }

    fn domain_error(&self, x: &SVector<f64, N>) -> Option<String> {
        match &self.trim {
            None => self.vehicle.domain_error(x),
            Some((x_op, _)) => self.vehicle.domain_error(&(x + x_op)),
        }
    }

    fn state_offset(&self) -> SVector<f64, N> {
        self.trim.as_ref().map_or_else(SVector::zeros, |(x_op, _)| *x_op)
    }

    /// The servos' states, the vehicle's last M.
    fn actuator_state(&self, input: usize) -> Option<usize> {
        V::actuator_of(input)
    }

    /// The reference implementation's step, in absolute coordinates, on the 6-DOF layout
    /// every [`Vehicle`] has: the position and Euler angles (eta, the first six states), the
    /// velocities (nu, up to the actuators), the M actuators last.
    fn reference_step(&self, t: f64, h: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> Option<SVector<f64, N>> {
        const ETA: usize = 6;
        let (xa, ua) = (self.absolute(x), self.command(u));
        let d = self.vehicle.deriv(t, &xa, &ua);
        let mut next = xa;
        for i in ETA..N - M {
            next[i] = xa[i] + h * d[i];
        }
        for k in 0..M {
            // The reference adds the step to the clamped actuator value, not to the state.
            next[N - M + k] = clamp_to(xa[N - M + k], self.limits[k]) + h * d[N - M + k];
        }
        // The kinematic rows of the derivative depend on the angles and the velocities only,
        // so evaluated at (old angles, new velocities) they are the reference's R(eta) nu[k+1]
        // and T(eta) nu[k+1].
        let kin = self.vehicle.deriv(t, &next, &ua);
        for i in 0..ETA {
            next[i] = xa[i] + h * kin[i];
        }
        Some(match &self.trim {
            Some((x_op, _)) => next - x_op,
            None => next,
        })
    }
}
