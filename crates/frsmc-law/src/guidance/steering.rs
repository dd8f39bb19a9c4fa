//! The steering laws of the horizontal plane: the desired heading from the cross-track error
//! of the active leg. All three are lookahead-based (Fossen 2021, ch. 12, "lookahead-based
//! steering": chi_d = pi_p - atan(Kp y_e), eq. 12.78, with Kp = 1 / Delta, eq. 12.79); the
//! book writes them for the course, and a heading autopilot flies psi_d = chi_d - beta, the
//! crab angle subtracted (eq. 12.106, crab-angle compensation). ILOS and ALOS add one state
//! that removes the steady offset a current causes (the book's integral LOS is eq. 12.108, in
//! course form), each propagated by forward Euler at the guidance's sample time, as the
//! reference toolbox (MSS `ILOSpsi.m`, `ALOSpsi.m`) does. MSS's headers cite the papers for
//! ILOS (Borhaug et al. 2008) and ALOS (Fossen 2023), no book equation; the chapter-12
//! numbers are those of NTNU's TTK4190 course code written against Fossen (2021).

use crate::math::Elementary;

/// The steering law of the horizontal plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "snake_case"))]
pub enum SteeringLaw {
    /// Proportional lookahead LOS.
    Los,
    /// Integral LOS (Borhaug, Pavlov & Pettersen 2008).
    Ilos,
    /// Adaptive LOS: the crab angle estimated on line (Fossen 2023).
    #[default]
    Alos,
    /// ALOS fed by a bottom-locked DVL: the crab angle measured, `beta = atan2(v, u)` from the
    /// body velocities over the ground (Fossen 2021, eq. 12.106's crab-angle compensation),
    /// with ALOS's adaptive estimate left only the residual (a sensor bias, the sideslip the
    /// measurement misses).
    AlosDvl,
}

/// What becomes of the steering law's state at a waypoint switch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "snake_case"))]
pub enum EstimateOnSwitch {
    /// Carried over unchanged (MSS `ALOSpsi.m`): right when the next leg is parallel, twice
    /// wrong on a lawnmower's return leg, where the crab angle flips sign.
    Keep,
    /// Back to zero: every leg adapts from scratch.
    Reset,
    /// Carried over as the current it implies: the crab angle's sine is the cross-leg current
    /// over the speed, kept as a horizontal vector (each leg updates the component across
    /// itself) and projected on the next leg's normal.
    #[default]
    Project,
}

/// The one state of a steering law: ILOS's integral of the cross-track error, ALOS's crab-angle
/// estimate beta_hat (rad); unused (0) by LOS.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SteeringState {
    /// y_int (m s) for ILOS, beta_hat (rad) for ALOS.
    pub estimate: f64,
}

/// The checked parameters of a steering law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steering {
    /// Which law.
    pub law: SteeringLaw,
    /// Lookahead distance Delta (m), > 0.
    pub lookahead: f64,
    /// kappa (ILOS) or gamma (ALOS), >= 0.
    pub gain: f64,
}

impl Steering {
    /// The crab angle the state compensates in steady state (rad): ALOS's beta_hat; for
    /// ILOS, `atan(kappa y_int / Delta)` (the heading offset its integral holds); 0 for LOS.
    #[must_use]
    pub fn crab<E: Elementary>(&self, state: &SteeringState) -> f64 {
        match self.law {
            SteeringLaw::Los => 0.0,
            SteeringLaw::Ilos => E::atan(self.gain * state.estimate / self.lookahead),
            SteeringLaw::Alos | SteeringLaw::AlosDvl => state.estimate,
        }
    }

    /// The state that compensates the crab angle `crab` (rad, within +-pi/2): the inverse of
    /// [`Steering::crab`] (ILOS with kappa = 0 holds no offset: 0).
    #[must_use]
    pub fn state_for<E: Elementary>(&self, crab: f64) -> SteeringState {
        let estimate = match self.law {
            SteeringLaw::Los => 0.0,
            SteeringLaw::Ilos if self.gain > 0.0 => self.lookahead * E::tan(crab) / self.gain,
            SteeringLaw::Ilos => 0.0,
            SteeringLaw::Alos | SteeringLaw::AlosDvl => crab,
        };
        SteeringState { estimate }
    }

    /// The desired heading relative to the leg's azimuth, `psi_los - pi_p` (rad), for the
    /// cross-track error `y_e` (m); then the law's state advanced by `h` (s).
    ///
    /// - LOS: `-atan(y_e / Delta)` (Fossen 2021, eqs. 12.78-12.79, as heading: no crab).
    /// - ILOS (Borhaug, Pavlov & Pettersen 2008, as MSS `ILOSpsi.m`; the book's integral LOS,
    ///   Fossen 2021 eq. 12.108, is its course form with Ki = kappa Kp):
    ///   `-atan((y_e + kappa y_int) / Delta)`, with
    ///   `y_int' = Delta y_e / (Delta^2 + (y_e + kappa y_int)^2)`, whose bounded rate keeps the
    ///   integral from winding up far from the path.
    /// - ALOS (Fossen 2023, IEEE TCST 31(6), as MSS `ALOSpsi.m`; Fossen 2021 eq. 12.106's
    ///   crab-angle compensation, the crab angle adapted): `-beta_hat - atan(y_e / Delta)`, with
    ///   `beta_hat' = gamma Delta y_e / sqrt(Delta^2 + y_e^2)`: the crab angle estimated from
    ///   the cross-track error alone, without measuring the sway velocity.
    /// - DVL-fed ALOS: `-beta_m - beta_hat - atan(y_e / Delta)`, `beta_m` the crab angle
    ///   measured (`measured`, rad: atan2(v, u) over the ground), beta_hat adapted as ALOS's on
    ///   what the measurement leaves.
    ///
    /// The state is held (not advanced) when `adapt` is false.
    #[inline]
    pub fn step<E: Elementary>(&self, state: &mut SteeringState, y_e: f64, h: f64, adapt: bool, measured: f64) -> f64 {
        let d = self.lookahead;
        let h = if adapt { h } else { 0.0 };
        match self.law {
            SteeringLaw::Los => -E::atan(y_e / d),
            SteeringLaw::Ilos => {
                let shifted = y_e + self.gain * state.estimate;
                let out = -E::atan(shifted / d);
                state.estimate += h * d * y_e / (d * d + shifted * shifted);
                out
            }
            SteeringLaw::Alos | SteeringLaw::AlosDvl => {
                let beta_m = if self.law == SteeringLaw::AlosDvl { measured } else { 0.0 };
                let out = -beta_m - state.estimate - E::atan(y_e / d);
                state.estimate += h * self.gain * d * y_e / E::hypot(d, y_e);
                out
            }
        }
    }
}
