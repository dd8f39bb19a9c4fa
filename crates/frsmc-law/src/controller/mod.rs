//! The controller file: every number the vehicle's computer needs to run a designed
//! autopilot's digital law, in a compact little-endian binary with a version and a checksum.
//!
//! Layout (all integers and floats little-endian; f64 as IEEE 754 binary64 bits):
//!
//! | bytes | field |
//! |---|---|
//! | 8 | magic `FRSMCLAW` |
//! | 4 | u32 format version ([`VERSION`]) |
//! | 4 | u32 payload length L |
//! | L | payload |
//! | 4 | u32 CRC-32 (IEEE) of everything before it |
//!
//! The payload: f64 sample time T; u32 states per channel (NC: 3, or 4 for the diving block
//! with heave, one size per file, [`AnyController`]); u32 channels (1 to
//! [`MAX_CHANNELS`]); then per channel: u32 plant input, NC x u32 measured state indices,
//! NC x f64 trim state, f64 trim command; the surface (NC x f64 g, NC x f64 c, f64 g^T c,
//! f64 lambda, u8 0 integral (eq. 5) / 1 classic (eq. 4), NC x f64 x0); NC x f64 `A_o^T g`,
//! f64 `1 / (g^T b)`; the switching function (u8 0 sign, 1 saturation; f64 1/Phi); the gain
//! (u8 0 fixed + f64 k; 1 bound + NC x f64 alpha + f64 offset; 2 fuzzy + f64 k0, k_min,
//! k_max, dead_zone + the tuner); the timing (u8 1 held, 2 digital + NC x f64
//! `(Phi - I)^T g`, f64 `1 / (g^T Gamma)`, f64 T); the anti-windup (u8 0 none, 1
//! conditional, 2 back-calculation + f64 gain; its direction `-lambda / g^T b` is derived by
//! `FrsmcLaw::new`, not carried); the
//! limits (u8 flag + f64 max |u|; u8 flag + f64 max_rate x h, x h/2, x T); u8 the one-sample
//! computational delay; the reference model (u8 flag + f64 value, initial, time, omega^3,
//! (2 zeta + 1) omega^2, (2 zeta + 1) omega, max rate, max acceleration, dt; inf for no
//! limit); then version 2's blocks: the speed schedule (u8 flag; u32 the plant state the
//! host reads the speed from, f64 its offset, u32 m grid points, m x f64 speeds, m
//! coefficient sets, m - 1 sets of each interval's exponents (NaN: linear); a set is NC x f64
//! g, f64 lambda, NC x f64 `(Phi - I)^T g`, f64 `1 / (g^T Gamma)`), and the estimator (u8 0
//! none: the law reads the measured states, 1 the latest readings held, 2 Kalman, 3
//! complementary; then u32 m instruments, m x u32 the measured state each reads, NC x f64
//! the initial estimate, u32 P samples of the arrival pattern, P x u16 the instruments due at
//! each (bit i: instrument i); Kalman: NC x NC f64 Phi row by row, NC x f64 Gamma, NC x NC Q_d,
//! m x NC measurement rows, m x f64 variances, NC x NC P0, u8 steady + (steady) u32 arrivals
//! and one NC x f64 gain each, in order of sample and instrument, then u8 a disturbance state
//! flag and, when set, NC x f64 g_d, m x f64 c_d, NC x f64 Q_xd, f64 Q_dd, NC x f64 P0_xd,
//! f64 P0_dd and (steady) one f64 d gain per arrival; complementary: Phi, Gamma,
//! m x (u32 state, f64 blending factor)). A tuner: for G, DG and DK each u32 n, 2 x f64 universe, n x 3 x f64 triangles;
//! then u8 rules row by row (n_G x n_DG), u8 defuzzifier (0 centre average, 1 centroid), f64
//! sigma scale, dsigma scale, dk scale.
//!
//! After the channels, version 3's guidance block (a mission's waypoint guidance,
//! [`GuidanceBlock`]): u8 0 absent, 1 present; then f64 the guidance's sample time (s, the
//! period the host calls it at); u32 the channel fed the heading command; u32 the channel fed
//! the depth command (`u32::MAX`: none); f64 the heading's trim and f64 the depth's (the
//! plant's operating point: a command minus its trim is the reference a step takes); u8 the
//! guidance sets the propeller (the leg's rpm); u8 the steering law (0 LOS, 1 ILOS, 2 ALOS,
//! 3 DVL-fed ALOS); f64 lookahead Delta (m); f64 gain (ILOS kappa, ALOS gamma); u8 the
//! switching rule (0 circle of acceptance, 1 normal plane); f64 acceptance radius (m), f64
//! observer gain (1/s), f64 max heading rate (rad/s), f64 max depth rate (m/s); u8 the
//! steering state at a switch (0 keep, 1 reset, 2 project); u8 adapt only in the band; f64
//! acquisition band (m), f64 acquisition time (s); u32 n waypoints (2 to
//! [`crate::guidance::MAX_WAYPOINTS`]), n x (f64 north, east, depth (m), rpm of the leg from
//! it). The reader rebuilds the legs with `Guidance::new`, which checks them again.
//!
//! A flag is a u8 0 or 1, and an absent option's f64 is written as 0.

mod blocks;
mod codec;
mod guidance;
mod runtime;

use core::fmt;

use nalgebra::SVector;

pub use blocks::EstimatorSpec;
use codec::{Load, Reader, Writer};
pub use guidance::GuidanceBlock;
pub use runtime::{Inputs, Runtime, StepError, Stepped};

use crate::crc32::crc32;
use crate::law::{DigitalLaw, FrsmcLaw, Gain, LawParts, Timing, Windup};
use crate::limits::{Limits, RateSteps};
use crate::reference_model::ReferenceModel;
use crate::surface::Surface;
use crate::switching::SwitchFn;
use crate::tuner::{Defuzzifier, FuzzyTuner, TunerSpec, TunerTable, MAX_SETS};

/// The file's first bytes.
pub const MAGIC: [u8; 8] = *b"FRSMCLAW";
/// The format version this build reads and writes.
pub const VERSION: u32 = 3;
/// Most channels in one controller.
pub const MAX_CHANNELS: usize = 4;
/// Fewest and most states per channel [`AnyController`] reads: the vehicles' steering and
/// diving blocks, (v, r, psi) and (q, theta, z), and the diving block with heave
/// (w, q, theta, z), beside which a 3-state channel is padded to 4 as the simulator pads it.
pub const MIN_STATES_PER_CHANNEL: usize = 3;
/// See [`MIN_STATES_PER_CHANNEL`].
pub const MAX_STATES_PER_CHANNEL: usize = 4;
/// The largest file (4 channels of 4 states with full tuners, the largest steady Kalman
/// filters and schedules stay below it).
pub const MAX_FILE_BYTES: usize = 64 * 1024;
const HEADER: usize = 16;

/// A reference model's parameters as a channel's set points are shaped (eq. 12.12 of Fossen
/// 2021): the model itself and where it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSpec {
    pub model: ReferenceModel,
    pub initial: f64,
    /// When the set point is applied (s).
    pub time: f64,
    /// The model's integration step (s).
    pub dt: f64,
}

/// One channel of a controller: its law and where it sits on the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelSpec<const NC: usize> {
    /// A sampled law (held or digital) on the integral surface of eq. (5).
    pub law: FrsmcLaw<NC>,
    pub limits: Limits,
    /// The u computed at kT goes out at (k+1)T.
    pub delay: bool,
    /// The plant input it drives.
    pub input: u32,
    /// The vehicle states it measures, in the law's order.
    pub states: [u32; NC],
    /// The trim the law's deviations are taken about: the measured states' and the
    /// command's (absolute = deviation + trim).
    pub x_trim: SVector<f64, NC>,
    pub u_trim: f64,
    pub reference: Option<ReferenceSpec>,
    /// The estimator between the instruments and the law (None: the law reads the measured
    /// states themselves).
    pub estimator: Option<EstimatorSpec<NC>>,
}

impl<const NC: usize> ChannelSpec<NC> {
    /// The quantities a step gives this channel: its instruments' readings, or its NC measured
    /// states without an estimator.
    #[must_use]
    pub fn quantities(&self) -> usize {
        self.estimator.as_ref().map_or(NC, |e| e.estimator.instruments())
    }
}

/// A whole controller: T and its channels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller<const NC: usize> {
    pub sample_time: f64,
    pub n_channels: usize,
    /// `channels[..n_channels]` are used.
    pub channels: [ChannelSpec<NC>; MAX_CHANNELS],
    /// The mission's guidance generating the heading and depth references, if any.
    pub guidance: Option<GuidanceBlock>,
}

/// A controller of any channel size a file carries (its payload's NC, one per file: every
/// channel of a controller measures as many states, as every channel of a simulation does).
/// Each size is its own monomorphised [`Controller`], so a 3-state file runs the very code it
/// ran before 4-state files existed.
#[derive(Debug, Clone, Copy, PartialEq)]
// The reader's value, moved at once into a runtime of its own size (no heap in this crate to
// box the larger variant in).
#[allow(clippy::large_enum_variant)]
pub enum AnyController {
    /// Channels of 3 states (the steering and the paper's diving block).
    States3(Controller<3>),
    /// Channels of 4 states (the diving block with heave; a 3-state channel beside it padded
    /// with a zero surface coefficient and a zero row and column of its model).
    States4(Controller<4>),
}

impl AnyController {
    /// Reads a file of [`MIN_STATES_PER_CHANNEL`] to [`MAX_STATES_PER_CHANNEL`] states per
    /// channel, as [`Controller::read`] reads one of its own size.
    ///
    /// # Errors
    /// [`LoadError`], naming what is wrong; another size is [`LoadError::StatesPerChannel`].
    pub fn read(bytes: &[u8]) -> Result<Self, LoadError> {
        match Controller::<3>::read(bytes) {
            Ok(c) => Ok(AnyController::States3(c)),
            Err(LoadError::StatesPerChannel { found: 4, .. }) => {
                Controller::<4>::read(bytes).map(AnyController::States4)
            }
            #[allow(clippy::cast_possible_truncation)]
            Err(LoadError::StatesPerChannel { found, .. }) => Err(LoadError::StatesPerChannel {
                found,
                min: MIN_STATES_PER_CHANNEL as u32,
                max: MAX_STATES_PER_CHANNEL as u32,
            }),
            Err(e) => Err(e),
        }
    }

    /// The states each channel measures.
    #[must_use]
    pub fn states_per_channel(&self) -> usize {
        match self {
            AnyController::States3(_) => 3,
            AnyController::States4(_) => 4,
        }
    }

    /// The sample time T (s).
    #[must_use]
    pub fn sample_time(&self) -> f64 {
        match self {
            AnyController::States3(c) => c.sample_time,
            AnyController::States4(c) => c.sample_time,
        }
    }

    /// The mission's guidance, if the file carries one.
    #[must_use]
    pub fn guidance(&self) -> Option<&GuidanceBlock> {
        match self {
            AnyController::States3(c) => c.guidance.as_ref(),
            AnyController::States4(c) => c.guidance.as_ref(),
        }
    }
}

/// Why bytes are not a controller, naming what is wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadError {
    /// Fewer bytes than the header or the payload it announces.
    Truncated { len: usize, need: usize },
    /// The first bytes are not [`MAGIC`].
    Magic,
    /// Another format version.
    Version { found: u32, expected: u32 },
    /// The stored checksum differs from the contents'.
    Checksum { stored: u32, computed: u32 },
    /// A field's value cannot be (named, with the value as read).
    Invalid { field: &'static str, value: u64 },
    /// Another channel size than the reader's (`min` to `max` states per channel).
    StatesPerChannel { found: u32, min: u32, max: u32 },
    /// Bytes left after the payload's last field.
    Trailing { extra: usize },
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            LoadError::Truncated { len, need } => {
                write!(f, "the controller file is truncated: {len} bytes, at least {need} needed")
            }
            LoadError::Magic => write!(f, "not a controller file: it does not start with FRSMCLAW"),
            LoadError::Version { found, expected } => {
                write!(f, "the controller file is format version {found}; this runtime reads version {expected}")
            }
            LoadError::Checksum { stored, computed } => write!(
                f,
                "the controller file is corrupted: its checksum is {stored:08x}, its contents give {computed:08x}"
            ),
            LoadError::Invalid { field, value } => {
                write!(f, "the controller file's {field} = {value} is not usable")
            }
            LoadError::StatesPerChannel { found, min, max } if min == max => {
                write!(f, "the controller file's channels measure {found} states; this reader is built for {min}")
            }
            LoadError::StatesPerChannel { found, min, max } => write!(
                f,
                "the controller file's channels measure {found} states; this runtime reads channels of {min} to {max}"
            ),
            LoadError::Trailing { extra } => write!(f, "the controller file has {extra} bytes past its last field"),
        }
    }
}

/// The buffer given to [`Controller::write`] is too small (`need` bytes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BufferTooSmall {
    pub need: usize,
}

fn write_table(w: &mut Writer<'_>, t: &TunerTable) {
    #[allow(clippy::cast_possible_truncation)]
    w.u32(t.n as u32);
    w.f64(t.universe[0]);
    w.f64(t.universe[1]);
    for s in t.sets.iter().take(t.n) {
        for v in s {
            w.f64(*v);
        }
    }
}

fn write_tuner(w: &mut Writer<'_>, t: &FuzzyTuner) {
    let s = t.spec();
    write_table(w, &s.g);
    write_table(w, &s.dg);
    write_table(w, &s.dk);
    for row in s.rules.iter().take(s.g.n) {
        for r in row.iter().take(s.dg.n) {
            w.u8(*r);
        }
    }
    w.u8(match s.defuzzifier {
        Defuzzifier::CenterAverage => 0,
        Defuzzifier::Centroid => 1,
    });
    w.f64(s.sigma_scale);
    w.f64(s.dsigma_scale);
    w.f64(s.dk_scale);
}

fn read_tuner(r: &mut Reader<'_>) -> Load<FuzzyTuner> {
    let g = r.table("tuner.g.count")?;
    let dg = r.table("tuner.dg.count")?;
    let dk = r.table("tuner.dk.count")?;
    let mut rules = [[0u8; MAX_SETS]; MAX_SETS];
    for row in rules.iter_mut().take(g.n) {
        for v in row.iter_mut().take(dg.n) {
            *v = r.u8()?;
        }
    }
    let defuzzifier = match r.u8()? {
        0 => Defuzzifier::CenterAverage,
        1 => Defuzzifier::Centroid,
        v => return Err(LoadError::Invalid { field: "tuner.defuzzifier", value: u64::from(v) }),
    };
    let spec =
        TunerSpec { g, dg, dk, rules, defuzzifier, sigma_scale: r.f64()?, dsigma_scale: r.f64()?, dk_scale: r.f64()? };
    FuzzyTuner::build(&spec).map_err(|e| match e {
        crate::tuner::TunerError::SetCount { n, .. } => LoadError::Invalid { field: "tuner.count", value: n as u64 },
        crate::tuner::TunerError::Rule { value, .. } => {
            LoadError::Invalid { field: "tuner.rules", value: u64::from(value) }
        }
    })
}

/// A channel that does nothing, to fill the unused slots.
fn idle<const NC: usize>() -> ChannelSpec<NC> {
    let zero = SVector::<f64, NC>::zeros();
    ChannelSpec {
        law: FrsmcLaw::new(
            LawParts {
                surface: Surface::new(zero, zero, 0.0, false),
                g_a_nominal: zero,
                inv_gb: 0.0,
                gain: Gain::Fixed(0.0),
                switching: SwitchFn::Sign,
            },
            Timing::Held,
            Windup::None,
            None,
        ),
        limits: Limits::default(),
        delay: false,
        input: 0,
        states: [0; NC],
        x_trim: zero,
        u_trim: 0.0,
        reference: None,
        estimator: None,
    }
}

impl<const NC: usize> Controller<NC> {
    /// A controller of the given channels (at most [`MAX_CHANNELS`]; `None` beyond, or none).
    #[must_use]
    pub fn new(sample_time: f64, channels: &[ChannelSpec<NC>]) -> Option<Self> {
        if channels.is_empty() || channels.len() > MAX_CHANNELS {
            return None;
        }
        let mut all = [idle::<NC>(); MAX_CHANNELS];
        all[..channels.len()].copy_from_slice(channels);
        Some(Controller { sample_time, n_channels: channels.len(), channels: all, guidance: None })
    }

    /// The controller with a mission's guidance (`None` when it names a channel it does not
    /// have).
    #[must_use]
    pub fn with_guidance(mut self, g: GuidanceBlock) -> Option<Self> {
        let n = self.n_channels;
        if g.heading_channel as usize >= n || g.depth_channel.is_some_and(|d| d as usize >= n || d == g.heading_channel)
        {
            return None;
        }
        self.guidance = Some(g);
        Some(self)
    }

    /// The used channels.
    #[must_use]
    pub fn channels(&self) -> &[ChannelSpec<NC>] {
        &self.channels[..self.n_channels.min(MAX_CHANNELS)]
    }

    /// Writes the file into `buf`; returns its length.
    ///
    /// # Errors
    /// [`BufferTooSmall`] with the length needed.
    pub fn write(&self, buf: &mut [u8]) -> Result<usize, BufferTooSmall> {
        let mut w = Writer { buf, at: 0 };
        w.bytes(&MAGIC);
        w.u32(VERSION);
        w.u32(0); // the payload's length, set below
        w.f64(self.sample_time);
        #[allow(clippy::cast_possible_truncation)]
        {
            w.u32(NC as u32);
            w.u32(self.channels().len() as u32);
        }
        for ch in self.channels() {
            let l = &ch.law;
            let sf = &l.surface;
            w.u32(ch.input);
            for s in ch.states {
                w.u32(s);
            }
            w.vec(&ch.x_trim);
            w.f64(ch.u_trim);
            w.vec(&sf.g);
            w.vec(&sf.c);
            w.f64(sf.gc);
            w.f64(sf.lambda);
            w.u8(u8::from(sf.classic));
            w.vec(&sf.x0);
            w.vec(&l.g_a_nominal);
            w.f64(l.inv_gb);
            match l.switching {
                SwitchFn::Sign => {
                    w.u8(0);
                    w.f64(0.0);
                }
                SwitchFn::Sat { inv_phi } => {
                    w.u8(1);
                    w.f64(inv_phi);
                }
            }
            match &l.gain {
                Gain::Fixed(k) => {
                    w.u8(0);
                    w.f64(*k);
                }
                Gain::Bound { alpha, offset } => {
                    w.u8(1);
                    w.vec(alpha);
                    w.f64(*offset);
                }
                Gain::Fuzzy { tuner, k0, k_min, k_max, dead_zone } => {
                    w.u8(2);
                    for v in [k0, k_min, k_max, dead_zone] {
                        w.f64(*v);
                    }
                    write_tuner(&mut w, tuner);
                }
            }
            match &l.timing {
                // not flyable: refused by the reader
                Timing::Continuous => w.u8(0),
                Timing::Held => w.u8(1),
                Timing::Digital(d) => {
                    w.u8(2);
                    w.vec(&d.g_phi_i);
                    w.f64(d.inv_g_gamma);
                    w.f64(d.t);
                }
            }
            match l.windup {
                Windup::None => w.u8(0),
                Windup::Conditional => w.u8(1),
                Windup::Back { gain } => {
                    w.u8(2);
                    w.f64(gain);
                }
            }
            w.opt(ch.limits.max_abs);
            w.u8(u8::from(ch.limits.rate.is_some()));
            let r = ch.limits.rate.unwrap_or(RateSteps { step: 0.0, half: 0.0, sample: 0.0 });
            for v in [r.step, r.half, r.sample] {
                w.f64(v);
            }
            w.u8(u8::from(ch.delay));
            w.u8(u8::from(ch.reference.is_some()));
            if let Some(r) = &ch.reference {
                let m = &r.model;
                for v in [m.value, r.initial, r.time, m.w3, m.c2, m.c1, m.max_rate, m.max_accel, r.dt] {
                    w.f64(v);
                }
            }
            blocks::write_schedule(&mut w, l.schedule.as_ref());
            blocks::write_estimator(&mut w, ch.estimator.as_ref());
        }
        guidance::write_guidance(&mut w, self.guidance.as_ref());
        let end = w.at;
        let need = end + 4;
        let buf = w.buf;
        if buf.len() < need {
            return Err(BufferTooSmall { need });
        }
        #[allow(clippy::cast_possible_truncation)]
        buf[12..16].copy_from_slice(&((end - HEADER) as u32).to_le_bytes());
        let sum = crc32(&buf[..end]);
        buf[end..need].copy_from_slice(&sum.to_le_bytes());
        Ok(need)
    }

    /// Reads a file: the magic, the version, the length and the checksum first, then every
    /// field.
    ///
    /// # Errors
    /// [`LoadError`], naming what is wrong.
    pub fn read(bytes: &[u8]) -> Result<Self, LoadError> {
        if bytes.len() < HEADER {
            return Err(LoadError::Truncated { len: bytes.len(), need: HEADER + 4 });
        }
        if bytes[..8] != MAGIC {
            return Err(LoadError::Magic);
        }
        let mut r = Reader { buf: bytes, at: 8 };
        let version = r.u32()?;
        if version != VERSION {
            return Err(LoadError::Version { found: version, expected: VERSION });
        }
        let len = r.u32()? as usize;
        let end = HEADER.saturating_add(len);
        let need = end.saturating_add(4);
        if bytes.len() < need {
            return Err(LoadError::Truncated { len: bytes.len(), need });
        }
        if bytes.len() > need {
            return Err(LoadError::Trailing { extra: bytes.len() - need });
        }
        let mut stored = [0u8; 4];
        stored.copy_from_slice(&bytes[end..need]);
        let stored = u32::from_le_bytes(stored);
        let computed = crc32(&bytes[..end]);
        if stored != computed {
            return Err(LoadError::Checksum { stored, computed });
        }
        let mut r = Reader { buf: &bytes[..end], at: HEADER };
        let sample_time = r.f64()?;
        let nc = r.u32()?;
        #[allow(clippy::cast_possible_truncation)]
        if nc as usize != NC {
            return Err(LoadError::StatesPerChannel { found: nc, min: NC as u32, max: NC as u32 });
        }
        let n = r.u32()? as usize;
        if n == 0 || n > MAX_CHANNELS {
            return Err(LoadError::Invalid { field: "channels", value: n as u64 });
        }
        let mut channels = [idle::<NC>(); MAX_CHANNELS];
        for ch in channels.iter_mut().take(n) {
            let input = r.u32()?;
            let mut states = [0u32; NC];
            for s in &mut states {
                *s = r.u32()?;
            }
            let x_trim = r.vec()?;
            let u_trim = r.f64()?;
            let g = r.vec()?;
            let c = r.vec()?;
            let gc = r.f64()?;
            let lambda = r.f64()?;
            if r.flag("surface.classic")? {
                // eq. (4)'s law feeds forward dy_d/dt, which a step does not carry
                return Err(LoadError::Invalid { field: "surface.classic", value: 1 });
            }
            let x0 = r.vec()?;
            let surface = Surface { g, c, gc, lambda, classic: false, x0 };
            let g_a_nominal = r.vec()?;
            let inv_gb = r.f64()?;
            let switching = match (r.u8()?, r.f64()?) {
                (0, _) => SwitchFn::Sign,
                (1, inv_phi) => SwitchFn::Sat { inv_phi },
                (v, _) => return Err(LoadError::Invalid { field: "switching", value: u64::from(v) }),
            };
            let gain = match r.u8()? {
                0 => Gain::Fixed(r.f64()?),
                1 => Gain::Bound { alpha: r.vec()?, offset: r.f64()? },
                2 => {
                    let (k0, k_min, k_max, dead_zone) = (r.f64()?, r.f64()?, r.f64()?, r.f64()?);
                    Gain::Fuzzy { tuner: read_tuner(&mut r)?, k0, k_min, k_max, dead_zone }
                }
                v => return Err(LoadError::Invalid { field: "gain", value: u64::from(v) }),
            };
            let timing = match r.u8()? {
                1 => Timing::Held,
                2 => Timing::Digital(DigitalLaw { g_phi_i: r.vec()?, inv_g_gamma: r.f64()?, t: r.f64()? }),
                // 0: the continuous law runs at every integration stage, not on a computer
                v => return Err(LoadError::Invalid { field: "timing", value: u64::from(v) }),
            };
            let windup = match r.u8()? {
                0 => Windup::None,
                1 => Windup::Conditional,
                2 => Windup::Back { gain: r.f64()? },
                v => return Err(LoadError::Invalid { field: "anti_windup", value: u64::from(v) }),
            };
            let max_abs = r.opt("max_abs")?;
            let has_rate = r.flag("max_rate")?;
            let rate = RateSteps { step: r.f64()?, half: r.f64()?, sample: r.f64()? };
            let delay = r.flag("delay")?;
            let reference = if r.flag("reference")? {
                let mut v = [0.0; 9];
                for x in &mut v {
                    *x = r.f64()?;
                }
                let [value, initial, time, w3, c2, c1, max_rate, max_accel, dt] = v;
                Some(ReferenceSpec {
                    model: ReferenceModel { value, w3, c2, c1, max_rate, max_accel },
                    initial,
                    time,
                    dt,
                })
            } else {
                None
            };
            let schedule = blocks::read_schedule(&mut r)?;
            if schedule.is_some() && !matches!(timing, Timing::Digital(_)) {
                // the schedule holds the digital law's coefficients
                return Err(LoadError::Invalid { field: "schedule", value: 1 });
            }
            let estimator = blocks::read_estimator(&mut r)?;
            *ch = ChannelSpec {
                law: FrsmcLaw::new(
                    LawParts { surface, g_a_nominal, inv_gb, gain, switching },
                    timing,
                    windup,
                    schedule,
                ),
                limits: Limits { max_abs, rate: has_rate.then_some(rate) },
                delay,
                input,
                states,
                x_trim,
                u_trim,
                reference,
                estimator,
            };
        }
        let guidance = guidance::read_guidance(&mut r, n)?;
        if r.at != end {
            return Err(LoadError::Trailing { extra: end - r.at });
        }
        Ok(Controller { sample_time, n_channels: n, channels, guidance })
    }
}
