//! The channels of the general form, by kind: an FRSMC loop ([`ChannelConfig`], untagged or
//! `"kind": "frsmc"`, so that every configuration written before kinds existed still reads)
//! or a channel of the conventional baseline autopilot on the vehicle
//! (`"kind": "baseline_depth"` on the stern plane, `"kind": "baseline_heading"` on the
//! rudder; [`BaselineChannelConfig`]), or the zigzag manoeuvre's relay on the heading
//! (`"kind": "zigzag"` on the rudder; [`ZigzagConfig`]).
//!
//! A channel is read through one flat record of every kind's keys ([`RawChannel`]) and then
//! sorted by its `kind`: serde's own tagged enums cannot default a missing tag, and its
//! untagged ones would replace every message about a bad field (and its path) by "did not
//! match any variant".

use std::collections::BTreeMap;

use serde::de::{value::MapDeserializer, Error as _};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::{ChannelConfig, EstimatorConfig, LawConfig, NominalConfig, Reference, SurfaceConfig};
use crate::autopilot::{DepthPidConfig, HeadingSmcConfig};

/// One channel of a [`super::SystemConfig`].
#[derive(Debug, Clone, PartialEq)]
// Unboxed: configurations are read once per run, and the FRSMC variant is the common one.
#[allow(clippy::large_enum_variant)]
pub enum SystemChannel {
    /// An FRSMC loop.
    Frsmc(ChannelConfig),
    /// A channel of the baseline autopilot (vehicle plants only).
    Baseline(BaselineChannelConfig),
    /// The zigzag manoeuvre's rudder (vehicle plants only).
    Zigzag(ZigzagConfig),
}

/// The zigzag manoeuvre's rudder: `+rudder` first, switched to the other side whenever the
/// heading change from the initial heading passes `+check` (rudder positive) or `-check`
/// (rudder negative). The switch is decided at each integration step's grid point from the
/// state there and held over the next step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ZigzagConfig {
    /// Rudder angle (rad), > 0 and within the rudder's travel.
    pub rudder: f64,
    /// Check angle of heading change (rad), > 0.
    pub check: f64,
}

impl From<ChannelConfig> for SystemChannel {
    fn from(c: ChannelConfig) -> Self {
        SystemChannel::Frsmc(c)
    }
}

impl From<BaselineChannelConfig> for SystemChannel {
    fn from(c: BaselineChannelConfig) -> Self {
        SystemChannel::Baseline(c)
    }
}

impl SystemChannel {
    /// The plant input it drives: an FRSMC channel's `input`; the stern plane (1) for the
    /// baseline depth channel, the rudder (0) for the heading channel.
    #[must_use]
    pub fn input(&self) -> usize {
        match self {
            SystemChannel::Frsmc(c) => c.input,
            SystemChannel::Baseline(b) => b.input(),
            SystemChannel::Zigzag(_) => 0,
        }
    }

    /// The FRSMC channel, if it is one, to change.
    pub fn frsmc_mut(&mut self) -> Option<&mut ChannelConfig> {
        match self {
            SystemChannel::Frsmc(c) => Some(c),
            SystemChannel::Baseline(_) | SystemChannel::Zigzag(_) => None,
        }
    }

    /// The FRSMC channel, if it is one.
    #[must_use]
    pub fn frsmc(&self) -> Option<&ChannelConfig> {
        match self {
            SystemChannel::Frsmc(c) => Some(c),
            SystemChannel::Baseline(_) | SystemChannel::Zigzag(_) => None,
        }
    }
}

/// Which baseline autopilot, with its gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BaselineLaw {
    /// The depth autopilot by successive loop closure (stern plane).
    Depth(DepthPidConfig),
    /// The heading autopilot, the integral SMC of Fossen (2021) eq. (16.479) (rudder).
    Heading(HeadingSmcConfig),
}

/// A channel of the baseline autopilot: sampled every `sample_time`, its command held in
/// between, driving the fin of its kind from the vehicle's absolute state.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineChannelConfig {
    /// The autopilot and its gains (the published ones for the keys left out).
    pub law: BaselineLaw,
    /// The set point, absolute: depth (m, positive down) or heading (rad).
    pub setpoint: f64,
    /// Sample time T (s), a whole multiple of `solver.dt`.
    pub sample_time: f64,
    /// What it reads the vehicle through: `None`, the plant's states themselves (as the
    /// reference implementation does).
    pub estimation: Option<BaselineEstimation>,
}

/// A baseline channel's instruments and estimator, on a linear block of the vehicle (the
/// filter's design model, as an FRSMC channel's `nominal`): its law reads each state of the
/// block from the estimate, and the states it reads outside the block from the plant.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineEstimation {
    /// The block's states (plant indices), in its model's order.
    pub states: Vec<usize>,
    /// The block's model about the trim (`c` is its output row, checked like an FRSMC
    /// channel's; the filter does not read it).
    pub nominal: NominalConfig,
    /// The instruments and the estimator.
    pub estimator: EstimatorConfig,
}

impl BaselineChannelConfig {
    /// The plant input it drives.
    #[must_use]
    pub fn input(&self) -> usize {
        match self.law {
            BaselineLaw::Depth(_) => 1,
            BaselineLaw::Heading(_) => 0,
        }
    }
}

/// The `kind` tag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Kind {
    Frsmc,
    BaselineDepth,
    BaselineHeading,
    Zigzag,
}

fn default_sample_time() -> f64 {
    0.02
}

/// Every key of every kind (the FRSMC ones as in [`ChannelConfig`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawChannel {
    #[serde(default)]
    kind: Option<Kind>,
    input: Option<usize>,
    states: Option<Vec<usize>>,
    nominal: Option<NominalConfig>,
    surface: Option<SurfaceConfig>,
    law: Option<LawConfig>,
    reference: Option<Reference>,
    gains: Option<BTreeMap<String, f64>>,
    estimator: Option<EstimatorConfig>,
    setpoint: Option<f64>,
    sample_time: Option<f64>,
    rudder: Option<f64>,
    check: Option<f64>,
}

fn required<T, E: serde::de::Error>(v: Option<T>, name: &'static str) -> Result<T, E> {
    v.ok_or_else(|| E::missing_field(name))
}

/// The gains of one autopilot from the `gains` table, the published values for the rest.
fn gains<'de, T: Deserialize<'de>, E: serde::de::Error>(map: Option<BTreeMap<String, f64>>) -> Result<T, E> {
    let de = MapDeserializer::<_, serde::de::value::Error>::new(map.unwrap_or_default().into_iter());
    T::deserialize(de).map_err(|e| E::custom(format!("gains: {e}")))
}

impl<'de> Deserialize<'de> for SystemChannel {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let r = RawChannel::deserialize(d)?;
        match r.kind.unwrap_or(Kind::Frsmc) {
            Kind::Frsmc => {
                let foreign = [
                    ("gains", r.gains.is_some()),
                    ("estimator", r.estimator.is_some()),
                    ("setpoint", r.setpoint.is_some()),
                    ("sample_time", r.sample_time.is_some()),
                    ("rudder", r.rudder.is_some()),
                    ("check", r.check.is_some()),
                ];
                if let Some((key, _)) = foreign.iter().find(|(_, given)| *given) {
                    let owner = if matches!(*key, "rudder" | "check") { "zigzag" } else { "baseline" };
                    return Err(D::Error::custom(format!(
                        "`{key}` is a key of a {owner} channel (kind = {}); an FRSMC channel has its sample time \
                         in law.sample_time and its set point in reference",
                        if owner == "zigzag" { "\"zigzag\"" } else { "\"baseline_depth\" or \"baseline_heading\"" }
                    )));
                }
                Ok(SystemChannel::Frsmc(ChannelConfig {
                    input: required(r.input, "input")?,
                    states: required(r.states, "states")?,
                    nominal: required(r.nominal, "nominal")?,
                    surface: required(r.surface, "surface")?,
                    law: required(r.law, "law")?,
                    reference: required(r.reference, "reference")?,
                }))
            }
            Kind::Zigzag => {
                let foreign = [
                    ("input", r.input.is_some()),
                    ("states", r.states.is_some()),
                    ("nominal", r.nominal.is_some()),
                    ("surface", r.surface.is_some()),
                    ("law", r.law.is_some()),
                    ("reference", r.reference.is_some()),
                    ("gains", r.gains.is_some()),
                    ("setpoint", r.setpoint.is_some()),
                    ("sample_time", r.sample_time.is_some()),
                ];
                if let Some((key, _)) = foreign.iter().find(|(_, given)| *given) {
                    return Err(D::Error::custom(format!(
                        "`{key}` is not a key of a zigzag channel, which has rudder and check (it drives the \
                         rudder at every step)"
                    )));
                }
                Ok(SystemChannel::Zigzag(ZigzagConfig {
                    rudder: required(r.rudder, "rudder")?,
                    check: required(r.check, "check")?,
                }))
            }
            kind => {
                let foreign = [
                    ("rudder", r.rudder.is_some()),
                    ("check", r.check.is_some()),
                    ("input", r.input.is_some()),
                    ("surface", r.surface.is_some()),
                    ("law", r.law.is_some()),
                    ("reference", r.reference.is_some()),
                ];
                if let Some((key, _)) = foreign.iter().find(|(_, given)| *given) {
                    return Err(D::Error::custom(format!(
                        "`{key}` is a key of an FRSMC channel; a baseline channel has gains, setpoint, \
                         sample_time and, to read instruments, states, nominal and estimator (its fin is \
                         given by its kind)"
                    )));
                }
                let estimation = match (r.states, r.nominal, r.estimator) {
                    (None, None, None) => None,
                    (Some(states), Some(nominal), Some(estimator)) => {
                        Some(BaselineEstimation { states, nominal, estimator })
                    }
                    (states, nominal, _) => {
                        let missing = if states.is_none() {
                            "states"
                        } else if nominal.is_none() {
                            "nominal"
                        } else {
                            "estimator"
                        };
                        return Err(D::Error::custom(format!(
                            "a baseline channel reads instruments with states, nominal and estimator together: \
                             `{missing}` is missing"
                        )));
                    }
                };
                let law = if kind == Kind::BaselineDepth {
                    BaselineLaw::Depth(gains(r.gains)?)
                } else {
                    BaselineLaw::Heading(gains(r.gains)?)
                };
                Ok(SystemChannel::Baseline(BaselineChannelConfig {
                    law,
                    setpoint: required(r.setpoint, "setpoint")?,
                    sample_time: r.sample_time.unwrap_or_else(default_sample_time),
                    estimation,
                }))
            }
        }
    }
}

#[derive(Serialize)]
#[serde(untagged)]
enum GainsRef<'a> {
    Depth(&'a DepthPidConfig),
    Heading(&'a HeadingSmcConfig),
}

#[derive(Serialize)]
struct BaselineWire<'a> {
    kind: Kind,
    gains: GainsRef<'a>,
    setpoint: f64,
    sample_time: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    states: Option<&'a [usize]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    nominal: Option<&'a NominalConfig>,
    #[serde(skip_serializing_if = "Option::is_none")]
    estimator: Option<&'a EstimatorConfig>,
}

#[derive(Serialize)]
struct ZigzagWire {
    kind: Kind,
    rudder: f64,
    check: f64,
}

impl Serialize for SystemChannel {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            SystemChannel::Frsmc(c) => c.serialize(s),
            SystemChannel::Baseline(b) => {
                let (kind, gains) = match &b.law {
                    BaselineLaw::Depth(g) => (Kind::BaselineDepth, GainsRef::Depth(g)),
                    BaselineLaw::Heading(g) => (Kind::BaselineHeading, GainsRef::Heading(g)),
                };
                let e = b.estimation.as_ref();
                BaselineWire {
                    kind,
                    gains,
                    setpoint: b.setpoint,
                    sample_time: b.sample_time,
                    states: e.map(|e| e.states.as_slice()),
                    nominal: e.map(|e| &e.nominal),
                    estimator: e.map(|e| &e.estimator),
                }
                .serialize(s)
            }
            SystemChannel::Zigzag(z) => {
                ZigzagWire { kind: Kind::Zigzag, rudder: z.rudder, check: z.check }.serialize(s)
            }
        }
    }
}
