//! Waypoint guidance as it runs on the vehicle at each guidance sample: the reference
//! generator of the heading and depth channels for a mission of straight legs (Fossen 2021,
//! ch. 12, path following for straight-line paths: the errors eqs. 12.54-12.55 and the
//! switching rule eq. 12.52 in [`path`], the laws eqs. 12.78-12.79, 12.106 and 12.108 in
//! [`steering`], the smoothing (MSS's LOS observer, eqs. B.46-B.47) in [`smoothing`]).
//!
//! [`Guidance::new`] checks the waypoints and the settings once and builds the legs in a
//! fixed-size table (at most [`MAX_WAYPOINTS`] waypoints, no heap); at every sample,
//! [`Guidance::update`] takes the vehicle's position and returns the smoothed heading and depth
//! commands, the leg's propeller command, the track errors and the mission's status. The
//! simulator (`frsmc-core`) builds this same guidance and steps it, and keeps only what is an
//! analysis of the run (the per-leg metrics, fed from [`GuidanceOutput`]) and the recording.
//!
//! Non-finite input: a sample whose position (or sample time, or, for the DVL-fed ALOS, the
//! measured crab angle) is not finite leaves the state untouched and returns the held
//! commands with [`GuidanceOutput::held`] set: a dropped navigation fix does not poison the
//! steering law's state.

pub mod path;
pub mod smoothing;
pub mod steering;

pub use path::{Leg, Path, SwitchRule, TrackErrors, Waypoint, MAX_LEGS, MAX_WAYPOINTS};
pub use smoothing::{ssa, RateLimited};
pub use steering::{EstimateOnSwitch, Steering, SteeringLaw, SteeringState};

use crate::math::Elementary;

/// Where a mission stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MissionStatus {
    /// Flying a leg.
    #[default]
    Running,
    /// The last waypoint was reached.
    Completed,
    /// The active leg was not acquired within the acquisition time: the mission cannot be
    /// completed as planned.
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

/// A waypoint's field, for errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaypointField {
    /// North (m).
    North,
    /// East (m).
    East,
    /// Depth (m).
    Depth,
    /// The leg's propeller command (rpm).
    Rpm,
}

impl WaypointField {
    /// The field's name (`waypoints[i].<name>`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            WaypointField::North => "north",
            WaypointField::East => "east",
            WaypointField::Depth => "depth",
            WaypointField::Rpm => "rpm",
        }
    }
}

/// A setting of [`GuidanceSpec`], for errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Setting {
    /// `lookahead`, > 0.
    Lookahead,
    /// `gain`, >= 0.
    Gain,
    /// `acceptance_radius`, > 0.
    AcceptanceRadius,
    /// `observer_gain`, > 0.
    ObserverGain,
    /// `max_rate`, > 0.
    MaxRate,
    /// `max_depth_rate`, > 0.
    MaxDepthRate,
    /// `acquire_band`, > 0.
    AcquireBand,
    /// `acquire_time`, > 0.
    AcquireTime,
}

impl Setting {
    /// The setting's name (`guidance.<name>`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Setting::Lookahead => "lookahead",
            Setting::Gain => "gain",
            Setting::AcceptanceRadius => "acceptance_radius",
            Setting::ObserverGain => "observer_gain",
            Setting::MaxRate => "max_rate",
            Setting::MaxDepthRate => "max_depth_rate",
            Setting::AcquireBand => "acquire_band",
            Setting::AcquireTime => "acquire_time",
        }
    }
}

/// Why a guidance cannot be built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GuidanceError {
    /// Fewer than two waypoints, or more than [`MAX_WAYPOINTS`].
    WaypointCount {
        /// The number given.
        count: usize,
    },
    /// A waypoint's field not finite, or out of range (a negative depth, an rpm not > 0).
    Waypoint {
        /// Which waypoint.
        index: usize,
        /// Which field.
        field: WaypointField,
        /// Its value.
        value: f64,
    },
    /// Waypoint `index` is horizontally `length` (m) from the one before: not more than the
    /// acceptance radius (0: equal to it, or straight below or above it).
    LegTooShort {
        /// Which waypoint.
        index: usize,
        /// Its horizontal distance from the one before (m).
        length: f64,
    },
    /// A setting not finite, or out of range.
    Setting {
        /// Which setting.
        field: Setting,
        /// Its value.
        value: f64,
    },
}

/// The guidance's settings (the `[guidance]` table of a mission, checked by
/// [`Guidance::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceSpec {
    /// The steering law.
    pub law: SteeringLaw,
    /// Lookahead distance Delta (m), > 0; also the vertical plane's.
    pub lookahead: f64,
    /// ILOS's kappa or ALOS's adaptation gain gamma, >= 0.
    pub gain: f64,
    /// The switching rule.
    pub switching: SwitchRule,
    /// The acceptance radius (or the normal plane's distance before the next waypoint) (m).
    pub acceptance_radius: f64,
    /// Gain of the smoothing filters (1/s), > 0.
    pub observer_gain: f64,
    /// The smoothed heading command's rate limit (rad/s), > 0.
    pub max_rate: f64,
    /// The smoothed depth command's rate limit (m/s), > 0.
    pub max_depth_rate: f64,
    /// The steering state at a waypoint switch.
    pub estimate_on_switch: EstimateOnSwitch,
    /// Whether the steering state adapts only within the acquisition band.
    pub adapt_in_band: bool,
    /// A leg is acquired once |cross-track error| falls to this (m), > 0.
    pub acquire_band: f64,
    /// A leg not acquired this long after it starts ends the mission (s), > 0.
    pub acquire_time: f64,
}

/// The leg that ended at a sample, with its track errors there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegEnd {
    /// Which leg.
    pub leg: usize,
    /// The track errors on it at the switch.
    pub errors: TrackErrors,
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
    /// The leg that ended at this sample (the previous one on a switch, the last one at
    /// completion).
    pub ended: Option<LegEnd>,
    /// Whether the active leg was flown at this sample (the mission was running after the
    /// switch): what a leg's statistics count.
    pub flown: bool,
    /// Whether the active leg has been acquired (|cross-track error| within the band).
    pub acquired: bool,
    /// The sample was not taken (non-finite input): the commands are held, the state is
    /// untouched.
    pub held: bool,
}

/// The state the guidance carries between samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct State {
    leg: usize,
    /// When the active leg started (s).
    leg_started: f64,
    acquired: bool,
    steering: SteeringState,
    heading: RateLimited,
    depth: RateLimited,
    status: MissionStatus,
    /// The current the estimate implies over the speed, (north, east): the sine of the crab
    /// angle across each leg flown ([`EstimateOnSwitch::Project`]).
    current: [f64; 2],
    /// The crab angle measured (rad), read by the DVL-fed ALOS ([`Guidance::measure_crab`]).
    measured_crab: f64,
    /// The last sample's steering heading and track errors (what a held sample returns).
    psi_los: f64,
    errors: TrackErrors,
}

/// A checked mission guidance with its state.
#[derive(Debug, Clone, PartialEq)]
pub struct Guidance {
    path: Path,
    steering: Steering,
    spec: GuidanceSpec,
    state: State,
}

fn positive(field: Setting, value: f64) -> Result<f64, GuidanceError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(GuidanceError::Setting { field, value })
    }
}

impl Guidance {
    /// Checks the settings and the waypoints and builds the legs (with `E`'s `atan2` and
    /// `hypot`: the same `E` as [`Guidance::update`]'s).
    ///
    /// # Errors
    /// [`GuidanceError::Setting`] for a setting not finite or out of range (in the order of
    /// [`GuidanceSpec`]'s fields), then [`Path::new`]'s.
    pub fn new<E: Elementary>(waypoints: &[Waypoint], spec: &GuidanceSpec) -> Result<Self, GuidanceError> {
        positive(Setting::Lookahead, spec.lookahead)?;
        if !(spec.gain.is_finite() && spec.gain >= 0.0) {
            return Err(GuidanceError::Setting { field: Setting::Gain, value: spec.gain });
        }
        positive(Setting::AcceptanceRadius, spec.acceptance_radius)?;
        positive(Setting::ObserverGain, spec.observer_gain)?;
        positive(Setting::MaxRate, spec.max_rate)?;
        positive(Setting::MaxDepthRate, spec.max_depth_rate)?;
        positive(Setting::AcquireBand, spec.acquire_band)?;
        positive(Setting::AcquireTime, spec.acquire_time)?;
        let path = Path::new::<E>(waypoints, spec.acceptance_radius)?;
        Ok(Guidance {
            path,
            steering: Steering { law: spec.law, lookahead: spec.lookahead, gain: spec.gain },
            spec: *spec,
            state: State::default(),
        })
    }

    /// The legs.
    #[inline]
    #[must_use]
    pub fn legs(&self) -> &[Leg] {
        self.path.legs()
    }

    /// The waypoints the legs were built from (the last one with the last leg's rpm, which no
    /// leg flies): what the controller file carries, rebuilt by [`Guidance::new`] to the same
    /// legs.
    pub fn waypoints(&self) -> impl Iterator<Item = Waypoint> + '_ {
        let legs = self.path.legs();
        let start = |l: &Leg| Waypoint { north: l.start[0], east: l.start[1], depth: l.depth[0], rpm: l.rpm };
        let end = |l: &Leg| Waypoint { north: l.end[0], east: l.end[1], depth: l.depth[1], rpm: l.rpm };
        legs.iter().map(start).chain(legs.last().map(end))
    }

    /// The settings.
    #[must_use]
    pub fn spec(&self) -> &GuidanceSpec {
        &self.spec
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

    /// The active leg.
    #[must_use]
    pub fn leg(&self) -> usize {
        self.state.leg
    }

    /// The mission's status.
    #[must_use]
    pub fn status(&self) -> MissionStatus {
        self.state.status
    }

    /// Starts the mission at time `t0` on the first leg with the smoothed commands at the
    /// vehicle's heading `psi` and depth `depth`, so that neither command starts with a step.
    pub fn start(&mut self, t0: f64, psi: f64, depth: f64) {
        self.state = State {
            leg_started: t0,
            heading: RateLimited { value: psi, rate: 0.0 },
            depth: RateLimited { value: depth, rate: 0.0 },
            psi_los: psi,
            ..State::default()
        };
    }

    /// One guidance sample at time `t` (s) from the position (north, east, depth) (m); the
    /// states advance over the sample time `h` (s).
    #[inline]
    pub fn update<E: Elementary>(&mut self, t: f64, north: f64, east: f64, depth: f64, h: f64) -> GuidanceOutput {
        let crab_ok = !self.reads_crab() || self.state.measured_crab.is_finite();
        if !(north.is_finite() && east.is_finite() && depth.is_finite() && h.is_finite() && h >= 0.0 && crab_ok) {
            return self.held();
        }
        let last = self.path.len().saturating_sub(1);
        let mut k = self.state.leg;
        let mut e = self.path.leg(k).errors(north, east, depth);
        let mut ended = None;
        if self.state.status == MissionStatus::Running
            && self.path.leg(k).reached(self.spec.switching, self.spec.acceptance_radius, north, east, e.along)
        {
            ended = Some(LegEnd { leg: k, errors: e });
            if k == last {
                self.state.status = MissionStatus::Completed;
            } else {
                k += 1;
                self.state.leg = k;
                self.state.leg_started = t;
                self.state.acquired = false;
                self.carry_estimate::<E>(k);
                e = self.path.leg(k).errors(north, east, depth);
            }
        }
        let leg = self.path.leg(k);
        let flown = self.state.status == MissionStatus::Running;
        let band = self.spec.acquire_band;
        if flown {
            if !self.state.acquired && e.cross.abs() <= band {
                self.state.acquired = true;
            } else if !self.state.acquired && t - self.state.leg_started > self.spec.acquire_time {
                self.state.status = MissionStatus::NotAcquired;
            }
        }
        let estimate = self.state.steering.estimate;
        let adapt = !self.spec.adapt_in_band || e.cross.abs() <= band;
        let beta_m = self.state.measured_crab;
        let psi_los = ssa(leg.azimuth + self.steering.step::<E>(&mut self.state.steering, e.cross, h, adapt, beta_m));
        // The commands of this sample are the filters' values before they advance.
        let heading = &mut self.state.heading;
        let psi_d = heading.value;
        heading.step(ssa(psi_los - psi_d), self.spec.observer_gain, self.spec.max_rate, h);
        let r_d = heading.rate;
        // The depth command: the leg's depth profile one lookahead ahead (a depth set point
        // per leg when the leg is level, as SIMremus100's 2-D ALOS mode flies).
        let z_los = leg.depth_at(e.along + self.steering.lookahead);
        let dz = &mut self.state.depth;
        let z_d = dz.value;
        dz.step(z_los - z_d, self.spec.observer_gain, self.spec.max_depth_rate, h);
        self.state.psi_los = psi_los;
        self.state.errors = e;
        GuidanceOutput {
            psi_d,
            r_d,
            psi_los,
            z_d,
            rpm: leg.rpm,
            errors: e,
            leg: k,
            estimate,
            status: self.state.status,
            ended,
            flown,
            acquired: self.state.acquired,
            held: false,
        }
    }

    /// The output of a sample not taken: the filters' values, the last errors.
    fn held(&self) -> GuidanceOutput {
        let s = &self.state;
        GuidanceOutput {
            psi_d: s.heading.value,
            r_d: 0.0,
            psi_los: s.psi_los,
            z_d: s.depth.value,
            rpm: self.path.leg(s.leg).rpm,
            errors: s.errors,
            leg: s.leg,
            estimate: s.steering.estimate,
            status: s.status,
            ended: None,
            flown: false,
            acquired: s.acquired,
            held: true,
        }
    }

    /// The steering state on entering leg `k` from leg `k - 1`.
    fn carry_estimate<E: Elementary>(&mut self, k: usize) {
        match self.spec.estimate_on_switch {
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
                let (old, new) = (self.path.leg(k.saturating_sub(1)), self.path.leg(k));
                let c = &mut self.state.current;
                let across = E::sin(self.steering.crab::<E>(&self.state.steering));
                let seen = -c[0] * old.sin + c[1] * old.cos;
                c[0] += (across - seen) * -old.sin;
                c[1] += (across - seen) * old.cos;
                let next = (-c[0] * new.sin + c[1] * new.cos).clamp(-1.0, 1.0);
                self.state.steering = self.steering.state_for::<E>(E::asin(next));
            }
        }
    }
}
