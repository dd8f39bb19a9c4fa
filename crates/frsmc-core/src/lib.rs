//! # frsmc-core
//!
//! The engine of frsmc: FRSMC (fuzzy root-locus sliding-mode control, Kuo, Huang & Yu 2009)
//! for the steering and diving loops of underwater vehicles. Pure Rust on nalgebra; the Python
//! bindings live in another crate.
//!
//! Data flows one way: a [`SimConfig`] (deserialised from Python or a scenario file) is
//! validated ([`SimConfig::validate`]), run ([`simulate`], [`run_batch`]) and returned as a
//! [`RunOutput`] with [`Metrics`] and an optional [`Trajectory`].

pub mod autopilot;
pub mod batch;
pub mod config;
pub mod disturbance;
pub mod dynamics;
pub mod error;
mod integrator;
pub mod law;
pub mod metrics;
pub mod plant;
pub mod reference;
pub mod sim;
pub mod surface;
pub mod tuner;
pub mod vehicle;

pub use batch::run_batch;
pub use config::{MetricsConfig, RecordConfig, RunPlan, SimConfig, SolverConfig, MAX_ORDER};
pub use disturbance::{Disturbance, Profile};
pub use dynamics::Dynamics;
pub use error::{Error, Result};
pub use law::{ActuatorConfig, GainConfig, LawConfig, Switching};
pub use metrics::Metrics;
pub use plant::PlantConfig;
pub use reference::Reference;
pub use sim::{simulate, RunOutput, Trajectory};
pub use surface::{SurfaceConfig, SurfaceKind};
pub use tuner::{Defuzzifier, FuzzyTuner, TunerConfig, MAX_SETS};
pub use vehicle::{CommandProfile, OpenLoopConfig, Remus100, VehicleConfig};
