//! The controller file's runtime as the controller process steps it: the one place that
//! knows the law crate's controller API (version 1 of the file: the measured states
//! themselves, every one needed at every step), so that the controller file's next version
//! (the estimator's readings with their arrived flags, the schedule's speed) changes this
//! file only.
//!
//! Each channel runs in a runtime of its own (a one-channel controller of the file's
//! channel), stepped by its own packets: the runtime's channels are independent, so this is
//! the file's controller, and a lost packet of one channel leaves the others' steps alone.

use frsmc_law::controller::{Controller, Runtime, StepError};
use frsmc_law::Elementary;

use crate::packet::{Answer, Sample, Status};

/// States per channel of the version 1 file (the vehicles' steering and diving blocks).
pub const NC: usize = 3;

/// The platform's elementary functions, the simulator's own (bit for bit).
struct Host;

impl Elementary for Host {
    fn exp(x: f64) -> f64 {
        x.exp()
    }
    fn ln(x: f64) -> f64 {
        x.ln()
    }
}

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
        let values = &s.values[..s.n.min(s.values.len())];
        let status = if s.arrived[..values.len()].iter().any(|a| !a) {
            Status::NotArrived
        } else {
            let mut u = [0.0];
            match rt.step::<Host>(s.t, values, &[s.reference], &mut u) {
                Ok(()) => Status::Ok,
                Err(StepError::Count { .. } | StepError::OutputCount { .. }) => Status::WrongCount,
                Err(StepError::NonFinite { .. }) => Status::NonFinite,
                Err(StepError::TimeBackwards) => Status::TimeBackwards,
                Err(StepError::NonFiniteCommand { .. }) => Status::NonFiniteCommand,
            }
        };
        let h = rt.held[0];
        a.status = status as u32;
        a.limited = h.limited;
        a.values = [h.u, h.u_command, h.u_nominal, h.u_switch, h.sigma, h.k, rt.states[0].integral.z];
        a
    }
}
