//! The configuration schema: what the Python layer and scenario files hand over, and nothing
//! else (no checks, no arithmetic: [`crate::model`] turns a configuration into a validated
//! model, once). Every struct denies unknown fields.
//!
//! Two forms describe a run:
//! - [`SimConfig`], the single loop of the paper: one LTI plant `{a, a_nominal, b, c}` with one
//!   control channel (`surface`, `law`, `reference`) on its only input;
//! - [`SystemConfig`], the general form: a tagged plant ([`PlantSpec`]) with m inputs and one or
//!   more [`ChannelConfig`]s, each driving one input from chosen measured states.
//!
//! Both are built into the same model; the single loop is the one-channel case.

use serde::{Deserialize, Serialize};

mod channel;
mod disturbance;
mod estimator;
mod law;
mod plant;
mod reference;
mod surface;
mod tuner;

pub use channel::{BaselineChannelConfig, BaselineEstimation, BaselineLaw, SystemChannel, ZigzagConfig};
pub use disturbance::{Disturbance, Profile};
pub use estimator::{DisturbanceKind, EstimatorConfig, EstimatorKind, InstrumentConfig};
pub use law::{
    ActuatorConfig, AntiWindup, Discretization, GainConfig, LawConfig, ScheduleConfig, SensorConfig, Switching,
};
pub use plant::PlantConfig;
pub use reference::Reference;
pub use surface::{SurfaceConfig, SurfaceKind};
pub use tuner::{Defuzzifier, TunerConfig, MAX_SETS};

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
    /// The integrator: RK4 (the default) or the reference implementation's forward Euler.
    #[serde(default)]
    pub stepping: crate::sim::Stepping,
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
    /// Refuse runs whose records would need more bytes than this (4 GiB by default, every
    /// run alike).
    pub max_bytes: u64,
    /// Record the last step too when `every` does not divide the steps (the vehicle runs'
    /// convention: a record that ends at `t_final`).
    pub last: bool,
}

impl Default for RecordConfig {
    fn default() -> Self {
        RecordConfig { every: 1, trajectory: true, max_bytes: 4 << 30, last: false }
    }
}

/// Metric settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MetricsConfig {
    /// Settling band as a fraction of the output's travel `|y_d(t_final) - y(0)|` (as an
    /// absolute band when the travel is zero).
    pub settling_band: f64,
    /// The metrics to accumulate, by name (`Metrics::NAMES`); every one when omitted.
    pub select: Option<Vec<String>>,
}

impl Default for MetricsConfig {
    fn default() -> Self {
        MetricsConfig { settling_band: 0.02, select: None }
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
    /// Seed of the sensor noise (each channel draws its own stream from it).
    #[serde(default)]
    pub seed: u64,
}

/// The general form of a run: a plant with m inputs and its control channels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemConfig {
    /// The true plant.
    pub plant: PlantSpec,
    /// The control channels, each driving one plant input (no two the same): FRSMC loops
    /// and, on a vehicle plant, channels of the baseline autopilot ([`SystemChannel`]).
    pub channels: Vec<SystemChannel>,
    /// Values of the inputs no channel drives, held constant over the run (length m; zeros when
    /// omitted; the entries of driven inputs are ignored).
    #[serde(default)]
    pub inputs: Option<Vec<f64>>,
    /// Command profiles of the inputs no channel drives (length m; a `null` entry holds its
    /// `inputs` value): constant, steps or a table in time, evaluated at every stage. A run
    /// with zero channels and profiles is an open-loop run.
    #[serde(default)]
    pub profiles: Option<Vec<Option<crate::vehicle::CommandProfile>>>,
    /// Integration settings.
    pub solver: SolverConfig,
    /// Initial plant state (zeros when omitted).
    #[serde(default)]
    pub x0: Option<Vec<f64>>,
    /// Recording.
    #[serde(default)]
    pub record: RecordConfig,
    /// Metric settings (for every channel).
    #[serde(default)]
    pub metrics: MetricsConfig,
    /// Seed of the sensor noise (each channel draws its own stream from it).
    #[serde(default)]
    pub seed: u64,
    /// A mission's guidance generating the heading (and depth) channels' references.
    #[serde(default)]
    pub guidance: Option<Box<crate::guidance::GuidedChannels>>,
}

/// Which plant, by its `type` tag. A new plant is one variant here and one arm of
/// `crate::sim::simulate_system`'s dispatch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum PlantSpec {
    /// `x' = A x + B u + w(t, x)` with an n x m input matrix (eq. 3 with m inputs).
    Lti {
        /// A (n x n), rows first.
        a: Vec<Vec<f64>>,
        /// B (n x m), rows first.
        b: Vec<Vec<f64>>,
        /// Additive terms of w(t, x).
        #[serde(default)]
        disturbances: Vec<Disturbance>,
    },
    /// The REMUS 100 6-DOF vehicle (15 states, inputs delta_r_c, delta_s_c, n_c), optionally
    /// about an operating point (see [`crate::vehicle::VehiclePlant`]). Boxed: its parameters
    /// are many more words than the other variants'.
    Remus100(Box<crate::vehicle::VehiclePlantConfig>),
    /// The NPS AUV II 6-DOF vehicle (17 states, inputs delta_r_c, delta_s_c, delta_bp_c,
    /// delta_bs_c, n_c), optionally about an operating point.
    NpsAuv2(Box<crate::vehicle::VehiclePlantConfig<crate::vehicle::NpsAuv2Config>>),
    /// A plant supplied in Rust by the caller of `crate::sim::simulate_dynamics` (any
    /// [`crate::Dynamics`]); refused from a configuration, which cannot carry code.
    Custom,
}

/// One control channel: an FRSMC loop from measured states to one plant input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelConfig {
    /// The plant input this channel drives (0-based).
    pub input: usize,
    /// Indices into the plant state x of the states the channel measures, in the order of its
    /// nominal model.
    pub states: Vec<usize>,
    /// The channel's nominal model, over the measured states.
    pub nominal: NominalConfig,
    /// The sliding function over the measured states.
    pub surface: SurfaceConfig,
    /// The control law.
    pub law: LawConfig,
    /// The channel's desired output y_d(t).
    pub reference: Reference,
}

/// The nominal single-input model `(A_o, b, c)` a channel's law is designed on (eq. 12).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NominalConfig {
    /// A_o (nc x nc), rows first.
    pub a: Vec<Vec<f64>>,
    /// b (nc).
    pub b: Vec<f64>,
    /// Output vector c (nc): y = c^T x_measured.
    pub c: Vec<f64>,
}
