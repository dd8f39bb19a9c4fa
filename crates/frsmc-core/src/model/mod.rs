//! Validated construction ("parse, don't validate"): a configuration of [`crate::config`]
//! becomes a [`Model`] in fixed-size form, or an error naming the field. Every number the loop
//! derives from the configuration (1/Phi, g^T b and the law's coefficients, gain sums, the
//! rate limit's products with the step) is computed here, once, and checked finite; the
//! stepper of [`crate::sim`] then runs on it without re-checking anything.

use nalgebra::{SMatrix, SVector};

use crate::config::{MetricsConfig, RecordConfig, SimConfig, SolverConfig, SystemChannel, SystemConfig};
use crate::dynamics::Dynamics;
use crate::error::{finite, finite_vec, positive, Error, RecordFields, Result};
use crate::sim::Stepping;
use crate::vehicle::CommandProfile;

mod actuator;
pub(crate) mod baseline;
mod channel;
pub(crate) mod digital;
mod disturbance;
mod estimator;
mod frsmc_law;
mod gain;
mod law;
mod limits;
pub mod link;
mod measurement;
mod plant;
pub(crate) mod reference;
mod reference_source;
mod schedule;
mod sensor;
mod signals;
mod surface;
mod tuner;
mod zigzag;

pub(crate) use baseline::{BaselineAutopilot, VehicleFrame};
pub(crate) use channel::{Channel, ChannelNames, ChannelSpec, ChannelState};
pub(crate) use estimator::Estimator;
pub(crate) use law::Law;
pub(crate) use limits::Span;
pub use plant::LtiPlant;
pub(crate) use plant::{check_disturbances, check_single_loop_plant};
pub(crate) use reference_source::ReferenceSource;
pub(crate) use signals::Signals;
pub use tuner::FuzzyTuner;

/// Largest plant order the single-loop form is compiled for.
pub const MAX_ORDER: usize = 12;

/// Largest magnitude allowed for a coefficient of the control law (eqs. 12-13).
pub const MAX_LAW_GAIN: f64 = 1e100;

/// Margin, in units of the dot product's own rounding, within which `g^T b` counts as zero.
pub const GB_ULPS: f64 = 16.0;

/// Refuses `g^T b`, the divisor of the control law (eqs. 12-13), naming `field`, when it is
/// zero to within the rounding of the dot product itself, `GB_ULPS n eps sum |g_i b_i|`.
///
/// The one check of it: the binding's `surface_gb` gives it to the design functions, so that a
/// design is refused (or accepted) there exactly as a run refuses it. The bound scales with the
/// terms summed: a norm-based `|g| |b|` would refuse valid designs whose `g` has large entries
/// orthogonal to `b` (a fast 4th-order design has `|g|` ~ 6e12 with `g^T b = 1` exactly).
///
/// # Errors
/// [`Error::Invalid`] on `field`: a zero or non-finite `g^T b`, or `g` and `b` of different
/// lengths.
pub fn check_gb(field: &str, g: &[f64], b: &[f64]) -> Result<()> {
    if g.len() != b.len() {
        return Err(Error::shape(field, format!("{} values (one per state)", b.len()), g.len().to_string()));
    }
    let gb: f64 = g.iter().zip(b).map(|(gi, bi)| gi * bi).sum();
    let terms: f64 = g.iter().zip(b).map(|(gi, bi)| (gi * bi).abs()).sum();
    #[allow(clippy::cast_precision_loss)] // n <= a few dozen
    let bound = GB_ULPS * g.len() as f64 * f64::EPSILON * terms;
    if !gb.is_finite() || gb.abs() <= bound {
        return Err(Error::invalid(
            field,
            format!("{g:?} (g^T b = {gb:e}, sum |g_i b_i| = {terms:e})"),
            "g^T b is zero to within the rounding of the dot product: the control law (eqs. 12-13) \
             divides by it",
        ));
    }
    Ok(())
}

/// Sizes of a validated run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunPlan {
    /// Plant order n.
    pub n: usize,
    /// Integration steps.
    pub steps: usize,
    /// Integration steps per controller sample period T (of the first channel).
    pub steps_per_sample: usize,
    /// Samples recorded (0 when the trajectory is not kept).
    pub samples: usize,
}

/// A run must take fewer integration steps than this (beyond it, `t_final / dt` is not exact
/// in f64 to the tolerance [`whole_ratio`] uses).
const MAX_STEPS: f64 = 1e15;

/// `x / y` as a whole number, if it is one to within round-off.
fn whole_ratio(x: f64, y: f64) -> Option<usize> {
    let r = x / y;
    let k = r.round();
    if k >= 1.0 && (r - k).abs() <= 1e-9 * k.max(1.0) && k < MAX_STEPS {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        Some(k as usize)
    } else {
        None
    }
}

/// Copies checked rows into a fixed-size matrix.
pub(crate) fn matrix<const N: usize>(rows: &[Vec<f64>]) -> SMatrix<f64, N, N> {
    SMatrix::from_fn(|i, j| rows[i][j])
}

/// Copies a checked slice into a fixed-size vector.
pub(crate) fn vector<const N: usize>(v: &[f64]) -> SVector<f64, N> {
    SVector::from_fn(|i, _| v[i])
}

/// Checks that `a` is n x n with finite entries.
pub(crate) fn check_square(field: &str, a: &[Vec<f64>], n: usize) -> Result<()> {
    if a.len() != n {
        return Err(Error::shape(field, format!("{n}x{n}"), format!("{} rows", a.len())));
    }
    for (i, row) in a.iter().enumerate() {
        if row.len() != n {
            return Err(Error::shape(field, format!("{n}x{n}"), format!("row {i} of length {}", row.len())));
        }
        for (j, v) in row.iter().enumerate() {
            finite(&format!("{field}[{i}][{j}]"), *v)?;
        }
    }
    Ok(())
}

/// The run-wide settings every form shares, borrowed from the configuration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RunSettings<'a> {
    pub solver: &'a SolverConfig,
    pub record: &'a RecordConfig,
    pub metrics: &'a MetricsConfig,
    /// The sensor noise's seed.
    pub seed: u64,
}

/// A validated run: the true plant, the channels that drive its inputs and the run's settings.
pub struct Model<'a, P, const N: usize, const M: usize, const NC: usize, const C: usize> {
    pub(crate) plant: P,
    pub(crate) channels: [Channel<'a, NC>; C],
    /// The plant input between channel updates: held values, then each channel's own entry.
    pub(crate) inputs: SVector<f64, M>,
    /// The command profiles of the inputs no channel drives, `(input, profile)`: the stage
    /// before the channels, evaluated at every grid point and RK4 stage.
    pub(crate) profiles: Vec<(usize, &'a CommandProfile)>,
    /// Whether the plant input is recorded (`Trajectory::inputs`): with profiles or no channel.
    pub(crate) record_inputs: bool,
    /// The integrator.
    pub(crate) stepping: Stepping,
    pub(crate) x0: SVector<f64, N>,
    pub(crate) plan: RunPlan,
    pub(crate) h: f64,
    pub(crate) bound: f64,
    pub(crate) every: usize,
    /// Whether the last step is recorded whatever `every` (`record.last`).
    pub(crate) record_last: bool,
    pub(crate) band: f64,
    /// The metrics the run accumulates (`metrics.select`).
    pub(crate) metrics: crate::sim::metrics::MetricSet,
    pub(crate) trajectory: bool,
    /// The sensor noise's seed (channel j draws from `Rng::for_channel(seed, j)`).
    pub(crate) seed: u64,
    /// A mission's guidance, the reference generator of its channels.
    pub(crate) guided: Option<crate::guidance::GuidedReference>,
}

/// Bytes one recorded sample takes: t, the n states and eight signals per channel.
pub(crate) fn sample_bytes(n: usize, channels: usize) -> u64 {
    (1 + n as u64 + 8 * channels as u64) * 8
}

impl<'a, P: Dynamics<N, M>, const N: usize, const M: usize, const NC: usize, const C: usize> Model<'a, P, N, M, NC, C> {
    /// Puts a model together from a built plant and built channels, checking the run-wide
    /// settings (and each channel's sample period against the step).
    pub(crate) fn assemble(
        plant: P,
        mut channels: [Channel<'a, NC>; C],
        inputs: SVector<f64, M>,
        x0: SVector<f64, N>,
        run: RunSettings<'_>,
    ) -> Result<Self> {
        let dt = positive("solver.dt", run.solver.dt)?;
        let tf = positive("solver.t_final", run.solver.t_final)?;
        positive("solver.divergence_bound", run.solver.divergence_bound)?;
        if tf / dt >= MAX_STEPS {
            return Err(Error::invalid(
                "solver.t_final",
                tf,
                &format!(
                    "would need t_final / dt = {:e} steps with solver.dt = {dt}; a run must have fewer than {MAX_STEPS:e}",
                    tf / dt
                ),
            ));
        }
        let steps = whole_ratio(tf, dt).ok_or_else(|| {
            Error::invalid("solver.t_final", tf, &format!("must be a whole multiple of solver.dt = {dt}"))
        })?;
        for ch in &mut channels {
            ch.bind_step(dt, whole_ratio)?;
        }
        if run.record.every == 0 {
            return Err(Error::invalid("record.every", 0, "must be >= 1"));
        }
        let band = run.metrics.settling_band;
        if !(band.is_finite() && band > 0.0) {
            return Err(Error::invalid("metrics.settling_band", band, "must be a finite number > 0"));
        }
        let metrics = crate::sim::metrics::MetricSet::from_names(run.metrics.select.as_deref())?;
        let every = run.record.every;
        let tail = run.record.last && steps % every != 0;
        let samples = if run.record.trajectory { steps / every + 1 + usize::from(tail) } else { 0 };
        let bytes = (samples as u64).saturating_mul(sample_bytes(N, C));
        if bytes > run.record.max_bytes {
            return Err(Error::TooLarge {
                samples: samples as u64,
                bytes,
                limit: run.record.max_bytes,
                names: RecordFields::GENERAL,
            });
        }
        let stepping = run.solver.stepping;
        if stepping == Stepping::Reference {
            if let Some(ch) = channels.iter().find(|c| c.sampling.steps != 1) {
                return Err(Error::invalid(
                    "solver.dt",
                    dt,
                    &format!(
                        "must equal {} = {} with solver.stepping = \"reference\" (forward Euler at the sample time)",
                        ch.sampling.field(),
                        ch.sampling.period
                    ),
                ));
            }
            if plant.reference_step(0.0, dt, &x0, &inputs).is_none() {
                return Err(Error::invalid(
                    "solver.stepping",
                    "\"reference\"",
                    &format!(
                        "is the reference implementation's stepping of a vehicle (plant.type = {}); this plant \
                         steps by \"rk4\"",
                        crate::vehicle::vehicle_types()
                    ),
                ));
            }
        }
        for ch in &mut channels {
            ch.set_start(&x0);
        }
        let steps_per_sample = channels.first().map_or(1, |c| c.sampling.steps);
        Ok(Model {
            plant,
            channels,
            inputs,
            x0,
            plan: RunPlan { n: N, steps, steps_per_sample, samples },
            h: dt,
            bound: run.solver.divergence_bound,
            every: run.record.every,
            record_last: run.record.last,
            band,
            metrics,
            trajectory: run.record.trajectory,
            seed: run.seed,
            guided: None,
            profiles: Vec::new(),
            record_inputs: C == 0 && run.record.trajectory,
            stepping,
        })
    }

    /// Puts the command profiles on the inputs, and records the plant input when there are
    /// any, re-checking the records' size with its rows (`record.max_bytes`).
    pub(crate) fn with_profiles(
        mut self,
        profiles: Vec<(usize, &'a CommandProfile)>,
        record: &RecordConfig,
    ) -> Result<Self> {
        self.record_inputs = record.trajectory && (C == 0 || !profiles.is_empty());
        self.profiles = profiles;
        let bytes = self.record_bytes();
        if bytes > record.max_bytes {
            return Err(Error::TooLarge {
                samples: self.plan.samples as u64,
                bytes,
                limit: record.max_bytes,
                names: RecordFields::GENERAL,
            });
        }
        Ok(self)
    }

    /// Bytes the records take: t, the n states, eight signals per channel, the m inputs and
    /// the laws' own signals when they are recorded.
    pub(crate) fn record_bytes(&self) -> u64 {
        let inputs = if self.record_inputs { 8 * M as u64 } else { 0 };
        let law = if self.records_law_signals() { 16 * C as u64 } else { 0 };
        (self.plan.samples as u64).saturating_mul(sample_bytes(N, C) + inputs + law)
    }

    /// Whether some channel's law has signals of its own to record.
    pub(crate) fn records_law_signals(&self) -> bool {
        self.channels.iter().any(Channel::has_internals)
    }

    /// The plant input before the channels at time t: the held values, each profile's value.
    #[inline(always)]
    pub(crate) fn inputs_at(&self, t: f64) -> SVector<f64, M> {
        let mut u = self.inputs;
        for &(k, p) in &self.profiles {
            if let Some(slot) = u.get_mut(k) {
                *slot = p.eval(t);
            }
        }
        u
    }

    /// Whether a channel has an actuator servo lag (a state the stepper then integrates).
    pub(crate) fn lagged(&self) -> bool {
        self.channels.iter().any(|c| c.actuator.lagged())
    }

    /// The sizes of the run.
    #[must_use]
    pub fn plan(&self) -> RunPlan {
        self.plan
    }
}

/// Checks an optional initial state of length n (zeros when omitted).
fn initial_state<const N: usize>(x0: Option<&[f64]>) -> Result<SVector<f64, N>> {
    match x0 {
        Some(x0) => {
            finite_vec("x0", x0, N)?;
            Ok(vector::<N>(x0))
        }
        None => Ok(SVector::zeros()),
    }
}

impl<'a, const N: usize> Model<'a, LtiPlant<'a, N, 1>, N, 1, N, 1> {
    /// The single loop of the paper (`plant {a, a_nominal, b, c}`, `surface`, `law`,
    /// `reference`) as the one-channel model: the channel drives input 0, measures every state
    /// in order and designs on `(a_nominal or a, b, c)`.
    pub fn try_new(cfg: &'a SimConfig) -> Result<Self> {
        let p = &cfg.plant;
        check_single_loop_plant(p, N)?;
        let states: Vec<usize> = (0..N).collect();
        let spec = ChannelSpec {
            input: 0,
            states: &states,
            a: p.nominal(),
            b: &p.b,
            c: &p.c,
            surface: &cfg.surface,
            law: &cfg.law,
            reference: &cfg.reference,
            names: ChannelNames::single_loop(p.a_nominal.is_some()),
        };
        let channel = Channel::<N>::try_new(&spec, N, 1)?;
        check_disturbances("disturbances", &cfg.disturbances, N)?;
        let x0 = initial_state::<N>(cfg.x0.as_deref())?;
        let plant = LtiPlant::single_input(&p.a, &p.b, &cfg.disturbances);
        let run = RunSettings { solver: &cfg.solver, record: &cfg.record, metrics: &cfg.metrics, seed: cfg.seed };
        Model::assemble(plant, [channel], SVector::zeros(), x0, run)
    }
}

/// Builds the channels of the general form (`channels[i]`), checks that no two drive the same
/// input, and the held inputs and the initial state. Baseline channels need the vehicle's
/// `frame` (`None`: the plant is not the vehicle, and they are refused).
pub(crate) fn system_parts<'a, const N: usize, const M: usize, const NC: usize, const C: usize>(
    cfg: &'a SystemConfig,
    frame: Option<&VehicleFrame<N, M>>,
) -> Result<([Channel<'a, NC>; C], SVector<f64, M>, SVector<f64, N>)> {
    let mut built = Vec::with_capacity(C);
    for (i, entry) in cfg.channels.iter().enumerate() {
        let lp = match entry {
            SystemChannel::Frsmc(c) => {
                let names = ChannelNames::channel(i);
                let spec = ChannelSpec {
                    input: c.input,
                    states: &c.states,
                    a: &c.nominal.a,
                    b: &c.nominal.b,
                    c: &c.nominal.c,
                    surface: &c.surface,
                    law: &c.law,
                    reference: &c.reference,
                    names,
                };
                Channel::<NC>::try_new(&spec, N, M)?
            }
            SystemChannel::Baseline(b) => match frame {
                Some(f) => Channel::baseline(BaselineAutopilot::try_new(b, i, f)?, i, b.estimation.as_ref(), N)?,
                None => {
                    return Err(Error::invalid(
                        format!("channels[{i}].kind"),
                        "a baseline channel",
                        &format!("needs a vehicle: plant.type = {}", crate::vehicle::vehicle_types()),
                    ))
                }
            },
            SystemChannel::Zigzag(z) => match frame {
                Some(f) => Channel::zigzag(zigzag::ZigzagLaw::try_new(z, i, f)?, i),
                None => {
                    return Err(Error::invalid(
                        format!("channels[{i}].kind"),
                        "a zigzag channel",
                        &format!("needs a vehicle: plant.type = {}", crate::vehicle::vehicle_types()),
                    ))
                }
            },
        };
        if let Some(j) = cfg.channels[..i].iter().position(|o| o.input() == entry.input()) {
            return Err(Error::invalid(
                format!("channels[{i}].input"),
                entry.input(),
                &format!("is already driven by channels[{j}]"),
            ));
        }
        built.push(lp);
    }
    let channels: [Channel<'a, NC>; C] = built.try_into().map_err(|v: Vec<Channel<'a, NC>>| {
        Error::shape("channels", format!("{C} channels"), format!("{} channels", v.len()))
    })?;
    let inputs = match &cfg.inputs {
        Some(u) => {
            finite_vec("inputs", u, M)?;
            vector::<M>(u)
        }
        None => SVector::zeros(),
    };
    let x0 = initial_state::<N>(cfg.x0.as_deref())?;
    Ok((channels, inputs, x0))
}

/// The command profiles of the general form (`profiles[k]`, length m), each checked, its values
/// within `limits[k]`, and on an input no channel drives.
pub(crate) fn system_profiles<'a, const M: usize>(
    cfg: &'a SystemConfig,
    limits: &[f64; M],
) -> Result<Vec<(usize, &'a CommandProfile)>> {
    let Some(given) = &cfg.profiles else { return Ok(Vec::new()) };
    if given.len() != M {
        return Err(Error::shape(
            "profiles",
            format!("length {M} (one per plant input)"),
            format!("length {}", given.len()),
        ));
    }
    let mut out = Vec::with_capacity(M);
    for (k, p) in given.iter().enumerate() {
        let Some(p) = p else { continue };
        let field = format!("profiles[{k}]");
        if let Some(j) = cfg.channels.iter().position(|c| c.input() == k) {
            return Err(Error::invalid(
                &field,
                "a profile",
                &format!("leave it out (null): channels[{j}] drives input {k}"),
            ));
        }
        p.validate(&field, limits[k])?;
        out.push((k, p));
    }
    Ok(out)
}

/// The run-wide settings of the general form.
pub(crate) fn system_settings(cfg: &SystemConfig) -> RunSettings<'_> {
    RunSettings { solver: &cfg.solver, record: &cfg.record, metrics: &cfg.metrics, seed: cfg.seed }
}
