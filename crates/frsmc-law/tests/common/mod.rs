//! A two-channel controller of the autopilot's shape (fuzzy gain, boundary layer, limits,
//! conditional anti-windup on one channel and back-calculation on the other), for the
//! format's and the runtime's tests (the C ABI's tests read it too).

#![allow(dead_code, clippy::unwrap_used)]

use frsmc_law::controller::{ChannelSpec, Controller, EstimatorSpec, ReferenceSpec};
use frsmc_law::estimator::{Arrivals, Estimator, Filter, Kalman, KalmanParts};
use frsmc_law::reference_model::ReferenceModel;
use frsmc_law::{
    Coefficients, Defuzzifier, DigitalLaw, FrsmcLaw, FuzzyTuner, Gain, Libm, Limits, RateSteps, Schedule, Surface,
    SwitchFn, Timing, TunerSpec, TunerTable, Windup, MAX_SETS,
};
use nalgebra::{SMatrix, SVector};

fn grid(lo: f64, hi: f64, n: usize) -> TunerTable {
    let step = (hi - lo) / (n - 1) as f64;
    let mut sets = [[0.0; 3]; MAX_SETS];
    for (i, s) in sets.iter_mut().take(n).enumerate() {
        let c = lo + step * i as f64;
        *s = [c - step, c, c + step];
    }
    TunerTable { sets, n, universe: [lo, hi] }
}

/// The paper's tuner (Table 2).
pub fn paper_tuner(defuzzifier: Defuzzifier) -> FuzzyTuner {
    let table = [[1, 2, 3, 4, 4], [2, 3, 4, 4, 5], [3, 4, 5, 5, 6], [4, 5, 5, 5, 6]];
    let mut rules = [[0u8; MAX_SETS]; MAX_SETS];
    for (i, row) in table.iter().enumerate() {
        rules[i][..5].copy_from_slice(row);
    }
    FuzzyTuner::build(&TunerSpec {
        g: grid(0.0, 1.0, 4),
        dg: grid(-1.0, 1.0, 5),
        dk: grid(-1.0, 1.0, 7),
        rules,
        defuzzifier,
        sigma_scale: 1.0,
        dsigma_scale: 0.05,
        dk_scale: 0.5,
    })
    .unwrap()
}

fn channel(input: u32, states: [u32; 3], windup: Windup, defuzzifier: Defuzzifier) -> ChannelSpec<3> {
    let mut surface = Surface::new(SVector::from([0.8, 2.1, 1.0]), SVector::from([0.0, 0.0, 1.0]), 0.3, false);
    surface.set_start(SVector::from([0.0, 0.01, -0.02]));
    ChannelSpec {
        law: FrsmcLaw {
            surface,
            g_a_nominal: SVector::from([0.1, -0.4, 0.0]),
            inv_gb: -0.42,
            switching: SwitchFn::Sat { inv_phi: 1.0 / 0.05 },
            gain: Gain::Fuzzy { tuner: paper_tuner(defuzzifier), k0: 0.5, k_min: 0.1, k_max: 3.0, dead_zone: 0.0 },
            timing: Timing::Digital(DigitalLaw {
                g_phi_i: SVector::from([-0.01, 0.002, 0.0]),
                inv_g_gamma: -8.5,
                t: 0.02,
            }),
            windup,
            // -lambda / (g^T b), as FrsmcLaw::new derives it (the file does not carry it)
            windup_direction: -0.3 * -0.42,
            schedule: None,
        },
        limits: Limits { max_abs: Some(0.26), rate: Some(RateSteps::new(2.5, 0.01, 0.02)) },
        delay: false,
        input,
        states,
        x_trim: SVector::from([0.0, 0.0, 0.1]),
        u_trim: 0.01,
        reference: Some(ReferenceSpec {
            model: ReferenceModel {
                value: 0.5,
                w3: 0.001,
                c2: 0.03,
                c1: 0.3,
                max_rate: 0.05,
                max_accel: f64::INFINITY,
            },
            initial: 0.0,
            time: 1.0,
            dt: 0.02,
        }),
        estimator: None,
    }
}

pub fn example() -> Controller<3> {
    Controller::new(
        0.02,
        &[
            channel(0, [1, 5, 11], Windup::Conditional, Defuzzifier::CenterAverage),
            channel(1, [4, 7, 2], Windup::Back { gain: 4.0 }, Defuzzifier::Centroid),
        ],
    )
    .unwrap()
}

pub fn example_bytes() -> Vec<u8> {
    let mut buf = vec![0u8; frsmc_law::controller::MAX_FILE_BYTES];
    let n = example().write(&mut buf).unwrap();
    buf.truncate(n);
    buf
}

/// The bytes with the version field set to `v` and the checksum made right again.
pub fn with_version(bytes: &[u8], v: u32) -> Vec<u8> {
    let mut b = bytes.to_vec();
    b[8..12].copy_from_slice(&v.to_le_bytes());
    let end = b.len() - 4;
    let sum = frsmc_law::crc32::crc32(&b[..end]);
    b[end..].copy_from_slice(&sum.to_le_bytes());
    b
}

/// The REMUS 100 suite's pattern at 50 Hz over 10 samples: the gyro (r) at every sample, the
/// compass (psi) at 20 Hz, the DVL (v) at 5 Hz: 15 arrivals.
pub fn remus_arrivals() -> Arrivals {
    Arrivals::new(10, 3, |p, i| match i {
        0 => p == 0,
        1 => true,
        _ => [0, 3, 5, 8].contains(&p),
    })
    .unwrap()
}

/// A steady Kalman filter on a (v, r, psi)-like block with the REMUS pattern.
pub fn kalman() -> EstimatorSpec<3> {
    let phi = SMatrix::<f64, 3, 3>::new(0.99, -0.02, 0.0, 0.001, 0.98, 0.0, 0.0, 0.02, 1.0);
    let gamma = SVector::<f64, 3>::new(-0.0077, 0.0477, 0.0005);
    let rows = [SVector::from([1.0, 0.0, 0.0]), SVector::from([0.0, 1.0, 0.0]), SVector::from([0.0, 0.0, 1.0])];
    let arrivals = remus_arrivals();
    let gains: Vec<SVector<f64, 3>> =
        (0..arrivals.count()).map(|k| SVector::from([0.05 + 0.001 * k as f64, 0.2, 0.1 - 0.002 * k as f64])).collect();
    let parts = KalmanParts {
        phi,
        gamma,
        q: SMatrix::identity() * 1e-6,
        rows: &rows,
        vars: &[1e-4, 3e-6, 7.6e-5],
        arrivals,
        gains: Some(&gains),
        p0: SMatrix::identity() * 1e-3,
    };
    let f = Kalman::new(&parts).unwrap();
    EstimatorSpec {
        estimator: Estimator::new(Filter::Kalman(f), &[0, 1, 2]).unwrap(),
        initial: SVector::from([0.0, 0.01, -0.02]),
    }
}

/// A three-point speed schedule about the example's digital law.
pub fn schedule() -> Schedule<3> {
    let at = |s: f64| Coefficients {
        g: SVector::from([0.8 * s, 2.1 * s, 1.0]),
        lambda: 0.3,
        g_phi_i: SVector::from([-0.01 * s, 0.002, 0.0]),
        inv_g_gamma: -8.5 / (s * s),
    };
    Schedule::new::<Libm>(0, 1.5, &[1.0, 1.5, 2.0], &[at(0.8), at(1.0), at(1.3)]).unwrap()
}

/// The example with a steady Kalman filter and a speed schedule on both channels (the
/// budget's case).
pub fn example_v2() -> Controller<3> {
    let mut c = example();
    for ch in &mut c.channels[..2] {
        ch.estimator = Some(kalman());
        ch.law.schedule = Some(schedule());
    }
    c
}

pub fn bytes_of(c: &Controller<3>) -> Vec<u8> {
    let mut buf = vec![0u8; frsmc_law::controller::MAX_FILE_BYTES];
    let n = c.write(&mut buf).unwrap();
    buf.truncate(n);
    buf
}

pub fn example_v2_bytes() -> Vec<u8> {
    bytes_of(&example_v2())
}

/// Measurements of the example's direct channels, all arrived.
pub const ALL: [u8; 6] = [1; 6];

/// The arrival flags of the REMUS pattern at sample `k`, for both channels of [`example_v2`].
pub fn remus_flags(k: usize) -> [u8; 6] {
    let a = remus_arrivals();
    let p = k % 10;
    let one: [u8; 3] = core::array::from_fn(|i| u8::from(a.at(p, i)));
    [one[0], one[1], one[2], one[0], one[1], one[2]]
}
