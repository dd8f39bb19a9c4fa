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
