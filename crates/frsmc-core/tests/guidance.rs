//! Issue 24: waypoint guidance. The track errors of geometries computed by hand, the switching
//! rules at their boundaries, LOS's cross-track convergence at the rate the lookahead predicts,
//! ALOS's crab angle against the true one, ILOS's removal of the current's offset, the
//! metrics, the terminal statuses and the checks.

#![allow(clippy::unwrap_used, clippy::float_cmp)]

use frsmc_core::guidance::{
    Guidance, GuidanceConfig, GuidanceSettings, MissionStatus, SteeringLaw, SwitchRule, WaypointConfig,
};
use frsmc_core::Error;

fn wp(north: f64, east: f64, depth: f64) -> WaypointConfig {
    WaypointConfig { north, east, depth, rpm: None }
}

fn mission(points: &[(f64, f64, f64)], settings: GuidanceSettings) -> GuidanceConfig {
    GuidanceConfig { waypoints: points.iter().map(|&(n, e, d)| wp(n, e, d)).collect(), guidance: settings, rpm: 1525.0 }
}

fn field(err: Error) -> String {
    err.field().unwrap().to_string()
}

#[test]
fn track_errors_of_a_point_off_a_north_leg() {
    let g = Guidance::new(&mission(&[(0.0, 0.0, 10.0), (100.0, 0.0, 20.0)], GuidanceSettings::default())).unwrap();
    let e = g.legs()[0].errors(30.0, 4.0, 12.0);
    // 30 m along, 4 m to starboard (east of a north-going leg); the profile is at 13 m there.
    assert_eq!(e.along, 30.0);
    assert_eq!(e.cross, 4.0);
    assert!((e.vertical - (12.0 - 13.0)).abs() < 1e-12);
    let port = g.legs()[0].errors(50.0, -2.5, 15.0);
    assert_eq!(port.cross, -2.5);
    assert!(port.vertical.abs() < 1e-12);
}

#[test]
fn track_errors_of_a_leg_at_an_angle() {
    // A leg towards the north-east (azimuth 45 deg) from (10, 20).
    let g = Guidance::new(&mission(&[(10.0, 20.0, 5.0), (110.0, 120.0, 5.0)], GuidanceSettings::default())).unwrap();
    let leg = g.legs()[0];
    assert!((leg.azimuth - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    assert!((leg.length - 100.0 * 2f64.sqrt()).abs() < 1e-12);
    // (60, 80) is (50, 60) from the start: along (50 + 60)/sqrt 2, cross (60 - 50)/sqrt 2.
    let e = leg.errors(60.0, 80.0, 5.0);
    assert!((e.along - 110.0 / 2f64.sqrt()).abs() < 1e-12, "{e:?}");
    assert!((e.cross - 10.0 / 2f64.sqrt()).abs() < 1e-12, "{e:?}");
    // A leg towards the south-west: the same point is now to port.
    let g = Guidance::new(&mission(&[(110.0, 120.0, 5.0), (10.0, 20.0, 5.0)], GuidanceSettings::default())).unwrap();
    let e = g.legs()[0].errors(60.0, 80.0, 5.0);
    assert!((e.cross + 10.0 / 2f64.sqrt()).abs() < 1e-12, "{e:?}");
    assert!((e.along - (100.0 * 2f64.sqrt() - 110.0 / 2f64.sqrt())).abs() < 1e-12, "{e:?}");
}

fn leg_after(rule: SwitchRule, north: f64, east: f64) -> usize {
    let settings = GuidanceSettings { switching: rule, acceptance_radius: 5.0, ..GuidanceSettings::default() };
    let mut g = Guidance::new(&mission(&[(0.0, 0.0, 0.0), (100.0, 0.0, 0.0), (100.0, 100.0, 0.0)], settings)).unwrap();
    g.start(0.0, 0.0, 0.0);
    g.update(0.02, north, east, 0.0, 0.02).leg
}

#[test]
fn the_switch_at_the_circle_of_acceptance_and_at_the_normal_plane() {
    // 4.9 m from the waypoint: inside the 5 m circle; 5.1 m: outside.
    assert_eq!(leg_after(SwitchRule::Circle, 95.1, 0.0), 1);
    assert_eq!(leg_after(SwitchRule::Circle, 94.9, 0.0), 0);
    assert_eq!(leg_after(SwitchRule::Circle, 100.0, 4.9), 1);
    assert_eq!(leg_after(SwitchRule::Circle, 100.0, 5.1), 0);
    // The normal plane 5 m before the waypoint: any cross-track error.
    assert_eq!(leg_after(SwitchRule::NormalPlane, 95.1, 30.0), 1);
    assert_eq!(leg_after(SwitchRule::NormalPlane, 94.9, 0.0), 0);
    assert_eq!(leg_after(SwitchRule::Circle, 95.1, 30.0), 0);
}

/// A kinematic vehicle: speed `u` through the water along its heading, the heading a
/// first-order response (time constant `tau`, 0: perfect) to the guidance's heading (the
/// smoothed one, or the raw LOS heading when `raw`), in a current `(vc, beta_c)`. Forward Euler
/// at `h`. Returns the samples (t, cross, along, estimate, psi) and the guidance.
struct Kinematic {
    u: f64,
    tau: f64,
    vc: f64,
    beta_c: f64,
    raw: bool,
}

impl Kinematic {
    fn fly(&self, g: &mut Guidance, start: (f64, f64, f64), h: f64, t_final: f64) -> Vec<[f64; 6]> {
        let (mut n, mut e, mut psi) = start;
        g.start(0.0, psi, 0.0);
        let steps = (t_final / h).round() as usize;
        let mut out = Vec::with_capacity(steps + 1);
        for k in 0..=steps {
            let t = k as f64 * h;
            // what a bottom-locked DVL gives (read only by the DVL-fed ALOS)
            g.measure_crab(self.crab(psi));
            let o = g.update(t, n, e, 0.0, h);
            out.push([t, o.errors.cross, o.errors.along, o.estimate, psi, o.leg as f64]);
            if o.status != MissionStatus::Running {
                break;
            }
            let target = if self.raw { o.psi_los } else { o.psi_d };
            let (dn, de) =
                (self.u * psi.cos() + self.vc * self.beta_c.cos(), self.u * psi.sin() + self.vc * self.beta_c.sin());
            n += h * dn;
            e += h * de;
            psi = if self.tau == 0.0 { target } else { psi + h * frsmc_core::guidance::ssa(target - psi) / self.tau };
        }
        out
    }

    /// The true crab angle at heading psi: the ground velocity in the body's axes,
    /// atan2(v, u), with (u, v) = (u_r, 0) + R(psi)^T v_c.
    fn crab(&self, psi: f64) -> f64 {
        let (u, v) = (self.u + self.vc * (self.beta_c - psi).cos(), self.vc * (self.beta_c - psi).sin());
        v.atan2(u)
    }
}

fn long_leg(law: SteeringLaw, gain: f64) -> Guidance {
    let settings = GuidanceSettings { law, lookahead: 20.0, gain, ..GuidanceSettings::default() };
    Guidance::new(&mission(&[(0.0, 0.0, 0.0), (100_000.0, 0.0, 0.0)], settings)).unwrap()
}

#[test]
fn los_converges_at_the_rate_the_lookahead_predicts() {
    // With the heading on the LOS heading, y_e' = -U sin(atan(y_e / Delta)) ~ -(U / Delta) y_e:
    // an exponential of rate U / Delta = 0.1 /s for U = 2 m/s, Delta = 20 m.
    let mut g = long_leg(SteeringLaw::Los, 0.0);
    let v = Kinematic { u: 2.0, tau: 0.0, vc: 0.0, beta_c: 0.0, raw: true };
    let h = 0.001;
    let rec = v.fly(&mut g, (0.0, 0.2, 0.0), h, 40.0);
    let at = |t: f64| rec[(t / h).round() as usize][1];
    // The fitted rate between 10 s and 40 s (the nonlinearity is below 1e-4 at 0.2 m).
    let rate = (at(10.0) / at(40.0)).ln() / 30.0;
    assert!((rate - 0.1).abs() < 2e-4 * 0.1 + 1e-4, "rate {rate} /s, expected 0.1");
    assert!(at(40.0) > 0.0, "no overshoot with a perfect heading: {}", at(40.0));
    // The other side converges alike.
    let mut g = long_leg(SteeringLaw::Los, 0.0);
    let rec = v.fly(&mut g, (0.0, -0.2, 0.0), h, 40.0);
    assert!((rec[(40.0 / h) as usize][1] + 0.2 * (-4.0f64).exp()).abs() < 2e-3 * 0.2 * (-4.0f64).exp() + 1e-5);
}

#[test]
fn alos_estimates_the_true_crab_angle_in_a_constant_current() {
    // REMUS-like: 2.55 m/s through the water, a 0.5 m/s current across the leg (towards east),
    // the heading a 2 s first-order response to the smoothed command, lookahead 20 m, gain
    // 0.001 (SIMremus100's). beta_hat must end at the crab angle atan2(v, u) of the true
    // velocity, and the cross-track error at zero.
    let mut g = long_leg(SteeringLaw::Alos, 0.001);
    let v = Kinematic { u: 2.55, tau: 2.0, vc: 0.5, beta_c: std::f64::consts::FRAC_PI_2, raw: false };
    let rec = v.fly(&mut g, (0.0, 0.0, 0.0), 0.02, 1500.0);
    let last = rec.last().unwrap();
    let (cross, beta_hat, psi) = (last[1], last[3], last[4]);
    let crab = v.crab(psi);
    assert!(crab > 0.19 && crab < 0.2, "crab angle {crab} rad: asin(0.5 / 2.55) = 0.197");
    assert!((beta_hat - crab).abs() < 1e-4, "beta_hat {beta_hat} rad, crab angle {crab} rad");
    assert!(cross.abs() < 1e-3, "cross-track error {cross} m");
    // Plain LOS keeps the offset Delta tan(crab): about 4 m.
    let mut g = long_leg(SteeringLaw::Los, 0.0);
    let rec = v.fly(&mut g, (0.0, 0.0, 0.0), 0.02, 1500.0);
    let last = rec.last().unwrap();
    let offset = 20.0 * v.crab(last[4]).tan();
    assert!((last[1] - offset).abs() < 1e-3 * offset, "LOS offset {} m, Delta tan(crab) = {offset} m", last[1]);
    // ILOS removes it.
    let mut g = long_leg(SteeringLaw::Ilos, 0.4);
    let rec = v.fly(&mut g, (0.0, 0.0, 0.0), 0.02, 3000.0);
    assert!(rec.last().unwrap()[1].abs() < 1e-2, "ILOS cross-track error {} m", rec.last().unwrap()[1]);
}

#[test]
fn dvl_fed_alos_removes_the_offset_with_the_measured_crab_angle_at_once() {
    // The crab angle measured (atan2(v, u) over the ground), not adapted: the cross-track
    // error is nearly gone after 100 s, where ALOS at gamma = 0.001 is still adapting, and the
    // residual estimate (the heading lag's) stays small and decays to zero.
    let v = Kinematic { u: 2.55, tau: 2.0, vc: 0.5, beta_c: std::f64::consts::FRAC_PI_2, raw: false };
    let at = |law, t: f64| {
        let mut g = long_leg(law, 0.001);
        let rec = v.fly(&mut g, (0.0, 0.0, 0.0), 0.02, t);
        *rec.last().unwrap()
    };
    let dvl = at(SteeringLaw::AlosDvl, 100.0);
    let alos = at(SteeringLaw::Alos, 100.0);
    assert!(dvl[1].abs() < 0.1, "DVL-fed ALOS cross-track error {} m at 100 s", dvl[1]);
    // (measured: 0.045 m against ALOS's 0.49 m)
    assert!(alos[1].abs() > 5.0 * dvl[1].abs(), "ALOS, adapting, {} m off at 100 s", alos[1]);
    assert!(dvl[3].abs() < 0.01, "the residual estimate {} rad", dvl[3]);
    let late = at(SteeringLaw::AlosDvl, 1500.0);
    assert!(late[1].abs() < 1e-3 && late[3].abs() < 1e-4, "at 1500 s: {late:?}");
    // Without the measurement (0 read), the DVL-fed law is ALOS.
    let mut g = long_leg(SteeringLaw::AlosDvl, 0.001);
    let mut a = long_leg(SteeringLaw::Alos, 0.001);
    g.start(0.0, 0.0, 0.0);
    a.start(0.0, 0.0, 0.0);
    for k in 0..100 {
        let t = f64::from(k) * 0.02;
        assert_eq!(g.update(t, 10.0, 3.0, 0.0, 0.02), a.update(t, 10.0, 3.0, 0.0, 0.02));
    }
}

#[test]
fn a_square_is_flown_leg_by_leg_with_its_metrics() {
    let settings = GuidanceSettings { metrics_from: 0.0, ..GuidanceSettings::default() };
    let mut g = Guidance::new(&mission(
        &[(0.0, 0.0, 0.0), (200.0, 0.0, 0.0), (200.0, 200.0, 0.0), (0.0, 200.0, 0.0), (0.0, 0.0, 0.0)],
        settings,
    ))
    .unwrap();
    let v = Kinematic { u: 2.0, tau: 1.0, vc: 0.0, beta_c: 0.0, raw: false };
    let rec = v.fly(&mut g, (0.0, 0.0, 0.0), 0.02, 2000.0);
    let m = g.metrics();
    assert_eq!(m.legs_completed, 4);
    assert!(rec.last().unwrap()[0] < 500.0, "finished at {} s", rec.last().unwrap()[0]);
    // The legs' times add up, each about its length over the speed.
    for (k, l) in m.legs.iter().enumerate() {
        assert!(l.completed);
        assert!(l.duration > 80.0 && l.duration < 120.0, "leg {k}: {l:?}");
        assert!(l.time_to_acquire.is_some());
        // Recomputed from the record: the max |y_e| of the leg's counted samples.
        let mine: Vec<f64> = rec.iter().filter(|r| r[5] as usize == k).map(|r| r[1]).collect();
        let band = g.acquire_band();
        let first = mine.iter().position(|c| c.abs() <= band).unwrap();
        // The last leg's completing sample ends the mission and is not counted (a switching
        // sample counts on the leg it switches to).
        let counted = &mine[first..mine.len() - usize::from(k == 3)];
        let max = counted.iter().fold(0.0f64, |a, c| a.max(c.abs()));
        let rms = (counted.iter().map(|c| c * c).sum::<f64>() / counted.len() as f64).sqrt();
        assert_eq!(l.samples as usize, counted.len(), "leg {k}");
        assert!((l.cross_track_max - max).abs() < 1e-12, "leg {k}: {} vs {max}", l.cross_track_max);
        assert!((l.cross_track_rms() - rms).abs() < 1e-9, "leg {k}: {} vs {rms}", l.cross_track_rms());
    }
    assert!(m.cross_track_max > 1.0 && m.cross_track_max < 30.0, "{m:?}");
}

#[test]
fn a_leg_never_acquired_ends_the_mission() {
    // Too slow for the current across the leg: the vehicle drifts away and never acquires.
    let settings = GuidanceSettings { acquire_time: 100.0, ..GuidanceSettings::default() };
    let mut g = Guidance::new(&mission(&[(0.0, 0.0, 0.0), (500.0, 0.0, 0.0)], settings)).unwrap();
    let v = Kinematic { u: 0.3, tau: 1.0, vc: 0.6, beta_c: std::f64::consts::FRAC_PI_2, raw: false };
    let rec = v.fly(&mut g, (0.0, 15.0, 0.0), 0.02, 1000.0);
    let t_end = rec.last().unwrap()[0];
    assert!((t_end - 100.02).abs() < 1e-9, "stopped at {t_end} s");
    let mut g2 = g.clone();
    assert_eq!(g2.update(t_end + 0.02, 0.0, 100.0, 0.0, 0.02).status, MissionStatus::NotAcquired);
    assert_eq!(g.metrics().legs_completed, 0);
    assert!(g.metrics().legs[0].time_to_acquire.is_none());
}

#[test]
fn the_heading_command_turns_at_the_rate_limit_at_a_switch() {
    let settings = GuidanceSettings { max_rate: 0.05, ..GuidanceSettings::default() };
    let mut g = Guidance::new(&mission(&[(0.0, 0.0, 0.0), (100.0, 0.0, 0.0), (100.0, 50.0, 0.0)], settings)).unwrap();
    g.start(0.0, 0.0, 0.0);
    let a = g.update(0.0, 99.0, 0.0, 0.0, 0.1);
    assert_eq!(a.leg, 1);
    // The raw LOS heading jumps towards the east; the command moves by max_rate * h a sample.
    assert!(a.psi_los > 1.0);
    let b = g.update(0.1, 99.0, 0.0, 0.0, 0.1);
    assert!((b.psi_d - a.psi_d - 0.05 * 0.1).abs() < 1e-15, "{} -> {}", a.psi_d, b.psi_d);
    assert_eq!(b.r_d, 0.05);
}

#[test]
fn the_depth_command_follows_the_legs_profile_one_lookahead_ahead() {
    let settings = GuidanceSettings { max_depth_rate: 100.0, observer_gain: 10.0, ..GuidanceSettings::default() };
    let mut g = Guidance::new(&mission(&[(0.0, 0.0, 10.0), (200.0, 0.0, 30.0)], settings)).unwrap();
    g.start(0.0, 0.0, 10.0);
    // At 50 m along, the profile is at 15 m; 20 m ahead at 17 m. With K_f h = 1 the smoothed
    // command reaches its target in one sample.
    g.update(0.0, 50.0, 0.0, 15.0, 0.1);
    let o = g.update(0.1, 50.0, 0.0, 15.0, 0.1);
    assert!((o.z_d - 17.0).abs() < 1e-12, "{}", o.z_d);
    assert!(o.errors.vertical.abs() < 1e-12);
    assert_eq!(o.rpm, 1525.0);
}

#[test]
fn per_leg_rpm() {
    let mut cfg = mission(&[(0.0, 0.0, 0.0), (100.0, 0.0, 0.0), (100.0, 100.0, 0.0)], GuidanceSettings::default());
    cfg.waypoints[1].rpm = Some(1000.0);
    let mut g = Guidance::new(&cfg).unwrap();
    g.start(0.0, 0.0, 0.0);
    assert_eq!(g.update(0.0, 10.0, 0.0, 0.0, 0.02).rpm, 1525.0);
    assert_eq!(g.update(0.02, 99.0, 0.0, 0.0, 0.02).rpm, 1000.0);
}

#[test]
fn bad_input_names_the_field() {
    let ok = [(0.0, 0.0, 10.0), (100.0, 0.0, 10.0), (100.0, 100.0, 20.0), (0.0, 100.0, 20.0)];
    let bad = |f: &dyn Fn(&mut GuidanceConfig)| {
        let mut cfg = mission(&ok, GuidanceSettings::default());
        f(&mut cfg);
        field(Guidance::new(&cfg).unwrap_err())
    };
    assert!(Guidance::new(&mission(&ok, GuidanceSettings::default())).is_ok());
    assert_eq!(bad(&|c| c.waypoints.truncate(1)), "waypoints");
    assert_eq!(bad(&|c| c.waypoints.clear()), "waypoints");
    assert_eq!(bad(&|c| c.waypoints[2] = c.waypoints[1]), "waypoints[2]");
    assert_eq!(bad(&|c| c.waypoints[2] = wp(100.0, 0.0, 50.0)), "waypoints[2]");
    assert_eq!(bad(&|c| c.waypoints[2] = wp(100.0, 3.0, 20.0)), "waypoints[2]");
    assert_eq!(bad(&|c| c.guidance.lookahead = 0.0), "guidance.lookahead");
    assert_eq!(bad(&|c| c.guidance.lookahead = -20.0), "guidance.lookahead");
    assert_eq!(bad(&|c| c.guidance.lookahead = f64::NAN), "guidance.lookahead");
    assert_eq!(bad(&|c| c.guidance.acceptance_radius = 0.0), "guidance.acceptance_radius");
    assert_eq!(bad(&|c| c.guidance.acceptance_radius = -1.0), "guidance.acceptance_radius");
    assert_eq!(bad(&|c| c.guidance.gain = -0.001), "guidance.gain");
    assert_eq!(bad(&|c| c.guidance.gain = f64::INFINITY), "guidance.gain");
    assert_eq!(bad(&|c| c.guidance.observer_gain = 0.0), "guidance.observer_gain");
    assert_eq!(bad(&|c| c.guidance.max_rate = f64::NAN), "guidance.max_rate");
    assert_eq!(bad(&|c| c.guidance.max_depth_rate = 0.0), "guidance.max_depth_rate");
    assert_eq!(bad(&|c| c.guidance.acquire_band = Some(0.0)), "guidance.acquire_band");
    assert_eq!(bad(&|c| c.guidance.acquire_time = 0.0), "guidance.acquire_time");
    assert_eq!(bad(&|c| c.guidance.metrics_from = -1.0), "guidance.metrics_from");
    assert_eq!(bad(&|c| c.guidance.max_depth = Some(f64::NAN)), "guidance.max_depth");
    assert_eq!(bad(&|c| c.rpm = 0.0), "rpm");
    assert_eq!(bad(&|c| c.waypoints[3].depth = f64::NAN), "waypoints[3].depth");
    assert_eq!(bad(&|c| c.waypoints[3].depth = -1.0), "waypoints[3].depth");
    assert_eq!(bad(&|c| c.waypoints[1].north = f64::NAN), "waypoints[1].north");
    assert_eq!(bad(&|c| c.waypoints[0].east = f64::INFINITY), "waypoints[0].east");
    assert_eq!(bad(&|c| c.waypoints[2].rpm = Some(-5.0)), "waypoints[2].rpm");
    // Deeper than the vehicle may go.
    assert_eq!(bad(&|c| c.guidance.max_depth = Some(15.0)), "waypoints[2].depth");
    let msg = {
        let mut cfg = mission(&ok, GuidanceSettings::default());
        cfg.guidance.max_depth = Some(15.0);
        Guidance::new(&cfg).unwrap_err().to_string()
    };
    assert!(msg.contains("deeper") && msg.contains("20"), "{msg}");
}

/// The vehicle's guidance (`frsmc-law`) holds its legs in a fixed table: a mission of more
/// waypoints is refused, naming `waypoints` and the count; one of exactly the table's size flies.
#[test]
fn more_waypoints_than_the_runtime_holds_are_refused() {
    use frsmc_core::guidance::MAX_WAYPOINTS;
    let line = |n: usize| {
        #[allow(clippy::cast_precision_loss)]
        let pts: Vec<(f64, f64, f64)> = (0..n).map(|k| (100.0 * k as f64, 0.0, 10.0)).collect();
        mission(&pts, GuidanceSettings::default())
    };
    assert_eq!(Guidance::new(&line(MAX_WAYPOINTS)).unwrap().legs().len(), MAX_WAYPOINTS - 1);
    let err = Guidance::new(&line(MAX_WAYPOINTS + 1)).unwrap_err();
    let msg = err.to_string();
    assert_eq!(field(err), "waypoints");
    assert!(msg.contains(&format!("{} waypoints", MAX_WAYPOINTS + 1)) && msg.contains("128"), "{msg}");
}
