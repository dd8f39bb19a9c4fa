//! What generic code may know of a vehicle: the [`Vehicle`] trait. The simulator's vehicle arm
//! ([`super::VehiclePlant`] about a trim), the baseline channels and the Python layer name
//! states through it, never by index; a new vehicle implements it and registers one
//! [`crate::PlantSpec`] variant and one dispatch arm.

use std::fmt::Debug;

use nalgebra::SVector;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::dynamics::Dynamics;
use crate::error::Result;

/// The states and commands generic code names by their role (indices into the vehicle's
/// state and command vectors).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Roles {
    /// Depth z (m, positive down).
    pub depth: usize,
    /// Pitch angle theta (rad).
    pub pitch: usize,
    /// Heading psi (rad).
    pub heading: usize,
    /// Surge velocity u (m/s).
    pub surge: usize,
    /// Heave velocity w (m/s).
    pub heave: usize,
    /// Pitch rate q (rad/s).
    pub pitch_rate: usize,
    /// Yaw rate r (rad/s).
    pub yaw_rate: usize,
    /// The rudder command (steering).
    pub rudder: usize,
    /// The stern-plane command (diving).
    pub stern_plane: usize,
    /// The propeller command (rpm).
    pub propeller: usize,
}

/// A vehicle model with `N` states and `M` commands, whose last `M` states are its actuators
/// (the actual positions of the servos the commands drive, in command order).
pub trait Vehicle<const N: usize, const M: usize>: Dynamics<N, M> + Clone + Debug + Send + 'static {
    /// The core's name: the plant's `type` tag and the `[vehicle] model` of scenario files.
    const NAME: &'static str;
    /// State names, in order.
    const STATE_NAMES: [&'static str; N];
    /// Command names, in order.
    const COMMAND_NAMES: [&'static str; M];
    /// The states and commands generic code needs.
    const ROLES: Roles;
    /// What a trim at a given propeller speed solves for, besides the surge (or the propeller
    /// speed, for a trim at a given surge): the states left free, all others but the position
    /// held at zero (p = q = r = 0 in a straight run; the actuators not named stay centred).
    const TRIM_FREE: &'static [&'static str];

    /// Its parameters, as the configuration schema carries them.
    type Config: Clone + Debug + Default + PartialEq + Serialize + DeserializeOwned;

    /// Validates `cfg`; errors name `prefix.<field>` (`<field>` for an empty prefix).
    fn build(cfg: &Self::Config, prefix: &str) -> Result<Self>;

    /// The actuators' travel, one per command (rad for a fin, rpm for a propeller).
    fn command_limits(&self) -> [f64; M];

    /// The servo the actuator states model, for messages (e.g. "the vehicle's t_fin = 0.1 s").
    fn servo(&self) -> String;

    /// The state outside the model's domain and why (the pitch at +-90 deg, a non-finite
    /// entry, ...), or `None` inside it; [`Dynamics::domain_error`] is its reason.
    fn domain_violation(&self, x: &SVector<f64, N>) -> Option<(usize, String)>;

    /// The state of the actuator that command `input` drives.
    #[must_use]
    fn actuator_of(input: usize) -> Option<usize> {
        (input < M).then_some(N - M + input)
    }

    /// The index of the state called `name`.
    #[must_use]
    fn state_index(name: &str) -> Option<usize> {
        Self::STATE_NAMES.iter().position(|s| *s == name)
    }
}
