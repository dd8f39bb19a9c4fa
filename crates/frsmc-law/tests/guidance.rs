//! The guidance runtime on the vehicle's terms (issue 23): refusals as values, a mission of
//! the table's full size flown to its end, a dropped navigation fix held without touching the
//! state, and no panic on any input. With `libm`'s functions, as a bare-metal build has them
//! (the simulator's bit-for-bit identity with the platform's functions is
//! `crates/frsmc-core/tests/guidance_identity.rs`).

#![allow(clippy::unwrap_used, clippy::cast_precision_loss)]

use frsmc_law::guidance::{
    EstimateOnSwitch, Guidance, GuidanceError, GuidanceSpec, MissionStatus, Setting, SteeringLaw, SwitchRule, Waypoint,
    WaypointField, MAX_WAYPOINTS,
};
use frsmc_law::Libm;

fn spec(law: SteeringLaw) -> GuidanceSpec {
    GuidanceSpec {
        law,
        lookahead: 20.0,
        gain: if law == SteeringLaw::Ilos { 0.5 } else { 0.001 },
        switching: SwitchRule::NormalPlane,
        acceptance_radius: 5.0,
        observer_gain: 1.0,
        max_rate: 5f64.to_radians(),
        max_depth_rate: 0.5,
        estimate_on_switch: EstimateOnSwitch::Project,
        adapt_in_band: true,
        acquire_band: 10.0,
        acquire_time: 600.0,
    }
}

fn wp(north: f64, east: f64, depth: f64) -> Waypoint {
    Waypoint { north, east, depth, rpm: 1525.0 }
}

/// A lawnmower of `n` waypoints: lines of 200 m, 50 m apart.
fn lawnmower(n: usize) -> Vec<Waypoint> {
    (0..n).map(|k| wp(if matches!(k % 4, 1 | 2) { 200.0 } else { 0.0 }, (k / 2) as f64 * 50.0, 20.0)).collect()
}

#[test]
fn a_bad_mission_is_refused_with_what_is_wrong() {
    let s = spec(SteeringLaw::Alos);
    let err = |w: &[Waypoint], s: &GuidanceSpec| Guidance::new::<Libm>(w, s).unwrap_err();
    assert_eq!(err(&lawnmower(1), &s), GuidanceError::WaypointCount { count: 1 });
    assert_eq!(err(&lawnmower(MAX_WAYPOINTS + 1), &s), GuidanceError::WaypointCount { count: MAX_WAYPOINTS + 1 });
    let mut w = lawnmower(4);
    w[2].east = f64::NAN;
    assert!(
        matches!(err(&w, &s), GuidanceError::Waypoint { index: 2, field: WaypointField::East, value } if value.is_nan())
    );
    let mut w = lawnmower(4);
    w[3].depth = -1.0;
    assert_eq!(err(&w, &s), GuidanceError::Waypoint { index: 3, field: WaypointField::Depth, value: -1.0 });
    let mut w = lawnmower(4);
    w[1].rpm = 0.0;
    assert_eq!(err(&w, &s), GuidanceError::Waypoint { index: 1, field: WaypointField::Rpm, value: 0.0 });
    // Straight below the one before: no horizontal length.
    let w = [wp(0.0, 0.0, 5.0), wp(0.0, 0.0, 20.0)];
    assert_eq!(err(&w, &s), GuidanceError::LegTooShort { index: 1, length: 0.0 });
    // 3-4-5: 5 m, not more than the acceptance radius of 5 m.
    let w = [wp(0.0, 0.0, 5.0), wp(100.0, 0.0, 5.0), wp(103.0, 4.0, 5.0)];
    assert_eq!(err(&w, &s), GuidanceError::LegTooShort { index: 2, length: 5.0 });
    for (field, bad) in [
        (Setting::Lookahead, GuidanceSpec { lookahead: 0.0, ..s }),
        (Setting::Gain, GuidanceSpec { gain: -1e-3, ..s }),
        (Setting::AcceptanceRadius, GuidanceSpec { acceptance_radius: f64::INFINITY, ..s }),
        (Setting::ObserverGain, GuidanceSpec { observer_gain: f64::NAN, ..s }),
        (Setting::MaxRate, GuidanceSpec { max_rate: -1.0, ..s }),
        (Setting::MaxDepthRate, GuidanceSpec { max_depth_rate: 0.0, ..s }),
        (Setting::AcquireBand, GuidanceSpec { acquire_band: 0.0, ..s }),
        (Setting::AcquireTime, GuidanceSpec { acquire_time: 0.0, ..s }),
    ] {
        assert!(matches!(err(&lawnmower(4), &bad), GuidanceError::Setting { field: f, .. } if f == field), "{field:?}");
    }
    assert!(Guidance::new::<Libm>(&lawnmower(MAX_WAYPOINTS), &s).is_ok());
}

/// Flies `g` with a first-order heading response at 2.5 m/s in a cross current of 0.3 m/s
/// until the mission ends or `t_final`; returns the last output's status and leg, and the RMS
/// cross-track error on the survey part of the legs (acquired, from 80 m along).
fn fly(g: &mut Guidance, t_final: f64) -> (MissionStatus, usize, f64) {
    let h = 0.1;
    let (mut n, mut e, mut psi) = (0.0f64, 0.0f64, 0.0f64);
    g.start(0.0, psi, 20.0);
    let (mut sum_sq, mut count) = (0.0f64, 0u32);
    let mut k = 0u32;
    loop {
        let t = f64::from(k) * h;
        let o = g.update::<Libm>(t, n, e, 20.0, h);
        if o.status != MissionStatus::Running || t >= t_final {
            return (o.status, o.leg, libm::sqrt(sum_sq / f64::from(count)));
        }
        if o.acquired && o.errors.along > 80.0 {
            sum_sq += o.errors.cross * o.errors.cross;
            count += 1;
        }
        psi += h * (o.psi_d - psi) / 1.5;
        n += h * 2.5 * libm::cos(psi);
        e += h * (2.5 * libm::sin(psi) + 0.3);
        k += 1;
    }
}

#[test]
fn a_survey_of_the_tables_full_size_is_flown_to_its_last_waypoint() {
    let w = lawnmower(MAX_WAYPOINTS);
    let mut g = Guidance::new::<Libm>(&w, &spec(SteeringLaw::Alos)).unwrap();
    assert_eq!(g.legs().len(), MAX_WAYPOINTS - 1);
    let (status, leg, alos) = fly(&mut g, 40_000.0);
    assert_eq!((status, leg), (MissionStatus::Completed, MAX_WAYPOINTS - 2));
    // Plain LOS keeps the current's offset, about lookahead x tan(asin(0.3 / 2.5)) = 2.4 m
    // on the lines; ALOS, adapting from 0.001 on 200 m lines behind a heading lag of 1.5 s,
    // removes more than half of it (measured 1.08 m against 2.43 m; the study of issue 24 on
    // the REMUS 100 is docs/guidance.md's).
    let mut los = Guidance::new::<Libm>(&w, &spec(SteeringLaw::Los)).unwrap();
    let (status, _, offset) = fly(&mut los, 40_000.0);
    assert_eq!(status, MissionStatus::Completed);
    assert!(offset > 1.5, "plain LOS's offset {offset} m");
    assert!(alos < 0.5 * offset, "ALOS {alos} m against LOS {offset} m");
}

#[test]
fn a_dropped_fix_is_held_and_leaves_the_state_untouched() {
    for law in [SteeringLaw::Los, SteeringLaw::Ilos, SteeringLaw::Alos, SteeringLaw::AlosDvl] {
        let mut a = Guidance::new::<Libm>(&lawnmower(6), &spec(law)).unwrap();
        a.start(0.0, 0.3, 0.0);
        let mut b = a.clone();
        for k in 0..2_000 {
            let t = f64::from(k) * 0.1;
            let (n, e) = (0.25 * t, 3.0 + 0.01 * t);
            a.measure_crab(0.05);
            b.measure_crab(0.05);
            if k % 7 == 3 {
                let before = b.clone();
                for bad in [(f64::NAN, e, 0.1), (n, f64::INFINITY, 0.1), (n, e, f64::NAN)] {
                    let o = b.update::<Libm>(t, bad.0, bad.1, 20.0, bad.2);
                    assert!(o.held && o.psi_d.is_finite() && o.z_d.is_finite(), "{law:?}: {o:?}");
                }
                if law == SteeringLaw::AlosDvl {
                    b.measure_crab(f64::NAN);
                    assert!(b.update::<Libm>(t, n, e, 20.0, 0.1).held);
                    b.measure_crab(0.05);
                }
                assert_eq!(b, before, "{law:?}: a held sample changed the state");
            }
            let (oa, ob) = (a.update::<Libm>(t, n, e, 20.0, 0.1), b.update::<Libm>(t, n, e, 20.0, 0.1));
            assert!(!oa.held);
            assert_eq!(oa, ob, "{law:?} at {t}");
        }
    }
}

/// Cross-track error of a leg at an angle, against the distance from the line computed
/// another way (the 2-D cross product of the leg's direction and the offset).
#[test]
fn the_track_errors_of_a_leg_at_an_angle() {
    let g = Guidance::new::<Libm>(&[wp(10.0, 20.0, 5.0), wp(70.0, 100.0, 15.0)], &spec(SteeringLaw::Los)).unwrap();
    let leg = g.legs()[0];
    assert_eq!(leg.length, 100.0);
    let (p, q) = ((40.0, 10.0), (0.6, 0.8));
    let (dn, de) = (p.0 - 10.0, p.1 - 20.0);
    let e = leg.errors(p.0, p.1, 12.0);
    // Starboard of a leg heading (0.6, 0.8) is (-0.8, 0.6): the cross product's sign.
    assert!((e.cross - (q.0 * de - q.1 * dn)).abs() < 1e-12, "{e:?}");
    assert!((e.along - (q.0 * dn + q.1 * de)).abs() < 1e-12, "{e:?}");
    assert!((e.vertical - (12.0 - (5.0 + 10.0 * e.along / 100.0))).abs() < 1e-12, "{e:?}");
}

/// No input makes the runtime panic: every law and switching rule, fed positions, times and
/// sample times from a generator mixing ordinary values with NaN, infinities and huge ones.
#[test]
fn no_input_panics() {
    let specials = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e308, -1e308, 0.0, -0.0, 5e-324];
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        if seed % 5 == 0 {
            specials[(seed >> 8) as usize % specials.len()]
        } else {
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 600.0 - 100.0
        }
    };
    for law in [SteeringLaw::Los, SteeringLaw::Ilos, SteeringLaw::Alos, SteeringLaw::AlosDvl] {
        for switching in [SwitchRule::Circle, SwitchRule::NormalPlane] {
            for on_switch in [EstimateOnSwitch::Keep, EstimateOnSwitch::Reset, EstimateOnSwitch::Project] {
                let s = GuidanceSpec { switching, estimate_on_switch: on_switch, ..spec(law) };
                let mut g = Guidance::new::<Libm>(&lawnmower(9), &s).unwrap();
                g.start(next(), next(), next());
                for _ in 0..2_000 {
                    g.measure_crab(next());
                    let o = g.update::<Libm>(next(), next(), next(), next(), next().abs() * 1e-3);
                    assert!(o.leg < g.legs().len());
                }
            }
        }
    }
}

#[test]
fn the_runtime_fits_a_vehicle_computer() {
    let size = core::mem::size_of::<Guidance>();
    println!("frsmc_law::guidance::Guidance: {size} bytes");
    assert!(size < 12 * 1024, "{size} bytes");
}
