//! Control channels: the simulator is generic over the plant ([`Dynamics`]) and runs one
//! channel per driven input. Two decoupled loops run side by side must each reproduce, bit for
//! bit, the run of their loop alone, for a nonlinear plant of the test's own and for the
//! general form of the schema with the paper's two LTI plants; coupled, they still track.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{dive_a, diving, steer_a, steering};
use frsmc_core::{
    simulate, simulate_dynamics, simulate_system, ChannelConfig, Disturbance, Dynamics, LawConfig, MetricsConfig,
    NominalConfig, PlantSpec, RecordConfig, Reference, RunContext, RunOutput, SimConfig, SystemConfig,
};
use nalgebra::SVector;

/// One third-order loop `x' = A x + b u - d (x0 |x0|, 0, 0)`: the paper's linear model with a
/// quadratic drag on its first state (which the nominal model does not know).
#[derive(Debug, Clone)]
struct Loop {
    a: [[f64; 3]; 3],
    b: [f64; 3],
    drag: f64,
}

impl Loop {
    fn deriv(&self, x: [f64; 3], u: f64) -> [f64; 3] {
        std::array::from_fn(|i| {
            let ax = self.a[i][0] * x[0] + self.a[i][1] * x[1] + self.a[i][2] * x[2];
            let drag = if i == 0 { self.drag * x[0] * x[0].abs() } else { 0.0 };
            ax + self.b[i] * u - drag
        })
    }

    fn steering() -> Self {
        let a = steer_a(2.6);
        Loop { a: std::array::from_fn(|i| [a[i][0], a[i][1], a[i][2]]), b: [0.12, -0.15, 0.0], drag: 0.4 }
    }

    fn diving() -> Self {
        let a = dive_a(1.4, 0.05);
        Loop { a: std::array::from_fn(|i| [a[i][0], a[i][1], a[i][2]]), b: [0.035, 0.0, 0.0], drag: 0.2 }
    }
}

/// One loop alone: 3 states, 1 input.
struct Alone(Loop);

impl Dynamics<3, 1> for Alone {
    fn deriv(&self, _t: f64, x: &SVector<f64, 3>, u: &SVector<f64, 1>) -> SVector<f64, 3> {
        SVector::from(self.0.deriv([x[0], x[1], x[2]], u[0]))
    }
}

/// Two loops on one plant: states 0-2 and 3-5, inputs 0 and 1; `coupling` feeds each loop's
/// second state into the other's first.
struct Pair {
    first: Loop,
    second: Loop,
    coupling: f64,
}

impl Dynamics<6, 2> for Pair {
    fn deriv(&self, _t: f64, x: &SVector<f64, 6>, u: &SVector<f64, 2>) -> SVector<f64, 6> {
        let mut d1 = self.first.deriv([x[0], x[1], x[2]], u[0]);
        let mut d2 = self.second.deriv([x[3], x[4], x[5]], u[1]);
        if self.coupling != 0.0 {
            d1[0] += self.coupling * x[4];
            d2[0] += self.coupling * x[1];
        }
        SVector::from([d1[0], d1[1], d1[2], d2[0], d2[1], d2[2]])
    }
}

/// The channel of a single-loop configuration, reading `states` and driving `input`.
fn channel_of(cfg: &SimConfig, input: usize, states: [usize; 3]) -> ChannelConfig {
    ChannelConfig {
        input,
        states: states.to_vec(),
        nominal: NominalConfig { a: cfg.plant.nominal().to_vec(), b: cfg.plant.b.clone(), c: cfg.plant.c.clone() },
        surface: cfg.surface.clone(),
        law: cfg.law.clone(),
        reference: cfg.reference.clone(),
    }
}

/// 40 s of each paper loop, every sample recorded.
fn paper_loops() -> (SimConfig, SimConfig) {
    let mut s = steering(2.6);
    let mut d = diving(1.4, 0.05, false);
    for c in [&mut s, &mut d] {
        c.solver.t_final = 40.0;
    }
    (s, d)
}

/// The FRSMC channel `i` of a configuration, to change.
fn frsmc(c: &mut SystemConfig, i: usize) -> &mut ChannelConfig {
    c.channels[i].frsmc_mut().expect("an FRSMC channel")
}

fn system(plant: PlantSpec, channels: Vec<ChannelConfig>, base: &SimConfig) -> SystemConfig {
    SystemConfig {
        plant,
        channels: channels.into_iter().map(Into::into).collect(),
        inputs: None,
        profiles: None,
        solver: base.solver.clone(),
        x0: None,
        record: RecordConfig::default(),
        metrics: MetricsConfig::default(),
        seed: 0,
        guidance: None,
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Channel j of a multi-channel run equals the single run `one`, bit for bit: metrics, its
/// signals and its states.
fn assert_channel_is(pair: &RunOutput, j: usize, one: &RunOutput, states: [usize; 3], what: &str) {
    let channels = pair.channel_metrics.len();
    assert_eq!(
        pair.channel_metrics[j].values().map(f64::to_bits),
        one.metrics.values().map(f64::to_bits),
        "{what}: metrics of channel {j}"
    );
    let (tp, t1) = (pair.trajectory.as_ref().unwrap(), one.trajectory.as_ref().unwrap());
    let len = t1.len();
    assert_eq!(tp.len(), len);
    assert_eq!(tp.channels, channels);
    for ((name, sp), (_, s1)) in tp.channel_signals().iter().zip(t1.channel_signals()) {
        assert_eq!(bits(&sp[j * len..(j + 1) * len]), bits(s1), "{what}: {name} of channel {j}");
    }
    for (i, &s) in states.iter().enumerate() {
        assert_eq!(bits(&tp.x[s * len..(s + 1) * len]), bits(&t1.x[i * len..(i + 1) * len]), "{what}: x[{s}]");
    }
}

#[test]
fn two_uncoupled_channels_on_a_nonlinear_plant_each_reproduce_their_single_run() {
    let (s, d) = paper_loops();
    let ctx = RunContext::default();
    let alone = |lp: Loop, cfg: &SimConfig| {
        let sys = system(PlantSpec::Custom, vec![channel_of(cfg, 0, [0, 1, 2])], &s);
        simulate_dynamics::<_, 3, 1, 3, 1>(Alone(lp), &sys, &ctx).unwrap()
    };
    let one_s = alone(Loop::steering(), &s);
    let one_d = alone(Loop::diving(), &d);
    // The drag matters: the nonlinear run is not the linear one.
    assert_ne!(one_s.metrics, simulate(&s).unwrap().metrics);

    let channels = vec![channel_of(&s, 0, [0, 1, 2]), channel_of(&d, 1, [3, 4, 5])];
    let sys = system(PlantSpec::Custom, channels.clone(), &s);
    let pair = Pair { first: Loop::steering(), second: Loop::diving(), coupling: 0.0 };
    let out = simulate_dynamics::<_, 6, 2, 3, 2>(pair, &sys, &ctx).unwrap();
    assert_channel_is(&out, 0, &one_s, [0, 1, 2], "uncoupled");
    assert_channel_is(&out, 1, &one_d, [3, 4, 5], "uncoupled");
    assert_eq!(out.metrics, out.channel_metrics[0]);

    // Coupled, each loop feels the other, and both still track their references.
    let pair = Pair { first: Loop::steering(), second: Loop::diving(), coupling: 0.05 };
    let coupled = simulate_dynamics::<_, 6, 2, 3, 2>(pair, &sys, &ctx).unwrap();
    for j in 0..2 {
        let (m, m1) = (coupled.channel_metrics[j], [one_s.metrics, one_d.metrics][j]);
        assert_ne!(m.iae, m1.iae, "channel {j}: the coupling changed nothing");
        assert!(
            m.max_abs_error < 2.0 * m1.max_abs_error + 1e-3,
            "channel {j}: {} vs {}",
            m.max_abs_error,
            m1.max_abs_error
        );
    }
    // The channels swapped in the list: the same run, channel by channel.
    let swapped = system(PlantSpec::Custom, vec![channels[1].clone(), channels[0].clone()], &s);
    let pair = Pair { first: Loop::steering(), second: Loop::diving(), coupling: 0.05 };
    let again = simulate_dynamics::<_, 6, 2, 3, 2>(pair, &swapped, &ctx).unwrap();
    assert_eq!(again.channel_metrics[0], coupled.channel_metrics[1]);
    assert_eq!(again.channel_metrics[1], coupled.channel_metrics[0]);
}

/// The general form with the paper's two LTI plants side by side, block-diagonal.
fn lti_pair(s: &SimConfig, d: &SimConfig) -> SystemConfig {
    let mut a = vec![vec![0.0; 6]; 6];
    let mut b = vec![vec![0.0; 2]; 6];
    for i in 0..3 {
        for j in 0..3 {
            a[i][j] = s.plant.a[i][j];
            a[i + 3][j + 3] = d.plant.a[i][j];
        }
        b[i][0] = s.plant.b[i];
        b[i + 3][1] = d.plant.b[i];
    }
    let disturbances = s
        .disturbances
        .iter()
        .map(|w| match w {
            Disturbance::StateSine { vector, amplitude, phase, state } => Disturbance::StateSine {
                vector: vector.iter().copied().chain([0.0; 3]).collect(),
                amplitude: *amplitude,
                phase: *phase,
                state: *state,
            },
            other => panic!("unexpected disturbance {other:?}"),
        })
        .collect();
    let channels = vec![channel_of(s, 0, [0, 1, 2]), channel_of(d, 1, [3, 4, 5])];
    system(PlantSpec::Lti { a, b, disturbances }, channels, s)
}

#[test]
fn the_general_form_runs_the_paper_loops_side_by_side_as_they_run_alone() {
    let (s, d) = paper_loops();
    let sys = lti_pair(&s, &d);
    // Through the schema, as the binding hands it over.
    let json = serde_json::to_string(&sys).unwrap();
    assert!(json.contains(r#""type":"lti""#), "{json}");
    let sys: SystemConfig = serde_json::from_str(&json).unwrap();
    let plan = sys.validate().unwrap();
    assert_eq!((plan.n, plan.samples), (6, 40_001));
    let out = simulate_system(&sys, &RunContext::default()).unwrap();
    assert_channel_is(&out, 0, &simulate(&s).unwrap(), [0, 1, 2], "lti pair");
    assert_channel_is(&out, 1, &simulate(&d).unwrap(), [3, 4, 5], "lti pair");
}

#[test]
fn the_general_form_names_its_fields() {
    let (s, d) = paper_loops();
    let refused = |what: &str, field: &str, edit: &dyn Fn(&mut SystemConfig)| {
        let mut sys = lti_pair(&s, &d);
        edit(&mut sys);
        let e = sys.validate().unwrap_err();
        assert_eq!(e.field(), Some(field), "{what}: {e}");
        assert_eq!(simulate_system(&sys, &RunContext::default()).unwrap_err(), e, "{what}");
    };
    refused("same input twice", "channels[1].input", &|c| frsmc(c, 1).input = 0);
    refused("input out of range", "channels[0].input", &|c| frsmc(c, 0).input = 2);
    refused("state out of range", "channels[1].states[2]", &|c| frsmc(c, 1).states[2] = 6);
    refused("state twice", "channels[0].states[1]", &|c| frsmc(c, 0).states[1] = 0);
    refused("surface", "channels[1].surface.g[0]", &|c| frsmc(c, 1).surface.g[0] = f64::NAN);
    refused("law", "channels[0].law.sample_time", &|c| frsmc(c, 0).law.sample_time = 0.0015);
    refused("nominal", "channels[1].nominal.a[2][1]", &|c| frsmc(c, 1).nominal.a[2][1] = f64::INFINITY);
    refused("reference", "channels[0].reference.duration", &|c| {
        frsmc(c, 0).reference =
            Reference::RaisedSine { amplitude: 1.0, duration: -1.0, switch_time: None, hold: None, offset: 0.0 };
    });
    refused("plant", "plant.b[4]", &|c| {
        if let PlantSpec::Lti { b, .. } = &mut c.plant {
            b[4] = vec![0.0];
        }
    });
    refused("held inputs", "inputs", &|c| c.inputs = Some(vec![0.0; 3]));
    refused("custom plant from a file", "plant.type", &|c| c.plant = PlantSpec::Custom);
    refused("a size not compiled in", "channels", &|c| {
        c.channels.pop();
    });
    // The law of a channel is checked as the single loop's is.
    refused("gain", "channels[1].law.gain.k", &|c| {
        frsmc(c, 1).law = LawConfig { gain: frsmc_core::GainConfig::Fixed { k: -1.0 }, ..frsmc(c, 1).law.clone() };
    });
}
