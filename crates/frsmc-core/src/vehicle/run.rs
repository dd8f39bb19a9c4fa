//! Open-loop runs of the vehicle: RK4 at a fixed step with a command profile per input, or the
//! zigzag manoeuvre's state-dependent rudder, recording every state and command. A run whose
//! state leaves the model's domain stops with [`Error::Diverged`].

use nalgebra::SVector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::command::CommandProfile;
use super::params::VehicleConfig;
use super::remus100::{Remus100, COMMANDS, STATES};
use crate::dynamics::Dynamics;
use crate::error::{Error, Result};

/// One classic RK4 step of `x' = f(t, x, u(t))` with the input evaluated at each stage's time.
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
    let k1 = plant.deriv(t, x, &u(t));
    let k2 = plant.deriv(t + hh, &(x + k1 * hh), &um);
    let k3 = plant.deriv(t + hh, &(x + k2 * hh), &um);
    let k4 = plant.deriv(t + h, &(x + k3 * h), &ue);
    x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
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
}

impl OpenLoopConfig {
    fn plan(&self) -> Result<Plan> {
        let vehicle = Remus100::new(&self.vehicle)?;
        let mut x0 = SVector::<f64, STATES>::zeros();
        if let Some(v) = &self.x0 {
            if v.len() != STATES {
                return Err(Error::shape("x0", format!("length {STATES}"), format!("length {}", v.len())));
            }
            for (i, xi) in v.iter().enumerate() {
                if !xi.is_finite() {
                    return Err(Error::invalid(format!("x0[{i}]"), xi, "must be a finite number"));
                }
                x0[i] = *xi;
            }
        }
        if let Some(reason) = vehicle.domain_error(&x0) {
            return Err(Error::invalid("x0[4]", x0[4], &reason));
        }
        let limits = vehicle.limits();
        let names = ["commands.delta_r", "commands.delta_s", "commands.n"];
        let given = [&self.commands.delta_r, &self.commands.delta_s, &self.commands.n];
        let mut profiles: [CommandProfile; COMMANDS] = Default::default();
        for k in 0..COMMANDS {
            if let Some(p) = given[k] {
                p.validate(names[k], limits[k])?;
                profiles[k] = p.clone();
            }
        }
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
        if !(self.t_final.is_finite() && self.t_final > 0.0) {
            return Err(Error::invalid("t_final", self.t_final, "must be a finite number > 0"));
        }
        let ratio = self.t_final / self.dt;
        if ratio > 1e12 {
            return Err(Error::invalid(
                "t_final",
                self.t_final,
                &format!("needs more than 1e12 steps of dt = {}", self.dt),
            ));
        }
        let steps = ratio.round();
        if steps < 1.0 || (steps - ratio).abs() > 1e-9 * ratio.max(1.0) {
            return Err(Error::invalid(
                "t_final",
                self.t_final,
                &format!("must be a whole number of steps dt = {}", self.dt),
            ));
        }
        // The float was range-checked above, so the conversion is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let steps = steps as u64;
        if self.record_every == 0 {
            return Err(Error::invalid("record_every", 0, "must be >= 1"));
        }
        let samples = steps / self.record_every + 1 + u64::from(steps % self.record_every != 0);
        let bytes = samples.saturating_mul(8 * (1 + STATES + COMMANDS) as u64);
        if bytes > self.max_record_bytes {
            return Err(Error::TooLarge { samples, bytes, limit: self.max_record_bytes });
        }
        let samples =
            usize::try_from(samples).map_err(|_| Error::TooLarge { samples, bytes, limit: self.max_record_bytes })?;
        Ok(Plan { vehicle, x0, profiles, steps, samples })
    }
}

/// Runs one open-loop configuration.
pub fn run_open_loop(cfg: &OpenLoopConfig) -> Result<OpenLoopOutput> {
    let plan = cfg.plan()?;
    let Plan { vehicle, x0, profiles, steps, samples } = plan;
    let h = cfg.dt;
    let mut out = OpenLoopOutput {
        t: Vec::with_capacity(samples),
        x: vec![0.0; STATES * samples],
        u: vec![0.0; COMMANDS * samples],
        steps,
        switches: Vec::new(),
    };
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
        let sign = rudder_sign;
        x = rk4_step(&vehicle, t0, h, &x, |t| command(t, sign));
        if let Some(reason) = vehicle.domain_error(&x) {
            return Err(Error::Diverged { t: t1, state: x.iter().copied().collect(), reason });
        }
        if let Some(z) = &cfg.zigzag {
            let change = x[5] - psi0;
            if (rudder_sign > 0.0 && change >= z.check) || (rudder_sign < 0.0 && change <= -z.check) {
                rudder_sign = -rudder_sign;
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
    Ok(pool.install(|| configs.par_iter().map(run_open_loop).collect()))
}
