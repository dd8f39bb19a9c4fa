//! Software-in-the-loop's law kind (issue 23): an FRSMC channel whose sample comes from a
//! [`Link`] to a controller that runs the law elsewhere (in this process, or in another one
//! over UDP: the crate `frsmc-sil`), not from the law evaluated here. The stepper knows no
//! link: the channel's grid point (`model/channel.rs`) hands the sample's measurements (its
//! measured states, or its instruments' readings with their arrived flags and the fin over the
//! period for a channel with an estimator), its reference and the speed to the link and
//! applies the answer as the law's held signals, so
//! the grid point's and the RK4 stages' arithmetic is the in-process law's own, and a
//! lossless lock-step run equals the in-process one bit for bit.
//!
//! The degradations are the simulator's (the controller never sees them): a packet lost with a
//! probability (one seeded stream per channel) is never sent, and an answer applied a number
//! of samples late. A sample without a fresh answer holds the last one applied (the fins stay
//! where they are; 0, the trim, before the first), and is counted as missed in the
//! [`LinkReport`].

use std::collections::VecDeque;
use std::sync::{Arc, Mutex};

use crate::error::{Error, Result};
use crate::model::frsmc_law::{FrsmcLaw, FrsmcState};
use crate::model::Signals;
use crate::rng::Rng;

/// One channel's sample as the controller receives it.
#[derive(Debug, Clone, Copy)]
pub struct LinkSample<'a> {
    /// The channel's index in the run.
    pub channel: usize,
    /// The channel's sample number (0 at t = 0; a lost sample's number is not sent).
    pub seq: u64,
    /// The sample's time, `seq * T` (s).
    pub t: f64,
    /// The measured states, or with an estimator its instruments' latest readings, as
    /// deviations from the trim (the law's coordinates).
    pub measurements: &'a [f64],
    /// Per measurement: whether it arrived at this sample (always, for measured states).
    pub arrived: &'a [bool],
    /// The reference y_d (a deviation too).
    pub reference: f64,
    /// The fin the servo applied over the period that ends at this sample (the mean of its
    /// positions at the period's integration steps; 0 at the first sample and without an
    /// estimator, which ignores it).
    pub fin: f64,
    /// The scheduling speed (0 without a schedule).
    pub speed: f64,
}

/// What the controller answers for one sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LinkAnswer {
    /// The law's signals at the sample (the command `u` and how it was made).
    pub signals: Signals,
    /// The surface's integral after the sample (what the law's grid point reads).
    pub z: f64,
    /// 0: stepped; otherwise the controller refused the step (its reason's code) and
    /// `signals` hold its last command.
    pub status: u32,
}

/// A controller the simulator exchanges samples with: the in-process runtime, or a process
/// over UDP (`frsmc-sil`). An `Err` ends the run with its text.
pub trait Link: Send {
    /// One sample of one channel, answered in lock-step.
    ///
    /// # Errors
    /// Why no answer came (a timeout, a dead controller, a malformed answer).
    fn exchange(&mut self, sample: &LinkSample<'_>) -> std::result::Result<LinkAnswer, String>;
}

/// What the simulator does to the link (latency, loss), on its side.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Degradation {
    /// Samples between a measurement and the use of its answer (0: lock-step).
    pub latency: usize,
    /// Probability that a sample's packet is lost, in [0, 1).
    pub loss: f64,
    /// The seed of the losses' streams.
    pub seed: u64,
}

/// How the link served each channel.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LinkReport {
    /// Samples taken, per channel.
    pub samples: Vec<u64>,
    /// Packets lost (drawn), per channel.
    pub lost: Vec<u64>,
    /// Samples that applied no fresh answer (lost, still under way, or refused by the
    /// controller), per channel.
    pub missed: Vec<u64>,
    /// The numbers of those samples, per channel: at each the last applied command was held.
    pub held: Vec<Vec<u64>>,
}

struct Driver {
    link: Box<dyn Link>,
    degradation: Degradation,
    /// Per channel: the sample period, the losses' stream, the answers under way (None: lost),
    /// the last applied answer.
    periods: Vec<f64>,
    rngs: Vec<Rng>,
    under_way: Vec<VecDeque<Option<LinkAnswer>>>,
    last: Vec<LinkAnswer>,
    report: LinkReport,
    error: Option<String>,
}

/// A link shared by the channels of one run (they sample in turn), with its degradation and
/// its report.
#[derive(Clone)]
pub struct SharedLink(Arc<Mutex<Driver>>);

impl std::fmt::Debug for SharedLink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SharedLink")
    }
}

/// The losses' streams: channel j draws from `Rng::for_channel(seed ^ LOSS_STREAM, j)`, one
/// uniform variate a sample, lost below the probability.
pub const LOSS_STREAM: u64 = 0x5115_5115_5115_5115;

impl SharedLink {
    /// A link with its degradation (`sil.latency`, `sil.loss` checked).
    ///
    /// # Errors
    /// [`Error::Invalid`] on `sil.loss` outside [0, 1) or `sil.latency` beyond 10 000 samples.
    pub fn new(link: Box<dyn Link>, degradation: Degradation) -> Result<Self> {
        let loss = degradation.loss;
        if !(loss.is_finite() && (0.0..1.0).contains(&loss)) {
            return Err(Error::invalid("sil.loss", loss, "must be a probability in [0, 1)"));
        }
        if degradation.latency > 10_000 {
            return Err(Error::invalid("sil.latency", degradation.latency, "must be at most 10000 samples"));
        }
        Ok(SharedLink(Arc::new(Mutex::new(Driver {
            link,
            degradation,
            periods: Vec::new(),
            rngs: Vec::new(),
            under_way: Vec::new(),
            last: Vec::new(),
            report: LinkReport::default(),
            error: None,
        }))))
    }

    /// The report so far.
    #[must_use]
    pub fn report(&self) -> LinkReport {
        self.0.lock().map(|d| d.report.clone()).unwrap_or_default()
    }

    /// Why the link stopped the run, if it did.
    #[must_use]
    pub fn error(&self) -> Option<String> {
        match self.0.lock() {
            Ok(d) => d.error.clone(),
            Err(_) => Some("the link's state was poisoned by a panic".into()),
        }
    }

    /// Registers channel `j` (sample period T, at most `samples` samples) and sizes its state
    /// once, so that no sample allocates.
    fn register(&self, j: usize, period: f64, samples: usize) -> Result<()> {
        let mut d = self.0.lock().map_err(|_| Error::invalid("sil", "the link", "was poisoned by a panic"))?;
        let seed = d.degradation.seed ^ LOSS_STREAM;
        let latency = d.degradation.latency;
        while d.periods.len() <= j {
            let k = d.periods.len();
            d.periods.push(0.0);
            d.rngs.push(Rng::for_channel(seed, k));
            d.under_way.push(VecDeque::with_capacity(latency + 1));
            d.last.push(LinkAnswer::default());
            d.report.samples.push(0);
            d.report.lost.push(0);
            d.report.missed.push(0);
            d.report.held.push(Vec::new());
        }
        d.periods[j] = period;
        d.report.held[j].reserve(samples);
        Ok(())
    }

    /// Channel j's sample: the answer to apply (a fresh one, or the last one held), or None
    /// when the link failed (its error kept for [`SharedLink::error`]).
    fn sample(&self, j: usize, inputs: SampleInputs<'_>) -> Option<LinkAnswer> {
        let SampleInputs { measurements, arrived, reference, fin, speed } = inputs;
        let mut guard = self.0.lock().ok()?;
        let d = &mut *guard;
        if d.error.is_some() || j >= d.periods.len() {
            return None;
        }
        let seq = d.report.samples[j];
        d.report.samples[j] += 1;
        let lost = d.degradation.loss > 0.0 && d.rngs[j].uniform() < d.degradation.loss;
        let fresh = if lost {
            d.report.lost[j] += 1;
            None
        } else {
            #[allow(clippy::cast_precision_loss)]
            let t = seq as f64 * d.periods[j];
            let s = LinkSample { channel: j, seq, t, measurements, arrived, reference, fin, speed };
            match d.link.exchange(&s) {
                Ok(a) => Some(a),
                Err(e) => {
                    d.error = Some(format!("channels[{j}], sample {seq} (t = {t} s): {e}"));
                    return None;
                }
            }
        };
        let queue = &mut d.under_way[j];
        queue.push_back(fresh);
        let due = if queue.len() > d.degradation.latency { queue.pop_front().flatten() } else { None };
        match due {
            Some(a) => {
                d.last[j] = a;
                if a.status != 0 {
                    d.report.missed[j] += 1;
                    d.report.held[j].push(seq);
                }
            }
            None => {
                d.report.missed[j] += 1;
                d.report.held[j].push(seq);
            }
        }
        Some(d.last[j])
    }
}

/// What a channel gives the link at a sample ([`LinkSample`]'s fields but the numbering).
#[derive(Clone, Copy)]
struct SampleInputs<'a> {
    measurements: &'a [f64],
    arrived: &'a [bool],
    reference: f64,
    fin: f64,
    speed: f64,
}

/// An FRSMC law whose samples come from a link: the law itself is kept for the grid point's
/// output and sigma and the RK4 stages' held command.
#[derive(Debug, Clone)]
pub(crate) struct LinkedLaw<const NC: usize> {
    pub law: FrsmcLaw<NC>,
    channel: usize,
    link: SharedLink,
}

impl<const NC: usize> LinkedLaw<NC> {
    /// The sample: the link's answer becomes the law's held signals and its integral; a failed
    /// link holds a non-finite command, which stops the run at this grid point (the caller
    /// reports the link's error in its place).
    pub(crate) fn sample(
        &self,
        st: &mut FrsmcState,
        measurements: &[f64],
        arrived: &[bool],
        yd: f64,
        fin: f64,
        speed: f64,
    ) {
        let inputs = SampleInputs { measurements, arrived, reference: yd, fin, speed };
        match self.link.sample(self.channel, inputs) {
            Some(a) => {
                st.held = Some(a.signals);
                st.integral.z = a.z;
                st.k = a.signals.k;
            }
            None => st.held = Some(Signals { u: f64::NAN, u_command: f64::NAN, ..Signals::default() }),
        }
    }
}

/// Puts the FRSMC channels of a built model on the link: each must be a digital law (what the
/// controller's runtime runs as the simulator does), reading its states or filtering its
/// instruments. `steps`: the run's integration steps (bounds each channel's samples).
pub(crate) fn attach<const NC: usize>(
    channels: &mut [crate::model::Channel<'_, NC>],
    link: &SharedLink,
    steps: usize,
) -> Result<()> {
    use crate::model::Law;
    for (j, ch) in channels.iter_mut().enumerate() {
        let law = match &ch.law {
            Law::Frsmc(l) if l.digital() => *l,
            Law::Frsmc(l) if l.sampled() => {
                // The runtime advances eq. (5)'s integral at the samples (the digital law's
                // way); the held law's is integrated with the plant, which the controller is not.
                return Err(Error::invalid(
                    format!("channels[{j}].law.discretization"),
                    "held",
                    "must be \"digital\" in a SIL run: the controller's runtime advances the surface's \
                     integral at the samples, and the held law's integral is integrated with the plant",
                ));
            }
            Law::Frsmc(_) => {
                return Err(Error::invalid(
                    format!("channels[{j}].law.sampled"),
                    false,
                    "must be true in a SIL run: the controller runs at the samples",
                ))
            }
            _ => {
                return Err(Error::invalid(
                    format!("channels[{j}].kind"),
                    "not frsmc",
                    "a SIL run links FRSMC channels",
                ))
            }
        };
        link.register(j, ch.sampling.period, steps / ch.sampling.steps.max(1) + 1)?;
        ch.law = Law::Linked(LinkedLaw { law, channel: j, link: link.clone() });
    }
    Ok(())
}
