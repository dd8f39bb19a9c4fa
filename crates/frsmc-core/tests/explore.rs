#![allow(clippy::unwrap_used, clippy::expect_used)]
mod common;
use common::*;
use frsmc_core::*;
use nalgebra::Vector3;

fn run(c: &SimConfig) -> Trajectory { simulate(c).unwrap().trajectory.unwrap() }
fn maxdiff(a: &[f64], b: &[f64]) -> f64 { a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) }

/// depth difference predicted from the sigma difference through xi' = A_eq xi + A_eq b dsigma / gb
fn predict(c: &SimConfig, ds: &[f64]) -> Vec<f64> {
    let au = dive_a(c.plant.a[2][1] / -1.832, 0.0);
    let aeq = a_eq(&au, &c.plant.b, &c.plant.c, &c.surface.g, c.surface.lambda);
    let b = Vector3::from_column_slice(&c.plant.b);
    let gb: f64 = c.surface.g.iter().zip(&c.plant.b).map(|(g, b)| g * b).sum();
    let h = c.solver.dt;
    let mut xi = Vector3::zeros();
    let mut out = vec![0.0; ds.len()];
    let f = |xi: &Vector3<f64>, s: f64| aeq * xi + aeq * b * (s / gb);
    for i in 0..ds.len() - 1 {
        let (s0, s1) = (ds[i], ds[i + 1]);
        let sm = 0.5 * (s0 + s1);
        let k1 = f(&xi, s0);
        let k2 = f(&(xi + k1 * (h / 2.0)), sm);
        let k3 = f(&(xi + k2 * (h / 2.0)), sm);
        let k4 = f(&(xi + k3 * h), s1);
        xi += (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0);
        out[i + 1] = xi[2];
    }
    out
}

#[test]
fn explore() {
    for eta in [1.0, 2.0, 3.0] {
        let base = diving(eta, -0.1, false);
        let a = run(&base);
        for (name, c) in [("da+0.1", diving(eta, 0.1, false)), ("pulse", diving(eta, -0.1, true)), ("unmatched", { let mut c = diving(eta, -0.1, false); c.disturbances = vec![Disturbance::Profile { vector: vec![0.0, 0.05*0.035, 0.0], profile: Profile::Pulse { start: 100.0, end: 120.0, value: 1.0 } }]; c })] {
            let b = run(&c);
            let dz: Vec<f64> = state_row(&b, 2).iter().zip(state_row(&a, 2)).map(|(x, y)| x - y).collect();
            let ds: Vec<f64> = b.sigma.iter().zip(&a.sigma).map(|(x, y)| x - y).collect();
            let p = predict(&base, &ds);
            let mz = dz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            println!("eta {eta} {name}: max dz {mz:e} max dsigma {:e} residual {:e}", ds.iter().fold(0.0f64, |m, v| m.max(v.abs())), maxdiff(&dz, &p));
        }
    }
}
