//! Replay of a recorded run through a controller file (docs/deploy.md, "Replay of a run"):
//! the controller file's runtime (`frsmc_law::controller::Runtime`, the one the C ABI and
//! the SIL controller step) is stepped on the samples a run recorded at every integration
//! step, and each channel's commands are compared with the ones the simulator applied, bit
//! for bit.
//!
//! What a sample gives the runtime, from the records at its integration step i (every
//! `steps_per_sample`-th, from 0):
//! - a channel with an estimator: its instruments' readings as recorded (deviations from the
//!   trim) with their arrived flags; a channel without: its measured states, the recorded
//!   absolute states less the file's trim `x_trim` (the deviation's bits back where it is
//!   not much smaller than the trim: adding the trim rounded those away);
//! - the channel's recorded reference;
//! - the fin over the period that ends at the sample: the mean of the fin servo's recorded
//!   positions (the plant's state of the channel's input; the vehicles keep their M servos
//!   as their last M states, in the order of the commands) at the period's integration steps,
//!   less the file's `u_trim` (a servo's trim is its command's), summed in their order as the
//!   simulator sums them (0 at the first sample);
//! - the speed: the recorded absolute state the schedule reads (the simulator's `deviation +
//!   offset`, the same bits: the schedule's offset is that state's trim).
//!
//! The trims are the controller file's: a file exported from another trim than the run's
//! differs, and the replay says where.

use frsmc_law::controller::{AnyController, Controller, Inputs, Runtime, StepError, MAX_CHANNELS};
use frsmc_law::Host;

/// One channel's records (each of the run's length N).
#[derive(Debug, Clone, Copy)]
pub struct RecordedChannel<'a> {
    /// The reference y_d (a deviation from the trim).
    pub y_ref: &'a [f64],
    /// The command the law gave (a deviation), what the replay compares with.
    pub u: &'a [f64],
    /// With an estimator: the instruments' readings, m rows of N (row-major), and whether
    /// each arrived at that step.
    pub measurements: Option<(&'a [f64], &'a [bool])>,
}

/// A run's records at every integration step.
#[derive(Debug, Clone)]
pub struct Recording<'a> {
    /// The recorded times (N).
    pub t: &'a [f64],
    /// The absolute plant states, `n_states` rows of N (row-major).
    pub x: &'a [f64],
    pub n_states: usize,
    /// The plant's commands (its last `n_commands` states are their servos).
    pub n_commands: usize,
    /// Integration steps per controller sample (T / dt).
    pub steps_per_sample: usize,
    /// In the controller file's channel order.
    pub channels: Vec<RecordedChannel<'a>>,
}

/// How one channel's replay went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelReplay {
    /// Samples stepped.
    pub samples: usize,
    /// The first sample whose command differs from the recorded one (by bits), if any.
    pub first_difference: Option<usize>,
    /// The largest |replayed - recorded| command (0 when bit-identical).
    pub max_difference: f64,
}

impl ChannelReplay {
    /// Every command equals the recorded one, bit for bit.
    #[must_use]
    pub fn identical(&self) -> bool {
        self.first_difference.is_none()
    }
}

fn step_error(e: StepError) -> String {
    match e {
        StepError::Count { measurements, arrived, references, fins } => format!(
            "{measurements} measurements, {arrived} arrived flags, {references} references and {fins} fins do not \
             fit the controller's channels"
        ),
        StepError::NonFinite { index } => format!("input {index} is not finite"),
        StepError::Arrival { index } => {
            format!("measurement {index} is flagged arrived at a sample its instrument is not due at")
        }
        StepError::TimeBackwards => "the time does not increase".into(),
        StepError::NonFiniteCommand { channel } => format!("channel {channel}'s command is not finite"),
        StepError::OutputCount { len } => format!("{len} outputs"),
    }
}

/// Replays `rec` through the controller file `controller`: per channel, the samples and how
/// the commands compare.
///
/// # Errors
/// The controller file's reason; records that do not fit it (named: `channels`, `x`,
/// `channels[j].measurements`, ...); a sample the runtime refuses (its time and reason).
pub fn replay(controller: &[u8], rec: &Recording<'_>) -> Result<Vec<ChannelReplay>, String> {
    match AnyController::read(controller).map_err(|e| e.to_string())? {
        AnyController::States3(c) => replay_on(c, rec),
        AnyController::States4(c) => replay_on(c, rec),
    }
}

/// [`replay`] on the file's controller, at its channel size.
fn replay_on<const NC: usize>(c: Controller<NC>, rec: &Recording<'_>) -> Result<Vec<ChannelReplay>, String> {
    let specs = c.channels();
    let n = rec.t.len();
    if rec.channels.len() != specs.len() {
        return Err(format!(
            "channels: the run records {} channels, the controller file has {}",
            rec.channels.len(),
            specs.len()
        ));
    }
    if rec.x.len() != rec.n_states * n || rec.n_commands > rec.n_states {
        return Err(format!("x: {} values for {} states of {n} steps", rec.x.len(), rec.n_states));
    }
    if rec.steps_per_sample == 0 {
        return Err("steps_per_sample: must be at least 1".into());
    }
    let at = |state: usize, i: usize| rec.x[state * n + i];
    let mut quantities = 0;
    for (j, (spec, ch)) in specs.iter().zip(&rec.channels).enumerate() {
        if ch.y_ref.len() != n || ch.u.len() != n {
            return Err(format!("channels[{j}]: its reference and command are not of the run's {n} steps"));
        }
        let q = spec.quantities();
        match (spec.estimator.is_some(), ch.measurements) {
            (true, None) => {
                return Err(format!(
                    "channels[{j}].measurements: the controller's channel filters {q} readings and the run recorded \
                     none (a run with the channel's sensors records them)"
                ))
            }
            (true, Some((v, a))) if v.len() != q * n || a.len() != q * n => {
                return Err(format!(
                    "channels[{j}].measurements: {} values for the controller's {q} readings of {n} steps",
                    v.len()
                ))
            }
            (false, _) if spec.states.iter().any(|&s| s as usize >= rec.n_states) => {
                return Err(format!("channels[{j}].states: beyond the run's {} states", rec.n_states))
            }
            _ => {}
        }
        if spec.input as usize >= rec.n_commands {
            return Err(format!("channels[{j}].input: {} beyond the run's {} commands", spec.input, rec.n_commands));
        }
        quantities += q;
    }
    let mut rt = Runtime::new(c);
    let nc = specs.len();
    let mut out: Vec<ChannelReplay> =
        vec![ChannelReplay { samples: 0, first_difference: None, max_difference: 0.0 }; nc];
    let mut meas = vec![0.0; quantities];
    let mut arrived = vec![0u8; quantities];
    let (mut refs, mut fins, mut u) = ([0.0; MAX_CHANNELS], [0.0; MAX_CHANNELS], [0.0; MAX_CHANNELS]);
    let sps = rec.steps_per_sample;
    let schedule = specs.iter().find_map(|s| s.law.schedule.as_ref()).map(|s| s.state);
    if let Some(s) = schedule.filter(|s| *s >= rec.n_states) {
        return Err(format!("the schedule's state {s} is beyond the run's {} states", rec.n_states));
    }
    for (k, i) in (0..n).step_by(sps).enumerate() {
        let mut row = 0;
        for (j, (spec, ch)) in specs.iter().zip(&rec.channels).enumerate() {
            match ch.measurements {
                Some((v, a)) if spec.estimator.is_some() => {
                    for q in 0..spec.quantities() {
                        meas[row + q] = v[q * n + i];
                        arrived[row + q] = u8::from(a[q * n + i]);
                    }
                }
                _ => {
                    for (q, &s) in spec.states.iter().enumerate() {
                        meas[row + q] = at(s as usize, i) - spec.x_trim[q];
                        arrived[row + q] = 1;
                    }
                }
            }
            row += spec.quantities();
            refs[j] = ch.y_ref[i];
            // the fin over the period, summed as the simulator's estimator sums it
            let fin = rec.n_states - rec.n_commands + spec.input as usize;
            let (mut sum, mut steps) = (0.0, 0u32);
            for s in i.saturating_sub(sps)..i {
                sum += at(fin, s) - spec.u_trim;
                steps += 1;
            }
            fins[j] = if steps > 0 { sum / f64::from(steps) } else { 0.0 };
        }
        let speed = schedule.map_or(0.0, |s| at(s, i));
        let inputs = Inputs {
            t: rec.t[i],
            measurements: &meas,
            arrived: &arrived,
            references: &refs[..nc],
            fins: &fins[..nc],
            speed,
        };
        rt.step::<Host>(&inputs, &mut u[..nc])
            .map_err(|e| format!("sample {k} (t = {} s): the controller refused it: {}", rec.t[i], step_error(e)))?;
        for (j, (o, ch)) in out.iter_mut().zip(&rec.channels).enumerate() {
            o.samples += 1;
            let (a, b) = (u[j], ch.u[i]);
            if a.to_bits() != b.to_bits() {
                o.first_difference.get_or_insert(k);
                let d = (a - b).abs();
                o.max_difference = if d.is_nan() { f64::NAN } else { o.max_difference.max(d) };
            }
        }
    }
    Ok(out)
}
