//! Waypoint guidance: the reference generator of a vehicle's heading and depth channels for a
//! mission of straight legs (Fossen 2021, ch. 12, path following for straight-line paths: the
//! errors eqs. 12.54-12.55 and the switching rule eq. 12.52, the laws eqs. 12.78-12.79, 12.106
//! and 12.108, the smoothing after MSS's LOS observer, eqs. B.46-B.47).
//!
//! What runs at each guidance sample lives in `frsmc-law` (`frsmc_law::guidance`: the legs'
//! table, the track errors, the switching rule, the steering laws, the smoothing, the
//! mission's status), the code that flies; this module is the user-facing part: the
//! configuration's schema and its checks with errors naming the fields ([`config`],
//! [`path`]), the per-leg metrics, an analysis of the run fed from what the runtime returns
//! ([`metrics`]), and the glue of a vehicle run ([`reference`]).
//!
//! Three departures from MSS's `ALOSpsi.m` / `LOSobserver.m`, each measured on the REMUS 100
//! lawnmower (docs/guidance.md): the steering state at a switch ([`EstimateOnSwitch`], default
//! projected, MSS keeps it), adaptation only within the acquisition band (`adapt_in_band`, MSS
//! adapts everywhere) and the smoothing filter's first-order, rate-limited form.
//!
//! [`Guidance::new`] checks a [`GuidanceConfig`] once and builds the runtime; at every sample,
//! [`Guidance::update`] steps it with the platform's elementary functions (those the golden
//! runs were recorded with) and accumulates the per-leg metrics. Nothing is allocated after
//! construction.

pub mod config;
pub mod metrics;
pub mod path;
pub mod reference;

pub use config::{EstimateOnSwitch, GuidanceConfig, GuidanceSettings, SteeringLaw, SwitchRule, WaypointConfig};
pub use frsmc_law::guidance::{
    ssa, GuidanceOutput, LegEnd, MissionStatus, RateLimited, Steering, SteeringState, MAX_WAYPOINTS,
};
pub use metrics::{LegMetrics, MissionMetrics};
pub use path::{Leg, TrackErrors};
pub use reference::{CrabFrom, CrabSource, GuidanceRecord, GuidedChannels, GuidedOutput, GuidedReference};

use frsmc_law::guidance as runtime;
use frsmc_law::Host;

use crate::error::{non_negative, positive, Error, Result};

/// A validated mission guidance: `frsmc-law`'s runtime, and the per-leg metrics of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Guidance {
    runtime: runtime::Guidance,
    metrics_from: f64,
    metrics: Vec<LegMetrics>,
}

impl Guidance {
    /// Checks `cfg` and builds the runtime's legs and the metrics' storage (the one
    /// allocation of the guidance).
    ///
    /// # Errors
    /// [`Error::Invalid`] or [`Error::Shape`] naming the field: `waypoints` (fewer than two,
    /// more than [`MAX_WAYPOINTS`]), `waypoints[i].depth` (negative, NaN or deeper than
    /// `guidance.max_depth`), `waypoints[i]` (equal to the one before, or within the
    /// acceptance radius of it), `guidance.lookahead`, `guidance.acceptance_radius`, ...
    pub fn new(cfg: &GuidanceConfig) -> Result<Self> {
        let g = &cfg.guidance;
        positive("rpm", cfg.rpm)?;
        let lookahead = positive("guidance.lookahead", g.lookahead)?;
        let gain = non_negative("guidance.gain", g.gain)?;
        let radius = positive("guidance.acceptance_radius", g.acceptance_radius)?;
        let observer_gain = positive("guidance.observer_gain", g.observer_gain)?;
        let max_rate = positive("guidance.max_rate", g.max_rate)?;
        let max_depth_rate = positive("guidance.max_depth_rate", g.max_depth_rate)?;
        let acquire_band = match g.acquire_band {
            Some(b) => positive("guidance.acquire_band", b)?,
            None => 0.5 * lookahead,
        };
        let acquire_time = positive("guidance.acquire_time", g.acquire_time)?;
        let metrics_from = non_negative("guidance.metrics_from", g.metrics_from)?;
        let max_depth = g.max_depth.map(|d| non_negative("guidance.max_depth", d)).transpose()?;
        let waypoints = path::waypoints(cfg, max_depth)?;
        let spec = runtime::GuidanceSpec {
            law: g.law,
            lookahead,
            gain,
            switching: g.switching,
            acceptance_radius: radius,
            observer_gain,
            max_rate,
            max_depth_rate,
            estimate_on_switch: g.estimate_on_switch,
            adapt_in_band: g.adapt_in_band,
            acquire_band,
            acquire_time,
        };
        let runtime =
            runtime::Guidance::new::<Host>(&waypoints, &spec).map_err(|e| path::config_error(e, cfg, radius))?;
        let legs = runtime.legs().len();
        let mut metrics = Vec::new();
        metrics
            .try_reserve_exact(legs)
            .map_err(|_| Error::shape("waypoints", "a number of waypoints that fits in memory", legs.to_string()))?;
        metrics.resize(legs, LegMetrics::default());
        Ok(Guidance { runtime, metrics_from, metrics })
    }

    /// The runtime that flies (`frsmc-law`'s).
    #[must_use]
    pub fn runtime(&self) -> &runtime::Guidance {
        &self.runtime
    }

    /// The crab angle the next [`Guidance::update`] reads (rad): atan2(v, u) of the body
    /// velocities over the ground, as a bottom-locked DVL measures them. Only the DVL-fed
    /// ALOS reads it.
    pub fn measure_crab(&mut self, beta: f64) {
        self.runtime.measure_crab(beta);
    }

    /// Whether the steering law reads a measured crab angle.
    #[must_use]
    pub fn reads_crab(&self) -> bool {
        self.runtime.reads_crab()
    }

    /// The depth command's rate over the last sample (m/s).
    #[must_use]
    pub fn depth_rate(&self) -> f64 {
        self.runtime.depth_rate()
    }

    /// The legs.
    #[must_use]
    pub fn legs(&self) -> &[Leg] {
        self.runtime.legs()
    }

    /// The acquisition band (m).
    #[must_use]
    pub fn acquire_band(&self) -> f64 {
        self.runtime.spec().acquire_band
    }

    /// Starts the mission at time `t0` on the first leg with the smoothed commands at the
    /// vehicle's heading `psi` and depth `depth`, so that neither command starts with a step.
    pub fn start(&mut self, t0: f64, psi: f64, depth: f64) {
        self.runtime.start(t0, psi, depth);
        self.metrics.fill(LegMetrics::default());
        if let Some(m) = self.metrics.first_mut() {
            m.started = t0;
        }
    }

    /// One guidance sample at time `t` (s) from the position (north, east, depth) (m); the
    /// states advance over the sample time `h` (s).
    #[inline]
    pub fn update(&mut self, t: f64, north: f64, east: f64, depth: f64, h: f64) -> GuidanceOutput {
        let o = self.runtime.update::<Host>(t, north, east, depth, h);
        self.observe(t, &o);
        o
    }

    /// Counts the sample `o` of time `t` in the legs' metrics.
    #[inline]
    fn observe(&mut self, t: f64, o: &GuidanceOutput) {
        let legs = self.runtime.legs();
        if let Some(end) = o.ended {
            if let (Some(m), Some(leg)) = (self.metrics.get_mut(end.leg), legs.get(end.leg)) {
                m.completed = true;
                m.duration = t - m.started;
                m.progress = m.progress.max(end.errors.along / leg.length);
            }
            if o.leg != end.leg {
                if let Some(m) = self.metrics.get_mut(o.leg) {
                    m.started = t;
                }
            }
        }
        if !o.flown {
            return;
        }
        let (Some(m), Some(leg)) = (self.metrics.get_mut(o.leg), legs.get(o.leg)) else { return };
        let e = o.errors;
        m.duration = t - m.started;
        m.progress = m.progress.max(e.along / leg.length);
        if m.time_to_acquire.is_none() && o.acquired {
            m.time_to_acquire = Some(t - m.started);
        }
        if m.time_to_acquire.is_some() && e.along >= self.metrics_from {
            m.push(e.cross, e.vertical);
        }
    }

    /// The mission's metrics so far.
    #[must_use]
    pub fn metrics(&self) -> MissionMetrics {
        MissionMetrics::from_legs(&self.metrics)
    }
}
