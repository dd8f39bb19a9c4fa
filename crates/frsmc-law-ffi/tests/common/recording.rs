//! The replay's recording of a run (tests/replay.rs documents what it feeds), and the
//! per-sample inputs it is made of (the bench steps them too).

#![allow(
    dead_code,
    clippy::unwrap_used,
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss
)]

use std::path::Path;

use frsmc_core::{simulate_system, RunContext, RunOutput, SystemChannel, SystemConfig, Trajectory};
use frsmc_law::controller::{AnyController, Controller};

/// A configuration of tests/data.
pub fn config(name: &str) -> SystemConfig {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name);
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// What one sample of a run gives the controller, and the commands the simulator applied.
pub struct Sample {
    pub t: f64,
    pub measurements: Vec<f64>,
    pub arrived: Vec<u8>,
    pub references: Vec<f64>,
    pub fins: Vec<f64>,
    pub speed: f64,
    pub commands: Vec<f64>,
}

/// A run of `cfg` over `t_final`, every integration step recorded.
pub fn run(cfg: &SystemConfig, t_final: f64) -> (SystemConfig, RunOutput) {
    let mut cfg = cfg.clone();
    cfg.solver.t_final = t_final;
    cfg.record.every = 1;
    let out = simulate_system(&cfg, &RunContext::default()).unwrap();
    (cfg, out)
}

/// The samples of a run of `cfg` over `t_final`, for the controller file `bytes`.
pub fn samples(cfg: &SystemConfig, bytes: &[u8], t_final: f64) -> Vec<Sample> {
    let (cfg, out) = run(cfg, t_final);
    samples_of(&cfg, bytes, out.trajectory.as_ref().unwrap())
}

/// The samples of a recorded run `tr` of `cfg` (every step recorded), for the file `bytes`.
pub fn samples_of(cfg: &SystemConfig, bytes: &[u8], tr: &Trajectory) -> Vec<Sample> {
    match AnyController::read(bytes).unwrap() {
        AnyController::States3(c) => samples_on(cfg, &c, tr),
        AnyController::States4(c) => samples_on(cfg, &c, tr),
    }
}

fn samples_on<const NC: usize>(cfg: &SystemConfig, controller: &Controller<NC>, tr: &Trajectory) -> Vec<Sample> {
    let len = tr.len();
    let sps = (controller.sample_time / cfg.solver.dt).round() as usize;
    assert!(sps >= 1 && (sps as f64 * cfg.solver.dt - controller.sample_time).abs() < 1e-12);
    let channels: Vec<(Vec<usize>, usize)> = cfg
        .channels
        .iter()
        .map(|c| match c {
            SystemChannel::Frsmc(f) => (f.states.clone(), f.input),
            _ => unreachable!("the autopilot's channels are FRSMC"),
        })
        .collect();
    let c = channels.len();
    let specs = controller.channels();
    // each channel's first row of the recorded readings
    let mut first_row = Vec::new();
    let mut row = 0;
    for (j, spec) in specs.iter().enumerate() {
        first_row.push(row);
        if spec.estimator.is_some() {
            assert_eq!(tr.measurement_counts[j], spec.quantities());
            row += tr.measurement_counts[j];
        }
    }
    // the REMUS 100's fin servos are its last three states, in the order of its commands
    let fin_state = |input: usize| tr.n - frsmc_core::vehicle::remus100::COMMANDS + input;
    let mut out = Vec::new();
    for i in (0..len).step_by(sps) {
        let mut smp = Sample {
            t: tr.t[i],
            measurements: Vec::new(),
            arrived: Vec::new(),
            references: (0..c).map(|j| tr.y_ref[j * len + i]).collect(),
            fins: Vec::new(),
            speed: specs
                .iter()
                .find_map(|s| s.law.schedule.as_ref())
                .map_or(0.0, |s| tr.x[s.state * len + i] + s.offset),
            commands: (0..c).map(|j| tr.u[j * len + i]).collect(),
        };
        for (j, spec) in specs.iter().enumerate() {
            if spec.estimator.is_some() {
                for q in 0..spec.quantities() {
                    let at = (first_row[j] + q) * len + i;
                    smp.measurements.push(tr.measurements[at]);
                    smp.arrived.push(u8::from(tr.measured[at]));
                }
            } else {
                for &k in &channels[j].0 {
                    smp.measurements.push(tr.x[k * len + i]);
                    smp.arrived.push(1);
                }
            }
        }
        for (_, input) in &channels {
            // the fin over the period that ends at this sample (none before the first), summed
            // in the order the simulator sums it
            let mut sum = 0.0;
            let mut n = 0u32;
            for s in i.saturating_sub(sps)..i {
                sum += tr.x[fin_state(*input) * len + s];
                n += 1;
            }
            smp.fins.push(if n > 0 { sum / f64::from(n) } else { 0.0 });
        }
        out.push(smp);
    }
    out
}

/// The recording replay.c reads (its header says the layout), and the number of samples.
pub fn recording(cfg: &SystemConfig, bytes: &[u8], t_final: f64) -> (Vec<u8>, usize) {
    let samples = samples(cfg, bytes, t_final);
    let c = samples[0].references.len();
    let nm = samples[0].measurements.len();
    let mut v = vec![samples.len() as f64, c as f64, nm as f64];
    for s in &samples {
        v.push(s.t);
        v.extend(&s.measurements);
        v.extend(s.arrived.iter().map(|&a| f64::from(a)));
        v.extend(&s.references);
        v.extend(&s.fins);
        v.push(s.speed);
        v.extend(&s.commands);
    }
    (v.iter().flat_map(|x| x.to_le_bytes()).collect(), samples.len())
}
