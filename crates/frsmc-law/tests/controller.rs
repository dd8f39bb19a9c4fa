//! The controller file: what is written is read back to the bit, and every damaged file is
//! refused, naming what is wrong, without a panic.

#![allow(clippy::unwrap_used)]

mod common;

use frsmc_law::controller::{Controller, Inputs, LoadError, Runtime, StepError, Stepped, VERSION};
use frsmc_law::Libm;

#[test]
fn a_written_controller_reads_back_equal() {
    let c = common::example();
    let bytes = common::example_bytes();
    assert_eq!(&bytes[..8], b"FRSMCLAW");
    let back = Controller::<3>::read(&bytes).unwrap();
    assert_eq!(back, c);
    // and what it writes is the same file
    let mut again = vec![0u8; bytes.len()];
    assert_eq!(back.write(&mut again).unwrap(), bytes.len());
    assert_eq!(again, bytes);
    // a buffer one byte short says how much it needs
    let mut short = vec![0u8; bytes.len() - 1];
    assert_eq!(c.write(&mut short).unwrap_err().need, bytes.len());
}

#[test]
fn every_truncation_and_every_flipped_byte_is_refused() {
    let bytes = common::example_bytes();
    for n in 0..bytes.len() {
        let e = Controller::<3>::read(&bytes[..n]).unwrap_err();
        assert!(matches!(e, LoadError::Truncated { .. } | LoadError::Magic), "{n}: {e}");
    }
    for i in 0..bytes.len() {
        for bit in [0x01u8, 0x80] {
            let mut b = bytes.clone();
            b[i] ^= bit;
            let e = Controller::<3>::read(&b).unwrap_err();
            // the header's fields are read before the checksum is
            assert!(
                matches!(
                    e,
                    LoadError::Checksum { .. }
                        | LoadError::Magic
                        | LoadError::Version { .. }
                        | LoadError::Truncated { .. }
                        | LoadError::Trailing { .. }
                ),
                "byte {i}: {e}"
            );
        }
    }
    let mut long = bytes.clone();
    long.push(0);
    assert_eq!(Controller::<3>::read(&long).unwrap_err(), LoadError::Trailing { extra: 1 });
}

#[test]
fn another_version_and_a_bad_checksum_are_named() {
    let bytes = common::example_bytes();
    let e = Controller::<3>::read(&common::with_version(&bytes, VERSION + 1)).unwrap_err();
    assert_eq!(e, LoadError::Version { found: VERSION + 1, expected: VERSION });
    assert!(e.to_string().contains("format version 4; this runtime reads version 3"), "{e}");
    // version 1 (before the estimator and the schedule) and version 2 (before the guidance)
    // are named as such
    for v in [1, 2] {
        let e = Controller::<3>::read(&common::with_version(&bytes, v)).unwrap_err();
        assert!(e.to_string().contains(&format!("format version {v}; this runtime reads version 3")), "{e}");
    }
    let mut b = bytes.clone();
    b[40] ^= 4;
    let e = Controller::<3>::read(&b).unwrap_err();
    assert!(e.to_string().contains("corrupted: its checksum is"), "{e}");
    // a file of another channel size is named as such, not read as garbage
    let e = Controller::<2>::read(&bytes).unwrap_err();
    assert_eq!(e, LoadError::StatesPerChannel { found: 3, min: 2, max: 2 });
}

fn direct<'a>(t: f64, x: &'a [f64], yd: &'a [f64]) -> Inputs<'a> {
    Inputs {
        t,
        measurements: x,
        arrived: &common::ALL[..x.len().min(6)],
        references: yd,
        fins: &[0.0, 0.0],
        speed: 1.5,
    }
}

#[test]
fn a_refused_step_changes_nothing() {
    let mut rt = Runtime::new(common::example());
    let mut u = [0.0; 2];
    let x = [0.01, -0.02, 0.1, 0.0, 0.03, -0.5];
    rt.step::<Libm>(&direct(0.0, &x, &[0.2, -0.1]), &mut u).unwrap();
    let (states, held) = (rt.states, rt.held);
    assert_eq!(
        rt.step::<Libm>(&direct(0.02, &x[..5], &[0.2, -0.1]), &mut u),
        Err(StepError::Count { measurements: 5, arrived: 5, references: 2, fins: 2 })
    );
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut y = x;
        y[4] = bad;
        assert_eq!(rt.step::<Libm>(&direct(0.02, &y, &[0.2, -0.1]), &mut u), Err(StepError::NonFinite { index: 4 }));
        assert_eq!(rt.step::<Libm>(&direct(0.02, &x, &[0.2, bad]), &mut u), Err(StepError::NonFinite { index: 7 }));
        let i = Inputs { fins: &[0.0, bad], ..direct(0.02, &x, &[0.2, -0.1]) };
        assert_eq!(rt.step::<Libm>(&i, &mut u), Err(StepError::NonFinite { index: 9 }));
        let i = Inputs { speed: bad, ..direct(0.02, &x, &[0.2, -0.1]) };
        assert_eq!(rt.step::<Libm>(&i, &mut u), Err(StepError::NonFinite { index: 10 }));
    }
    // a direct channel reads every state at every sample: a missing one, or a flag not 0 or 1
    let i = Inputs { arrived: &[1, 1, 1, 1, 0, 1], ..direct(0.02, &x, &[0.2, -0.1]) };
    assert_eq!(rt.step::<Libm>(&i, &mut u), Err(StepError::Arrival { index: 4 }));
    let i = Inputs { arrived: &[1, 2, 1, 1, 1, 1], ..direct(0.02, &x, &[0.2, -0.1]) };
    assert_eq!(rt.step::<Libm>(&i, &mut u), Err(StepError::Arrival { index: 1 }));
    assert_eq!(rt.step::<Libm>(&direct(0.0, &x, &[0.2, -0.1]), &mut u), Err(StepError::TimeBackwards));
    assert_eq!(rt.step::<Libm>(&direct(-1.0, &x, &[0.2, -0.1]), &mut u), Err(StepError::TimeBackwards));
    assert_eq!(rt.step::<Libm>(&direct(f64::NAN, &x, &[0.2, -0.1]), &mut u), Err(StepError::TimeBackwards));
    assert_eq!(rt.states, states);
    assert_eq!(rt.held, held);
    assert_eq!(rt.samples, 1);
    // and the next good step goes on from where the state was
    rt.step::<Libm>(&direct(0.02, &x, &[0.2, -0.1]), &mut u).unwrap();
    assert_eq!(rt.samples, 2);
    rt.reset();
    assert_eq!(rt.samples, 0);
    assert!(rt.t_prev.is_none());
}

#[test]
fn a_v2_controller_with_estimators_and_schedules_reads_back_equal() {
    let c = common::example_v2();
    let bytes = common::example_v2_bytes();
    let back = Controller::<3>::read(&bytes).unwrap();
    // (the linear intervals' exponents are NaN, so compare what is written, to the bit)
    assert_eq!(common::bytes_of(&back), bytes);
    assert_eq!(back.channels[1].estimator, c.channels[1].estimator);
    assert_eq!(back.channels[1].law.schedule.unwrap().speeds(), [1.0, 1.5, 2.0]);
    // every flipped byte of the new blocks is refused too
    for i in 0..bytes.len() {
        let mut b = bytes.clone();
        b[i] ^= 0x40;
        assert!(Controller::<3>::read(&b).is_err(), "byte {i}");
    }
}

#[test]
fn the_runtime_filters_as_the_estimator_does_and_checks_the_pattern() {
    // The runtime's estimator is the law crate's `Estimator` stepped as the simulator's stage
    // steps it: predict with the fin over the period, update with what arrived, finish.
    let c = common::example_v2();
    let mut rt = Runtime::new(c);
    let mut est = common::kalman().estimator;
    est.reset(&common::kalman().initial);
    let mut u = [0.0; 2];
    let mut dropped = 0;
    for k in 0..301usize {
        let t = k as f64 * 0.02;
        let x = [0.01 * t.sin(), 0.02 * t.cos(), 0.3 * t, 0.0, 0.01, -0.1];
        let mut flags = common::remus_flags(k);
        // the DVL drops out now and then, and a NaN compass reading is dropped by the rule
        if k % 30 == 0 {
            flags[0] = 0;
        }
        let mut y = x;
        if k == 43 {
            y[2] = f64::NAN;
        }
        let fins = [0.01 * t.cos(), -0.02];
        let i = Inputs { t, measurements: &y, arrived: &flags, references: &[0.2, -0.1], fins: &fins, speed: 1.2 };
        let out = rt.step::<Libm>(&i, &mut u).unwrap();
        dropped += out.dropped;
        est.applied(fins[0]);
        est.begin();
        for q in 0..3 {
            if flags[q] == 1 && y[q].is_finite() {
                est.update(q, y[q]);
            }
        }
        let xe = *est.finish();
        assert_eq!(rt.x_hat[0], xe, "sample {k}");
        if k == 43 {
            assert_eq!(out, Stepped { dropped: 1 });
        }
    }
    assert_eq!(dropped, 1);
    // a reading flagged arrived where the pattern has none due is refused, naming its index
    let k = 301; // phase 1: the gyro only
    let x = [0.0; 6];
    let mut flags = common::remus_flags(k);
    flags[5] = 1;
    let i =
        Inputs { t: 6.02, measurements: &x, arrived: &flags, references: &[0.2, -0.1], fins: &[0.0; 2], speed: 1.2 };
    let (states, xh) = (rt.states, rt.x_hat);
    assert_eq!(rt.step::<Libm>(&i, &mut u), Err(StepError::Arrival { index: 5 }));
    assert_eq!((rt.states, rt.x_hat), (states, xh));
}

#[test]
fn the_runtime_is_the_laws_sample_and_grid_point() {
    // The runtime runs each channel's `FrsmcLaw::sample` then `grid`, as the simulator's
    // stepper does at a sample, with the measurements split in channel order: stepping the law
    // by hand gives the same bits.
    let c = common::example();
    let mut rt = Runtime::new(c);
    let mut st = [c.channels[0].law.start(), c.channels[1].law.start()];
    let mut lim = [frsmc_law::LimitsState::default(); 2];
    let mut u = [0.0; 2];
    let mut limited = 0;
    for i in 0..2000 {
        let t = f64::from(i) * 0.02;
        let x = [0.1 * (t * 0.7).sin(), -0.05 * t.cos(), 0.02 * t, 0.01, -0.03 * t.sin(), 0.4 * t.cos()];
        let yd = [0.3 * (t * 0.1).sin(), -0.2];
        rt.step::<Libm>(&direct(t, &x, &yd), &mut u).unwrap();
        for j in 0..2 {
            let ch = &c.channels[j];
            let xs = nalgebra::SVector::<f64, 3>::from_fn(|k, _| x[3 * j + k]);
            ch.law.sample::<Libm>(&mut st[j], &ch.limits, &lim[j], &xs, (yd[j], 0.0), i == 0, false, 0.0);
            let s = ch.law.grid(&st[j], &ch.limits, &lim[j], &xs, (yd[j], 0.0));
            lim[j].limited = s.limited;
            limited += usize::from(s.limited);
            assert_eq!(s.u.to_bits(), u[j].to_bits(), "sample {i} channel {j}");
        }
    }
    assert_eq!(rt.states[..2], st);
    // the limits and the anti-windup were exercised, not only the linear part
    assert!(limited > 100, "{limited} limited samples");
}

#[test]
fn a_kalman_filter_with_a_disturbance_state_reads_back_equal() {
    use frsmc_law::estimator::{DisturbanceParts, Filter};
    let mut c = common::example_v2();
    let mut spec = common::kalman();
    let Filter::Kalman(k) = spec.estimator.filter() else { unreachable!() };
    let n = common::remus_arrivals().count();
    let d_gains: Vec<f64> = (0..n).map(|i| 0.01 + 1e-4 * i as f64).collect();
    let parts = DisturbanceParts {
        g: nalgebra::SVector::from([-0.0077, 0.0477, 0.0005]),
        c: &[0.0, 0.0, 0.0],
        q_xd: nalgebra::SVector::from([1e-9, 2e-9, 0.0]),
        q_dd: 1e-6,
        gains: Some(&d_gains),
        p0_xd: nalgebra::SVector::zeros(),
        p0_dd: 1e-3,
    };
    let k = k.with_disturbance(&parts).unwrap();
    spec.estimator = frsmc_law::estimator::Estimator::new(Filter::Kalman(k), &[0, 1, 2]).unwrap();
    c.channels[0].estimator = Some(spec);
    let bytes = common::bytes_of(&c);
    // the disturbance's parts make the file longer than the plain filter's
    assert!(bytes.len() > common::example_v2_bytes().len());
    let back = Controller::<3>::read(&bytes).unwrap();
    assert_eq!(back.channels[0].estimator, c.channels[0].estimator);
    let Some(est) = &back.channels[0].estimator else { unreachable!() };
    let Filter::Kalman(k) = est.estimator.filter() else { unreachable!() };
    assert!(k.disturbance().is_some());
    assert_eq!(common::bytes_of(&back), bytes);
}
