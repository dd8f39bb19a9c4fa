//! Running a validated model: [`simulate`] for the single loop of [`SimConfig`],
//! [`simulate_system`] for the general form of [`SystemConfig`], [`simulate_dynamics`] for a
//! plant supplied in Rust. Each builds the model once (the sizes are dispatched to const
//! generics here) and hands it to the stepper.

use crate::config::{PlantSpec, SimConfig, SystemConfig};
use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::model::link::SharedLink;
use crate::model::{system_parts, system_profiles, system_settings, LtiPlant, Model, RunPlan, VehicleFrame, MAX_ORDER};
use crate::vehicle::{nps_auv2, remus100, NpsAuv2, Remus100, Vehicle, VehiclePlant, VehiclePlantConfig};

pub(crate) mod integrator;
pub mod metrics;
pub mod recorder;
pub(crate) mod stepper;

pub use integrator::Stepping;
pub use metrics::{MetricSet, Metrics, WARN_GAIN_AT_CLAMP, WARN_SATURATED, WARN_UNSETTLED};
pub use recorder::{Trajectory, CHANNEL_SIGNAL_NAMES, SIGNAL_NAMES};

/// The interrupt hook is polled every this many steps (a fraction of a millisecond of run).
pub const POLL_STEPS: usize = 4096;

/// What a run may be told while it runs.
#[derive(Clone, Copy, Default)]
pub struct RunContext<'a> {
    /// Polled every [`POLL_STEPS`] steps (and at the first); `true` stops the run with
    /// [`Error::Interrupted`]. Shared by the workers of a batch, hence `Sync`.
    pub interrupt: Option<&'a (dyn Fn() -> bool + Sync)>,
}

impl std::fmt::Debug for RunContext<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunContext").field("interrupt", &self.interrupt.is_some()).finish()
    }
}

impl RunContext<'_> {
    /// Whether the run has been asked to stop.
    #[inline]
    #[must_use]
    pub fn interrupted(&self) -> bool {
        self.interrupt.is_some_and(|f| f())
    }
}

/// A run's context and, in software-in-the-loop, the link its FRSMC channels sample over.
#[derive(Clone, Copy)]
struct Run<'r, 'a> {
    ctx: &'r RunContext<'a>,
    link: Option<&'r SharedLink>,
}

/// Runs a general-form configuration with its FRSMC channels' samples taken by a controller
/// over `link` (software-in-the-loop, `model/link.rs`); the link's report is the caller's.
///
/// # Errors
/// As [`simulate_system`]; a channel the link cannot carry (not a sampled FRSMC law, an
/// estimator); the link's failure, named with the channel and the sample, in place of the
/// run's own error.
pub fn simulate_linked(cfg: &SystemConfig, ctx: &RunContext<'_>, link: &SharedLink) -> Result<RunOutput> {
    let out = system(cfg, Some(Run { ctx, link: Some(link) }));
    if let Some(e) = link.error() {
        return Err(Error::invalid("sil", "the controller", &e));
    }
    match out? {
        (_, Some(out)) => Ok(out),
        (_, None) => Err(Error::invalid("channels", "none", "internal: the run did not run")),
    }
}

/// What a run returns.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// The metrics of the first (for the single loop, the only) channel.
    pub metrics: Metrics,
    /// The metrics of every channel, in order.
    pub channel_metrics: Vec<Metrics>,
    /// The metrics the run accumulated (`metrics.select`): the others' values are not
    /// metrics of the run.
    pub selected: MetricSet,
    /// The time series, when `record.trajectory` is set.
    pub trajectory: Option<Trajectory>,
    /// Integration steps taken.
    pub steps: usize,
    /// The mission's guidance record and metrics, on a guided run.
    pub guidance: Option<crate::guidance::GuidedOutput>,
    /// The times a relay law switched (the zigzag's rudder; s), in order.
    pub switches: Vec<f64>,
}

/// The single loop's order n, dispatched to a const generic `$n` bound in `$body`.
macro_rules! single_loop {
    ($cfg:expr, $n:ident => $body:expr) => {{
        let n = $cfg.plant.a.len();
        single_loop!(@arms n, $n => $body; 1 2 3 4 5 6 7 8 9 10 11 12)
    }};
    (@arms $value:ident, $n:ident => $body:expr; $($lit:literal)*) => {
        match $value {
            $($lit => {
                const $n: usize = $lit;
                $body
            })*
            n => Err(Error::shape("plant.a", format!("n x n with 1 <= n <= {MAX_ORDER}"), format!("{n} rows"))),
        }
    };
}

impl SimConfig {
    /// Builds the run's model (every check of the configuration) and returns its sizes.
    pub fn validate(&self) -> Result<RunPlan> {
        single_loop!(self, N => Model::<LtiPlant<'_, N, 1>, N, 1, N, 1>::try_new(self).map(|m| m.plan()))
    }
}

/// Builds and runs a single-loop configuration.
pub fn simulate(cfg: &SimConfig) -> Result<RunOutput> {
    simulate_with(cfg, &RunContext::default())
}

/// As [`simulate`], with an interrupt hook.
pub fn simulate_with(cfg: &SimConfig, ctx: &RunContext<'_>) -> Result<RunOutput> {
    single_loop!(cfg, N => {
        let model = Model::<LtiPlant<'_, N, 1>, N, 1, N, 1>::try_new(cfg)?;
        // The single loop's channel measures every state in order, by construction.
        stepper::run_identity(&model, ctx)
    })
}

/// The sizes `(n, m, nc, channels)` of a general-form LTI configuration.
fn lti_sizes(a: &[Vec<f64>], b: &[Vec<f64>], cfg: &SystemConfig) -> (usize, usize, usize, usize) {
    (a.len(), b.first().map_or(0, Vec::len), measured(cfg, 0), cfg.channels.len())
}

/// Baseline channels fly a vehicle only: refused on any other plant, naming the first.
fn refuse_baseline(cfg: &SystemConfig, plant: &str) -> Result<()> {
    match cfg.channels.iter().position(|c| c.frsmc().is_none()) {
        Some(i) => Err(Error::invalid(
            format!("channels[{i}].kind"),
            "a baseline channel",
            &format!(
                "needs a vehicle (plant.type = {}), not plant.type = \"{plant}\"",
                crate::vehicle::vehicle_types()
            ),
        )),
        None => Ok(()),
    }
}

/// The number of states the FRSMC channels measure (the first one's; `none` when there is no
/// FRSMC channel: then any compiled size serves).
pub(crate) fn measured(cfg: &SystemConfig, none: usize) -> usize {
    cfg.channels.iter().find_map(|c| c.frsmc()).map_or(none, |c| c.states.len())
}

/// The sizes the general form is compiled for, as `(n, m, nc, channels)`: the single loop's
/// shapes (every state measured), two two-state channels on a four-state, two-input plant (two
/// coupled second-order loops, `frsmc.LtiPlant`'s smallest MIMO case) and two three-state
/// channels on a six-state, two-input plant (heading and depth together).
const SYSTEM_SIZES: &str = "(n, m, nc, channels) = (n, 1, n, 1) for 1 <= n <= 12, (4, 2, 2, 2) or (6, 2, 3, 2)";

/// The sizes a vehicle plant is compiled for, as `(nc, channels)`: one or two channels of
/// three measured states each (heading on (v, r, psi), depth on (q, theta, z)), or of four (the
/// depth channel on (w, q, theta, z)).
const VEHICLE_SIZES: &str = "(nc, channels) = (3, 1), (3, 2), (4, 1) or (4, 2)";

/// Builds a general-form model on an already built plant.
pub(crate) fn build_on<'a, P: Dynamics<N, M>, const N: usize, const M: usize, const NC: usize, const C: usize>(
    plant: P,
    cfg: &'a SystemConfig,
    frame: Option<&VehicleFrame<N, M>>,
    limits: &[f64; M],
) -> Result<Model<'a, P, N, M, NC, C>> {
    let (channels, inputs, x0) = system_parts::<N, M, NC, C>(cfg, frame)?;
    let profiles = system_profiles(cfg, limits)?;
    let mut model = Model::<P, N, M, NC, C>::assemble(plant, channels, inputs, x0, system_settings(cfg))?
        .with_profiles(profiles, &cfg.record)?;
    if let Some(g) = &cfg.guidance {
        // The guided channels read their references from the generator's slots.
        let mut guided = crate::guidance::GuidedReference::new(g, C, N, M, model.h, model.plan.samples)?;
        if let Some(v) = guided.crab_state() {
            let ch = &model.channels[guided.channels().0];
            let at = ch.measurement.states.iter().position(|&s| s == v);
            guided
                .read_crab(at.and_then(|k| ch.estimator.reading_of(k).map(|raw| (k, raw))), ch.estimator.records())?;
        }
        let offset = model.plant.state_offset();
        for (slot, (j, final_value)) in guided.final_values(offset.as_slice()).into_iter().enumerate() {
            if let Some(j) = j {
                model.channels[j].reference = crate::model::ReferenceSource::System { slot, final_value };
            }
        }
        model.guided = Some(guided);
    }
    Ok(model)
}

/// Builds a general-form model on an already built plant and runs it.
fn run_on<P: Dynamics<N, M>, const N: usize, const M: usize, const NC: usize, const C: usize>(
    plant: P,
    cfg: &SystemConfig,
    frame: Option<&VehicleFrame<N, M>>,
    limits: &[f64; M],
    ctx: Option<Run<'_, '_>>,
) -> Result<(RunPlan, Option<RunOutput>)> {
    let mut model = build_on::<P, N, M, NC, C>(plant, cfg, frame, limits)?;
    match ctx {
        Some(run) => {
            if let Some(link) = run.link {
                crate::model::link::attach(&mut model.channels, link, model.plan.steps)?;
            }
            stepper::run(&model, run.ctx).map(|o| (model.plan(), Some(o)))
        }
        None => Ok((model.plan(), None)),
    }
}

/// Builds (and, with `ctx`, runs) a general-form configuration: one arm per plant type.
fn system(cfg: &SystemConfig, ctx: Option<Run<'_, '_>>) -> Result<(RunPlan, Option<RunOutput>)> {
    match &cfg.plant {
        PlantSpec::Lti { a, b, disturbances } => {
            refuse_baseline(cfg, "lti")?;
            macro_rules! lti {
                ($(($n:literal, $m:literal, $nc:literal, $c:literal))*) => {
                    match lti_sizes(a, b, cfg) {
                        $(($n, $m, $nc, $c) => {
                            let plant = LtiPlant::<'_, $n, $m>::try_new(a, b, disturbances)?;
                            run_on::<_, $n, $m, $nc, $c>(plant, cfg, None, &[f64::INFINITY; $m], ctx)
                        })*
                        (n, m, nc, c) => Err(Error::invalid(
                            "channels",
                            format!("(n, m, nc, channels) = ({n}, {m}, {nc}, {c})"),
                            &format!("is not a size the core is compiled for: {SYSTEM_SIZES} (every channel measuring nc states)"),
                        )),
                    }
                };
            }
            lti!((1, 1, 1, 1)(2, 1, 2, 1)(3, 1, 3, 1)(4, 1, 4, 1)(5, 1, 5, 1)(6, 1, 6, 1)(7, 1, 7, 1)(8, 1, 8, 1)(
                9, 1, 9, 1
            )(10, 1, 10, 1)(11, 1, 11, 1)(12, 1, 12, 1)(4, 2, 2, 2)(6, 2, 3, 2))
        }
        PlantSpec::Remus100(p) => vehicle::<Remus100, { remus100::STATES }, { remus100::COMMANDS }>(p, cfg, ctx),
        PlantSpec::NpsAuv2(p) => vehicle::<NpsAuv2, { nps_auv2::STATES }, { nps_auv2::COMMANDS }>(p, cfg, ctx),
        PlantSpec::Custom => Err(Error::invalid(
            "plant.type",
            "\"custom\"",
            "is only for Rust callers of simulate_dynamics, which supply the plant",
        )),
    }
}

/// A vehicle plant of a general-form configuration, checked against its channels and inputs,
/// with its frame and the limits of its command profiles.
pub(crate) type VehicleParts<V, const N: usize, const M: usize> = (VehiclePlant<V, N, M>, VehicleFrame<N, M>, [f64; M]);

/// The vehicle plant of a general-form configuration (the checks every vehicle shares).
pub(crate) fn vehicle_plant<V: Vehicle<N, M>, const N: usize, const M: usize>(
    p: &VehiclePlantConfig<V::Config>,
    cfg: &SystemConfig,
) -> Result<VehicleParts<V, N, M>> {
    let plant = VehiclePlant::<V, N, M>::try_new(p)?;
    // The fins' servo is the vehicle's own first-order state: a channel lag on top would
    // be a second servo nobody fitted.
    let lag_of = |c: &crate::config::SystemChannel| c.frsmc().and_then(|f| f.law.actuator.lag);
    if let Some((i, lag)) = cfg.channels.iter().enumerate().find_map(|(i, c)| Some((i, lag_of(c)?))) {
        return Err(Error::invalid(
            format!("channels[{i}].law.actuator.lag"),
            lag,
            &format!(
                "is not for the {} plant: its fin servo is already a state of the vehicle, {}",
                V::NAME,
                plant.vehicle().servo()
            ),
        ));
    }
    let mut driven = [false; M];
    for c in &cfg.channels {
        if let Some(d) = driven.get_mut(c.input()) {
            *d = true;
        }
    }
    plant.check_held(cfg.inputs.as_deref(), driven)?;
    if let Some(x0) = &cfg.x0 {
        // The Euler kinematics are singular at +-90 deg pitch: refuse such a start here
        // (the stepper checks the domain only after each step). Shape and finiteness
        // are checked, with their own messages, when the model is built.
        if x0.len() == N && x0.iter().all(|v| v.is_finite()) {
            let x = plant.absolute(&nalgebra::SVector::<f64, N>::from_column_slice(x0));
            if let Some((i, reason)) = plant.vehicle().domain_violation(&x) {
                return Err(Error::invalid(format!("x0[{i}]"), x0[i], &reason));
            }
        }
    }
    let frame = VehicleFrame::of(&plant);
    // A profile is in the plant's coordinates: about a trim a deviation, which the plant
    // clamps to the travel with the trim added; without one it must lie within the travel.
    let limits = match &p.trim {
        None => plant.limits(),
        Some(_) => [f64::INFINITY; M],
    };
    Ok((plant, frame, limits))
}

/// Builds (and, with `ctx`, runs) a general-form configuration on a vehicle plant: the one arm
/// every vehicle shares, naming the vehicle's states through [`Vehicle`].
fn vehicle<V: Vehicle<N, M>, const N: usize, const M: usize>(
    p: &VehiclePlantConfig<V::Config>,
    cfg: &SystemConfig,
    ctx: Option<Run<'_, '_>>,
) -> Result<(RunPlan, Option<RunOutput>)> {
    let (plant, frame, limits) = vehicle_plant::<V, N, M>(p, cfg)?;
    match (cfg.channels.len(), measured(cfg, 3)) {
        (2, 3) => run_on::<_, N, M, 3, 2>(plant, cfg, Some(&frame), &limits, ctx),
        (1, 3) => run_on::<_, N, M, 3, 1>(plant, cfg, Some(&frame), &limits, ctx),
        // the depth channel on the diving block with heave (w, q, theta, z); a three-state
        // heading channel beside it is padded to four by the scenario (a zero coefficient)
        (2, 4) => run_on::<_, N, M, 4, 2>(plant, cfg, Some(&frame), &limits, ctx),
        (1, 4) => run_on::<_, N, M, 4, 1>(plant, cfg, Some(&frame), &limits, ctx),
        // An open-loop run: the inputs on their profiles and held values.
        (0, _) => run_on::<_, N, M, 3, 0>(plant, cfg, Some(&frame), &limits, ctx),
        (c, nc) => Err(Error::invalid(
            "channels",
            format!("{c} channels of {nc} states"),
            &format!(
                "is not a size the core is compiled for: {VEHICLE_SIZES} on the {} plant (every channel measuring \
                 nc states)",
                V::NAME
            ),
        )),
    }
}

impl SystemConfig {
    /// Builds the run's model (every check of the configuration) and returns its sizes.
    pub fn validate(&self) -> Result<RunPlan> {
        system(self, None).map(|(plan, _)| plan)
    }
}

/// Builds and runs a general-form configuration.
pub fn simulate_system(cfg: &SystemConfig, ctx: &RunContext<'_>) -> Result<RunOutput> {
    match system(cfg, Some(Run { ctx, link: None }))? {
        (_, Some(out)) => Ok(out),
        (_, None) => Err(Error::invalid("channels", "none", "internal: the run did not run")),
    }
}

/// Runs the channels, inputs and settings of `cfg` on a plant supplied in Rust (any
/// [`Dynamics`]): `cfg.plant` must be `{"type": "custom"}`. `NC` is the number of states every
/// channel measures and `C` the number of channels.
pub fn simulate_dynamics<P: Dynamics<N, M>, const N: usize, const M: usize, const NC: usize, const C: usize>(
    plant: P,
    cfg: &SystemConfig,
    ctx: &RunContext<'_>,
) -> Result<RunOutput> {
    if cfg.plant != PlantSpec::Custom {
        return Err(Error::invalid("plant.type", "a built-in plant", "must be \"custom\": the plant is the argument"));
    }
    refuse_baseline(cfg, "custom")?;
    if cfg.channels.len() != C {
        return Err(Error::shape("channels", format!("{C} channels"), format!("{} channels", cfg.channels.len())));
    }
    match run_on::<P, N, M, NC, C>(plant, cfg, None, &[f64::INFINITY; M], Some(Run { ctx, link: None }))? {
        (_, Some(out)) => Ok(out),
        (_, None) => Err(Error::invalid("channels", "none", "internal: the run did not run")),
    }
}
