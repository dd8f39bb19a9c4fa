//! The configuration of one run, as the Python layer and scenario files hand it over. Every
//! struct denies unknown fields, and [`SimConfig::validate`] checks every value, so a run never
//! starts on input it cannot honour.

use serde::{Deserialize, Serialize};

use crate::disturbance::Disturbance;
use crate::error::{finite_vec, positive, Error, Result};
use crate::law::LawConfig;
use crate::plant::PlantConfig;
use crate::reference::Reference;
use crate::surface::SurfaceConfig;

/// Largest plant order the engine is compiled for.
pub const MAX_ORDER: usize = 12;

/// Fixed-step integration settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverConfig {
    /// Integration step h (s).
    pub dt: f64,
    /// Length of the run (s); a whole multiple of `dt`.
    pub t_final: f64,
    /// A state component beyond this magnitude stops the run as diverged.
    #[serde(default = "default_bound")]
    pub divergence_bound: f64,
}

fn default_bound() -> f64 {
    1e6
}

/// What to record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RecordConfig {
    /// Record every `every`-th step (decimation), starting at t = 0.
    pub every: usize,
    /// Keep the time series; `false` keeps only the metrics.
    pub trajectory: bool,
    /// Refuse runs whose records would need more bytes than this.
    pub max_bytes: u64,
}

impl Default for RecordConfig {
    fn default() -> Self {
        RecordConfig { every: 1, trajectory: true, max_bytes: 4 << 30 }
    }
}

/// Metric settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MetricsConfig {
    /// Settling band as a fraction of the output's travel `|y_d(t_final) - y(0)|` (as an
    /// absolute band when the travel is zero).
    pub settling_band: f64,
}

impl Default for MetricsConfig {
    fn default() -> Self {
        MetricsConfig { settling_band: 0.02 }
    }
}

/// Everything one closed-loop run needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    /// True plant and nominal model.
    pub plant: PlantConfig,
    /// Sliding function.
    pub surface: SurfaceConfig,
    /// Control law.
    pub law: LawConfig,
    /// Desired output y_d(t).
    pub reference: Reference,
    /// Additive disturbance terms w(t, x).
    #[serde(default)]
    pub disturbances: Vec<Disturbance>,
    /// Integration settings.
    pub solver: SolverConfig,
    /// Initial state (zeros when omitted).
    #[serde(default)]
    pub x0: Option<Vec<f64>>,
    /// Recording.
    #[serde(default)]
    pub record: RecordConfig,
    /// Metric settings.
    #[serde(default)]
    pub metrics: MetricsConfig,
}

/// Sizes of a validated run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunPlan {
    /// Plant order n.
    pub n: usize,
    /// Integration steps.
    pub steps: usize,
    /// Integration steps per controller sample period T.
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

impl SimConfig {
    /// Validates every field and returns the sizes of the run.
    pub fn validate(&self) -> Result<RunPlan> {
        let n = self.plant.validate()?;
        self.surface.validate(n, &self.plant)?;
        self.law.validate(n)?;
        self.reference.validate("reference")?;
        for (i, d) in self.disturbances.iter().enumerate() {
            d.validate(&format!("disturbances[{i}]"), n)?;
        }
        if let Some(x0) = &self.x0 {
            finite_vec("x0", x0, n)?;
        }
        let dt = positive("solver.dt", self.solver.dt)?;
        let tf = positive("solver.t_final", self.solver.t_final)?;
        positive("solver.divergence_bound", self.solver.divergence_bound)?;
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
        let steps_per_sample = whole_ratio(self.law.sample_time, dt).ok_or_else(|| {
            Error::invalid(
                "law.sample_time",
                self.law.sample_time,
                &format!("must be a whole multiple (>= 1) of solver.dt = {dt}"),
            )
        })?;
        if self.record.every == 0 {
            return Err(Error::invalid("record.every", 0, "must be >= 1"));
        }
        let positive_band = self.metrics.settling_band;
        if !(positive_band.is_finite() && positive_band > 0.0) {
            return Err(Error::invalid("metrics.settling_band", positive_band, "must be a finite number > 0"));
        }
        let samples = if self.record.trajectory { steps / self.record.every + 1 } else { 0 };
        // t, y, y_ref, u, u_nominal, u_switch, sigma, k and n states, 8 bytes each.
        let bytes = (samples as u64).saturating_mul((n as u64 + 8) * 8);
        if bytes > self.record.max_bytes {
            return Err(Error::TooLarge { samples: samples as u64, bytes, limit: self.record.max_bytes });
        }
        Ok(RunPlan { n, steps, steps_per_sample, samples })
    }
}
