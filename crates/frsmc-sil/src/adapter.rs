//! The controller file's runtime as the controller process steps it: the one place that
//! knows the law crate's controller API (version 2 of the file: the measurements with their
//! arrived flags, the fin applied over the period, the schedule's speed). The same runtime
//! the C ABI steps (`frsmc_law::controller::Runtime`): a channel's estimator, its schedule
//! and its law, as the simulator runs them.
//!
//! Each channel runs in a runtime of its own (a one-channel controller of the file's
//! channel), stepped by its own packets: the runtime's channels are independent, so this is
//! the file's controller, and a lost packet of one channel leaves the others' steps alone.
//!
//! **Lost samples.** A channel reading its states cannot step without them: it skips a
//! sample whose packet was lost (its integral does not advance). A channel with an estimator
//! runs on its clock, as it would on the vehicle: when a sample's sequence number shows that
//! samples it has not stepped came before it (lost, or refused), it first steps each of them
//! with no reading arrived (the filter predicts, with this packet's fin, reference and
//! speed; the law samples the prediction; those commands go nowhere), at most
//! [`MAX_CATCH_UP`] of them. Without it the filter's arrival pattern (which instruments are
//! due at which sample, and the steady gains that go with them) would stay out of step with
//! the instruments after a loss, and the runtime would refuse their readings.

use frsmc_law::controller::{AnyController, Controller, Inputs, Runtime, StepError};
use frsmc_law::Host;

use crate::packet::{Answer, Sample, Status, MAX_VALUES};

/// Most samples a channel with an estimator steps without readings before a sample.
pub const MAX_CATCH_UP: u64 = 1000;

/// The channels' runtimes, at the file's channel size (3 or 4 states, `AnyController`).
enum Runtimes {
    States3(Vec<Runtime<3>>),
    States4(Vec<Runtime<4>>),
}

/// A loaded controller, one runtime per channel.
pub struct Adapter {
    runtimes: Runtimes,
    sample_time: f64,
}

/// One runtime per channel of `c`: a one-channel controller of each.
fn per_channel<const NC: usize>(c: &Controller<NC>) -> Result<Vec<Runtime<NC>>, String> {
    c.channels()
        .iter()
        .map(|ch| Controller::new(c.sample_time, std::slice::from_ref(ch)).map(Runtime::new))
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| "the controller file has no channel".into())
}

impl Adapter {
    /// Loads a controller file.
    ///
    /// # Errors
    /// The file's reason (truncated, corrupted, another version, ...).
    pub fn load(bytes: &[u8]) -> Result<Self, String> {
        let c = AnyController::read(bytes).map_err(|e| e.to_string())?;
        let runtimes = match &c {
            AnyController::States3(c) => Runtimes::States3(per_channel(c)?),
            AnyController::States4(c) => Runtimes::States4(per_channel(c)?),
        };
        Ok(Adapter { runtimes, sample_time: c.sample_time() })
    }

    /// The controller's channels.
    #[must_use]
    pub fn channels(&self) -> usize {
        match &self.runtimes {
            Runtimes::States3(r) => r.len(),
            Runtimes::States4(r) => r.len(),
        }
    }

    /// One sample of one channel: the answer (on a refused sample, the status and the last
    /// command, the runtime's state unchanged).
    pub fn step(&mut self, s: &Sample) -> Answer {
        let channel = usize::from(s.channel);
        let rt = match &mut self.runtimes {
            Runtimes::States3(r) => r.get_mut(channel).map(|rt| step(rt, s, self.sample_time)),
            Runtimes::States4(r) => r.get_mut(channel).map(|rt| step(rt, s, self.sample_time)),
        };
        rt.unwrap_or(Answer {
            channel: s.channel,
            seq: s.seq,
            status: Status::UnknownChannel as u32,
            ..Answer::default()
        })
    }
}

/// One sample of one channel's runtime `rt` (the channel's sample period `sample_time`).
fn step<const NC: usize>(rt: &mut Runtime<NC>, s: &Sample, sample_time: f64) -> Answer {
    let mut a = Answer { channel: s.channel, seq: s.seq, ..Answer::default() };
    let n = s.n.min(s.values.len());
    if rt.controller.channels[0].estimator.is_some() {
        let missed = s.seq.saturating_sub(rt.samples).min(MAX_CATCH_UP);
        let none = [0u8; MAX_VALUES];
        for m in s.seq - missed..s.seq {
            #[allow(clippy::cast_precision_loss)] // the simulator's own `seq * T`
            let t = m as f64 * sample_time;
            let inputs = Inputs {
                t,
                measurements: &s.values[..n],
                arrived: &none[..n],
                references: &[s.reference],
                fins: &[s.fin],
                speed: s.speed,
            };
            // a refused catch-up step changes nothing; the sample itself says why
            rt.step::<Host>(&inputs, &mut [0.0]).ok();
        }
    }
    let mut arrived = [0u8; MAX_VALUES];
    for (flag, &a) in arrived.iter_mut().zip(&s.arrived[..n]) {
        *flag = u8::from(a);
    }
    let inputs = Inputs {
        t: s.t,
        measurements: &s.values[..n],
        arrived: &arrived[..n],
        references: &[s.reference],
        fins: &[s.fin],
        speed: s.speed,
    };
    let mut u = [0.0];
    let status = match rt.step::<Host>(&inputs, &mut u) {
        Ok(_) => Status::Ok,
        Err(StepError::Count { .. } | StepError::OutputCount { .. }) => Status::WrongCount,
        Err(StepError::NonFinite { .. }) => Status::NonFinite,
        Err(StepError::Arrival { .. }) => Status::NotArrived,
        Err(StepError::TimeBackwards) => Status::TimeBackwards,
        Err(StepError::NonFiniteCommand { .. }) => Status::NonFiniteCommand,
    };
    let h = rt.held[0];
    a.status = status as u32;
    a.limited = h.limited;
    a.values = [h.u, h.u_command, h.u_nominal, h.u_switch, h.sigma, h.k, rt.states[0].integral.z];
    a
}
