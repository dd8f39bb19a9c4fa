//! The hand-written C loop of `benches/c_baseline/steering.c` (the speed baseline of
//! `benches/README.md`) computes the same thing as frsmc-core: compiled with `gcc -O2` it must
//! end the paper's steering run (eta = 2, current, fuzzy tuner, 60 s at 1 ms) in the same state,
//! with the same gain and metrics, to round-off. Skipped, with a note, where gcc is missing.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::path::PathBuf;
use std::process::Command;

fn parse(out: &str, key: &str) -> Vec<f64> {
    let line = out.lines().find(|l| l.starts_with(key)).unwrap_or_else(|| panic!("no {key} in {out}"));
    line[key.len()..].split_whitespace().map(|v| v.parse().unwrap()).collect()
}

#[test]
fn c_baseline_ends_in_the_same_state() {
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../benches/c_baseline/steering.c");
    let exe = std::env::temp_dir().join(format!("frsmc_c_baseline_{}", std::process::id()));
    let built = Command::new("gcc").args(["-O2", "-o"]).arg(&exe).arg(&src).arg("-lm").status();
    match built {
        Ok(s) if s.success() => {}
        Ok(s) => panic!("gcc failed on {}: {s}", src.display()),
        Err(e) => {
            eprintln!("skipped: gcc not available ({e})");
            return;
        }
    }
    let out = Command::new(&exe).arg("1").output().unwrap();
    let _ = std::fs::remove_file(&exe);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();

    let run = frsmc_core::simulate(&common::steering(2.0)).unwrap();
    let tr = run.trajectory.as_ref().unwrap();
    let n = tr.len();
    let x = [common::state_row(tr, 0)[n - 1], common::state_row(tr, 1)[n - 1], common::state_row(tr, 2)[n - 1]];
    let c_x = parse(&text, "final_state");
    eprintln!("frsmc final x = {x:?}, C final x = {c_x:?}");
    for i in 0..3 {
        assert!((x[i] - c_x[i]).abs() <= 1e-9, "x[{i}]: frsmc {} vs C {}", x[i], c_x[i]);
    }
    // sigma = g^T x + lambda z (x0 = 0) gives frsmc's error integral z.
    let g = common::STEER_G;
    let z = (tr.sigma[n - 1] - (g[0] * x[0] + g[1] * x[1] + g[2] * x[2])) / common::STEER_LAMBDA;
    let c_z = parse(&text, "final_z")[0];
    assert!((z - c_z).abs() <= 1e-9, "z: frsmc {z} vs C {c_z}");
    let c_k = parse(&text, "final_k")[0];
    assert!((tr.k[n - 1] - c_k).abs() <= 1e-9, "k: frsmc {} vs C {c_k}", tr.k[n - 1]);
    let m = run.metrics;
    for (name, ours) in [
        ("max_abs_error", m.max_abs_error),
        ("max_abs_u", m.max_abs_u),
        ("control_energy", m.control_energy),
        ("total_variation", m.total_variation),
    ] {
        let theirs = parse(&text, name)[0];
        assert!((ours - theirs).abs() <= 1e-9 * theirs.abs().max(1.0), "{name}: frsmc {ours} vs C {theirs}");
    }
}
