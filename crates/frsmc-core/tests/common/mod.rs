//! Builders of the paper's two scenarios (Kuo, Huang & Yu 2009, section IV) as `SimConfig`,
//! shared by the integration tests and the benchmark.
//!
//! Sliding surfaces are the exact values of Steps 1-6 (docs/paper.md, "The design of section IV"), without the
//! paper's rounding:
//! - steering (zeta 0.95, wn 7, eta = 2): g = [0, -20/3, -266/3], lambda = -980/3;
//! - diving (zeta 0.9, wn 0.5, eta = 2): g = [200/7, 9845/63, -218125/6412],
//!   lambda = -146875/16488, the third pole at -(p1 + 3.6) = -329/72 with p1 = 349/360.
//!
//! [`design`] recomputes a surface from pole specifications by the general route of the
//! notes (Ackermann, then `[A^T c; b^T 0] [g; lambda] = [K^T; 1]`), and the tests check that it
//! gives these constants.

#![allow(dead_code)]

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use frsmc_core::sim::Stepping;
use frsmc_core::{
    ActuatorConfig, Disturbance, GainConfig, LawConfig, MetricsConfig, PlantConfig, Profile, RecordConfig, Reference,
    SimConfig, SolverConfig, SurfaceConfig, SurfaceKind, Switching, TunerConfig,
};
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

/// Every `type` tag and enum word of the configuration schema: the fuzzers' vocabulary, so
/// that a tag added to the schema reaches both of them.
pub const SCHEMA_TAGS: &[&str] = &[
    "fixed",
    "bound",
    "fuzzy",
    "sign",
    "saturation",
    "raised_sine",
    "step",
    "constant",
    "table",
    "pulse",
    "sine",
    "sum_of_sines",
    "profile",
    "state_sine",
    "integral",
    "classic",
    "center_average",
    "centroid",
];

/// Exact steering surface g (docs/paper.md, "The design of section IV").
pub const STEER_G: [f64; 3] = [0.0, -20.0 / 3.0, -266.0 / 3.0];
/// Exact steering lambda.
pub const STEER_LAMBDA: f64 = -980.0 / 3.0;
/// Exact diving surface g.
pub const DIVE_G: [f64; 3] = [200.0 / 7.0, 9845.0 / 63.0, -218_125.0 / 6412.0];
/// Exact diving lambda.
pub const DIVE_LAMBDA: f64 = -146_875.0 / 16488.0;

/// Steering system matrix A(eta) of eq. (1).
pub fn steer_a(eta: f64) -> Vec<Vec<f64>> {
    vec![vec![-0.27 * eta, 0.40 * eta, 0.0], vec![-0.05 * eta, -0.54 * eta, 0.0], vec![0.0, 1.0, 0.0]]
}

/// Diving system matrix of eq. (2).
pub fn dive_a(eta: f64, da11: f64) -> Vec<Vec<f64>> {
    vec![vec![-0.7 + da11, -0.3, 0.0], vec![1.0, 0.0, 0.0], vec![0.0, -1.832 * eta, 0.0]]
}

/// The ocean current of eq. (1): `-[-0.27 eta, -0.05 eta, 0] Vc sin(pi/2 - psi)`.
pub fn current(eta: f64, vc: f64) -> Disturbance {
    Disturbance::StateSine { vector: vec![0.27 * eta, 0.05 * eta, 0.0], amplitude: vc, phase: FRAC_PI_2, state: 2 }
}

/// The fuzzy-tuned law of frsmc's paper runs (docs/paper.md, "Open parameters"): default tuner, k0 = 0, k in [0, 50],
/// T = 10 ms, boundary layer Phi = 0.05.
pub fn fuzzy_law() -> LawConfig {
    LawConfig {
        gain: GainConfig::Fuzzy { tuner: TunerConfig::default(), k0: 0.0, k_min: 0.0, k_max: 50.0, dead_zone: 0.0 },
        switching: Switching::Saturation { boundary_layer: 0.05 },
        sample_time: 0.01,
        sampled: false,
        actuator: ActuatorConfig::default(),
        discretization: frsmc_core::Discretization::Digital,
        anti_windup: None,
        tracking_time: 1.0,
        schedule: None,
        sensor: frsmc_core::SensorConfig::default(),
        estimator: frsmc_core::EstimatorConfig::default(),
    }
}

/// A fixed-gain law (k = 0 is the nominal control u = u_o alone).
pub fn fixed_law(k: f64) -> LawConfig {
    LawConfig { gain: GainConfig::Fixed { k }, ..fuzzy_law() }
}

/// The paper's steering scenario at speed ratio `eta`, with the current (Vc = 0.5), the
/// continuous raised sine of eq. (19) (amplitude pi/4), h = 1 ms, 60 s.
pub fn steering(eta: f64) -> SimConfig {
    SimConfig {
        plant: PlantConfig {
            a: steer_a(eta),
            a_nominal: Some(steer_a(2.0)),
            b: vec![0.12, -0.15, 0.0],
            c: vec![0.0, 0.0, 1.0],
        },
        surface: SurfaceConfig { g: STEER_G.to_vec(), lambda: STEER_LAMBDA, kind: SurfaceKind::Integral },
        law: fuzzy_law(),
        reference: Reference::RaisedSine {
            amplitude: FRAC_PI_4,
            duration: 35.0,
            switch_time: None,
            hold: None,
            offset: 0.0,
        },
        disturbances: vec![current(eta, 0.5)],
        solver: SolverConfig { dt: 0.001, t_final: 60.0, divergence_bound: 1e6, stepping: Stepping::Rk4 },
        x0: None,
        record: RecordConfig::default(),
        metrics: MetricsConfig::default(),
        seed: 0,
    }
}

/// The paper's diving scenario at `eta`, `da11`, with the bounded disturbance of Fig. 14
/// (`[0.05, 0, 0] d(t)`, d = 1 on [100, 120] s) when `disturbed`, the continuous (pi/85)
/// reading of eq. (25), h = 1 ms, 160 s.
pub fn diving(eta: f64, da11: f64, disturbed: bool) -> SimConfig {
    let disturbances = if disturbed {
        vec![Disturbance::Profile {
            vector: vec![0.05, 0.0, 0.0],
            profile: Profile::Pulse { start: 100.0, end: 120.0, value: 1.0 },
        }]
    } else {
        Vec::new()
    };
    SimConfig {
        plant: PlantConfig {
            a: dive_a(eta, da11),
            a_nominal: Some(dive_a(2.0, 0.0)),
            b: vec![0.035, 0.0, 0.0],
            c: vec![0.0, 0.0, 1.0],
        },
        surface: SurfaceConfig { g: DIVE_G.to_vec(), lambda: DIVE_LAMBDA, kind: SurfaceKind::Integral },
        law: fuzzy_law(),
        reference: Reference::RaisedSine { amplitude: 5.3, duration: 85.0, switch_time: None, hold: None, offset: 0.0 },
        disturbances,
        solver: SolverConfig { dt: 0.001, t_final: 160.0, divergence_bound: 1e6, stepping: Stepping::Rk4 },
        x0: None,
        record: RecordConfig::default(),
        metrics: MetricsConfig::default(),
        seed: 0,
    }
}

/// Row `i` of a recorded state, from the `(n, len)` row-major layout.
pub fn state_row(tr: &frsmc_core::Trajectory, i: usize) -> &[f64] {
    let len = tr.len();
    &tr.x[i * len..(i + 1) * len]
}

fn m3(rows: &[Vec<f64>]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| rows[i][j])
}

/// Characteristic polynomial `s^3 + p[2] s^2 + p[1] s + p[0]` of a 3x3 matrix.
pub fn charpoly3(m: &Matrix3<f64>) -> [f64; 3] {
    let tr = m.trace();
    let minors = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)] + m[(0, 0)] * m[(2, 2)] - m[(0, 2)] * m[(2, 0)]
        + m[(1, 1)] * m[(2, 2)]
        - m[(1, 2)] * m[(2, 1)];
    [-m.determinant(), minors, -tr]
}

/// `(s - r) (s^2 + 2 zeta wn s + wn^2)` as `[p0, p1, p2]` (monic, cubic).
pub fn cubic(real_pole: f64, zeta: f64, wn: f64) -> [f64; 3] {
    let (a1, a0) = (2.0 * zeta * wn, wn * wn);
    let r = -real_pole;
    [a0 * r, a1 * r + a0, a1 + r]
}

/// `A_eq = A - b (g^T b)^-1 (g^T A + lambda c^T)` (eq. 8).
pub fn a_eq(a: &[Vec<f64>], b: &[f64], c: &[f64], g: &[f64], lambda: f64) -> Matrix3<f64> {
    let a = m3(a);
    let (b, c, g) = (Vector3::from_column_slice(b), Vector3::from_column_slice(c), Vector3::from_column_slice(g));
    let row = (a.transpose() * g + c * lambda) / g.dot(&b);
    a - b * row.transpose()
}

/// The general route of the notes: Ackermann's gain K for the desired characteristic
/// polynomial `p` (`[p0, p1, p2]`), then `[A^T c; b^T 0] [g; lambda] = [K^T; 1]`.
pub fn design(a: &[Vec<f64>], b: &[f64], c: &[f64], p: [f64; 3]) -> ([f64; 3], f64) {
    let a = m3(a);
    let (b, c) = (Vector3::from_column_slice(b), Vector3::from_column_slice(c));
    let ctrb = Matrix3::from_columns(&[b, a * b, a * a * b]);
    let phi = a * a * a + a * a * p[2] + a * p[1] + Matrix3::identity() * p[0];
    let inv = ctrb.try_inverse().unwrap_or_else(|| panic!("uncontrollable pair (A, b)"));
    let k = (Vector3::new(0.0, 0.0, 1.0).transpose() * inv * phi).transpose();
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&a.transpose());
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&c);
    m.fixed_view_mut::<1, 3>(3, 0).copy_from(&b.transpose());
    let rhs = Vector4::new(k[0], k[1], k[2], 1.0);
    let sol = m.lu().solve(&rhs).unwrap_or_else(|| panic!("singular design system"));
    ([sol[0], sol[1], sol[2]], sol[3])
}
