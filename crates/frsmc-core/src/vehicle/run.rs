//! Runs of the vehicle. Open loop: RK4 at a fixed step with a command profile per input, or the
//! zigzag manoeuvre's state-dependent rudder. Closed loop: a discrete controller
//! ([`SampledController`]) sampled every T with its commands held in between (zero-order
//! hold) drives some inputs, command profiles the others, and the vehicle is integrated by RK4
//! at h (T a whole multiple of h), or stepped exactly as the reference implementation does
//! ([`Stepping::Reference`]). Every state and command is recorded; a run whose state leaves
//! the model's domain stops with [`Error::Diverged`].

use nalgebra::SVector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::command::CommandProfile;
use super::params::VehicleConfig;
use super::plant::clamp_to;
use super::remus100::{Remus100, COMMANDS, STATES};
use super::traits::Vehicle;
use crate::autopilot::metrics::{ChannelAccumulator, ChannelMetrics, ChannelSpec};
use crate::autopilot::{BaselineAutopilot, BaselineConfig};
use crate::dynamics::Dynamics;
use crate::error::{positive, Error, RecordFields, Result};
use crate::sim::integrator::{self, StageAt};
use crate::sim::{RunContext, POLL_STEPS};

/// The most integration steps a vehicle run takes: about 20 minutes of one core (the 15-state
/// RK4 step takes about a microsecond) and 115 days of vehicle time at dt = 0.01 s. A longer
/// request is a typo in `t_final` or `dt`, not a run anyone waits for.
pub const MAX_VEHICLE_STEPS: u64 = 1_000_000_000;

/// A vector of `len` zeros, or [`Error::OutOfMemory`] naming the vehicle run's settings: the
/// records are sized from the caller's numbers, so their allocation must not abort.
fn zeros(len: usize, bytes: u64) -> Result<Vec<f64>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| Error::OutOfMemory { bytes, names: RecordFields::VEHICLE })?;
    v.resize(len, 0.0);
    Ok(v)
}

/// The interrupt hook's answer at `step` (polled every [`POLL_STEPS`] steps).
#[inline]
fn interrupted(ctx: &RunContext<'_>, step: u64, t: f64) -> Result<()> {
    if step % POLL_STEPS as u64 == 0 && ctx.interrupted() {
        return Err(Error::Interrupted { t });
    }
    Ok(())
}

/// One classic RK4 step of `x' = f(t, x, u(t))` with the input evaluated at each stage's time:
/// the general simulator's integrator ([`crate::sim`]) with no channel states, so that an
/// open-loop vehicle run and the same vehicle in the general simulator take the same steps.
#[inline]
pub fn rk4_step<const N: usize, const M: usize, D: Dynamics<N, M>>(
    plant: &D,
    t: f64,
    h: f64,
    x: &SVector<f64, N>,
    u: impl Fn(f64) -> SVector<f64, M>,
) -> SVector<f64, N> {
    let hh = 0.5 * h;
    let (um, ue) = (u(t + hh), u(t + h));
    let mut next = *x;
    let mut none = SVector::<f64, 0>::zeros();
    let mut no_servo = SVector::<f64, 0>::zeros();
    let k1 = (plant.deriv(t, x, &u(t)), none, no_servo);
    integrator::rk4_step(h, &mut next, &mut none, &mut no_servo, k1, |at, xs, _, _| match at {
        StageAt::Mid => (plant.deriv(t + hh, xs, &um), SVector::zeros(), SVector::zeros()),
        StageAt::End => (plant.deriv(t + h, xs, &ue), SVector::zeros(), SVector::zeros()),
    });
    next
}

/// The three command profiles. Omitted ones are zero.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Commands {
    /// Rudder command (rad); leave out with `zigzag`.
    pub delta_r: Option<CommandProfile>,
    /// Stern-plane command (rad).
    pub delta_s: Option<CommandProfile>,
    /// Propeller command (rpm).
    pub n: Option<CommandProfile>,
}

/// The zigzag manoeuvre's rudder: `+rudder` first, switched to the opposite side whenever the
/// heading change from the initial heading passes `+check` (rudder positive) or `-check`
/// (rudder negative). The switch is decided at the end of each step and held over the next.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Zigzag {
    /// Rudder angle (rad), > 0 and within the rudder limit.
    pub rudder: f64,
    /// Check angle of heading change (rad), > 0.
    pub check: f64,
}

fn default_dt() -> f64 {
    0.01
}
fn default_every() -> u64 {
    1
}
fn default_max_bytes() -> u64 {
    1 << 30
}

/// An open-loop run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OpenLoopConfig {
    /// The vehicle (REMUS 100 when omitted).
    #[serde(default)]
    pub vehicle: VehicleConfig,
    /// Initial state, 15 values in the state order; zeros when omitted.
    #[serde(default)]
    pub x0: Option<Vec<f64>>,
    /// Command profiles.
    #[serde(default)]
    pub commands: Commands,
    /// The zigzag rudder instead of a rudder profile.
    #[serde(default)]
    pub zigzag: Option<Zigzag>,
    /// RK4 step (s).
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Run length (s), a whole number of steps.
    pub t_final: f64,
    /// Record every this many steps (and the last step).
    #[serde(default = "default_every")]
    pub record_every: u64,
    /// Upper bound on the memory of the records (bytes).
    #[serde(default = "default_max_bytes")]
    pub max_record_bytes: u64,
}

/// What an open-loop run recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoopOutput {
    /// Sample times (s), length S.
    pub t: Vec<f64>,
    /// States, row-major (15, S): `x[i * S + k]` is state `i` at sample `k`.
    pub x: Vec<f64>,
    /// Commands, row-major (3, S).
    pub u: Vec<f64>,
    /// RK4 steps taken.
    pub steps: u64,
    /// Times of the zigzag's rudder switches (s).
    pub switches: Vec<f64>,
}

struct Plan {
    vehicle: Remus100,
    x0: SVector<f64, STATES>,
    profiles: [CommandProfile; COMMANDS],
    steps: u64,
    samples: usize,
    bytes: u64,
}

/// The vehicle and the initial state (zeros when omitted), validated.
fn vehicle_and_x0(cfg: &VehicleConfig, x0: Option<&Vec<f64>>) -> Result<(Remus100, SVector<f64, STATES>)> {
    let vehicle = Remus100::new(cfg)?;
    let mut x = SVector::<f64, STATES>::zeros();
    if let Some(v) = x0 {
        if v.len() != STATES {
            return Err(Error::shape("x0", format!("length {STATES}"), format!("length {}", v.len())));
        }
        for (i, xi) in v.iter().enumerate() {
            if !xi.is_finite() {
                return Err(Error::invalid(format!("x0[{i}]"), xi, "must be a finite number"));
            }
            x[i] = *xi;
        }
    }
    if let Some((i, reason)) = vehicle.domain_violation(&x) {
        return Err(Error::invalid(format!("x0[{i}]"), x[i], &reason));
    }
    Ok((vehicle, x))
}

const PROFILE_NAMES: [&str; COMMANDS] = ["commands.delta_r", "commands.delta_s", "commands.n"];

fn given_profiles(commands: &Commands) -> [&Option<CommandProfile>; COMMANDS] {
    [&commands.delta_r, &commands.delta_s, &commands.n]
}

/// The three profiles, validated against the actuator limits; omitted ones are zero.
fn command_profiles(commands: &Commands, limits: [f64; COMMANDS]) -> Result<[CommandProfile; COMMANDS]> {
    let given = given_profiles(commands);
    let mut profiles: [CommandProfile; COMMANDS] = Default::default();
    for k in 0..COMMANDS {
        if let Some(p) = given[k] {
            p.validate(PROFILE_NAMES[k], limits[k])?;
            profiles[k] = p.clone();
        }
    }
    Ok(profiles)
}

/// `t_final` as a whole number of steps of `step` (named `step_name` in the message).
fn whole_steps(t_final: f64, step: f64, step_name: &str) -> Result<u64> {
    if !(t_final.is_finite() && t_final > 0.0) {
        return Err(Error::invalid("t_final", t_final, "must be a finite number > 0"));
    }
    let ratio = t_final / step;
    #[allow(clippy::cast_precision_loss)]
    if ratio > MAX_VEHICLE_STEPS as f64 {
        return Err(Error::invalid(
            "t_final",
            t_final,
            &format!(
                "needs {ratio:e} steps of {step_name} = {step}, more than the {MAX_VEHICLE_STEPS:e} a vehicle run takes \
                 (about 20 minutes of computing); shorten t_final or lengthen {step_name}"
            ),
        ));
    }
    let steps = ratio.round();
    if steps < 1.0 || (steps - ratio).abs() > 1e-9 * ratio.max(1.0) {
        return Err(Error::invalid(
            "t_final",
            t_final,
            &format!("must be a whole number of steps {step_name} = {step}"),
        ));
    }
    // The float was range-checked above, so the conversion is exact.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    Ok(steps as u64)
}

/// Checks a vehicle run's length before it is built: `step` (named `step_name`) > 0, `t_final`
/// a whole number of it, and at most [`MAX_VEHICLE_STEPS`] integration steps of `dt`. Errors
/// name `t_final` (or `step_name`).
pub fn check_run_length(t_final: f64, step: f64, step_name: &str, dt: f64) -> Result<()> {
    positive(step_name, step)?;
    let samples = whole_steps(t_final, step, step_name)?;
    if dt > 0.0 && dt < step {
        let total = t_final / dt;
        #[allow(clippy::cast_precision_loss)]
        if total > MAX_VEHICLE_STEPS as f64 {
            return Err(Error::invalid(
                "t_final",
                t_final,
                &format!(
                    "needs {total:e} steps of dt = {dt}, more than the {MAX_VEHICLE_STEPS:e} a vehicle run takes \
                     (about 20 minutes of computing); shorten t_final or lengthen dt"
                ),
            ));
        }
    }
    let _ = samples;
    Ok(())
}

/// Samples recorded when every `every`-th of `steps` steps and the last are kept, checked
/// against the memory bound (`row_bytes` per sample).
fn record_plan(steps: u64, every: u64, row_bytes: u64, max_bytes: u64) -> Result<(usize, u64)> {
    if every == 0 {
        return Err(Error::invalid("record_every", 0, "must be >= 1"));
    }
    let samples = steps / every + 1 + u64::from(steps % every != 0);
    let bytes = samples.saturating_mul(row_bytes);
    let too_large = Error::TooLarge { samples, bytes, limit: max_bytes, names: RecordFields::VEHICLE };
    if bytes > max_bytes {
        return Err(too_large);
    }
    Ok((usize::try_from(samples).map_err(|_| too_large)?, bytes))
}

impl OpenLoopConfig {
    fn plan(&self) -> Result<Plan> {
        let (vehicle, x0) = vehicle_and_x0(&self.vehicle, self.x0.as_ref())?;
        let limits = vehicle.limits();
        let profiles = command_profiles(&self.commands, limits)?;
        if let Some(z) = &self.zigzag {
            if self.commands.delta_r.is_some() {
                return Err(Error::invalid(
                    "commands.delta_r",
                    "a profile",
                    "leave the rudder profile out: zigzag drives the rudder",
                ));
            }
            if !(z.rudder.is_finite() && z.rudder > 0.0 && z.rudder <= limits[0]) {
                return Err(Error::invalid(
                    "zigzag.rudder",
                    z.rudder,
                    &format!("must lie in (0, rudder_max = {}]", limits[0]),
                ));
            }
            if !(z.check.is_finite() && z.check > 0.0) {
                return Err(Error::invalid("zigzag.check", z.check, "must be a finite number > 0"));
            }
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(Error::invalid("dt", self.dt, "must be a finite number > 0"));
        }
        let steps = whole_steps(self.t_final, self.dt, "dt")?;
        let row = 8 * (1 + STATES + COMMANDS) as u64;
        let (samples, bytes) = record_plan(steps, self.record_every, row, self.max_record_bytes)?;
        Ok(Plan { vehicle, x0, profiles, steps, samples, bytes })
    }
}

/// Runs one open-loop configuration.
pub fn run_open_loop(cfg: &OpenLoopConfig) -> Result<OpenLoopOutput> {
    run_open_loop_with(cfg, &RunContext::default())
}

/// As [`run_open_loop`], with an interrupt hook polled every [`POLL_STEPS`] steps.
pub fn run_open_loop_with(cfg: &OpenLoopConfig, ctx: &RunContext<'_>) -> Result<OpenLoopOutput> {
    let plan = cfg.plan()?;
    let Plan { vehicle, x0, profiles, steps, samples, bytes } = plan;
    let h = cfg.dt;
    // The largest first: a request beyond the machine fails before a smaller one is filled.
    let x = zeros(STATES * samples, bytes)?;
    let u = zeros(COMMANDS * samples, bytes)?;
    let mut t = zeros(samples, bytes)?;
    t.clear();
    let mut out = OpenLoopOutput { t, x, u, steps, switches: Vec::new() };
    let psi0 = x0[5];
    let mut rudder_sign = 1.0;
    let command = |t: f64, sign: f64| -> SVector<f64, COMMANDS> {
        let dr = match &cfg.zigzag {
            Some(z) => sign * z.rudder,
            None => profiles[0].eval(t),
        };
        SVector::<f64, COMMANDS>::new(dr, profiles[1].eval(t), profiles[2].eval(t))
    };
    let record = |out: &mut OpenLoopOutput, t: f64, x: &SVector<f64, STATES>, u: &SVector<f64, COMMANDS>| {
        let k = out.t.len();
        out.t.push(t);
        for i in 0..STATES {
            out.x[i * samples + k] = x[i];
        }
        for i in 0..COMMANDS {
            out.u[i * samples + k] = u[i];
        }
    };
    let mut x = x0;
    record(&mut out, 0.0, &x, &command(0.0, rudder_sign));
    for step in 1..=steps {
        // Times from the step count, so that long runs do not accumulate round-off in t.
        #[allow(clippy::cast_precision_loss)]
        let t0 = (step - 1) as f64 * h;
        #[allow(clippy::cast_precision_loss)]
        let t1 = step as f64 * h;
        interrupted(ctx, step - 1, t0)?;
        let sign = rudder_sign;
        x = rk4_step(&vehicle, t0, h, &x, |t| command(t, sign));
        if let Some(reason) = vehicle.domain_error(&x) {
            return Err(Error::Diverged { t: t1, state: x.iter().copied().collect(), reason });
        }
        if let Some(z) = &cfg.zigzag {
            let change = x[5] - psi0;
            if (rudder_sign > 0.0 && change >= z.check) || (rudder_sign < 0.0 && change <= -z.check) {
                rudder_sign = -rudder_sign;
                // Fallible: a tiny check angle can switch at every step of a long run.
                out.switches.try_reserve(1).map_err(|_| Error::OutOfMemory { bytes, names: RecordFields::VEHICLE })?;
                out.switches.push(t1);
            }
        }
        if step % cfg.record_every == 0 || step == steps {
            record(&mut out, t1, &x, &command(t1, rudder_sign));
        }
    }
    Ok(out)
}

/// Runs every configuration on `workers` threads (`None`: one per core). Each run is the same
/// sequential computation whatever the thread count, so its bits do not depend on it.
pub fn run_open_loop_batch(configs: &[OpenLoopConfig], workers: Option<usize>) -> Result<Vec<Result<OpenLoopOutput>>> {
    run_open_loop_batch_with(configs, workers, &RunContext::default())
}

/// As [`run_open_loop_batch`], with an interrupt hook shared by every run: once it returns
/// `true`, running runs stop within [`POLL_STEPS`] steps and the others at their first.
pub fn run_open_loop_batch_with(
    configs: &[OpenLoopConfig],
    workers: Option<usize>,
    ctx: &RunContext<'_>,
) -> Result<Vec<Result<OpenLoopOutput>>> {
    if workers == Some(0) {
        return Err(Error::invalid("workers", 0, "must be >= 1"));
    }
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(w) = workers {
        builder = builder.num_threads(w.min(configs.len().max(1)));
    }
    let pool = builder.build().map_err(|e| {
        Error::invalid("workers", format!("{workers:?}"), &format!("could not start the thread pool: {e}"))
    })?;
    Ok(pool.install(|| configs.par_iter().map(|c| run_open_loop_with(c, ctx)).collect()))
}

/// A discrete controller of the vehicle: sampled every T from the measured state, its commands
/// held until the next sample. It drives the inputs `drives()` marks; the run takes the others
/// from command profiles.
pub trait SampledController<const N: usize, const M: usize> {
    /// Which of the vehicle's M commands it drives.
    fn drives(&self) -> [bool; M];
    /// The channels whose metrics the run reports.
    fn channels(&self) -> &[ChannelSpec];
    /// One sample: the commands from the measured state `x`, sample time `dt` (s). Entries
    /// of inputs it does not drive are ignored.
    fn update(&mut self, x: &SVector<f64, N>, dt: f64) -> SVector<f64, M>;
    /// Names of internal signals to record at each sample.
    fn signal_names(&self) -> &[&'static str] {
        &[]
    }
    /// The internal signals of the last sample, in the order of `signal_names`.
    fn signals(&self, _out: &mut [f64]) {}
}

/// How a closed-loop run integrates the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stepping {
    /// Classic RK4 at `dt`, the profiles evaluated at each stage's time.
    #[default]
    Rk4,
    /// Forward Euler at the sample time, in the reference implementation's order: the
    /// controller from the state at t_k, then the velocities and actuators advanced (each
    /// actuator from its value clamped to the limit), then the positions and angles with the
    /// new velocities. For checking against that implementation to round-off.
    Reference,
}

fn default_sample_time() -> f64 {
    0.02
}

/// A closed-loop run. Commands for the inputs the controller drives are clamped to the
/// actuator limits before they reach the vehicle (the servo's travel).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClosedLoopConfig {
    /// The vehicle (REMUS 100 when omitted).
    #[serde(default)]
    pub vehicle: VehicleConfig,
    /// Initial state, 15 values in the state order; zeros when omitted.
    #[serde(default)]
    pub x0: Option<Vec<f64>>,
    /// Profiles of the inputs the controller does not drive (zero when omitted).
    #[serde(default)]
    pub commands: Commands,
    /// Controller sample time T (s).
    #[serde(default = "default_sample_time")]
    pub sample_time: f64,
    /// Integration step h (s), T a whole multiple of it; `None`: T/2 for RK4, T for the
    /// reference stepping (which needs h = T).
    #[serde(default)]
    pub dt: Option<f64>,
    /// Run length (s), a whole number of samples.
    pub t_final: f64,
    /// RK4 or the reference's forward Euler.
    #[serde(default)]
    pub stepping: Stepping,
    /// Record every this many samples (and the last).
    #[serde(default = "default_every")]
    pub record_every: u64,
    /// Upper bound on the memory of the records (bytes).
    #[serde(default = "default_max_bytes")]
    pub max_record_bytes: u64,
}

/// What a closed-loop run recorded, at the controller's samples.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoopOutput {
    /// Sample times (s), length S.
    pub t: Vec<f64>,
    /// States, row-major (15, S).
    pub x: Vec<f64>,
    /// Commands sent to the vehicle (after the clamp), row-major (3, S): at each sample the
    /// command held from then on (at the end, the controller's last output).
    pub u: Vec<f64>,
    /// The controller's internal signals, row-major (signal_names.len(), S).
    pub signals: Vec<f64>,
    /// Their names.
    pub signal_names: Vec<&'static str>,
    /// Integration steps taken.
    pub steps: u64,
    /// Integration step h (s).
    pub dt: f64,
    /// Metrics of each channel, accumulated at every integration step.
    pub metrics: Vec<(&'static str, ChannelMetrics)>,
}

/// One step of the reference implementation's integrator (forward Euler, velocities first).
fn reference_step(
    vehicle: &Remus100,
    t: f64,
    h: f64,
    x: &SVector<f64, STATES>,
    u: &SVector<f64, COMMANDS>,
) -> SVector<f64, STATES> {
    let d = vehicle.deriv(t, x, u);
    let limits = vehicle.limits();
    let mut next = *x;
    for i in 6..12 {
        next[i] = x[i] + h * d[i];
    }
    for k in 0..COMMANDS {
        // The reference adds the step to the clamped actuator value, not to the state.
        next[12 + k] = clamp_to(x[12 + k], limits[k]) + h * d[12 + k];
    }
    // The kinematic rows of the derivative depend on the angles and the velocities only, so
    // evaluated at (old angles, new velocities) they are the reference's R(eta) nu[k+1] and
    // T(eta) nu[k+1].
    let k = vehicle.deriv(t, &next, u);
    for i in 0..6 {
        next[i] = x[i] + h * k[i];
    }
    next
}

struct ClosedLoopPlan {
    vehicle: Remus100,
    x0: SVector<f64, STATES>,
    profiles: [CommandProfile; COMMANDS],
    h: f64,
    per_sample: u64,
    samples: u64,
    records: usize,
    bytes: u64,
}

impl ClosedLoopConfig {
    fn plan(&self, drives: [bool; COMMANDS], signals: usize) -> Result<ClosedLoopPlan> {
        let (vehicle, x0) = vehicle_and_x0(&self.vehicle, self.x0.as_ref())?;
        let given = given_profiles(&self.commands);
        for k in 0..COMMANDS {
            if drives[k] && given[k].is_some() {
                return Err(Error::invalid(
                    PROFILE_NAMES[k],
                    "a profile",
                    "leave it out: the controller drives this input",
                ));
            }
        }
        let profiles = command_profiles(&self.commands, vehicle.limits())?;
        let t_s = positive("sample_time", self.sample_time)?;
        let h = match (self.dt, self.stepping) {
            (Some(dt), _) => positive("dt", dt)?,
            (None, Stepping::Rk4) => 0.5 * t_s,
            (None, Stepping::Reference) => t_s,
        };
        if self.stepping == Stepping::Reference && h != t_s {
            return Err(Error::invalid(
                "dt",
                h,
                &format!("must equal sample_time = {t_s} with the reference stepping (Euler at the sample time)"),
            ));
        }
        let ratio = t_s / h;
        let per = ratio.round();
        if !(1.0..=1e6).contains(&per) || (per - ratio).abs() > 1e-9 * ratio {
            return Err(Error::invalid("dt", h, &format!("must divide sample_time = {t_s} a whole number of times")));
        }
        // Range-checked above.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let per_sample = per as u64;
        let samples = whole_steps(self.t_final, t_s, "sample_time")?;
        if samples.saturating_mul(per_sample) > MAX_VEHICLE_STEPS {
            return Err(Error::invalid(
                "t_final",
                self.t_final,
                &format!(
                    "needs {} steps of dt = {h}, more than the {MAX_VEHICLE_STEPS:e} a vehicle run takes (about 20 \
                     minutes of computing); shorten t_final or lengthen dt",
                    samples.saturating_mul(per_sample)
                ),
            ));
        }
        let row = 8 * (1 + STATES + COMMANDS + signals) as u64;
        let (records, bytes) = record_plan(samples, self.record_every, row, self.max_record_bytes)?;
        Ok(ClosedLoopPlan { vehicle, x0, profiles, h, per_sample, samples, records, bytes })
    }
}

/// Runs the vehicle under `controller` (which it updates in place).
pub fn run_closed_loop<C: SampledController<STATES, COMMANDS>>(
    cfg: &ClosedLoopConfig,
    controller: &mut C,
) -> Result<ClosedLoopOutput> {
    run_closed_loop_with(cfg, controller, &RunContext::default())
}

/// As [`run_closed_loop`], with an interrupt hook polled every [`POLL_STEPS`] integration steps.
pub fn run_closed_loop_with<C: SampledController<STATES, COMMANDS>>(
    cfg: &ClosedLoopConfig,
    controller: &mut C,
    ctx: &RunContext<'_>,
) -> Result<ClosedLoopOutput> {
    let drives = controller.drives();
    let signal_names: Vec<&'static str> = controller.signal_names().to_vec();
    let n_sig = signal_names.len();
    let ClosedLoopPlan { vehicle, x0, profiles, h, per_sample, samples, records, bytes } = cfg.plan(drives, n_sig)?;
    let limits = vehicle.limits();
    let t_s = cfg.sample_time;
    // The largest first: a request beyond the machine fails before a smaller one is filled.
    let x = zeros(STATES * records, bytes)?;
    let signals = zeros(n_sig * records, bytes)?;
    let u = zeros(COMMANDS * records, bytes)?;
    let mut t = zeros(records, bytes)?;
    t.clear();
    let mut out =
        ClosedLoopOutput { t, x, u, signals, signal_names, steps: samples * per_sample, dt: h, metrics: Vec::new() };
    let mut acc: Vec<ChannelAccumulator> =
        controller.channels().iter().map(|s| ChannelAccumulator::new(*s, h, x0[s.output])).collect();
    let mut sig = vec![0.0; n_sig];
    let command = |held: &SVector<f64, COMMANDS>, t: f64| -> SVector<f64, COMMANDS> {
        let mut u = *held;
        for k in 0..COMMANDS {
            if !drives[k] {
                u[k] = profiles[k].eval(t);
            }
        }
        u
    };
    let mut x = x0;
    let mut held = SVector::<f64, COMMANDS>::zeros();
    let mut limited = [false; COMMANDS];
    for k in 0..=samples {
        // Times from the counts, so that long runs do not accumulate round-off in t.
        #[allow(clippy::cast_precision_loss)]
        let t_k = k as f64 * t_s;
        let raw = controller.update(&x, t_s);
        for i in 0..COMMANDS {
            if drives[i] {
                if !raw[i].is_finite() {
                    return Err(Error::Diverged {
                        t: t_k,
                        state: x.iter().copied().collect(),
                        reason: format!("the controller's command {} is {}", super::COMMAND_NAMES[i], raw[i]),
                    });
                }
                held[i] = clamp_to(raw[i], limits[i]);
                limited[i] = raw[i].abs() >= limits[i];
            }
        }
        let u_k = command(&held, t_k);
        let last = k == samples;
        if k % cfg.record_every == 0 || last {
            let s = out.t.len();
            out.t.push(t_k);
            for i in 0..STATES {
                out.x[i * records + s] = x[i];
            }
            for i in 0..COMMANDS {
                out.u[i * records + s] = u_k[i];
            }
            controller.signals(&mut sig);
            for (i, v) in sig.iter().enumerate() {
                out.signals[i * records + s] = *v;
            }
        }
        for a in &mut acc {
            let c = *a.spec();
            a.push(t_k, x[c.output], x[c.actuator], u_k[c.input], limited[c.input], last);
        }
        if last {
            break;
        }
        for j in 0..per_sample {
            let step = k * per_sample + j;
            #[allow(clippy::cast_precision_loss)]
            let (t0, t1) = (step as f64 * h, (step + 1) as f64 * h);
            interrupted(ctx, step, t0)?;
            x = match cfg.stepping {
                Stepping::Rk4 => rk4_step(&vehicle, t0, h, &x, |t| command(&held, t)),
                Stepping::Reference => reference_step(&vehicle, t0, h, &x, &command(&held, t0)),
            };
            if let Some(reason) = vehicle.domain_error(&x) {
                return Err(Error::Diverged { t: t1, state: x.iter().copied().collect(), reason });
            }
            if j + 1 < per_sample {
                let u = command(&held, t1);
                for a in &mut acc {
                    let c = *a.spec();
                    a.push(t1, x[c.output], x[c.actuator], u[c.input], limited[c.input], false);
                }
            }
        }
    }
    #[allow(clippy::cast_precision_loss)]
    let t_end = samples as f64 * t_s;
    out.metrics = acc.iter().map(|a| (a.spec().name, a.finish(t_end))).collect();
    // A state can stay finite while an error integral overflows (a set point near the float
    // limit): that run did not succeed either, and is not returned as if it had.
    for (name, m) in &out.metrics {
        let values = [m.overshoot, m.iae, m.max_abs_fin, m.fin_total_variation, m.saturation_time, m.final_value];
        if values.iter().any(|v| !v.is_finite()) {
            return Err(Error::Diverged {
                t: t_end,
                state: x.iter().copied().collect(),
                reason: format!("a metric of the {name} channel is not finite: {m:?}"),
            });
        }
    }
    Ok(out)
}

/// A closed-loop run of the vehicle with the baseline autopilot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaselineRunConfig {
    /// The run: vehicle, initial state, the propeller profile, sampling and stepping.
    pub run: ClosedLoopConfig,
    /// The gains (the published ones when omitted).
    #[serde(default)]
    pub autopilot: BaselineConfig,
    /// Depth set point (m, positive down).
    pub z_ref: f64,
    /// Heading set point (rad).
    pub psi_ref: f64,
}

/// Runs the vehicle with the baseline autopilot.
pub fn run_baseline(cfg: &BaselineRunConfig) -> Result<ClosedLoopOutput> {
    run_baseline_with(cfg, &RunContext::default())
}

/// As [`run_baseline`], with an interrupt hook (see [`run_closed_loop_with`]).
pub fn run_baseline_with(cfg: &BaselineRunConfig, ctx: &RunContext<'_>) -> Result<ClosedLoopOutput> {
    let mut autopilot = BaselineAutopilot::new::<Remus100, STATES, COMMANDS>(&cfg.autopilot, cfg.z_ref, cfg.psi_ref)?;
    run_closed_loop_with(&cfg.run, &mut autopilot, ctx)
}
