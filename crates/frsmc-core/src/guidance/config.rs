//! The serde schema of a mission's guidance: the waypoints and the `[guidance]` table. No
//! checks here: [`super::Guidance::new`] validates once, naming the fields as written here
//! (`waypoints[3].depth`, `guidance.lookahead`).

use serde::{Deserialize, Serialize};

// One definition of each, in the law crate that flies them (its `serde` feature spells them
// as the scenario files do).
pub use frsmc_law::guidance::{EstimateOnSwitch, SteeringLaw, SwitchRule};

/// One waypoint in NED (m): north, east, depth (positive down).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointConfig {
    /// North (m).
    pub north: f64,
    /// East (m).
    pub east: f64,
    /// Depth (m, down, >= 0).
    pub depth: f64,
    /// Propeller command (rpm) on the leg that starts here; the mission's rpm when omitted.
    #[serde(default)]
    pub rpm: Option<f64>,
}

fn default_true() -> bool {
    true
}
fn default_lookahead() -> f64 {
    20.0
}
fn default_gain() -> f64 {
    0.001
}
fn default_radius() -> f64 {
    5.0
}
fn default_observer_gain() -> f64 {
    1.0
}
fn default_max_rate() -> f64 {
    5.0_f64.to_radians()
}
fn default_max_depth_rate() -> f64 {
    0.5
}
fn default_acquire_time() -> f64 {
    600.0
}

/// The `[guidance]` table. Defaults: the REMUS 100 reference simulator of MSS
/// (`SIMremus100.m`: ALOS, lookahead 20 m, gain 0.001, switching 5 m before the next waypoint,
/// turn rate limited to 5 deg/s), but for the smoothing filter's gain: MSS's LOS observer
/// (K_f = 0.5 with its rate fed forward, T_f = 1 / (5 K_f)) follows a slow LOS heading like a
/// first-order filter of gain K_f / (1 - T_f) = 0.83 /s; the first-order form here takes 1 /s,
/// measured best on the REMUS 100 lawnmower (docs/guidance.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuidanceSettings {
    /// The steering law.
    #[serde(default)]
    pub law: SteeringLaw,
    /// Lookahead distance Delta (m), > 0; also the vertical plane's.
    #[serde(default = "default_lookahead")]
    pub lookahead: f64,
    /// ILOS: kappa (the integral gain over the proportional one, Ki = kappa Kp); ALOS: the
    /// adaptation gain gamma (rad/(m s)). Ignored by LOS. >= 0.
    #[serde(default = "default_gain")]
    pub gain: f64,
    /// The switching rule.
    #[serde(default)]
    pub switching: SwitchRule,
    /// Radius of the circle of acceptance, or the normal plane's distance before the next
    /// waypoint (m), > 0 and shorter than every leg.
    #[serde(default = "default_radius")]
    pub acceptance_radius: f64,
    /// Gain of the filter that smooths the heading and depth commands (1/s), > 0.
    #[serde(default = "default_observer_gain")]
    pub observer_gain: f64,
    /// The smoothed heading command's rate limit (rad/s), > 0.
    #[serde(default = "default_max_rate")]
    pub max_rate: f64,
    /// The smoothed depth command's rate limit (m/s), > 0: the descent limit of the REMUS 100
    /// autopilot's depth design (0.6 m/s) rounded down.
    #[serde(default = "default_max_depth_rate")]
    pub max_depth_rate: f64,
    /// What becomes of the steering law's state (ALOS's crab angle, ILOS's integral) at a
    /// waypoint switch.
    #[serde(default)]
    pub estimate_on_switch: EstimateOnSwitch,
    /// Whether the steering law's state adapts only while |cross-track error| is within the
    /// acquisition band: in the turn onto a leg the error is the turn's, not the current's,
    /// and adapting on it winds the estimate up (MSS adapts always: `false`).
    #[serde(default = "default_true")]
    pub adapt_in_band: bool,
    /// A leg counts as acquired once |cross-track error| falls to this (m), > 0; default half
    /// the lookahead.
    #[serde(default)]
    pub acquire_band: Option<f64>,
    /// A leg not acquired this long after it starts ends the mission (s), > 0.
    #[serde(default = "default_acquire_time")]
    pub acquire_time: f64,
    /// The cross-track statistics of a leg count from this along-track distance on (m), >= 0
    /// (besides after acquisition): the survey part of a leg, after the turn.
    #[serde(default)]
    pub metrics_from: f64,
    /// The deepest a waypoint may be (m), the vehicle's rated depth; none when omitted.
    #[serde(default)]
    pub max_depth: Option<f64>,
}

impl Default for GuidanceSettings {
    fn default() -> Self {
        GuidanceSettings {
            law: SteeringLaw::default(),
            lookahead: default_lookahead(),
            gain: default_gain(),
            switching: SwitchRule::default(),
            acceptance_radius: default_radius(),
            observer_gain: default_observer_gain(),
            max_rate: default_max_rate(),
            max_depth_rate: default_max_depth_rate(),
            estimate_on_switch: EstimateOnSwitch::default(),
            adapt_in_band: true,
            acquire_band: None,
            acquire_time: default_acquire_time(),
            metrics_from: 0.0,
            max_depth: None,
        }
    }
}

/// A mission's path and guidance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuidanceConfig {
    /// At least two waypoints.
    pub waypoints: Vec<WaypointConfig>,
    /// The guidance settings.
    #[serde(default)]
    pub guidance: GuidanceSettings,
    /// The propeller command of legs without their own (rpm), > 0.
    pub rpm: f64,
}
