//! The paper's claims (Kuo, Huang & Yu 2009, section IV; docs/paper.md, "Claims") reproduced on
//! the exact Step 1-6 designs: steering tracks eq. (19) at every speed with the ocean current,
//! diving tracks eq. (25) with the pitch of Fig. 11, and the diving loop is invariant to the
//! matched perturbations (da11 and the disturbance d along b).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{
    a_eq, charpoly3, cubic, design, dive_a, diving, fixed_law, state_row, steer_a, steering, DIVE_G, DIVE_LAMBDA,
    STEER_G, STEER_LAMBDA,
};
use frsmc_core::{run_batch, simulate, Disturbance, Profile, Reference, SimConfig};
use nalgebra::Vector3;

fn run(cfg: &SimConfig) -> frsmc_core::RunOutput {
    simulate(cfg).unwrap_or_else(|e| panic!("run failed: {e}"))
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

fn assert_close(got: f64, want: f64, tol: f64, what: &str) {
    assert!((got - want).abs() <= tol, "{what}: got {got}, want {want} +- {tol}");
}

// ---------------------------------------------------------------------------------------
// The design (Steps 1-6, docs/paper.md "The design of section IV")
// ---------------------------------------------------------------------------------------

#[test]
fn steering_surface_is_the_exact_root_locus_design() {
    let (a, b, c) = (steer_a(2.0), [0.12, -0.15, 0.0], [0.0, 0.0, 1.0]);
    // zeta 0.95, wn 7, and the zero at -0.62 cancelled (Step 1).
    let want = cubic(-0.62, 0.95, 7.0);
    let (g, lambda) = design(&a, &b, &c, want);
    for i in 0..3 {
        assert_close(g[i], STEER_G[i], 1e-10, &format!("g[{i}]"));
    }
    assert_close(lambda, STEER_LAMBDA, 1e-9, "lambda");
    // The paper's rounded figures (eq. 21): g = [0, -6.66, -88.7], lambda = -326.
    assert_close(STEER_G[1], -6.66, 0.01, "paper g[1]");
    assert_close(STEER_G[2], -88.7, 0.05, "paper g[2]");
    assert_close(STEER_LAMBDA, -326.0, 1.0, "paper lambda");
    // eig(A_eq) = -0.62, -6.65 +- 2.1857j (eq. 8), via the characteristic polynomial.
    let p = charpoly3(&a_eq(&a, &b, &c, &STEER_G, STEER_LAMBDA));
    for i in 0..3 {
        assert_close(p[i], want[i], 1e-9 * want[i].abs().max(1.0), &format!("charpoly[{i}]"));
    }
    // u_o gains of eq. (22): -(g^T b)^-1 g^T A_o = [-0.667, 81.47, 0], and 326.667 on (y - y_d).
    let at = nalgebra::Matrix3::from_fn(|i, j| a[j][i]);
    let gb: f64 = STEER_G.iter().zip(&b).map(|(g, b)| g * b).sum();
    assert_close(gb, 1.0, 1e-14, "g^T b");
    let gains = -(at * Vector3::from_column_slice(&STEER_G)) / gb;
    assert_close(gains[0], -2.0 / 3.0, 1e-12, "u_o gain on v");
    assert_close(gains[1], 81.466_666_666_666_67, 1e-10, "u_o gain on r");
    assert_close(gains[2], 0.0, 1e-15, "u_o gain on psi");
    assert_close(-STEER_LAMBDA / gb, 326.666_666_666_666_7, 1e-9, "u_o gain on e");
}

#[test]
fn diving_surface_is_the_exact_root_locus_design() {
    let (a, b, c) = (dive_a(2.0, 0.0), [0.035, 0.0, 0.0], [0.0, 0.0, 1.0]);
    // zeta 0.9, wn 0.5, p2 = 4.5 (Step 2); the angle condition gives p1 = 349/360 (Step 3),
    // so the third closed-loop pole is at -(p1 + 4.5 - 0.9) = -329/72 = -4.5694.
    let p1 = 349.0 / 360.0;
    let sd = nalgebra::Complex::new(-0.45, (0.25f64 - 0.2025).sqrt());
    let angle = -(sd.arg() + (sd + p1).arg() + (sd + 4.5).arg());
    assert_close(angle.rem_euclid(2.0 * std::f64::consts::PI), std::f64::consts::PI, 1e-12, "angle condition");
    let k = (sd * (sd + p1) * (sd + 4.5)).norm();
    assert_close(k, 1.142_361_111_111_111, 1e-12, "root-locus gain k (paper 1.14)");
    let want = cubic(-329.0 / 72.0, 0.9, 0.5);
    let (g, lambda) = design(&a, &b, &c, want);
    for i in 0..3 {
        assert_close(g[i], DIVE_G[i], 1e-9, &format!("g[{i}]"));
    }
    assert_close(lambda, DIVE_LAMBDA, 1e-11, "lambda");
    assert_close(lambda, k / -0.12824, 1e-9, "lambda = k_hat = k / (-0.12824)");
    // Paper's rounding (eq. 24): g = [28.6, 156, -34.0], lambda = -8.89.
    assert_close(DIVE_G[0], 28.6, 0.05, "paper g[0]");
    assert_close(DIVE_G[1], 156.0, 0.5, "paper g[1]");
    assert_close(DIVE_G[2], -34.0, 0.05, "paper g[2]");
    assert_close(DIVE_LAMBDA, -8.89, 0.02, "paper lambda");
    let p = charpoly3(&a_eq(&a, &b, &c, &DIVE_G, DIVE_LAMBDA));
    for i in 0..3 {
        assert_close(p[i], want[i], 1e-9 * want[i].abs().max(1.0), &format!("charpoly[{i}]"));
    }
    // u_o gains of eq. (26): [-136.27, -116.07, 0] and 8.908.
    let at = nalgebra::Matrix3::from_fn(|i, j| a[j][i]);
    let gains = -(at * Vector3::from_column_slice(&DIVE_G));
    assert_close(gains[0], -136.269_841_269_841_27, 1e-9, "u_o gain on q");
    assert_close(gains[1], -116.071_428_571_428_57, 1e-9, "u_o gain on theta");
    assert_close(gains[2], 0.0, 1e-15, "u_o gain on z");
}

// ---------------------------------------------------------------------------------------
// Steering (section IV.1, Figs. 6-9)
// ---------------------------------------------------------------------------------------

#[test]
fn steering_tracks_at_every_speed_with_the_current() {
    let mut peak_u = Vec::new();
    for eta in [1.0, 2.0, 3.0] {
        let out = run(&steering(eta));
        let m = out.metrics;
        // Notes' reference run: max |e| ~ 0.019 rad, no overshoot, final error < 1e-6.
        assert!(m.max_abs_error < 0.03, "eta {eta}: max |e| = {}", m.max_abs_error);
        assert!(m.max_abs_error > 0.015, "eta {eta}: max |e| = {} (reference ~0.019)", m.max_abs_error);
        assert!(m.overshoot < 1e-3, "eta {eta}: overshoot {}", m.overshoot);
        assert!(m.final_error.abs() < 1e-5, "eta {eta}: final error {}", m.final_error);
        let tr = out.trajectory.as_ref().unwrap();
        // psi reaches pi/2 by t = 35 s; v and r settle (Figs. 7, 8).
        let n = tr.len();
        assert_close(state_row(tr, 2)[n - 1], std::f64::consts::FRAC_PI_2, 1e-5, "final heading");
        assert!(state_row(tr, 0)[n - 1].abs() < 1e-3, "eta {eta}: v does not settle");
        assert!(state_row(tr, 1)[n - 1].abs() < 1e-6, "eta {eta}: r does not settle");
        // The switching gain stays within its clamp.
        assert!(tr.k.iter().all(|k| (0.0..=50.0).contains(k)));
        peak_u.push(m.max_abs_u);
    }
    // "more control effort is needed for the underwater vehicle traveling at high speed" (Fig. 9).
    assert!(peak_u[0] < peak_u[1] && peak_u[1] < peak_u[2], "peak rudder by eta: {peak_u:?}");
}

#[test]
fn steering_literal_reference_also_tracks() {
    // The printed eq. (19): 0.785 sin(...) + 0.785, then pi/2, with its 0.0008 rad step at t = 35 s.
    let mut cfg = steering(2.0);
    cfg.reference = Reference::RaisedSine {
        amplitude: 0.785,
        duration: 35.0,
        switch_time: None,
        hold: Some(std::f64::consts::FRAC_PI_2),
        offset: 0.0,
    };
    let m = run(&cfg).metrics;
    assert!(m.max_abs_error < 0.03, "max |e| = {}", m.max_abs_error);
    assert!(m.overshoot < 1e-3, "overshoot {}", m.overshoot);
    assert!(m.final_error.abs() < 1e-5, "final error {}", m.final_error);
}

#[test]
fn nominal_plant_with_nominal_control_stays_on_the_surface() {
    // eta = 2, no current, k = 0 so u = u_o: d sigma/dt = 0 exactly (eq. 12 cancels it), so
    // sigma is zero up to round-off (and RK4 on a linear system keeps the invariant exactly).
    let mut cfg = steering(2.0);
    cfg.disturbances.clear();
    cfg.law = fixed_law(0.0);
    let out = run(&cfg);
    let tr = out.trajectory.as_ref().unwrap();
    assert!(max_abs(&tr.sigma) < 1e-9, "steering max |sigma| = {:e}", max_abs(&tr.sigma));
    assert_eq!(out.metrics.max_abs_sigma, max_abs(&tr.sigma));
    assert!(tr.u_switch.iter().all(|u| *u == 0.0));
    // The sliding dynamics alone (A_eq) already track: same error as the robust run.
    assert!(out.metrics.max_abs_error < 0.03);

    let mut cfg = diving(2.0, 0.0, false);
    cfg.law = fixed_law(0.0);
    let tr = run(&cfg).trajectory.unwrap();
    assert!(max_abs(&tr.sigma) < 1e-9, "diving max |sigma| = {:e}", max_abs(&tr.sigma));

    // Control: the current (g^T w = -(20/3) 0.05 eta Vc cos psi != 0) moves sigma off zero.
    let mut cfg = steering(2.0);
    cfg.law = fixed_law(0.0);
    let sigma = run(&cfg).metrics.max_abs_sigma;
    assert!(sigma > 1e-3, "the current should move sigma: {sigma:e}");
}

// ---------------------------------------------------------------------------------------
// Diving (section IV.2, Figs. 10-14)
// ---------------------------------------------------------------------------------------

#[test]
fn diving_tracks_with_the_pitch_of_fig_11() {
    // Notes' reference run: peak |theta| 0.107, 0.053, 0.035 rad; kinematics give
    // 5.3 pi / 85 / (1.832 eta) = 0.1069, 0.0535, 0.0357.
    let mut effort = Vec::new();
    for (eta, theta_peak) in [(1.0, 0.107), (2.0, 0.053), (3.0, 0.035)] {
        let out = run(&diving(eta, 0.0, true));
        let tr = out.trajectory.as_ref().unwrap();
        let th = max_abs(state_row(tr, 1));
        assert!((th - theta_peak).abs() <= 0.02 * theta_peak, "eta {eta}: peak |theta| {th} vs {theta_peak}");
        let n = tr.len();
        // Dives 10.6 m; q vanishes after the dive (Fig. 12).
        assert_close(state_row(tr, 2)[n - 1], 10.6, 1e-5, "final depth");
        assert!(state_row(tr, 0)[n - 1].abs() < 1e-6, "eta {eta}: q = {}", state_row(tr, 0)[n - 1]);
        assert!(out.metrics.final_error.abs() < 1e-5);
        assert!(tr.k.iter().all(|k| (0.0..=50.0).contains(k)));
        effort.push(out.metrics.control_energy);
    }
    // "less effort when traveling at a high speed" (Fig. 13).
    assert!(effort[0] > effort[1] && effort[1] > effort[2], "stern-plane energy by eta: {effort:?}");
}

/// Depth deviation that a sigma deviation `ds` (sampled on the step grid) causes through the
/// sliding dynamics: for x' = A x + b u + w with every difference between two runs along b,
/// xi = x - b sigma / (g^T b) obeys xi' = A_eq (xi + b sigma / (g^T b)) + (terms common to both
/// runs), whatever u is (P = I - b g^T / (g^T b) annihilates b). `a_unmatched` is the plant
/// without its matched part; A_eq is eq. (8) on it. Integrated by RK4 with sigma linearly
/// interpolated at the half steps.
fn depth_from_sigma(cfg: &SimConfig, a_unmatched: &[Vec<f64>], ds: &[f64]) -> Vec<f64> {
    let aeq = a_eq(a_unmatched, &cfg.plant.b, &cfg.plant.c, &cfg.surface.g, cfg.surface.lambda);
    let b = Vector3::from_column_slice(&cfg.plant.b);
    let gb: f64 = cfg.surface.g.iter().zip(&cfg.plant.b).map(|(g, b)| g * b).sum();
    let f = |xi: &Vector3<f64>, s: f64| aeq * (xi + b * (s / gb));
    let h = cfg.solver.dt;
    let mut xi = Vector3::zeros();
    let mut out = vec![0.0; ds.len()];
    for i in 1..ds.len() {
        let (s0, s1) = (ds[i - 1], ds[i]);
        let sm = 0.5 * (s0 + s1);
        let k1 = f(&xi, s0);
        let k2 = f(&(xi + k1 * (0.5 * h)), sm);
        let k3 = f(&(xi + k2 * (0.5 * h)), sm);
        let k4 = f(&(xi + k3 * h), s1);
        xi += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        out[i] = xi[2];
    }
    out
}

/// (depth, sigma) of each run, run in parallel.
fn batch(cfgs: &[SimConfig]) -> Vec<(Vec<f64>, Vec<f64>)> {
    run_batch(cfgs, None)
        .unwrap()
        .into_iter()
        .map(|r| {
            let tr = r.unwrap_or_else(|e| panic!("run failed: {e}")).trajectory.unwrap();
            (state_row(&tr, 2).to_vec(), tr.sigma)
        })
        .collect()
}

fn diff(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

#[test]
fn diving_is_invariant_to_matched_perturbations() {
    // da11 enters A's first row and d(t) enters along [0.05, 0, 0] = (0.05 / 0.035) b: both are
    // matched, so they act on the loop only through sigma. Two checks:
    //
    // 1. Directly, with the paper's law (fuzzy k, Phi = 0.05): the depth trajectories for
    //    da11 = -0.1 and +0.1, and with or without the Fig. 14 pulse, agree to within what the
    //    boundary layer leaves of sigma (|sigma| ~ Phi |g^T delta| / k, and the sliding
    //    dynamics turn a unit of sigma into ~0.02 m of depth). Measured: <= 5.3e-5 m for da11
    //    (worst at eta = 2, where k stays near 1) and <= 5.4e-4 m for the pulse (eta = 2; it
    //    strikes while k is still small), against 10.6 m of travel. The same pulse turned to an
    //    unmatched direction (the pitch row, same norm) moves the depth by ~3 cm.
    // 2. Exactly: the depth difference minus the part that the recorded sigma difference drives
    //    through A_eq (see `depth_from_sigma`) is ~1e-9 m (the RK4 and sigma-interpolation
    //    error); for the unmatched pulse that residual is the whole ~3 cm.
    let pulse = |v: Vec<f64>| Disturbance::Profile {
        vector: v,
        profile: Profile::Pulse { start: 100.0, end: 120.0, value: 1.0 },
    };
    let short = |mut c: SimConfig| {
        c.solver.t_final = 130.0; // the pulse is over at 120 s
        c
    };
    let mut cfgs = Vec::new();
    for eta in [1.0, 2.0, 3.0] {
        let base = short(diving(eta, -0.1, false));
        let mut unmatched = base.clone();
        unmatched.disturbances = vec![pulse(vec![0.0, 0.05, 0.0])];
        cfgs.extend([base, short(diving(eta, 0.1, false)), short(diving(eta, -0.1, true)), unmatched]);
    }
    let runs: Vec<(Vec<f64>, Vec<f64>)> = batch(&cfgs);
    for (e, eta) in [1.0, 2.0, 3.0].into_iter().enumerate() {
        let base = &cfgs[4 * e];
        let (z0, s0) = &runs[4 * e];
        let a_u = dive_a(eta, 0.0);
        for (i, what, bound) in
            [(1, "da11 = +0.1", Some(1e-4)), (2, "pulse d along b", Some(1e-3)), (3, "unmatched pulse", None)]
        {
            let (z1, s1) = &runs[4 * e + i];
            let dz = diff(z1, z0);
            let moved = max_abs(&dz);
            let predicted = depth_from_sigma(base, &a_u, &diff(s1, s0));
            let residual = max_abs_diff(&dz, &predicted);
            if let Some(bound) = bound {
                assert!(moved < bound, "eta {eta}, {what}: the depth moved by {moved:e} m");
                assert!(residual < 1e-8, "eta {eta}, {what}: depth not explained by sigma, residual {residual:e} m");
            } else {
                assert!(moved > 1e-2, "eta {eta}, {what}: the depth moved by only {moved:e} m");
                assert!(residual > 1e-2, "eta {eta}, {what}: residual {residual:e} m should be large");
            }
        }
    }
}

#[test]
fn diving_stiff_switching_makes_da11_invisible_in_the_depth() {
    // With the switching part stiffer (k >= 10, Phi = 0.01: k / Phi = 1000 /s, within RK4's
    // stability at h = 1 ms) sigma shrinks ~10x and da11 = -0.1 vs +0.1 moves the depth by
    // < 1e-6 m (measured <= 3e-7 m).
    let stiff = |mut c: SimConfig| {
        c.law.gain = frsmc_core::GainConfig::Fuzzy {
            tuner: frsmc_core::TunerConfig::default(),
            k0: 10.0,
            k_min: 10.0,
            k_max: 25.0,
            dead_zone: 0.0,
        };
        c.law.switching = frsmc_core::Switching::Saturation { boundary_layer: 0.01 };
        c.solver.t_final = 100.0;
        c
    };
    let cfgs: Vec<SimConfig> = [1.0, 2.0, 3.0]
        .into_iter()
        .flat_map(|eta| [stiff(diving(eta, -0.1, false)), stiff(diving(eta, 0.1, false))])
        .collect();
    let runs = batch(&cfgs);
    for (e, eta) in [1.0, 2.0, 3.0].into_iter().enumerate() {
        let d = max_abs_diff(&runs[2 * e].0, &runs[2 * e + 1].0);
        assert!(d < 1e-6, "eta {eta}, stiff law: da11 moves the depth by {d:e} m");
    }
}
