//! Issue 24: the guidance as the reference generator of a vehicle run in the core. The
//! configuration (tests/data/guided_lawnmower.json) is what `frsmc.vehicles.design_autopilot`
//! makes for a lawnmower mission (2 legs of 200 m, 50 m apart, 20 m deep, 0.5 m/s current
//! across): the REMUS 100's FRSMC heading and depth channels, the guidance feeding both.

#![allow(clippy::unwrap_used)]

use frsmc_core::{simulate_system, PlantSpec, RunContext, SystemConfig};

fn config() -> SystemConfig {
    serde_json::from_str(include_str!("data/guided_lawnmower.json")).unwrap()
}

fn trim_state(cfg: &SystemConfig) -> Vec<f64> {
    match &cfg.plant {
        PlantSpec::Remus100(p) => p.trim.as_ref().unwrap().state.clone(),
        _ => panic!("a REMUS 100 configuration"),
    }
}

#[test]
fn the_guidance_feeds_the_channels_and_records_the_track_errors_of_the_recorded_path() {
    let cfg = config();
    let out = simulate_system(&cfg, &RunContext::default()).unwrap();
    let g = out.guidance.unwrap();
    let tr = out.trajectory.unwrap();
    let len = tr.t.len();
    assert_eq!(g.record.cross.len(), len);
    let off = trim_state(&cfg);
    let mission = &cfg.guidance.as_ref().unwrap().mission;
    let wp = |k: usize| (mission.waypoints[k].north, mission.waypoints[k].east);
    let mut legs_seen = 0;
    for k in 0..len {
        let (n, e) = (tr.x[k] + off[0], tr.x[len + k] + off[1]);
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let leg = g.record.leg[k] as usize;
        legs_seen = legs_seen.max(leg);
        let ((n0, e0), (n1, e1)) = (wp(leg), wp(leg + 1));
        let pi_p = (e1 - e0).atan2(n1 - n0);
        let cross = -(n - n0) * pi_p.sin() + (e - e0) * pi_p.cos();
        assert!((cross - g.record.cross[k]).abs() < 1e-9, "sample {k}: {cross} vs {}", g.record.cross[k]);
        // Channel 0 (heading) reads the guidance's command, as a deviation from the trim.
        assert_eq!(tr.y_ref[k], g.record.psi_d[k] - off[5], "sample {k}");
        assert_eq!(tr.y_ref[len + k], g.record.z_d[k] - off[2], "sample {k}");
    }
    assert!(legs_seen >= 1, "the run reached leg {legs_seen}");
    assert!(g.metrics.legs[0].completed);
    assert_eq!(g.status.name(), "running");
    assert!((g.status_time - 120.0).abs() < 1e-12);
    // The first leg, flown from its start on its line: LOS-like transient, then the current's
    // crab angle adapted; |y_e| stays within a few metres.
    assert!(g.metrics.legs[0].cross_track_max < 6.0, "{:?}", g.metrics.legs[0]);
}

#[test]
fn without_guidance_the_channels_follow_their_own_references() {
    let mut cfg = config();
    cfg.guidance = None;
    let out = simulate_system(&cfg, &RunContext::default()).unwrap();
    assert!(out.guidance.is_none());
    let guided = simulate_system(&config(), &RunContext::default()).unwrap();
    assert_ne!(out.trajectory.unwrap().y_ref, guided.trajectory.unwrap().y_ref);
}

#[test]
fn a_bad_guidance_entry_names_its_field() {
    let field = |f: &dyn Fn(&mut SystemConfig)| {
        let mut cfg = config();
        f(&mut cfg);
        cfg.validate().unwrap_err().field().unwrap().to_string()
    };
    assert_eq!(field(&|c| c.guidance.as_mut().unwrap().heading_channel = 2), "guidance.heading_channel");
    assert_eq!(field(&|c| c.guidance.as_mut().unwrap().depth_channel = Some(0)), "guidance.depth_channel");
    assert_eq!(field(&|c| c.guidance.as_mut().unwrap().states[3] = 99), "guidance.states[3]");
    assert_eq!(field(&|c| c.guidance.as_mut().unwrap().sample_time = 0.015), "guidance.sample_time");
    assert_eq!(field(&|c| c.guidance.as_mut().unwrap().mission.guidance.lookahead = -1.0), "guidance.lookahead");
    assert_eq!(field(&|c| c.guidance.as_mut().unwrap().mission.waypoints[2].depth = f64::NAN), "waypoints[2].depth");
    assert_eq!(field(&|c| c.guidance.as_mut().unwrap().propeller_input = Some(3)), "guidance.propeller_input");
    assert_eq!(field(&|c| c.guidance.as_mut().unwrap().velocity = Some([6, 15])), "guidance.velocity[1]");
    let dvl = |c: &mut SystemConfig| {
        let g = c.guidance.as_mut().unwrap();
        g.velocity = None;
        g.mission.guidance.law = frsmc_core::guidance::SteeringLaw::AlosDvl;
    };
    assert_eq!(field(&dvl), "guidance.law");
}

#[test]
fn the_run_ends_with_the_mission_unless_told_to_fly_on() {
    // 450 m of legs at 2.55 m/s: about 190 s, in a run of 300 s.
    let mut cfg = config();
    cfg.solver.t_final = 300.0;
    let stop = simulate_system(&cfg, &RunContext::default()).unwrap();
    let g = stop.guidance.as_ref().unwrap();
    assert_eq!(g.status, frsmc_core::guidance::MissionStatus::Completed);
    cfg.guidance.as_mut().unwrap().stop_at_completion = false;
    let on = simulate_system(&cfg, &RunContext::default()).unwrap();
    assert_eq!(on.steps, 30_000);
    assert!(stop.steps < 25_000, "{} steps, flying on {}", stop.steps, on.steps);
    let (ts, to) = (stop.trajectory.unwrap(), on.trajectory.unwrap());
    assert!(ts.len() < to.len() && *ts.t.last().unwrap() <= g.status_time);
    assert_eq!(ts.x.len(), ts.n * ts.len());
    // the shortened rows are the first samples of the full ones, state by state
    for i in 0..ts.n {
        assert_eq!(ts.x[i * ts.len()..(i + 1) * ts.len()], to.x[i * to.len()..i * to.len() + ts.len()]);
    }
    assert_eq!(g.metrics, on.guidance.unwrap().metrics);
}

#[test]
fn the_dvl_fed_alos_reads_the_heading_channels_instruments_or_refuses_a_channel_without_a_dvl() {
    use frsmc_core::guidance::{CrabFrom, CrabSource, GuidedReference, SteeringLaw};
    let mut cfg = config();
    let g = cfg.guidance.as_mut().unwrap();
    g.mission.guidance.law = SteeringLaw::AlosDvl;
    g.velocity = Some([6, 7]);
    let build = |g: &frsmc_core::guidance::GuidedChannels| GuidedReference::new(g, 2, 15, 3, 0.01, 10).unwrap();
    // Instruments, none on v: refused, not flown on the plant's true v.
    let err = build(g).read_crab(None, true).unwrap_err();
    assert_eq!(err.field(), Some("guidance.law"));
    // No instruments: the true states.
    let mut r = build(g);
    r.read_crab(None, false).unwrap();
    assert_eq!(r.clone().finish(0.0).crab_source, CrabSource::TrueStates);
    // A DVL on v: its reading by default, the filter's estimate when asked.
    r.read_crab(Some((0, false)), true).unwrap();
    assert!(!r.reads_estimate());
    assert_eq!(r.finish(0.0).crab_source, CrabSource::DvlReading);
    g.crab_from = CrabFrom::Estimate;
    let mut r = build(g);
    r.read_crab(Some((0, false)), true).unwrap();
    assert!(r.reads_estimate());
    assert_eq!(r.finish(0.0).crab_source, CrabSource::Estimate);
    // The other laws read no crab angle.
    g.mission.guidance.law = SteeringLaw::Alos;
    let mut r = build(g);
    r.read_crab(None, true).unwrap();
    assert_eq!(r.finish(0.0).crab_source, CrabSource::None);
}
