//! The controller file's runtime as the controller process steps it: the one place that
//! knows the law crate's controller API (version 2 of the file: the measurements with their
//! arrived flags, the schedule's speed). The sample packet carries no fin position yet, so
//! a channel with a filter (which predicts with the fin applied) is refused on the
//! simulator's side (`attach`); the runtime ignores the fin on every other channel.
//!
//! Each channel runs in a runtime of its own (a one-channel controller of the file's
//! channel), stepped by its own packets: the runtime's channels are independent, so this is
//! the file's controller, and a lost packet of one channel leaves the others' steps alone.

use frsmc_law::controller::{Controller, Inputs, Runtime, StepError};
use frsmc_law::Host;

use crate::packet::{Answer, Sample, Status, MAX_VALUES};

/// States per channel of the version 1 file (the vehicles' steering and diving blocks).
pub const NC: usize = 3;

/// A loaded controller, one runtime per channel.
pub struct Adapter {
    runtimes: Vec<Runtime<NC>>,
}

impl Adapter {
    /// Loads a controller file.
    ///
    /// # Errors
    /// The file's reason (truncated, corrupted, another version, ...).
    pub fn load(bytes: &[u8]) -> Result<Self, String> {
        let c = Controller::<NC>::read(bytes).map_err(|e| e.to_string())?;
        let runtimes = c
            .channels()
            .iter()
            .map(|ch| Controller::new(c.sample_time, std::slice::from_ref(ch)).map(Runtime::new))
            .collect::<Option<Vec<_>>>()
            .ok_or("the controller file has no channel")?;
        Ok(Adapter { runtimes })
    }

    /// The controller's channels.
    #[must_use]
    pub fn channels(&self) -> usize {
        self.runtimes.len()
    }

    /// One sample of one channel: the answer (on a refused sample, the status and the last
    /// command, the runtime's state unchanged).
    pub fn step(&mut self, s: &Sample) -> Answer {
        let mut a = Answer { channel: s.channel, seq: s.seq, ..Answer::default() };
        let Some(rt) = self.runtimes.get_mut(usize::from(s.channel)) else {
            a.status = Status::UnknownChannel as u32;
            return a;
        };
        let n = s.n.min(s.values.len());
        let mut arrived = [0u8; MAX_VALUES];
        for (flag, &a) in arrived.iter_mut().zip(&s.arrived[..n]) {
            *flag = u8::from(a);
        }
        let inputs = Inputs {
            t: s.t,
            measurements: &s.values[..n],
            arrived: &arrived[..n],
            references: &[s.reference],
            fins: &[0.0],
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
}
