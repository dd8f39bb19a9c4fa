//! The heading autopilot of the reference implementation: the integral sliding-mode
//! controller of Fossen (2021), eq. (16.479), designed on the first-order Nomoto model
//! `T r' + r = K delta`, tracking a third-order reference model of the heading demand.
//!
//! With `e = ssa(psi - psi_d)`, `e_r = r - r_d` and `e_int` the integral of `e`:
//!
//! ```text
//! sigma     = e_r + 2 lambda e + lambda^2 e_int                     (sliding surface)
//! r_r       = r_d - 2 lambda e - lambda^2 e_int                     (virtual reference)
//! r_r'      = a_d - 2 lambda e_r - lambda^2 e
//! delta_r_c = (T r_r' + r_r - k_d sigma - k_sigma sat(sigma / phi_b)) / K
//! ```
//!
//! where `psi_d, r_d, a_d` are the reference model's state *before* its step of this sample.
//! `sat` is the boundary layer: `sigma / phi_b` inside it, `sgn(sigma)` outside.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::reference_model::ReferenceModel3;
use super::ssa;
use crate::error::{finite, non_negative, positive, Result};
use crate::vehicle::Roles;

/// Gains of the heading autopilot; the default is the reference implementation's set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HeadingSmcConfig {
    /// Reference model natural frequency (rad/s), > 0.
    pub wn_d: f64,
    /// Reference model damping ratio, > 0.
    pub zeta_d: f64,
    /// Reference model yaw-rate limit (rad/s), > 0.
    pub r_max: f64,
    /// Sliding-surface bandwidth lambda (rad/s), > 0.
    pub lam: f64,
    /// Boundary-layer thickness on sigma (rad/s), > 0.
    pub phi_b: f64,
    /// Linear gain on sigma (dimensionless), >= 0.
    pub k_d: f64,
    /// Switching gain (rad/s), >= 0.
    pub k_sigma: f64,
    /// Nomoto gain K (1/s: yaw rate per rudder angle), > 0.
    pub k_nomoto: f64,
    /// Nomoto time constant T (s), >= 0.
    pub t_nomoto: f64,
}

impl Default for HeadingSmcConfig {
    fn default() -> Self {
        HeadingSmcConfig {
            wn_d: 0.1,
            zeta_d: 1.0,
            r_max: 5.0_f64.to_radians(),
            lam: 0.1,
            phi_b: 0.1,
            k_d: 0.5,
            k_sigma: 0.05,
            // r_max / delta_max: 5 deg/s of yaw rate at 20 deg of rudder.
            k_nomoto: 5.0 / 20.0,
            t_nomoto: 1.0,
        }
    }
}

impl HeadingSmcConfig {
    /// Checks the gains; errors name `prefix.<field>` (`<field>` for an empty prefix).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let name = |f: &str| if prefix.is_empty() { f.to_string() } else { format!("{prefix}.{f}") };
        positive(&name("wn_d"), self.wn_d)?;
        positive(&name("zeta_d"), self.zeta_d)?;
        positive(&name("r_max"), self.r_max)?;
        positive(&name("lam"), self.lam)?;
        positive(&name("phi_b"), self.phi_b)?;
        non_negative(&name("k_d"), self.k_d)?;
        non_negative(&name("k_sigma"), self.k_sigma)?;
        positive(&name("k_nomoto"), self.k_nomoto)?;
        non_negative(&name("t_nomoto"), self.t_nomoto)?;
        Ok(())
    }
}

/// The heading autopilot: gains, set point, reference model and integral state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingSmc {
    cfg: HeadingSmcConfig,
    psi_ref: f64,
    started: bool,
    /// The reference model (psi_d, r_d, a_d).
    pub model: ReferenceModel3,
    /// Integral of the wrapped heading error (rad s).
    pub e_int: f64,
    /// The reference heading used by the last sample (rad).
    pub psi_d: f64,
    /// The reference yaw rate used by the last sample (rad/s).
    pub r_d: f64,
    /// The sliding variable of the last sample (rad/s).
    pub sigma: f64,
}

impl HeadingSmc {
    /// A validated controller for the heading `psi_ref` (rad, finite); gain errors name
    /// `prefix.<field>`. The reference model
    /// goes to `psi_ref` as given, without wrapping: 350 deg from 0 is a 350 deg turn to
    /// starboard (as in the reference implementation); ask for -10 deg for the short way.
    pub fn new(cfg: &HeadingSmcConfig, psi_ref: f64, prefix: &str) -> Result<Self> {
        Self::named(cfg, psi_ref, prefix, "psi_ref")
    }

    /// As [`HeadingSmc::new`], the set point's errors naming `setpoint_field`.
    pub fn named(cfg: &HeadingSmcConfig, psi_ref: f64, prefix: &str, setpoint_field: &str) -> Result<Self> {
        cfg.validate(prefix)?;
        finite(setpoint_field, psi_ref)?;
        Ok(HeadingSmc {
            cfg: *cfg,
            psi_ref,
            started: false,
            model: ReferenceModel3::default(),
            e_int: 0.0,
            psi_d: 0.0,
            r_d: 0.0,
            sigma: 0.0,
        })
    }

    /// The gains.
    #[must_use]
    pub fn config(&self) -> &HeadingSmcConfig {
        &self.cfg
    }

    /// The heading set point (rad).
    #[must_use]
    pub fn reference(&self) -> f64 {
        self.psi_ref
    }

    /// One sample: the rudder command (rad) from the measured state of a vehicle whose states
    /// have the `roles`, sample time `dt` (s).
    #[inline]
    pub fn update<const N: usize>(&mut self, x: &SVector<f64, N>, roles: &Roles, dt: f64) -> f64 {
        self.update_from(x[roles.heading], x[roles.yaw_rate], dt)
    }

    /// Follows a guidance's smoothed heading command `psi_d` and rate `r_d` (rad, rad/s) from
    /// the next sample on: they replace the reference model's state (its acceleration 0), as
    /// MSS's waypoint simulation of its AUV feeds the LOS observer's output to `integralSMCheading.m`.
    pub fn follow(&mut self, psi_d: f64, r_d: f64) {
        self.started = true;
        self.psi_ref = psi_d;
        self.model = ReferenceModel3 { x: psi_d, v: r_d, a: 0.0 };
    }

    /// One sample from the measured heading `psi` (rad) and yaw rate `r` (rad/s).
    #[inline]
    pub fn update_from(&mut self, psi: f64, r: f64, dt: f64) -> f64 {
        let c = &self.cfg;
        if !self.started {
            // The reference model starts at the measured heading and yaw rate (the reference
            // starts it at zero, where its runs start), so a run begun on another heading
            // turns from there.
            self.started = true;
            self.model = ReferenceModel3 { x: psi, v: r.clamp(-c.r_max, c.r_max), a: 0.0 };
        }
        let m = self.model;
        let e = ssa(psi - m.x);
        let e_r = r - m.v;
        let lam = c.lam;
        let lam2 = lam * lam;
        // eq. (16.479)
        let r_r_dot = m.a - 2.0 * lam * e_r - lam2 * e;
        let r_r = m.v - 2.0 * lam * e - lam2 * self.e_int;
        let sigma = e_r + 2.0 * lam * e + lam2 * self.e_int;
        let switching = if (sigma / c.phi_b).abs() > 1.0 { sigma.signum() } else { sigma / c.phi_b };
        let delta = (c.t_nomoto * r_r_dot + r_r - c.k_d * sigma - c.k_sigma * switching) / c.k_nomoto;
        self.e_int += dt * e;
        self.psi_d = m.x;
        self.r_d = m.v;
        self.sigma = sigma;
        self.model.step(self.psi_ref, c.wn_d, c.zeta_d, c.r_max, dt);
        delta
    }
}
