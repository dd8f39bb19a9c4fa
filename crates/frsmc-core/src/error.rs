//! The one error type of the core. Every message names the field, the value and what is
//! allowed, because the Python layer shows it to the user unchanged.

use thiserror::Error;

/// Everything that can go wrong in frsmc-core.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// A configuration value that is not allowed.
    #[error("{field}: {reason}, got {value}")]
    Invalid {
        /// Dotted path of the offending field, e.g. `plant.a[1][2]`.
        field: String,
        /// The offending value as text.
        value: String,
        /// What is allowed.
        reason: String,
    },
    /// An array of the wrong size.
    #[error("{field}: expected {expected}, got {got}")]
    Shape {
        /// Dotted path of the offending field.
        field: String,
        /// The expected shape, as text.
        expected: String,
        /// The shape given.
        got: String,
    },
    /// The run would need more memory for its records than allowed.
    #[error(
        "{}: the run would record {samples} samples needing {bytes} bytes, more than {} = {limit}; \
         raise {} (decimation) or {}, or shorten the run",
        names.field, names.max_bytes, names.every, names.max_bytes
    )]
    TooLarge {
        /// Number of samples that would be recorded.
        samples: u64,
        /// Bytes the records would need.
        bytes: u64,
        /// The configured limit.
        limit: u64,
        /// The caller's names of the recording settings.
        names: RecordFields,
    },
    /// The memory for the run's records could not be reserved.
    #[error(
        "{}: could not reserve {bytes} bytes for the run's records; raise {} (decimation) or lower {}",
        names.field, names.every, names.max_bytes
    )]
    OutOfMemory {
        /// Bytes the records would need.
        bytes: u64,
        /// The caller's names of the recording settings.
        names: RecordFields,
    },
    /// The run was stopped by its interrupt hook (Ctrl-C).
    #[error("the run was interrupted at t = {t} s")]
    Interrupted {
        /// Simulation time at which the interrupt was seen.
        t: f64,
    },
    /// The closed loop left the region of finite, bounded states.
    #[error("the run diverged at t = {t} s ({reason}); state x = {state:?}")]
    Diverged {
        /// Simulation time at which divergence was detected.
        t: f64,
        /// The state at that time.
        state: Vec<f64>,
        /// Why the run was stopped.
        reason: String,
    },
}

impl Error {
    pub(crate) fn invalid(field: impl Into<String>, value: impl std::fmt::Display, reason: &str) -> Self {
        Error::Invalid { field: field.into(), value: value.to_string(), reason: reason.to_string() }
    }

    pub(crate) fn shape(field: impl Into<String>, expected: impl Into<String>, got: impl Into<String>) -> Self {
        Error::Shape { field: field.into(), expected: expected.into(), got: got.into() }
    }

    /// The field named by the error, if any (for the Python layer's exception attributes).
    #[must_use]
    pub fn field(&self) -> Option<&str> {
        match self {
            Error::Invalid { field, .. } | Error::Shape { field, .. } => Some(field),
            Error::TooLarge { names, .. } | Error::OutOfMemory { names, .. } => Some(names.field),
            Error::Diverged { .. } | Error::Interrupted { .. } => None,
        }
    }

    /// Where in the configuration the error is, as path segments (`channels[1].law.gain` is
    /// `channels`, 1, `law`, `gain`): what a caller maps to its own names by table, without
    /// parsing the message. Empty when the error names no field.
    #[must_use]
    pub fn path(&self) -> Vec<Segment<'_>> {
        self.field().map(segments).unwrap_or_default()
    }
}

/// One step of a configuration path: a table's key or an array's index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Segment<'a> {
    /// A key of a table (`law`).
    Key(&'a str),
    /// An index into an array (`[1]`).
    Index(usize),
}

/// The segments of a dotted path with indices (`plant.a[1][2]`). A bracket that does not hold
/// a whole number stays part of its key, so that no path loses a character.
fn segments(path: &str) -> Vec<Segment<'_>> {
    let mut out = Vec::new();
    for part in path.split('.').filter(|p| !p.is_empty()) {
        let (key, mut rest) = part.find('[').map_or((part, ""), |i| (&part[..i], &part[i..]));
        let mut indices = Vec::new();
        while let Some(body) = rest.strip_prefix('[') {
            let Some(end) = body.find(']') else { break };
            let Ok(i) = body[..end].parse::<usize>() else { break };
            indices.push(Segment::Index(i));
            rest = &body[end + 1..];
        }
        if rest.is_empty() {
            if !key.is_empty() {
                out.push(Segment::Key(key));
            }
            out.extend(indices);
        } else {
            out.push(Segment::Key(part));
        }
    }
    out
}

/// How the caller of a run names its recording settings, so that a refusal names fields the
/// caller can set: the general schema's `record.every` and `record.max_bytes` (the error's field
/// the `record` table), a vehicle run's flat `record_every` and `max_record_bytes`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordFields {
    /// The field the error names.
    pub field: &'static str,
    /// The decimation setting.
    pub every: &'static str,
    /// The memory limit.
    pub max_bytes: &'static str,
}

impl RecordFields {
    /// The general schema's `[record]` table.
    pub const GENERAL: RecordFields =
        RecordFields { field: "record", every: "record.every", max_bytes: "record.max_bytes" };
    /// An open- or closed-loop vehicle run (the binding's vehicle functions, whose settings are `record_every` and
    /// `max_record_bytes`).
    pub const VEHICLE: RecordFields =
        RecordFields { field: "record_every", every: "record_every", max_bytes: "max_record_bytes" };
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that `v` is finite; names `field` otherwise.
pub(crate) fn finite(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::invalid(field, v, "must be a finite number"))
    }
}

/// Checks that `v` is finite and strictly positive.
pub(crate) fn positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(field, v, "must be a finite number > 0"))
    }
}

/// Checks that `v` is finite and not negative.
pub(crate) fn non_negative(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(field, v, "must be a finite number >= 0"))
    }
}

/// Checks a vector's length and that every entry is finite.
pub(crate) fn finite_vec(field: &str, v: &[f64], len: usize) -> Result<()> {
    if v.len() != len {
        return Err(Error::shape(field, format!("length {len}"), format!("length {}", v.len())));
    }
    // The entry's name is formatted only for the one that fails: a 10^4-entry table checked
    // entry by entry with its name formatted each time made 2 allocations an entry.
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(Error::invalid(format!("{field}[{i}]"), v[i], "must be a finite number")),
        None => Ok(()),
    }
}

/// Checks that `v` is non-empty with finite entries; returns its length.
pub(crate) fn finite_nonempty(field: &str, v: &[f64]) -> Result<usize> {
    if v.is_empty() {
        return Err(Error::shape(field, "at least one entry", "an empty array"));
    }
    finite_vec(field, v, v.len())?;
    Ok(v.len())
}

#[cfg(test)]
mod tests {
    use super::{segments, Segment};

    #[test]
    fn a_path_splits_into_keys_and_indices() {
        use Segment::{Index, Key};
        assert_eq!(segments("plant.a[1][2]"), vec![Key("plant"), Key("a"), Index(1), Index(2)]);
        assert_eq!(
            segments("channels[1].law.sample_time"),
            vec![Key("channels"), Index(1), Key("law"), Key("sample_time")]
        );
        assert_eq!(segments("inputs[2]"), vec![Key("inputs"), Index(2)]);
        assert_eq!(segments("seed"), vec![Key("seed")]);
        // not an index: kept whole, nothing lost
        assert_eq!(segments("a[x]"), vec![Key("a[x]")]);
        assert!(segments("").is_empty());
    }
}
