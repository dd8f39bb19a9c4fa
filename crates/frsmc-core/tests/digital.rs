//! The digital FRSMC law (`sampled = true`, `discretization = "digital"`) and the anti-windup
//! of the integral surface, against the targets of issue 11 on the paper's scenarios.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{diving, steering};
use frsmc_core::{simulate, AntiWindup, Discretization, Metrics, Reference, SimConfig};

fn metrics(cfg: &SimConfig) -> Metrics {
    let mut c = cfg.clone();
    c.record.trajectory = false;
    simulate(&c).unwrap().metrics
}

fn sampled(cfg: &SimConfig, t: f64, how: Discretization) -> SimConfig {
    let mut c = cfg.clone();
    c.law.sampled = true;
    c.law.sample_time = t;
    c.law.discretization = how;
    c
}

#[test]
fn explore() {
    for eta in [1.0, 2.0, 3.0] {
        for (name, cfg, t) in [("steering", steering(eta), 0.05), ("diving", diving(eta, 0.1, true), 0.1)] {
            let c = metrics(&cfg);
            let d = metrics(&sampled(&cfg, t, Discretization::Digital));
            println!(
                "{name} eta={eta}: err {:.4} vs {:.4} ({:.2}x), |u| {:.4} vs {:.4} ({:.2}x), tv {:.3} vs {:.3} ({:.2}x)",
                d.max_abs_error, c.max_abs_error, d.max_abs_error / c.max_abs_error,
                d.max_abs_u, c.max_abs_u, d.max_abs_u / c.max_abs_u,
                d.total_variation, c.total_variation, d.total_variation / c.total_variation
            );
        }
    }
    for aw in [AntiWindup::None, AntiWindup::Conditional, AntiWindup::BackCalculation { tracking_time: 1.0 }, AntiWindup::BackCalculation { tracking_time: 0.1 }] {
        let mut c = steering(2.0);
        c.reference = Reference::Step { time: 0.0, value: 1.0, initial: 0.0 };
        c.disturbances.clear();
        c.law.actuator.max_abs = Some(15f64.to_radians());
        c.law.anti_windup = Some(aw);
        c.solver.t_final = 120.0;
        let m = metrics(&c);
        println!("{aw:?}: overshoot {:.4} settling {:.2} sat {:.2} final {:.2e}", m.overshoot, m.settling_time, m.saturation_time, m.final_error);
    }
}

#[test]
fn explore_peak() {
    for eta in [1.0, 3.0] {
        let cfg = diving(eta, 0.1, true);
        for c in [cfg.clone(), sampled(&cfg, 0.1, Discretization::Digital)] {
            let out = simulate(&c).unwrap();
            let tr = out.trajectory.unwrap();
            let (i, u) = tr.u.iter().enumerate().fold((0, 0.0f64), |b, (i, u)| if u.abs() > b.1 { (i, u.abs()) } else { b });
            println!("eta {eta} sampled {}: peak {u:.4} at t = {:.3}, k there {:.3}, un {:.3} us {:.3}", c.law.sampled, tr.t[i], tr.k[i], tr.u_nominal[i], tr.u_switch[i]);
            for t in [99.9, 100.0, 100.1, 100.2, 100.3, 100.4, 100.5, 101.0, 110.0, 120.0, 120.1, 120.2] {
                let j = (t / 0.001) as usize;
                print!("[{t}: u {:.3} un {:.3} us {:.3} k {:.2} s {:.3}]\n", tr.u[j], tr.u_nominal[j], tr.u_switch[j], tr.k[j], tr.sigma[j]);
            }
            println!();
        }
    }
}
