//! One control channel as a pipeline of typed stages, from the plant state to one plant input:
//!
//! measurement ([`Measurement`]: which plant states) -> sensor ([`Sensor`]: noise,
//! quantisation, delay, read at the [`Sampling`] instants) -> estimator ([`Estimator`]) -> law
//! ([`Law`]: FRSMC continuous, held or digital on its sliding surface, or a baseline
//! autopilot) -> limits ([`Limits`]: magnitude, rate) -> actuator ([`Actuator`]: servo lag),
//! with its reference from a [`ReferenceSource`]. Each stage is one type, validated here once;
//! its per-run state is a field of [`ChannelState`]. The stepper (`sim/stepper.rs`) calls the
//! channel at three places of a step: [`Channel::grid`] (the sample and the grid point's
//! signals), [`Channel::stage`] (an RK4 stage inside the step) and [`Channel::after_step`].

use nalgebra::SVector;

use crate::config::{BaselineEstimation, LawConfig, Reference, SurfaceConfig};
use crate::error::{finite_vec, positive, Error, Result};
use crate::model::actuator::Actuator;
use crate::model::baseline::BaselineAutopilot;
use crate::model::digital::StdMath;
use crate::model::estimator::{Estimator, EstimatorState};
use crate::model::frsmc_law::{self, FrsmcLaw, LawParts};
use crate::model::gain;
use crate::model::law::{Law, LawState};
use crate::model::limits::{Limits, LimitsState, Span};
use crate::model::link::LinkedLaw;
use crate::model::measurement::Measurement;
use crate::model::reference_source::{ReferenceSource, ReferenceState};
use crate::model::sensor::Sensor;
use crate::model::surface;
use crate::model::zigzag::ZigzagLaw;
use crate::model::{check_square, vector, Signals};
use crate::rng::Rng;

/// Where the configuration of a channel sits, for error messages: the single loop's fields
/// (`surface.g`, `plant.a_nominal`) or the general form's (`channels[1].surface.g`).
#[derive(Debug, Clone)]
pub(crate) struct ChannelNames {
    pub nominal_a: String,
    pub nominal_b: String,
    pub nominal_c: String,
    pub states: String,
    pub input: String,
    pub surface: String,
    pub law: String,
    pub reference: String,
}

impl ChannelNames {
    /// The single-loop schema's names (the nominal model is the plant's `a_nominal` or `a`).
    pub(crate) fn single_loop(has_nominal: bool) -> Self {
        ChannelNames {
            nominal_a: if has_nominal { "plant.a_nominal" } else { "plant.a" }.into(),
            nominal_b: "plant.b".into(),
            nominal_c: "plant.c".into(),
            states: "plant.a".into(),
            input: "plant.b".into(),
            surface: "surface".into(),
            law: "law".into(),
            reference: "reference".into(),
        }
    }

    /// The general form's names for `channels[i]`.
    pub(crate) fn channel(i: usize) -> Self {
        let p = format!("channels[{i}]");
        ChannelNames {
            nominal_a: format!("{p}.nominal.a"),
            nominal_b: format!("{p}.nominal.b"),
            nominal_c: format!("{p}.nominal.c"),
            states: format!("{p}.states"),
            input: format!("{p}.input"),
            surface: format!("{p}.surface"),
            law: format!("{p}.law"),
            reference: format!("{p}.reference"),
        }
    }
}

/// An FRSMC channel's configuration, borrowed from either form.
pub(crate) struct ChannelSpec<'a, 's> {
    pub input: usize,
    pub states: &'s [usize],
    pub a: &'a [Vec<f64>],
    pub b: &'a [f64],
    pub c: &'a [f64],
    pub surface: &'a SurfaceConfig,
    pub law: &'a LawConfig,
    pub reference: &'a Reference,
    pub names: ChannelNames,
}

/// The channel's sample instants: every `steps` integration steps, from step 0.
#[derive(Debug, Clone)]
pub(crate) struct Sampling {
    /// T; 0 for a law sampled at every integration step, whatever its length (the zigzag).
    pub period: f64,
    /// Integration steps per sample (set when the channel is tied to the step).
    pub steps: usize,
    /// The field of T, for messages.
    field: String,
}

impl Sampling {
    /// The field of T, for messages.
    pub(crate) fn field(&self) -> &str {
        &self.field
    }
}

/// A validated channel.
#[derive(Debug, Clone)]
pub(crate) struct Channel<'a, const NC: usize> {
    /// The plant input it drives.
    pub input: usize,
    pub measurement: Measurement<NC>,
    /// The sensors of a sampled law, when any is on.
    pub sensor: Option<Sensor<NC>>,
    pub sampling: Sampling,
    pub estimator: Estimator<NC>,
    pub law: Law<NC>,
    pub limits: Limits,
    pub actuator: Actuator,
    pub reference: ReferenceSource<'a>,
}

/// A channel's state during a run: one part per stage.
#[derive(Debug, Clone)]
pub(crate) struct ChannelState<'m, const NC: usize> {
    /// Steps to the next sample (a countdown: no division a step).
    until_sample: usize,
    /// The sensor-noise stream.
    rng: Rng,
    estimator: EstimatorState<NC>,
    law: LawState<'m, NC>,
    limits: LimitsState,
    reference: ReferenceState,
    /// The command the actuator last applied (the estimator's input at the next sample).
    u_applied: f64,
}

impl<'a, const NC: usize> Channel<'a, NC> {
    /// Checks an FRSMC channel against a plant of n states and m inputs and builds it: input,
    /// measurement, nominal model, surface, law, limits, actuator, sensor, reference, in that
    /// order (the order of the messages a caller sees).
    pub(crate) fn try_new(spec: &ChannelSpec<'a, '_>, n: usize, m: usize) -> Result<Self> {
        let names = &spec.names;
        if spec.input >= m {
            return Err(Error::invalid(&names.input, spec.input, &format!("must be a plant input index in 0..{m}")));
        }
        let measurement = Measurement::<NC>::try_new(&names.states, spec.states, n)?;
        check_square(&names.nominal_a, spec.a, NC)?;
        finite_vec(&names.nominal_b, spec.b, NC)?;
        finite_vec(&names.nominal_c, spec.c, NC)?;

        let sf = &names.surface;
        let surface = surface::try_new::<NC>(spec.surface, spec.b, spec.c, sf)?;
        let ao = nalgebra::SMatrix::<f64, NC, NC>::from_fn(|i, j| spec.a[i][j]);
        let b = vector::<NC>(spec.b);
        let (g_a_nominal, inv_gb) = frsmc_law::nominal(&surface, &spec.surface.g, &ao, &b, sf)?;

        let law = spec.law;
        let lf = &names.law;
        let gain = gain::gain::<NC>(law, lf, inv_gb)?;
        let switching = gain::switching(law, lf)?;
        let field = format!("{lf}.sample_time");
        positive(&field, law.sample_time)?;
        let limits = Limits::try_new(&law.actuator, lf)?;
        let actuator = Actuator::try_new(&law.actuator, lf)?;
        let sensor = Sensor::<NC>::try_new(&law.sensor, lf, law.sampled)?;
        let estimator = Estimator::try_new(&law.estimator, &ao, &b, law.sample_time, law.sampled, lf)?;
        let signal = spec.reference.for_run(&names.reference)?;
        let parts = LawParts { surface, g_a_nominal, inv_gb, gain, switching };
        let frsmc = frsmc_law::try_new(parts, law, lf, &ao, (&b, spec.b, &spec.surface.g), limits.any(), n)?;
        Ok(Channel {
            input: spec.input,
            measurement,
            sensor,
            sampling: Sampling { period: law.sample_time, steps: 1, field },
            estimator,
            reference: ReferenceSource::Signal { signal, rate: frsmc.surface.classic },
            law: Law::Frsmc(frsmc),
            limits,
            actuator,
        })
    }

    /// A channel of the baseline autopilot `channels[i]` (its law clamps to the fin's travel
    /// itself; the vehicle's fin servo is a plant state). Without `estimation` its law reads
    /// the plant by role; with it, the block's states through the instruments and the
    /// estimator (`channels[i].states`, `channels[i].nominal`, `channels[i].estimator`), on a
    /// plant of n states.
    pub(crate) fn baseline(
        mut law: BaselineAutopilot,
        i: usize,
        estimation: Option<&BaselineEstimation>,
        n: usize,
    ) -> Result<Self> {
        let p = format!("channels[{i}]");
        let (measurement, estimator) = match estimation {
            None => (Measurement::identity(), Estimator::Direct),
            Some(e) => {
                let measurement = Measurement::<NC>::try_new(&format!("{p}.states"), &e.states, n)?;
                check_square(&format!("{p}.nominal.a"), &e.nominal.a, NC)?;
                finite_vec(&format!("{p}.nominal.b"), &e.nominal.b, NC)?;
                finite_vec(&format!("{p}.nominal.c"), &e.nominal.c, NC)?;
                let a = nalgebra::SMatrix::<f64, NC, NC>::from_fn(|r, c| e.nominal.a[r][c]);
                let estimator =
                    Estimator::try_new(&e.estimator, &a, &vector::<NC>(&e.nominal.b), law.sample_time(), true, &p)?;
                law.read_estimate_of(&measurement.states);
                (measurement, estimator)
            }
        };
        Ok(Channel {
            input: law.input,
            measurement,
            sensor: None,
            sampling: Sampling { period: law.sample_time(), steps: 1, field: format!("{p}.sample_time") },
            estimator,
            reference: ReferenceSource::Setpoint(law.setpoint()),
            law: Law::Baseline(law),
            limits: Limits::none(),
            actuator: Actuator::DIRECT,
        })
    }

    /// The zigzag rudder of `channels[i]`, sampled at every integration step.
    pub(crate) fn zigzag(law: ZigzagLaw, i: usize) -> Self {
        Channel {
            input: law.input,
            measurement: Measurement::identity(),
            sensor: None,
            sampling: Sampling { period: 0.0, steps: 1, field: format!("channels[{i}]") },
            estimator: Estimator::Direct,
            reference: ReferenceSource::Setpoint(0.0),
            law: Law::Zigzag(law),
            limits: Limits::none(),
            actuator: Actuator::DIRECT,
        }
    }

    /// Ties the channel to the integration step h: its sample period in steps, and the rate
    /// limit's products `max_rate * span`, each checked finite.
    pub(crate) fn bind_step(&mut self, h: f64, ratio: fn(f64, f64) -> Option<usize>) -> Result<()> {
        let s = &mut self.sampling;
        if s.period == 0.0 {
            s.steps = 1;
            return Ok(());
        }
        s.steps = ratio(s.period, h).ok_or_else(|| {
            Error::invalid(&s.field, s.period, &format!("must be a whole multiple (>= 1) of solver.dt = {h}"))
        })?;
        self.limits.bind_step(h, s.period)
    }

    /// Records the plant's initial state (the FRSMC surface's zero).
    pub(crate) fn set_start<const N: usize>(&mut self, x0: &SVector<f64, N>) {
        match &mut self.law {
            Law::Frsmc(l) | Law::Linked(LinkedLaw { law: l, .. }) => {
                l.surface.set_start(self.measurement.measure::<N, false>(x0));
            }
            Law::Zigzag(z) => z.set_start(x0),
            Law::Baseline(_) => {}
        }
        self.estimator.set_start(&self.measurement.measure::<N, false>(x0));
    }

    /// Whether the channel measures `0..NC` in order (a baseline law without an estimator
    /// reads the plant by role, and its measurement is `0..NC`, so it does not stand in the way).
    pub(crate) fn is_identity(&self) -> bool {
        match &self.law {
            Law::Frsmc(_) | Law::Linked(_) | Law::Baseline(_) => self.measurement.is_identity(),
            Law::Zigzag(_) => true,
        }
    }

    /// Whether the law reads y_d at RK4's mid-step (the continuous and held FRSMC laws).
    pub(crate) fn reads_reference_mid_step(&self) -> bool {
        matches!(&self.law, Law::Frsmc(l) | Law::Linked(LinkedLaw { law: l, .. }) if !l.digital())
    }

    /// Its output at the plant state x.
    pub(crate) fn output_at<const N: usize>(&self, x: &SVector<f64, N>) -> f64 {
        match &self.law {
            Law::Frsmc(l) | Law::Linked(LinkedLaw { law: l, .. }) => {
                l.surface.output(&self.measurement.measure::<N, false>(x))
            }
            Law::Baseline(b) => b.output(x),
            Law::Zigzag(z) => z.output(x),
        }
    }

    /// What makes its output absolute, for a plant about the operating point `x_op`.
    pub(crate) fn output_offset<const N: usize>(&self, x_op: &SVector<f64, N>) -> f64 {
        match &self.law {
            Law::Frsmc(_) | Law::Linked(_) => self.output_at(x_op),
            Law::Baseline(b) => b.output_offset(),
            Law::Zigzag(z) => z.output_offset(),
        }
    }

    /// The state at the start of a run (channel j's noise stream from the run's seed).
    pub(crate) fn start(&self, seed: u64, j: usize) -> ChannelState<'_, NC> {
        ChannelState {
            until_sample: 0,
            rng: Rng::for_channel(seed, j),
            estimator: self.estimator.start(seed, j),
            law: self.law.start(),
            limits: LimitsState::default(),
            reference: ReferenceState::default(),
            u_applied: 0.0,
        }
    }

    /// y_d and dy_d/dt at t, for times read in increasing order; `system`: the references a
    /// system-level generator holds (empty without one).
    #[inline(always)]
    pub(crate) fn reference_at(&self, t: f64, st: &mut ChannelState<'_, NC>, system: &[(f64, f64)]) -> (f64, f64) {
        self.reference.at(t, &mut st.reference, system)
    }

    /// The grid point at step `step`: at a sample instant, the sensor's reading, the
    /// estimate and the law's sample; then the signals at the grid point (RK4's first stage).
    /// `plain`: its law is [`Channel::plain_law`] (decided once a run).
    #[inline(always)]
    pub(crate) fn grid<const N: usize, const ID: bool>(
        &self,
        st: &mut ChannelState<'_, NC>,
        x: &SVector<f64, N>,
        yd: (f64, f64),
        step: usize,
        plain: bool,
    ) -> Signals {
        // The samples fall on the steps 0, sps, 2 sps, ... (`step % sps == 0`).
        let at_sample = st.until_sample == 0;
        st.until_sample = if at_sample { self.sampling.steps - 1 } else { st.until_sample - 1 };
        let s = match &mut st.law {
            LawState::Frsmc(law, ls) => {
                let xs = self.measurement.measure::<N, ID>(x);
                if at_sample {
                    let read;
                    let seen = match &self.sensor {
                        Some(sensor) => {
                            read = sensor.read(&xs, &mut st.rng);
                            &read
                        }
                        None => &xs,
                    };
                    let xe = self.estimator.update(&mut st.estimator, seen);
                    let delay = self.sensor.is_some_and(|s| s.delay);
                    // the scheduling speed, read from the plant state (model/schedule.rs)
                    let speed = law.schedule.as_ref().map_or(0.0, |s| x[s.state] + s.offset);
                    law.sample::<StdMath>(ls, &self.limits, &st.limits, &xe, yd, step == 0, delay, speed);
                }
                if plain {
                    law.plain(&xs, ls.integral.z, yd.0, law.stage_gain(ls))
                } else {
                    law.grid(ls, &self.limits, &st.limits, &xs, yd)
                }
            }
            // SIL: the sample is the controller's, over the link (model/link.rs)
            LawState::Linked(law, ls, link) => {
                let xs = self.measurement.measure::<N, ID>(x);
                if at_sample {
                    let seen = match &self.sensor {
                        Some(sensor) => sensor.read(&xs, &mut st.rng),
                        None => xs,
                    };
                    let speed = law.schedule.as_ref().map_or(0.0, |s| x[s.state] + s.offset);
                    // read before the estimator opens the next period
                    let fin = Estimator::fin_over_period(&st.estimator);
                    // The simulator's instruments draw the readings (its own filter's estimate
                    // is what the run records as x_hat); the controller filters the same
                    // readings with the same fin.
                    self.estimator.update(&mut st.estimator, &seen);
                    match Estimator::sample_readings(&st.estimator) {
                        Some((readings, arrived)) => link.sample(ls, readings, arrived, yd.0, fin, speed),
                        None => link.sample(ls, seen.as_slice(), &[true; NC], yd.0, fin, speed),
                    }
                }
                law.grid(ls, &self.limits, &st.limits, &xs, yd)
            }
            LawState::Baseline(b, run) => {
                // A mission's guidance drives the baseline through the same slot as FRSMC's.
                let guided = matches!(self.reference, ReferenceSource::System { .. }).then_some(yd);
                // Only a channel with instruments has an estimate of its own to read.
                let xe = (at_sample && self.estimator.records())
                    .then(|| self.estimator.update(&mut st.estimator, &self.measurement.measure::<N, ID>(x)));
                b.grid(run, x, at_sample, guided, xe.as_ref())
            }
            LawState::Zigzag(z, run) => z.grid(run, x, step),
        };
        st.limits.limited = s.limited;
        s
    }

    /// Records what the actuator applied at the grid point: the command `u`, and `fin`, the
    /// fin itself (the plant's actuator state where it has one), the estimator's input.
    #[inline(always)]
    pub(crate) fn applied(&self, st: &mut ChannelState<'_, NC>, u: f64, fin: f64) {
        st.u_applied = u;
        Estimator::applied(&mut st.estimator, fin);
    }

    /// The estimate its law read last, when its estimator has one of its own (recorded as
    /// `x_hat`).
    #[inline(always)]
    pub(crate) fn estimate<'s>(&self, st: &'s ChannelState<'_, NC>) -> Option<&'s SVector<f64, NC>> {
        Estimator::recorded(&st.estimator)
    }

    /// Its instruments' latest readings and whether each arrived since the last call (recorded
    /// as `measurements`).
    #[inline(always)]
    pub(crate) fn take_readings(&self, st: &mut ChannelState<'_, NC>, each: impl FnMut(usize, f64, bool)) {
        Estimator::take_readings(&mut st.estimator, each);
    }

    /// Its instruments' latest readings, held, when it has instruments (what a system-level
    /// reference generator may read of the channel).
    #[inline(always)]
    pub(crate) fn reading<'s>(&self, st: &'s ChannelState<'_, NC>) -> Option<&'s SVector<f64, NC>> {
        Estimator::reading(&st.estimator)
    }

    /// The rate of the surface's integral at the grid point, from its signals `s`.
    #[inline(always)]
    pub(crate) fn grid_rate(&self, st: &ChannelState<'_, NC>, s: &Signals, yd: f64) -> f64 {
        match &st.law {
            LawState::Frsmc(law, _) | LawState::Linked(law, _, _) => law.grid_rate(s, yd),
            LawState::Baseline(..) | LawState::Zigzag(..) => 0.0,
        }
    }

    /// Its law when its RK4 stages need only the law's u and integral rate, with nothing to
    /// decide (`FrsmcLaw::plain_stage`: the paper's continuous law without limits or
    /// anti-windup): the stepper then calls [`Channel::stage_plain`] with it.
    pub(crate) fn plain_law(&self) -> Option<&FrsmcLaw<NC>> {
        match &self.law {
            Law::Frsmc(l) if l.plain_stage(&self.limits) => Some(l),
            _ => None,
        }
    }

    /// The switching gain in force over the step, for [`Channel::stage_plain`].
    #[inline(always)]
    pub(crate) fn stage_gain(&self, st: &ChannelState<'_, NC>) -> f64 {
        match &st.law {
            LawState::Frsmc(law, ls) | LawState::Linked(law, ls, _) => law.stage_gain(ls),
            LawState::Baseline(..) | LawState::Zigzag(..) => 0.0,
        }
    }

    /// [`Channel::stage`] of a channel whose law is `law` = [`Channel::plain_law`], under the
    /// gain `k` = [`Channel::stage_gain`]: the same numbers, with no dispatch on the law's kind.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn stage_plain<const N: usize, const ID: bool, const L: usize>(
        &self,
        law: &FrsmcLaw<NC>,
        xs: &SVector<f64, N>,
        z: f64,
        yd: f64,
        k: f64,
        servo: &SVector<f64, L>,
        j: usize,
    ) -> (f64, f64, f64) {
        let (u, dz) = law.stage_plain(&self.measurement.measure::<N, ID>(xs), z, yd, k);
        let (ua, rate) = self.actuator.apply(servo, j, u);
        (ua, rate, dz)
    }

    /// An RK4 stage inside the step at the plant state `xs`, the integral `z` and the servo
    /// states `servo`: what the actuator applies, the servo's rate and the integral's rate.
    /// `u_grid` is the grid point's command (a baseline law's is held over the step).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn stage<const N: usize, const ID: bool, const L: usize>(
        &self,
        st: &ChannelState<'_, NC>,
        xs: &SVector<f64, N>,
        z: f64,
        r: (f64, f64),
        u_grid: f64,
        span: Span,
        servo: &SVector<f64, L>,
        j: usize,
    ) -> (f64, f64, f64) {
        let (u, dz) = match &st.law {
            LawState::Frsmc(law, ls) | LawState::Linked(law, ls, _) => {
                let xm = self.measurement.measure::<N, ID>(xs);
                law.stage(ls, &self.limits, &xm, z, r, u_grid, span)
            }
            LawState::Baseline(..) | LawState::Zigzag(..) => (u_grid, 0.0),
        };
        let (ua, rate) = self.actuator.apply(servo, j, u);
        (ua, rate, dz)
    }

    /// Whether its stages hold the grid point's command whatever the stage's state, with no
    /// integral rate: the digital FRSMC law once it has sampled, the baseline autopilot, the
    /// zigzag; no servo lag. A step in which every channel holds may step the plant alone
    /// under held inputs (the lane step, `vehicle/lane_runs.rs`).
    #[inline(always)]
    pub(crate) fn holds(&self, st: &ChannelState<'_, NC>) -> bool {
        let law = match &st.law {
            LawState::Frsmc(law, ls) => law.digital() && ls.held.is_some(),
            LawState::Baseline(..) | LawState::Zigzag(..) => true,
            LawState::Linked(..) => false,
        };
        law && !self.actuator.lagged()
    }

    /// The surface's integral (0 for a law without one).
    #[inline(always)]
    pub(crate) fn integral(&self, st: &ChannelState<'_, NC>) -> f64 {
        match &st.law {
            LawState::Frsmc(_, ls) | LawState::Linked(_, ls, _) => ls.integral.z,
            LawState::Baseline(..) | LawState::Zigzag(..) => 0.0,
        }
    }

    /// After the RK4 step: the integral RK4 advanced, and the rate limit's anchor, the grid
    /// point's command `u_grid`.
    #[inline(always)]
    pub(crate) fn after_step(&self, st: &mut ChannelState<'_, NC>, z: f64, u_grid: f64) {
        if let LawState::Frsmc(_, ls) | LawState::Linked(_, ls, _) = &mut st.law {
            ls.integral.z = z;
        }
        // A limit only binds once there is a previous value; the first grid point is free.
        if self.limits.rate_limited() {
            st.limits.anchor = Some(u_grid);
        }
    }

    /// Whether the fuzzy gain ended the run at its upper clamp.
    pub(crate) fn gain_at_clamp(&self, st: &ChannelState<'_, NC>) -> bool {
        match &st.law {
            LawState::Frsmc(law, ls) | LawState::Linked(law, ls, _) => law.at_clamp(ls),
            LawState::Baseline(..) | LawState::Zigzag(..) => false,
        }
    }

    /// The law's own signals at the last grid point (see `LawState::internals`).
    pub(crate) fn internals(&self, st: &ChannelState<'_, NC>) -> [f64; 2] {
        st.law.internals()
    }

    /// Whether its law has signals of its own to record (the baseline autopilot's).
    pub(crate) fn has_internals(&self) -> bool {
        matches!(self.law, Law::Baseline(_))
    }

    /// Whether the last grid point switched its relay (the zigzag's rudder).
    #[inline(always)]
    pub(crate) fn switched(&self, st: &ChannelState<'_, NC>) -> bool {
        st.law.switched()
    }

    /// Whether its law is a relay whose switch times the run reports.
    pub(crate) fn is_relay(&self) -> bool {
        matches!(self.law, Law::Zigzag(_))
    }
}
