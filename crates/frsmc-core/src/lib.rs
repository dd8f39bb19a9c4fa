//! # frsmc-core
//!
//! The engine of frsmc: FRSMC (fuzzy root-locus sliding-mode control, Kuo, Huang & Yu 2009)
//! for the steering and diving loops of underwater vehicles. Pure Rust on nalgebra; the Python
//! bindings live in another crate.
//!
//! Data flows one way, through three layers:
//! - [`config`]: the serde schema, a [`SimConfig`] (the paper's single loop) or a
//!   [`SystemConfig`] (a tagged plant with m inputs and one or more control channels);
//! - [`model`]: validated construction, once ([`Model::try_new`]): the plant behind the
//!   [`Dynamics`] trait, each channel's surface, gain, law and limits in fixed-size form;
//! - [`sim`]: the RK4 stepper, the recorder and the on-line metrics, returning a [`RunOutput`]
//!   ([`simulate`], [`simulate_system`], [`simulate_dynamics`], [`run_batch`]).

pub mod autopilot;
pub mod batch;
pub mod config;
pub mod dynamics;
pub mod error;
pub mod estimator;
pub mod export;
pub mod guidance;
pub mod model;
pub mod rng;
pub mod sim;
pub mod vehicle;

pub use batch::{run_batch, run_batch_with, run_each, run_each_in_lanes, run_system_batch_with};
pub use config::{
    ActuatorConfig, AntiWindup, BaselineChannelConfig, BaselineEstimation, BaselineLaw, ChannelConfig, Defuzzifier,
    Discretization, Disturbance, EstimatorConfig, EstimatorKind, GainConfig, InstrumentConfig, LawConfig,
    MetricsConfig, NominalConfig, PlantConfig, PlantSpec, Profile, RecordConfig, Reference, SensorConfig, SimConfig,
    SolverConfig, SurfaceConfig, SurfaceKind, Switching, SystemChannel, SystemConfig, TunerConfig, MAX_SETS,
};
pub use dynamics::Dynamics;
pub use error::{Error, RecordFields, Result, Segment};
pub use model::{check_gb, FuzzyTuner, LtiPlant, Model, RunPlan, GB_ULPS, MAX_ORDER};
pub use sim::{
    simulate, simulate_dynamics, simulate_system, simulate_with, MetricSet, Metrics, RunContext, RunOutput, Trajectory,
    CHANNEL_SIGNAL_NAMES, POLL_STEPS, SIGNAL_NAMES,
};
pub use vehicle::{CommandProfile, Remus100, VehicleConfig};
