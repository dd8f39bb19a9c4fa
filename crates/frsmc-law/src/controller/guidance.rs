//! Version 3's guidance block (module doc of [`super`] gives its layout): a mission's
//! waypoints and every guidance setting, the channels its commands feed and the trims that
//! turn them into the law's coordinates. Written from the simulator's runtime guidance and
//! read back through [`Guidance::new`], which checks it again.

use super::codec::{Load, Reader, Writer};
use super::LoadError;
use crate::guidance::{
    EstimateOnSwitch, Guidance, GuidanceError, GuidanceSpec, Setting, SteeringLaw, SwitchRule, Waypoint, WaypointField,
    MAX_WAYPOINTS,
};
use crate::math::{Elementary, Libm};

const NONE: u32 = u32::MAX;

/// A mission's guidance as the file carries it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceBlock {
    /// The guidance's sample time (s): the host calls the guidance at this period.
    pub sample_time: f64,
    /// The channel fed the heading command.
    pub heading_channel: u32,
    /// The channel fed the depth command, if any.
    pub depth_channel: Option<u32>,
    /// The heading's and the depth's trim (the plant's operating point): a command minus its
    /// trim is the reference the law takes.
    pub heading_trim: f64,
    pub depth_trim: f64,
    /// Whether the guidance sets the propeller (the leg's rpm).
    pub sets_rpm: bool,
    pub spec: GuidanceSpec,
    /// `waypoints[..n_waypoints]` are the mission's.
    pub waypoints: [Waypoint; MAX_WAYPOINTS],
    pub n_waypoints: usize,
}

impl GuidanceBlock {
    /// The block of a built guidance.
    #[must_use]
    pub fn of(g: &Guidance, sample_time: f64, channels: (u32, Option<u32>), trims: (f64, f64), sets_rpm: bool) -> Self {
        let mut waypoints = [Waypoint { north: 0.0, east: 0.0, depth: 0.0, rpm: 0.0 }; MAX_WAYPOINTS];
        let mut n = 0;
        for (slot, w) in waypoints.iter_mut().zip(g.waypoints()) {
            *slot = w;
            n += 1;
        }
        GuidanceBlock {
            sample_time,
            heading_channel: channels.0,
            depth_channel: channels.1,
            heading_trim: trims.0,
            depth_trim: trims.1,
            sets_rpm,
            spec: *g.spec(),
            waypoints,
            n_waypoints: n,
        }
    }

    /// The mission's waypoints.
    #[must_use]
    pub fn waypoints(&self) -> &[Waypoint] {
        &self.waypoints[..self.n_waypoints.min(MAX_WAYPOINTS)]
    }

    /// The runtime guidance, with `E`'s functions (those its updates will use).
    ///
    /// # Errors
    /// [`Guidance::new`]'s (a block read from a file has passed them with [`Libm`]).
    pub fn build<E: Elementary>(&self) -> Result<Guidance, GuidanceError> {
        Guidance::new::<E>(self.waypoints(), &self.spec)
    }
}

pub(crate) fn write_guidance(w: &mut Writer<'_>, g: Option<&GuidanceBlock>) {
    let Some(g) = g else {
        w.u8(0);
        return;
    };
    w.u8(1);
    w.f64(g.sample_time);
    w.u32(g.heading_channel);
    w.u32(g.depth_channel.unwrap_or(NONE));
    w.f64(g.heading_trim);
    w.f64(g.depth_trim);
    w.u8(u8::from(g.sets_rpm));
    let s = &g.spec;
    w.u8(match s.law {
        SteeringLaw::Los => 0,
        SteeringLaw::Ilos => 1,
        SteeringLaw::Alos => 2,
        SteeringLaw::AlosDvl => 3,
    });
    w.f64(s.lookahead);
    w.f64(s.gain);
    w.u8(match s.switching {
        SwitchRule::Circle => 0,
        SwitchRule::NormalPlane => 1,
    });
    for v in [s.acceptance_radius, s.observer_gain, s.max_rate, s.max_depth_rate] {
        w.f64(v);
    }
    w.u8(match s.estimate_on_switch {
        EstimateOnSwitch::Keep => 0,
        EstimateOnSwitch::Reset => 1,
        EstimateOnSwitch::Project => 2,
    });
    w.u8(u8::from(s.adapt_in_band));
    w.f64(s.acquire_band);
    w.f64(s.acquire_time);
    w.index(g.waypoints().len());
    for p in g.waypoints() {
        for v in [p.north, p.east, p.depth, p.rpm] {
            w.f64(v);
        }
    }
}

fn setting_field(s: Setting) -> &'static str {
    match s {
        Setting::Lookahead => "guidance.lookahead",
        Setting::Gain => "guidance.gain",
        Setting::AcceptanceRadius => "guidance.acceptance_radius",
        Setting::ObserverGain => "guidance.observer_gain",
        Setting::MaxRate => "guidance.max_rate",
        Setting::MaxDepthRate => "guidance.max_depth_rate",
        Setting::AcquireBand => "guidance.acquire_band",
        Setting::AcquireTime => "guidance.acquire_time",
    }
}

/// The file's name of a refused guidance, with the waypoint's index or the value's bits.
fn refused(e: GuidanceError) -> LoadError {
    match e {
        GuidanceError::WaypointCount { count } => {
            LoadError::Invalid { field: "guidance.waypoints", value: count as u64 }
        }
        GuidanceError::Waypoint { index, field, .. } => LoadError::Invalid {
            field: match field {
                WaypointField::North => "guidance.waypoints.north",
                WaypointField::East => "guidance.waypoints.east",
                WaypointField::Depth => "guidance.waypoints.depth",
                WaypointField::Rpm => "guidance.waypoints.rpm",
            },
            value: index as u64,
        },
        GuidanceError::LegTooShort { index, .. } => {
            LoadError::Invalid { field: "guidance.waypoints.leg_length", value: index as u64 }
        }
        GuidanceError::Setting { field, value } => {
            LoadError::Invalid { field: setting_field(field), value: value.to_bits() }
        }
    }
}

pub(crate) fn read_guidance(r: &mut Reader<'_>, channels: usize) -> Load<Option<GuidanceBlock>> {
    if !r.flag("guidance")? {
        return Ok(None);
    }
    let sample_time = r.f64()?;
    if !(sample_time.is_finite() && sample_time > 0.0) {
        return Err(LoadError::Invalid { field: "guidance.sample_time", value: sample_time.to_bits() });
    }
    let heading_channel = r.u32()?;
    if heading_channel as usize >= channels {
        return Err(LoadError::Invalid { field: "guidance.heading_channel", value: u64::from(heading_channel) });
    }
    let depth_channel = match r.u32()? {
        NONE => None,
        d if d as usize >= channels || d == heading_channel => {
            return Err(LoadError::Invalid { field: "guidance.depth_channel", value: u64::from(d) })
        }
        d => Some(d),
    };
    let (heading_trim, depth_trim) = (r.f64()?, r.f64()?);
    for (field, v) in [("guidance.heading_trim", heading_trim), ("guidance.depth_trim", depth_trim)] {
        if !v.is_finite() {
            return Err(LoadError::Invalid { field, value: v.to_bits() });
        }
    }
    let sets_rpm = r.flag("guidance.rpm")?;
    let law = match r.u8()? {
        0 => SteeringLaw::Los,
        1 => SteeringLaw::Ilos,
        2 => SteeringLaw::Alos,
        3 => SteeringLaw::AlosDvl,
        v => return Err(LoadError::Invalid { field: "guidance.law", value: u64::from(v) }),
    };
    let (lookahead, gain) = (r.f64()?, r.f64()?);
    let switching = match r.u8()? {
        0 => SwitchRule::Circle,
        1 => SwitchRule::NormalPlane,
        v => return Err(LoadError::Invalid { field: "guidance.switching", value: u64::from(v) }),
    };
    let (acceptance_radius, observer_gain, max_rate, max_depth_rate) = (r.f64()?, r.f64()?, r.f64()?, r.f64()?);
    let estimate_on_switch = match r.u8()? {
        0 => EstimateOnSwitch::Keep,
        1 => EstimateOnSwitch::Reset,
        2 => EstimateOnSwitch::Project,
        v => return Err(LoadError::Invalid { field: "guidance.estimate_on_switch", value: u64::from(v) }),
    };
    let adapt_in_band = r.flag("guidance.adapt_in_band")?;
    let (acquire_band, acquire_time) = (r.f64()?, r.f64()?);
    let n = r.index("guidance.waypoints", MAX_WAYPOINTS)?;
    let mut waypoints = [Waypoint { north: 0.0, east: 0.0, depth: 0.0, rpm: 0.0 }; MAX_WAYPOINTS];
    for p in &mut waypoints[..n] {
        *p = Waypoint { north: r.f64()?, east: r.f64()?, depth: r.f64()?, rpm: r.f64()? };
    }
    let spec = GuidanceSpec {
        law,
        lookahead,
        gain,
        switching,
        acceptance_radius,
        observer_gain,
        max_rate,
        max_depth_rate,
        estimate_on_switch,
        adapt_in_band,
        acquire_band,
        acquire_time,
    };
    let block = GuidanceBlock {
        sample_time,
        heading_channel,
        depth_channel,
        heading_trim,
        depth_trim,
        sets_rpm,
        spec,
        waypoints,
        n_waypoints: n,
    };
    block.build::<Libm>().map_err(refused)?;
    Ok(Some(block))
}
