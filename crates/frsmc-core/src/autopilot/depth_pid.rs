//! The depth autopilot of the reference implementation, by successive loop closure
//! (Fossen 2021, PID control by successive loop closure): the depth demand through a
//! first-order low-pass filter, an outer PI loop on depth that commands pitch, and an inner PID
//! loop on pitch with heave-velocity feedback that commands the stern plane.
//!
//! With `z_f` the filtered demand and `e_theta = ssa(theta - theta_d)`:
//!
//! ```text
//! z_f[k]     = exp(-T wn_d_z) z_f[k-1] + (1 - exp(-T wn_d_z)) z_ref
//! theta_d    = kp_z ((z - z_f) + z_int / t_z)
//! tau        = -kp_theta e_theta - kd_theta q - ki_theta theta_int - k_w w
//! delta_s_c  = -tau
//! ```
//!
//! and the integrals advance by forward Euler after the law. The sign flip of the last line is
//! the reference's convention: its pitch loop is written for a plane whose positive angle
//! pitches the nose up, the vehicle's positive stern plane pitches it down.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::ssa;
use crate::error::{non_negative, positive, Error, Result};
use crate::vehicle::Roles;

/// Gains of the depth autopilot; the default is the reference implementation's published set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DepthPidConfig {
    /// Natural frequency of the low-pass filter on the depth demand (rad/s), > 0.
    pub wn_d_z: f64,
    /// Outer loop: proportional gain from depth error to pitch command (rad/m), >= 0.
    pub kp_z: f64,
    /// Outer loop: integral time (s), > 0.
    pub t_z: f64,
    /// Inner loop: proportional gain on the pitch error (rad/rad), >= 0.
    pub kp_theta: f64,
    /// Inner loop: derivative gain on the pitch rate q (s), >= 0.
    pub kd_theta: f64,
    /// Inner loop: integral gain on the pitch error (1/s), >= 0.
    pub ki_theta: f64,
    /// Heave-velocity feedback gain (rad s/m), >= 0.
    pub k_w: f64,
}

impl Default for DepthPidConfig {
    fn default() -> Self {
        DepthPidConfig { wn_d_z: 0.02, kp_z: 0.1, t_z: 100.0, kp_theta: 5.0, kd_theta: 2.0, ki_theta: 0.3, k_w: 5.0 }
    }
}

impl DepthPidConfig {
    /// Checks the gains; errors name `prefix.<field>` (`<field>` for an empty prefix).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let name = |f: &str| if prefix.is_empty() { f.to_string() } else { format!("{prefix}.{f}") };
        positive(&name("wn_d_z"), self.wn_d_z)?;
        non_negative(&name("kp_z"), self.kp_z)?;
        positive(&name("t_z"), self.t_z)?;
        non_negative(&name("kp_theta"), self.kp_theta)?;
        non_negative(&name("kd_theta"), self.kd_theta)?;
        non_negative(&name("ki_theta"), self.ki_theta)?;
        non_negative(&name("k_w"), self.k_w)?;
        Ok(())
    }
}

/// The depth autopilot: gains, set point and its discrete state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthPid {
    cfg: DepthPidConfig,
    z_ref: f64,
    started: bool,
    /// Filtered depth demand z_f (m).
    pub z_filtered: f64,
    /// Integral of the depth error (m s).
    pub z_int: f64,
    /// Integral of the pitch error (rad s).
    pub theta_int: f64,
    /// The pitch command of the last sample (rad).
    pub theta_d: f64,
}

/// The deepest set point (m): the ocean's deepest point is 10 935 m (Challenger Deep). A
/// deeper one is a typo, and a set point near the float limit made the run's error integral
/// overflow in a run that otherwise finished.
pub const MAX_DEPTH: f64 = 11_000.0;

impl DepthPid {
    /// A validated controller for the depth `z_ref` (m, positive down, >= 0: the model has no
    /// free surface to stop at); gain errors name `prefix.<field>`.
    pub fn new(cfg: &DepthPidConfig, z_ref: f64, prefix: &str) -> Result<Self> {
        Self::named(cfg, z_ref, prefix, "z_ref")
    }

    /// As [`DepthPid::new`], the set point's errors naming `setpoint_field`.
    pub fn named(cfg: &DepthPidConfig, z_ref: f64, prefix: &str, setpoint_field: &str) -> Result<Self> {
        cfg.validate(prefix)?;
        non_negative(setpoint_field, z_ref)?;
        if z_ref > MAX_DEPTH {
            return Err(Error::invalid(
                setpoint_field,
                z_ref,
                &format!("must be at most {MAX_DEPTH} m, deeper than any ocean"),
            ));
        }
        Ok(DepthPid { cfg: *cfg, z_ref, started: false, z_filtered: 0.0, z_int: 0.0, theta_int: 0.0, theta_d: 0.0 })
    }

    /// The gains.
    #[must_use]
    pub fn config(&self) -> &DepthPidConfig {
        &self.cfg
    }

    /// The depth set point (m).
    #[must_use]
    pub fn reference(&self) -> f64 {
        self.z_ref
    }

    /// One sample: the stern-plane command (rad) from the measured state of a vehicle whose
    /// states have the `roles`, sample time `dt` (s).
    #[inline]
    pub fn update<const N: usize>(&mut self, x: &SVector<f64, N>, roles: &Roles, dt: f64) -> f64 {
        self.update_from(x[roles.depth], x[roles.pitch], x[roles.heave], x[roles.pitch_rate], dt)
    }

    /// Follows a guidance's depth command `z_d` (m) from the next sample on, through the
    /// autopilot's own depth filter (as MSS's waypoint simulation takes the active waypoint's depth).
    pub fn follow(&mut self, z_d: f64) {
        self.z_ref = z_d;
    }

    /// One sample from the measured depth `z` (m), pitch `theta` (rad), heave velocity `w`
    /// (m/s) and pitch rate `q` (rad/s).
    #[inline]
    pub fn update_from(&mut self, z: f64, theta: f64, w: f64, q: f64, dt: f64) -> f64 {
        let c = &self.cfg;
        if !self.started {
            // The filter starts at the measured depth, so a run that does not start at the
            // surface gets no depth step (the reference starts it at 0, where its runs start).
            self.started = true;
            self.z_filtered = z;
        }
        let a = (-dt * c.wn_d_z).exp();
        self.z_filtered = a * self.z_filtered + (1.0 - a) * self.z_ref;
        let e_z = z - self.z_filtered;
        self.theta_d = c.kp_z * (e_z + (1.0 / c.t_z) * self.z_int);
        let e_theta = ssa(theta - self.theta_d);
        let tau = -c.kp_theta * e_theta - c.kd_theta * q - c.ki_theta * self.theta_int - c.k_w * w;
        self.z_int += dt * e_z;
        self.theta_int += dt * e_theta;
        -tau
    }
}
