//! Waypoint guidance: the reference generator of a vehicle's heading and depth channels for a
//! mission of straight legs (Fossen 2021, ch. 12, path following for straight-line paths: the
//! errors eqs. 12.54-12.55 and the switching rule eq. 12.52 in [`path`], the laws eqs.
//! 12.78-12.79, 12.106 and 12.108 in [`steering`], the smoothing in [`smoothing`]; the numbers
//! and where they come from are in each module).
//!
//! Three departures from MSS's `ALOSpsi.m` / `LOSobserver.m`, each measured on the REMUS 100
//! lawnmower (docs/guidance.md): the steering state at a switch ([`EstimateOnSwitch`], default
//! projected, MSS keeps it), adaptation only within the acquisition band (`adapt_in_band`, MSS
//! adapts everywhere) and the smoothing filter's first-order, rate-limited form.
//!
//! [`Guidance::new`] checks a [`GuidanceConfig`] once and derives the legs; at every sample,
//! [`Guidance::update`] takes the vehicle's position and returns the smoothed heading and depth
//! commands, the leg's propeller command, the track errors and the mission's status, and
//! accumulates the per-leg metrics. Nothing is allocated after construction.

pub mod config;
pub mod metrics;
pub mod path;
pub mod reference;
pub mod smoothing;
pub mod steering;

pub use config::{EstimateOnSwitch, GuidanceConfig, GuidanceSettings, SteeringLaw, SwitchRule, WaypointConfig};
pub use metrics::{LegMetrics, MissionMetrics};
pub use path::{Leg, TrackErrors};
pub use reference::{CrabFrom, CrabSource, GuidanceRecord, GuidedChannels, GuidedOutput, GuidedReference};
pub use smoothing::{ssa, RateLimited};
pub use steering::{Steering, SteeringState};

use crate::error::{non_negative, positive, Error, Result};

/// Where a mission stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MissionStatus {
    /// Flying a leg.
    #[default]
    Running,
    /// The last waypoint was reached.
    Completed,
    /// The active leg was not acquired within `guidance.acquire_time`: the mission cannot be
    /// completed as planned, and the run stops.
    NotAcquired,
}

impl MissionStatus {
    /// The status as the Python layer names it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            MissionStatus::Running => "running",
            MissionStatus::Completed => "completed",
            MissionStatus::NotAcquired => "not_acquired",
        }
    }
}

/// What the guidance commands at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceOutput {
    /// Smoothed heading command psi_d (rad), continuous (not wrapped).
    pub psi_d: f64,
    /// Its rate r_d (rad/s).
    pub r_d: f64,
    /// The steering law's heading before smoothing (rad, in [-pi, pi)).
    pub psi_los: f64,
    /// Smoothed depth command z_d (m).
    pub z_d: f64,
    /// The active leg's propeller command (rpm).
    pub rpm: f64,
    /// The track errors on the active leg.
    pub errors: TrackErrors,
    /// Index of the active leg.
    pub leg: usize,
    /// The steering law's state (ALOS: beta_hat, rad; ILOS: y_int, m s).
    pub estimate: f64,
    /// The mission's status after this sample.
    pub status: MissionStatus,
}

/// The state the guidance carries between samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct State {
    leg: usize,
    steering: SteeringState,
    heading: RateLimited,
    depth: RateLimited,
    status: MissionStatus,
    /// The current the estimate implies over the speed, (north, east): the sine of the crab
    /// angle across each leg flown ([`EstimateOnSwitch::Project`]).
    current: [f64; 2],
    /// The crab angle measured (rad), read by the DVL-fed ALOS ([`Guidance::measure_crab`]).
    measured_crab: f64,
}

/// A validated mission guidance with its state and metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct Guidance {
    legs: Vec<Leg>,
    steering: Steering,
    switching: SwitchRule,
    radius: f64,
    observer_gain: f64,
    max_rate: f64,
    max_depth_rate: f64,
    band: f64,
    acquire_time: f64,
    metrics_from: f64,
    on_switch: EstimateOnSwitch,
    adapt_in_band: bool,
    state: State,
    metrics: Vec<LegMetrics>,
}

impl Guidance {
    /// Checks `cfg` and builds the legs (the one allocation of the guidance).
    ///
    /// # Errors
    /// [`Error::Invalid`] or [`Error::Shape`] naming the field: `waypoints` (fewer than two),
    /// `waypoints[i].depth` (negative, NaN or deeper than `guidance.max_depth`),
    /// `waypoints[i]` (equal to the one before, or within the acceptance radius of it),
    /// `guidance.lookahead`, `guidance.acceptance_radius`, ...
    pub fn new(cfg: &GuidanceConfig) -> Result<Self> {
        let g = &cfg.guidance;
        positive("rpm", cfg.rpm)?;
        let lookahead = positive("guidance.lookahead", g.lookahead)?;
        let gain = non_negative("guidance.gain", g.gain)?;
        let radius = positive("guidance.acceptance_radius", g.acceptance_radius)?;
        let observer_gain = positive("guidance.observer_gain", g.observer_gain)?;
        let max_rate = positive("guidance.max_rate", g.max_rate)?;
        let max_depth_rate = positive("guidance.max_depth_rate", g.max_depth_rate)?;
        let band = match g.acquire_band {
            Some(b) => positive("guidance.acquire_band", b)?,
            None => 0.5 * lookahead,
        };
        let acquire_time = positive("guidance.acquire_time", g.acquire_time)?;
        let metrics_from = non_negative("guidance.metrics_from", g.metrics_from)?;
        let max_depth = g.max_depth.map(|d| non_negative("guidance.max_depth", d)).transpose()?;
        let legs = path::legs(cfg, radius, max_depth)?;
        let mut metrics = Vec::new();
        metrics.try_reserve_exact(legs.len()).map_err(|_| {
            Error::shape("waypoints", "a number of waypoints that fits in memory", legs.len().to_string())
        })?;
        metrics.resize(legs.len(), LegMetrics::default());
        Ok(Guidance {
            legs,
            steering: Steering { law: g.law, lookahead, gain },
            switching: g.switching,
            radius,
            observer_gain,
            max_rate,
            max_depth_rate,
            band,
            acquire_time,
            metrics_from,
            on_switch: g.estimate_on_switch,
            adapt_in_band: g.adapt_in_band,
            state: State::default(),
            metrics,
        })
    }

    /// The crab angle the next [`Guidance::update`] reads (rad): atan2(v, u) of the body
    /// velocities over the ground, as a bottom-locked DVL measures them. Only the DVL-fed
    /// ALOS reads it.
    pub fn measure_crab(&mut self, beta: f64) {
        self.state.measured_crab = beta;
    }

    /// Whether the steering law reads a measured crab angle.
    #[must_use]
    pub fn reads_crab(&self) -> bool {
        self.steering.law == SteeringLaw::AlosDvl
    }

    /// The depth command's rate over the last sample (m/s).
    #[must_use]
    pub fn depth_rate(&self) -> f64 {
        self.state.depth.rate
    }

    /// The legs.
    #[must_use]
    pub fn legs(&self) -> &[Leg] {
        &self.legs
    }

    /// The acquisition band (m).
    #[must_use]
    pub fn acquire_band(&self) -> f64 {
        self.band
    }

    /// Starts the mission at time `t0` on the first leg with the smoothed commands at the
    /// vehicle's heading `psi` and depth `depth`, so that neither command starts with a step.
    pub fn start(&mut self, t0: f64, psi: f64, depth: f64) {
        self.state = State {
            heading: RateLimited { value: psi, rate: 0.0 },
            depth: RateLimited { value: depth, rate: 0.0 },
            ..State::default()
        };
        self.metrics.fill(LegMetrics::default());
        self.metrics[0].started = t0;
    }

    /// One guidance sample at time `t` (s) from the position (north, east, depth) (m); the
    /// states advance over the sample time `h` (s).
    pub fn update(&mut self, t: f64, north: f64, east: f64, depth: f64, h: f64) -> GuidanceOutput {
        let last = self.legs.len() - 1;
        let mut k = self.state.leg;
        let mut e = self.legs[k].errors(north, east, depth);
        if self.state.status == MissionStatus::Running
            && self.legs[k].reached(self.switching, self.radius, north, east, e.along)
        {
            let m = &mut self.metrics[k];
            m.completed = true;
            m.duration = t - m.started;
            m.progress = m.progress.max(e.along / self.legs[k].length);
            if k == last {
                self.state.status = MissionStatus::Completed;
            } else {
                k += 1;
                self.state.leg = k;
                self.metrics[k].started = t;
                self.carry_estimate(k);
                e = self.legs[k].errors(north, east, depth);
            }
        }
        let leg = self.legs[k];
        if self.state.status == MissionStatus::Running {
            let m = &mut self.metrics[k];
            m.duration = t - m.started;
            m.progress = m.progress.max(e.along / leg.length);
            if m.time_to_acquire.is_none() && e.cross.abs() <= self.band {
                m.time_to_acquire = Some(t - m.started);
            }
            if m.time_to_acquire.is_some() && e.along >= self.metrics_from {
                m.push(e.cross, e.vertical);
            } else if m.time_to_acquire.is_none() && m.duration > self.acquire_time {
                self.state.status = MissionStatus::NotAcquired;
            }
        }
        let estimate = self.state.steering.estimate;
        let adapt = !self.adapt_in_band || e.cross.abs() <= self.band;
        let beta_m = self.state.measured_crab;
        let psi_los = ssa(leg.azimuth + self.steering.step(&mut self.state.steering, e.cross, h, adapt, beta_m));
        // The commands of this sample are the filters' values before they advance.
        let heading = &mut self.state.heading;
        let psi_d = heading.value;
        heading.step(ssa(psi_los - psi_d), self.observer_gain, self.max_rate, h);
        // The depth command: the leg's depth profile one lookahead ahead (a depth set point
        // per leg when the leg is level, as SIMremus100's 2-D ALOS mode flies).
        let z_los = leg.depth_at(e.along + self.steering.lookahead);
        let dz = &mut self.state.depth;
        let z_d = dz.value;
        dz.step(z_los - z_d, self.observer_gain, self.max_depth_rate, h);
        GuidanceOutput {
            psi_d,
            r_d: heading.rate,
            psi_los,
            z_d,
            rpm: leg.rpm,
            errors: e,
            leg: k,
            estimate,
            status: self.state.status,
        }
    }

    /// The steering state on entering leg `k` from leg `k - 1`.
    fn carry_estimate(&mut self, k: usize) {
        match self.on_switch {
            EstimateOnSwitch::Keep => {}
            EstimateOnSwitch::Reset => self.state.steering = SteeringState::default(),
            // The DVL-fed ALOS measures the current's part of the crab angle: what its
            // estimate holds is a residual of the leg flown (the turn's), not a current to
            // carry over, and it starts each leg from zero.
            EstimateOnSwitch::Project if self.steering.law == SteeringLaw::AlosDvl => {
                self.state.steering = SteeringState::default();
            }
            EstimateOnSwitch::Project => {
                // Leg k - 1 observed the current across itself: sin(crab) along its normal
                // (starboard of the leg, (-sin, cos) of its azimuth) replaces that component.
                let (old, new) = (self.legs[k - 1], self.legs[k]);
                let c = &mut self.state.current;
                let across = self.steering.crab(&self.state.steering).sin();
                let seen = -c[0] * old.sin + c[1] * old.cos;
                c[0] += (across - seen) * -old.sin;
                c[1] += (across - seen) * old.cos;
                let next = (-c[0] * new.sin + c[1] * new.cos).clamp(-1.0, 1.0);
                self.state.steering = self.steering.state_for(next.asin());
            }
        }
    }

    /// The mission's metrics so far.
    #[must_use]
    pub fn metrics(&self) -> MissionMetrics {
        MissionMetrics::from_legs(&self.metrics)
    }
}
