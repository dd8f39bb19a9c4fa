//! Issue 23: the guidance moved into `frsmc-law` (the runtime that flies) and the core steps
//! it. The move must not change a bit: these digests of every output of the guidance, alone
//! (every steering law, switching rule and estimate-on-switch mode on a lawnmower flown by a
//! kinematic vehicle) and in a guided REMUS 100 run (the channels' commands, the guidance's
//! record and metrics), were recorded with the core's own guidance before the move (main
//! 5df4f3f) and must stay.

#![allow(clippy::unwrap_used, clippy::cast_precision_loss)]

use frsmc_core::guidance::{
    EstimateOnSwitch, Guidance, GuidanceConfig, GuidanceSettings, MissionMetrics, SteeringLaw, SwitchRule,
    WaypointConfig,
};
use frsmc_core::{simulate_system, RunContext, SystemConfig};

/// FNV-1a over the bits of a sequence of numbers.
#[derive(Default)]
struct Digest(u64);

impl Digest {
    fn new() -> Self {
        Digest(0xcbf2_9ce4_8422_2325)
    }
    fn f(&mut self, v: f64) {
        for b in v.to_bits().to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn all(&mut self, v: &[f64]) {
        for &x in v {
            self.f(x);
        }
    }
    fn metrics(&mut self, m: &MissionMetrics) {
        for l in &m.legs {
            self.all(&[l.started, l.duration, l.time_to_acquire.unwrap_or(-1.0), f64::from(u8::from(l.completed))]);
            self.all(&[
                l.progress,
                l.samples as f64,
                l.cross_track_max,
                l.cross_track_sq,
                l.vertical_max,
                l.vertical_sq,
            ]);
        }
        self.all(&[m.legs_completed as f64, m.cross_track_max, m.cross_track_rms, m.vertical_max, m.vertical_rms]);
    }
}

/// A lawnmower of 9 waypoints with a descent on the first leg and one leg at its own rpm.
fn lawnmower(settings: GuidanceSettings) -> GuidanceConfig {
    let waypoints = (0..9)
        .map(|k| WaypointConfig {
            north: if matches!(k % 4, 1 | 2) { 200.0 } else { 0.0 },
            east: f64::from(k / 2) * 50.0,
            depth: if k == 0 { 5.0 } else { 20.0 },
            rpm: (k == 3).then_some(1200.0),
        })
        .collect();
    GuidanceConfig { waypoints, guidance: settings, rpm: 1525.0 }
}

/// Flies `g` with a first-order heading response at 2.5 m/s in a current of (0, 0.4) m/s for
/// `n` samples of 0.05 s, digesting every output, then the metrics.
fn fly(g: &mut Guidance, n: u32) -> u64 {
    let mut d = Digest::new();
    let h = 0.05;
    let (mut north, mut east, mut depth, mut psi) = (-3.0f64, 4.0f64, 0.0f64, 0.3f64);
    g.start(0.0, psi, depth);
    for k in 0..n {
        let t = f64::from(k) * h;
        let (u, v) = (2.5, 0.0);
        let (vn, ve) = (u * psi.cos() - v * psi.sin(), u * psi.sin() + v * psi.cos() + 0.4);
        // The crab angle over the ground, as a bottom-locked DVL measures it.
        let (ug, vg) = (vn * psi.cos() + ve * psi.sin(), -vn * psi.sin() + ve * psi.cos());
        g.measure_crab(vg.atan2(ug));
        let o = g.update(t, north, east, depth, h);
        d.all(&[o.psi_d, o.r_d, o.psi_los, o.z_d, o.rpm, o.errors.along, o.errors.cross, o.errors.vertical]);
        d.all(&[o.leg as f64, o.estimate, g.depth_rate()]);
        d.f(match o.status.name() {
            "running" => 0.0,
            "completed" => 1.0,
            _ => 2.0,
        });
        psi += h * (o.psi_d - psi) / 2.0;
        north += h * vn;
        east += h * ve;
        depth += h * (o.z_d - depth) / 5.0;
    }
    d.metrics(&g.metrics());
    d.0
}

#[test]
fn the_guidance_alone_is_unchanged_bit_for_bit() {
    let mut got = Vec::new();
    for law in [SteeringLaw::Los, SteeringLaw::Ilos, SteeringLaw::Alos, SteeringLaw::AlosDvl] {
        for on_switch in [EstimateOnSwitch::Keep, EstimateOnSwitch::Reset, EstimateOnSwitch::Project] {
            for switching in [SwitchRule::NormalPlane, SwitchRule::Circle] {
                for adapt_in_band in [true, false] {
                    let settings = GuidanceSettings {
                        law,
                        gain: if law == SteeringLaw::Ilos { 0.5 } else { 0.002 },
                        estimate_on_switch: on_switch,
                        switching,
                        acceptance_radius: if switching == SwitchRule::Circle { 10.0 } else { 5.0 },
                        adapt_in_band,
                        metrics_from: 40.0,
                        acquire_time: 150.0,
                        ..GuidanceSettings::default()
                    };
                    let mut g = Guidance::new(&lawnmower(settings)).unwrap();
                    got.push(format!("{:016x}", fly(&mut g, 16_000)));
                }
            }
        }
    }
    let got = got.join(" ");
    println!("{got}");
    assert_eq!(got, EXPECTED_ALONE);
}

#[test]
fn a_guided_run_is_unchanged_bit_for_bit() {
    let mut got = Vec::new();
    for law in [SteeringLaw::Los, SteeringLaw::Ilos, SteeringLaw::Alos] {
        let mut cfg: SystemConfig = serde_json::from_str(include_str!("data/guided_lawnmower.json")).unwrap();
        let g = cfg.guidance.as_mut().unwrap();
        g.mission.guidance.law = law;
        if law == SteeringLaw::Ilos {
            g.mission.guidance.gain = 0.5;
        }
        let out = simulate_system(&cfg, &RunContext::default()).unwrap();
        let mut d = Digest::new();
        let tr = out.trajectory.unwrap();
        d.all(&tr.x);
        d.all(&tr.u);
        d.all(&tr.y_ref);
        let g = out.guidance.unwrap();
        let r = &g.record;
        for s in [&r.psi_d, &r.z_d, &r.along, &r.cross, &r.vertical, &r.leg, &r.estimate, &r.rpm, &r.crab] {
            d.all(s);
        }
        d.metrics(&g.metrics);
        d.f(g.status_time);
        got.push(format!("{:016x}", d.0));
    }
    let got = got.join(" ");
    println!("{got}");
    assert_eq!(got, EXPECTED_RUN);
}

const EXPECTED_ALONE: &str = "0493e43295fdb3a4 0493e43295fdb3a4 a253f2ce7203756c a253f2ce7203756c 0493e43295fdb3a4 0493e43295fdb3a4 a253f2ce7203756c a253f2ce7203756c 0493e43295fdb3a4 0493e43295fdb3a4 a253f2ce7203756c a253f2ce7203756c 14af52dc7d14e858 1b691a0c98dde53a bf63a303cc6d2533 0302016103098e65 0015ed43156b9be1 1dc7fa0fcc16f700 3bfdc2c8e288e954 70df4a4c9dc55cbe 60e6cf5701c93041 7158844f7f7a68d2 3bfdc2c8e288e954 70df4a4c9dc55cbe 97aaec4ba6ce8448 885f348a2d7488e1 e83c876c4dacf87b 091ddca1ee372563 73654d6964991d46 f5e570f5e68726a8 cfdf2169d9017952 349bfd3151632fc3 9750d81696f8e65d ab2ecff5b5c55f68 cfdf2169d9017952 349bfd3151632fc3 ff56c6bba0a7b9f8 acd7f0d468a2719d ef4c28470fd2f3ed af879adbb5ce5110 7dac6502f17ab100 c565770ddb8102fb 46738150da7fc364 3f64ea127730a451 7dac6502f17ab100 c565770ddb8102fb 46738150da7fc364 3f64ea127730a451";
const EXPECTED_RUN: &str = "dcb1f04bd38614a0 e173f7d85428bea2 f73b26de9546a925";
