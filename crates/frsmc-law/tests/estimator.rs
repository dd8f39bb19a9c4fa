//! The estimator's runtime step: its maxima refused as values, the steady Kalman update against
//! its formula, measurements that arrive off their pattern, the raw hold, and the order of a
//! sample (predict with the mean fin, update, read).

#![allow(clippy::unwrap_used, clippy::float_cmp)]

use frsmc_law::estimator::{
    Arrivals, Complementary, Estimator, EstimatorError, Filter, Kalman, KalmanParts, MAX_INSTRUMENTS, MAX_PHASES,
};
use nalgebra::{SMatrix, SVector};

type V = SVector<f64, 2>;

fn e(j: usize) -> V {
    V::from_fn(|i, _| f64::from(u8::from(i == j)))
}

/// A gyro (state 0) at every sample and a compass (state 1) every other one.
fn arrivals() -> Arrivals {
    Arrivals::new(2, 2, |phase, i| i == 0 || phase == 0).unwrap()
}

fn kalman(steady: bool) -> Kalman<2> {
    let gains = [V::new(0.5, 0.1), V::new(0.2, 0.3), V::new(0.4, 0.05)];
    Kalman::new(&KalmanParts {
        phi: SMatrix::<f64, 2, 2>::new(0.9, 0.0, 0.02, 1.0),
        gamma: V::new(0.05, 0.0),
        q: SMatrix::<f64, 2, 2>::identity() * 1e-4,
        rows: &[e(0), e(1)],
        vars: &[1e-2, 4e-2],
        arrivals: arrivals(),
        gains: steady.then_some(&gains[..]),
        p0: SMatrix::<f64, 2, 2>::identity(),
    })
    .unwrap()
}

#[test]
fn the_maxima_are_refused_as_values() {
    assert_eq!(
        Arrivals::new(MAX_PHASES + 1, 1, |_, _| true).unwrap_err(),
        EstimatorError::Phases { len: MAX_PHASES + 1 }
    );
    assert_eq!(
        Arrivals::new(1, MAX_INSTRUMENTS + 1, |_, _| true).unwrap_err(),
        EstimatorError::Instruments { count: MAX_INSTRUMENTS + 1 }
    );
    assert_eq!(Arrivals::new(0, 1, |_, _| true).unwrap_err(), EstimatorError::Phases { len: 0 });
    assert_eq!(arrivals().count(), 3);
    let two = [V::zeros(); 2];
    let err = Kalman::new(&KalmanParts {
        phi: SMatrix::identity(),
        gamma: V::zeros(),
        q: SMatrix::zeros(),
        rows: &[e(0), e(1)],
        vars: &[1.0, 1.0],
        arrivals: arrivals(),
        gains: Some(&two),
        p0: SMatrix::zeros(),
    })
    .unwrap_err();
    assert_eq!(err, EstimatorError::GainCount { given: 2, arrivals: 3 });
    let filter: Filter<2> = Filter::Raw(arrivals());
    assert_eq!(Estimator::new(filter, &[0, 2]).unwrap_err(), EstimatorError::State { instrument: 1 });
}

#[test]
fn the_steady_update_is_its_formula_with_each_phases_gain() {
    let mut f = kalman(true);
    f.reset(&V::new(1.0, 2.0));
    // Phase 0: the gyro's gain (0.5, 0.1), then the compass's (0.2, 0.3).
    assert!(f.update(0, 3.0));
    let x1 = V::new(1.0, 2.0) + V::new(0.5, 0.1) * (3.0 - 1.0);
    assert_eq!(*f.estimate(), x1);
    assert!(f.update(1, 5.0));
    let x2 = x1 + V::new(0.2, 0.3) * (5.0 - x1[1]);
    assert_eq!(*f.estimate(), x2);
    f.predict(0.7);
    let x3 = SMatrix::<f64, 2, 2>::new(0.9, 0.0, 0.02, 1.0) * x2 + V::new(0.05, 0.0) * 0.7;
    assert_eq!(*f.estimate(), x3);
    // Phase 1: the compass is not due, and the steady filter has no gain for it there.
    assert!(!f.due(1) && !f.update(1, 9.0));
    assert_eq!(*f.estimate(), x3);
    assert!(f.update(0, 0.0));
    assert_eq!(*f.estimate(), x3 + V::new(0.4, 0.05) * (0.0 - x3[0]));
    assert!(!f.update(5, 1.0));
}

#[test]
fn the_time_varying_filter_accepts_any_arrival_and_shrinks_its_covariance() {
    let mut f = kalman(false);
    f.reset(&V::zeros());
    f.predict(0.0);
    assert!(f.update(1, 1.0), "off its pattern, the time-varying filter still updates");
    let p = f.covariance();
    assert!(p[(1, 1)] < 1.0 && p[(1, 1)] > 0.0, "{p}");
}

#[test]
fn a_sample_predicts_with_the_mean_fin_then_updates() {
    let mut est = Estimator::new(Filter::Kalman(kalman(true)), &[0, 1]).unwrap();
    let mut reference = kalman(true);
    est.reset(&V::zeros());
    reference.reset(&V::zeros());
    est.begin();
    assert!(est.due(0) && est.due(1));
    est.update(0, 0.1);
    reference.update(0, 0.1);
    assert_eq!(est.finish(), reference.estimate());
    for fin in [0.2, 0.4, 0.9] {
        est.applied(fin);
    }
    est.begin();
    reference.predict((0.2 + 0.4 + 0.9) / 3.0);
    assert!(!est.due(1));
    est.update(0, -0.3);
    reference.update(0, -0.3);
    assert_eq!(est.finish(), reference.estimate());
}

#[test]
fn the_raw_hold_keeps_the_latest_reading_of_each_state() {
    let mut est = Estimator::new(Filter::Raw(arrivals()), &[1, 0]).unwrap();
    est.reset(&V::new(7.0, 8.0));
    est.begin();
    est.update(1, 3.0);
    assert_eq!(*est.finish(), V::new(3.0, 8.0));
    est.begin();
    assert!(est.due(0) && !est.due(1));
    est.update(0, 4.0);
    assert_eq!(*est.finish(), V::new(3.0, 4.0));
}

#[test]
fn the_complementary_filter_blends_each_reading_into_its_state() {
    let mut f = Complementary::new(SMatrix::identity(), V::zeros(), &[(0, 1.0), (1, 0.25)], arrivals()).unwrap();
    f.reset(&V::new(0.0, 4.0));
    assert!(f.update(0, 2.0) && f.update(1, 0.0));
    assert_eq!(*f.estimate(), V::new(2.0, 3.0));
    assert!(!f.update(2, 1.0));
}

/// The REMUS 100's heading suite at 50 Hz: compass at 20 Hz (phases 0, 3, 5, 8 of 10), gyro
/// at every sample, DVL at 5 Hz (phase 0); a steady Kalman filter on a 3-state block.
fn remus_heading() -> Estimator<3> {
    let arrivals = Arrivals::new(10, 3, |phase, i| match i {
        0 => [0, 3, 5, 8].contains(&phase),
        1 => true,
        _ => phase == 0,
    })
    .unwrap();
    let unit = |j: usize| SVector::<f64, 3>::from_fn(|i, _| f64::from(u8::from(i == j)));
    let gains: Vec<SVector<f64, 3>> = (0..arrivals.count()).map(|k| SVector::repeat(0.01 * k as f64)).collect();
    let phi = SMatrix::<f64, 3, 3>::new(1.0, -0.025, 0.0, 0.0, 0.98, 0.0, 0.0, 0.0198, 1.0);
    let f = Kalman::new(&KalmanParts {
        phi,
        gamma: SVector::<f64, 3>::new(-0.0077, 0.047, 0.0005),
        q: SMatrix::identity() * 1e-6,
        rows: &[unit(2), unit(1), unit(0)],
        vars: &[7.6e-5, 3.0e-6, 1e-4],
        arrivals,
        gains: Some(&gains),
        p0: SMatrix::identity(),
    })
    .unwrap();
    Estimator::new(Filter::Kalman(f), &[2, 1, 0]).unwrap()
}

#[test]
#[allow(clippy::cast_precision_loss)]
fn the_estimator_fits_its_budget() {
    // Printed with `-- --nocapture` (docs/deploy.md's budget); no time is asserted.
    let bytes = std::mem::size_of::<Estimator<3>>();
    println!("budget: one channel's estimator (3 states, steady Kalman, its maxima) {bytes} B");
    assert!(bytes < 8 * 1024, "{bytes} B");
    let mut channels = [remus_heading(), remus_heading()];
    for c in &mut channels {
        c.reset(&SVector::zeros());
    }
    let n = 200_000_u32;
    let mut best = f64::INFINITY;
    let mut sink = 0.0;
    for _ in 0..5 {
        let start = std::time::Instant::now();
        for k in 0..n {
            let y = 1e-3 * f64::from(k % 7);
            for c in &mut channels {
                c.applied(0.01);
                c.begin();
                for i in 0..3 {
                    if c.due(i) {
                        c.update(i, y);
                    }
                }
                sink += c.finish()[2];
            }
        }
        best = best.min(start.elapsed().as_secs_f64() / f64::from(n) * 1e9);
    }
    println!("budget: one sample of two channels' estimators, best of 5 x {n}: {best:.0} ns");
    assert!(best.is_finite() && sink.is_finite());
}
