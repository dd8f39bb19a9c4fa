//! The SIL packets (docs/deploy.md, "Software-in-the-loop"): little-endian, f64 as IEEE 754
//! binary64 bits. Every packet starts with the magic `FSIL`, a u16 version and a u8 kind.
//!
//! Layout version 2 carries what the controller file's runtime steps a channel with: the
//! readings with their arrived flags, the reference, the fin the servo applied over the
//! period (an estimator predicts with it) and the speed (a schedule reads it). One sample
//! packet per channel and sample: the runtime's channels are independent (`adapter.rs`).
//!
//! A sample (simulator -> controller, kind 1), 52 + 9 n bytes:
//!
//! | offset | bytes | field |
//! |---|---|---|
//! | 0 | 4 | magic `FSIL` |
//! | 4 | 2 | u16 version ([`VERSION`], 2) |
//! | 6 | 1 | u8 kind: 1 sample, 2 stop, 3 hello, 4 answer |
//! | 7 | 1 | u8 channel |
//! | 8 | 8 | u64 sequence number (the channel's sample number) |
//! | 16 | 8 | f64 the sample's time stamp (s) |
//! | 24 | 8 | f64 the reference y_d |
//! | 32 | 8 | f64 the speed (for a gain schedule; 0 without) |
//! | 40 | 8 | f64 the fin applied over the period that ends at this sample (0 at the first) |
//! | 48 | 4 | u32 n, the measurement count (at most [`MAX_VALUES`]) |
//! | 52 | 8 n | f64 the measurements: the measured states, or the instruments' readings |
//! | 52 + 8 n | n | u8 per measurement: 1 arrived at this sample, 0 not (its value ignored) |
//!
//! The answer (controller -> simulator, kind 4), 80 bytes: the header with the channel, u64
//! the sequence number echoed, u32 status ([`Status`]), u8 1 if a limit bound, u8 0, u16 the
//! layout version of a sample refused for its version ([`Status::Version`]; 0 otherwise),
//! then f64 u, u_command, u_nominal, u_switch, sigma, k, and the surface's integral z.
//!
//! Hello (controller -> simulator, kind 3, 16 bytes): the header, channel 0, u64 the
//! controller's channel count. Stop (kind 2, 8 bytes): the header alone.
//!
//! Version 1 (no fin field, the measurement count at offset 40) is refused: the controller
//! answers a version 1 sample (whose channel and sequence number sit where version 2's do)
//! with [`Status::Version`] and the version it had; the simulator refuses a controller whose
//! hello is of another version, naming it.

/// The first bytes of every packet.
pub const MAGIC: [u8; 4] = *b"FSIL";
/// The layout's version.
pub const VERSION: u16 = 2;
/// Most measurements in one sample.
pub const MAX_VALUES: usize = 32;
/// A sample's bytes before its measurements.
pub const SAMPLE_HEAD: usize = 52;
/// The largest packet.
pub const MAX_PACKET: usize = SAMPLE_HEAD + 9 * MAX_VALUES;
/// An answer's length.
pub const ANSWER_LEN: usize = 80;

const SAMPLE: u8 = 1;
const STOP: u8 = 2;
const HELLO: u8 = 3;
const ANSWER: u8 = 4;

/// The controller's verdict on a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Status {
    /// Stepped: the answer is the law's.
    Ok = 0,
    /// Not the controller's measurement count for the channel.
    WrongCount = 1,
    /// A measurement or the reference is NaN or infinite.
    NonFinite = 2,
    /// The time stamp is not after the last stepped sample's.
    TimeBackwards = 3,
    /// The law's command came out non-finite.
    NonFiniteCommand = 4,
    /// An arrived flag the runtime refuses: a measured state (no estimator) that did not
    /// arrive, or a reading of an instrument not due at this sample.
    NotArrived = 5,
    /// No such channel in the controller.
    UnknownChannel = 6,
    /// The sample is of another layout version (the answer names it).
    Version = 7,
}

/// One sample, as decoded (the values borrowed from the packet's buffer are copied into
/// fixed arrays: nothing allocates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub channel: u8,
    pub seq: u64,
    pub t: f64,
    pub reference: f64,
    pub speed: f64,
    pub fin: f64,
    pub n: usize,
    pub values: [f64; MAX_VALUES],
    pub arrived: [bool; MAX_VALUES],
}

/// The controller's answer.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Answer {
    pub channel: u8,
    pub seq: u64,
    pub status: u32,
    pub limited: bool,
    /// With [`Status::Version`], the refused sample's layout version (0 otherwise).
    pub refused_version: u16,
    /// u, u_command, u_nominal, u_switch, sigma, k, z.
    pub values: [f64; 7],
}

/// A decoded packet. (Unboxed: a sample's fixed arrays keep decoding free of the heap.)
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum Packet {
    Sample(Sample),
    Stop,
    Hello { channels: u64 },
    Answer(Answer),
}

/// Why bytes are not a packet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BadPacket {
    Short(usize),
    Magic,
    Version(u16),
    Kind(u8),
    Count(u32),
    Flag(u8),
}

impl std::fmt::Display for BadPacket {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BadPacket::Short(n) => write!(f, "a packet of {n} bytes is shorter than its layout"),
            BadPacket::Magic => write!(f, "a packet without the magic FSIL"),
            BadPacket::Version(v) => write!(f, "a packet of layout version {v}; this build speaks {VERSION}"),
            BadPacket::Kind(k) => write!(f, "a packet of unknown kind {k}"),
            BadPacket::Count(n) => write!(f, "a sample of {n} measurements (at most {MAX_VALUES})"),
            BadPacket::Flag(v) => write!(f, "an arrived flag of {v} (0 or 1)"),
        }
    }
}

fn header(buf: &mut [u8], kind: u8, channel: u8) {
    buf[..4].copy_from_slice(&MAGIC);
    buf[4..6].copy_from_slice(&VERSION.to_le_bytes());
    buf[6] = kind;
    buf[7] = channel;
}

fn put_u64(buf: &mut [u8], at: usize, v: u64) {
    buf[at..at + 8].copy_from_slice(&v.to_le_bytes());
}

fn put_f64(buf: &mut [u8], at: usize, v: f64) {
    put_u64(buf, at, v.to_bits());
}

fn get_u64(buf: &[u8], at: usize) -> u64 {
    let mut b = [0u8; 8];
    b.copy_from_slice(&buf[at..at + 8]);
    u64::from_le_bytes(b)
}

fn get_f64(buf: &[u8], at: usize) -> f64 {
    f64::from_bits(get_u64(buf, at))
}

fn get_u32(buf: &[u8], at: usize) -> u32 {
    let mut b = [0u8; 4];
    b.copy_from_slice(&buf[at..at + 4]);
    u32::from_le_bytes(b)
}

/// Writes a sample into `buf` (at least [`MAX_PACKET`] bytes); its length. `arrived`: one
/// flag per value (missing ones count as arrived).
///
/// # Panics
/// Never for `values.len() <= MAX_VALUES` and a buffer of [`MAX_PACKET`]; more values are cut.
#[allow(clippy::too_many_arguments)]
#[must_use]
pub fn write_sample(
    buf: &mut [u8; MAX_PACKET],
    channel: u8,
    seq: u64,
    t: f64,
    reference: f64,
    speed: f64,
    fin: f64,
    values: &[f64],
    arrived: &[bool],
) -> usize {
    let n = values.len().min(MAX_VALUES);
    header(buf, SAMPLE, channel);
    put_u64(buf, 8, seq);
    put_f64(buf, 16, t);
    put_f64(buf, 24, reference);
    put_f64(buf, 32, speed);
    put_f64(buf, 40, fin);
    #[allow(clippy::cast_possible_truncation)] // n <= MAX_VALUES
    buf[48..52].copy_from_slice(&(n as u32).to_le_bytes());
    for (i, v) in values.iter().take(n).enumerate() {
        put_f64(buf, SAMPLE_HEAD + 8 * i, *v);
        buf[SAMPLE_HEAD + 8 * n + i] = u8::from(arrived.get(i).copied().unwrap_or(true));
    }
    SAMPLE_HEAD + 9 * n
}

/// Writes an answer; its length ([`ANSWER_LEN`]).
pub fn write_answer(buf: &mut [u8; MAX_PACKET], a: &Answer) -> usize {
    header(buf, ANSWER, a.channel);
    put_u64(buf, 8, a.seq);
    buf[16..20].copy_from_slice(&a.status.to_le_bytes());
    buf[20] = u8::from(a.limited);
    buf[21] = 0;
    buf[22..24].copy_from_slice(&a.refused_version.to_le_bytes());
    for (i, v) in a.values.iter().enumerate() {
        put_f64(buf, 24 + 8 * i, *v);
    }
    ANSWER_LEN
}

/// Writes a hello (`channels`: the controller's) or, with `None`, a stop; its length.
pub fn write_control(buf: &mut [u8; MAX_PACKET], hello: Option<u64>) -> usize {
    match hello {
        Some(channels) => {
            header(buf, HELLO, 0);
            put_u64(buf, 8, channels);
            16
        }
        None => {
            header(buf, STOP, 0);
            8
        }
    }
}

/// The answer to a sample of another layout version, when `buf` is one (a header of kind 1
/// and room for the channel and the sequence number, which every version keeps at offsets 7
/// and 8): [`Status::Version`], naming the version it had.
#[must_use]
pub fn version_refusal(buf: &[u8]) -> Option<Answer> {
    if buf.len() < 16 || buf[..4] != MAGIC || buf[6] != SAMPLE {
        return None;
    }
    let version = u16::from_le_bytes([buf[4], buf[5]]);
    (version != VERSION).then(|| Answer {
        channel: buf[7],
        seq: get_u64(buf, 8),
        status: Status::Version as u32,
        refused_version: version,
        ..Answer::default()
    })
}

/// Whether `buf` is a hello of another layout version (its version, to name it).
#[must_use]
pub fn foreign_hello(buf: &[u8]) -> Option<u16> {
    if buf.len() < 8 || buf[..4] != MAGIC || buf[6] != HELLO {
        return None;
    }
    let version = u16::from_le_bytes([buf[4], buf[5]]);
    (version != VERSION).then_some(version)
}

/// Reads a packet.
///
/// # Errors
/// [`BadPacket`], naming what is wrong.
pub fn read(buf: &[u8]) -> Result<Packet, BadPacket> {
    let short = |need: usize| if buf.len() < need { Err(BadPacket::Short(buf.len())) } else { Ok(()) };
    short(8)?;
    if buf[..4] != MAGIC {
        return Err(BadPacket::Magic);
    }
    let version = u16::from_le_bytes([buf[4], buf[5]]);
    if version != VERSION {
        return Err(BadPacket::Version(version));
    }
    let channel = buf[7];
    match buf[6] {
        STOP => Ok(Packet::Stop),
        HELLO => {
            short(16)?;
            Ok(Packet::Hello { channels: get_u64(buf, 8) })
        }
        ANSWER => {
            short(ANSWER_LEN)?;
            let mut values = [0.0; 7];
            for (i, v) in values.iter_mut().enumerate() {
                *v = get_f64(buf, 24 + 8 * i);
            }
            Ok(Packet::Answer(Answer {
                channel,
                seq: get_u64(buf, 8),
                status: get_u32(buf, 16),
                limited: buf[20] != 0,
                refused_version: u16::from_le_bytes([buf[22], buf[23]]),
                values,
            }))
        }
        SAMPLE => {
            short(SAMPLE_HEAD)?;
            let count = get_u32(buf, 48);
            let n = count as usize;
            if n > MAX_VALUES {
                return Err(BadPacket::Count(count));
            }
            short(SAMPLE_HEAD + 9 * n)?;
            let mut s = Sample {
                channel,
                seq: get_u64(buf, 8),
                t: get_f64(buf, 16),
                reference: get_f64(buf, 24),
                speed: get_f64(buf, 32),
                fin: get_f64(buf, 40),
                n,
                values: [0.0; MAX_VALUES],
                arrived: [false; MAX_VALUES],
            };
            for i in 0..n {
                s.values[i] = get_f64(buf, SAMPLE_HEAD + 8 * i);
                s.arrived[i] = match buf[SAMPLE_HEAD + 8 * n + i] {
                    0 => false,
                    1 => true,
                    v => return Err(BadPacket::Flag(v)),
                };
            }
            Ok(Packet::Sample(s))
        }
        k => Err(BadPacket::Kind(k)),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_reads_back_bit_for_bit() {
        let mut buf = [0u8; MAX_PACKET];
        let values = [1.5, -0.0, f64::MIN_POSITIVE];
        let n = write_sample(&mut buf, 1, 42, 0.02, -3.25, 1.5, -0.125, &values, &[true, false, true]);
        assert_eq!(n, 52 + 27);
        let Packet::Sample(s) = read(&buf[..n]).unwrap() else { panic!("not a sample") };
        assert_eq!((s.channel, s.seq, s.t, s.reference, s.speed, s.fin, s.n), (1, 42, 0.02, -3.25, 1.5, -0.125, 3));
        assert_eq!(s.values[1].to_bits(), (-0.0f64).to_bits());
        assert_eq!(&s.arrived[..3], &[true, false, true]);
        // the layout's offsets, as documented
        assert_eq!(&buf[..4], b"FSIL");
        assert_eq!(u16::from_le_bytes([buf[4], buf[5]]), 2);
        assert_eq!(u64::from_le_bytes(buf[8..16].try_into().unwrap()), 42);
        assert_eq!(f64::from_le_bytes(buf[16..24].try_into().unwrap()), 0.02);
        assert_eq!(f64::from_le_bytes(buf[40..48].try_into().unwrap()), -0.125);
        assert_eq!(u32::from_le_bytes(buf[48..52].try_into().unwrap()), 3);
        assert_eq!(f64::from_le_bytes(buf[52..60].try_into().unwrap()), 1.5);
        assert_eq!(buf[52 + 24 + 1], 0);
    }

    #[test]
    fn an_answer_reads_back_and_bad_bytes_are_named() {
        let mut buf = [0u8; MAX_PACKET];
        let a = Answer {
            channel: 1,
            seq: 7,
            status: 5,
            limited: true,
            refused_version: 0,
            values: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0],
        };
        let n = write_answer(&mut buf, &a);
        assert_eq!(read(&buf[..n]).unwrap(), Packet::Answer(a));
        assert_eq!(read(&buf[..n - 1]), Err(BadPacket::Short(n - 1)));
        buf[4] = 9;
        assert_eq!(read(&buf[..n]), Err(BadPacket::Version(9)));
        buf[0] = b'X';
        assert_eq!(read(&buf[..n]), Err(BadPacket::Magic));
        let n = write_sample(&mut buf, 0, 0, 0.0, 0.0, 0.0, 0.0, &[1.0], &[true]);
        buf[52 + 8] = 2;
        assert_eq!(read(&buf[..n]), Err(BadPacket::Flag(2)));
        buf[48] = 200;
        assert_eq!(read(&buf[..n]), Err(BadPacket::Count(200)));
    }

    /// A version 1 sample as its layout was: the measurement count at offset 40, the values
    /// at 44.
    fn version_1_sample(buf: &mut [u8; MAX_PACKET], channel: u8, seq: u64) -> usize {
        buf[..4].copy_from_slice(b"FSIL");
        buf[4..6].copy_from_slice(&1u16.to_le_bytes());
        buf[6] = 1;
        buf[7] = channel;
        buf[8..16].copy_from_slice(&seq.to_le_bytes());
        buf[16..40].fill(0);
        buf[40..44].copy_from_slice(&3u32.to_le_bytes());
        buf[44..71].fill(0);
        44 + 27
    }

    #[test]
    fn a_version_1_sample_is_refused_naming_its_version() {
        let mut buf = [0u8; MAX_PACKET];
        let n = version_1_sample(&mut buf, 1, 99);
        assert_eq!(read(&buf[..n]), Err(BadPacket::Version(1)));
        let a = version_refusal(&buf[..n]).unwrap();
        assert_eq!((a.channel, a.seq, a.status, a.refused_version), (1, 99, Status::Version as u32, 1));
        let mut out = [0u8; MAX_PACKET];
        let len = write_answer(&mut out, &a);
        assert_eq!(u16::from_le_bytes([out[22], out[23]]), 1, "the answer names the version at offset 22");
        assert_eq!(read(&out[..len]).unwrap(), Packet::Answer(a));
        // a sample of this version, a stop, a hello: no refusal
        let n = write_sample(&mut buf, 0, 0, 0.0, 0.0, 0.0, 0.0, &[1.0], &[true]);
        assert_eq!(version_refusal(&buf[..n]), None);
        let n = write_control(&mut buf, Some(2));
        assert_eq!(version_refusal(&buf[..n]), None);
        assert_eq!(foreign_hello(&buf[..n]), None);
        buf[4] = 1;
        assert_eq!(foreign_hello(&buf[..n]), Some(1));
    }
}
