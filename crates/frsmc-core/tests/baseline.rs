//! The baseline autopilot (Fossen 2021: depth by successive loop closure, heading by the
//! integral SMC of eq. 16.479) on the REMUS 100, against the reference implementation's own
//! run of the same autopilots (`tests/data/remus100_reference.json`, `autopilot_manoeuvre`):
//! dive to 30 m and turn to 50 deg at 1525 rpm in a 0.5 m/s current towards 170 deg,
//! forward Euler at 50 Hz for 200 s.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use frsmc_core::autopilot::BaselineConfig;
use frsmc_core::{simulate_system, Error, Metrics, RunContext, RunOutput, SystemConfig};
use serde_json::{json, Value};

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/remus100_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// The reference manoeuvre on the one stepper: the heading and depth channels of the baseline
/// autopilot at 50 Hz, the propeller on a profile; `record_every` in samples.
fn manoeuvre(stepping: &str, dt: Option<f64>, record_every: usize) -> Value {
    let dt = dt.unwrap_or(if stepping == "rk4" { 0.01 } else { 0.02 });
    let per = (0.02 / dt).round() as usize;
    json!({
        "plant": {"type": "remus100", "vehicle": {"current_speed": 0.5, "current_direction": 170.0_f64.to_radians()}},
        "channels": [
            {"kind": "baseline_heading", "setpoint": 50.0_f64.to_radians(), "sample_time": 0.02},
            {"kind": "baseline_depth", "setpoint": 30.0, "sample_time": 0.02},
        ],
        "profiles": [null, null, {"type": "constant", "value": 1525.0}],
        "solver": {"dt": dt, "t_final": 200.0, "stepping": stepping},
        "record": {"every": record_every * per, "last": true},
    })
}

fn fly(v: &Value) -> Result<RunOutput, Error> {
    let cfg: SystemConfig = serde_json::from_value(v.clone()).unwrap();
    simulate_system(&cfg, &RunContext::default())
}

fn run_baseline(v: &Value) -> RunOutput {
    fly(v).unwrap()
}

fn series(out: &RunOutput, name: &str) -> Vec<f64> {
    let tr = out.trajectory.as_ref().unwrap();
    let s = tr.len();
    let states = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "delta_r", "delta_s", "n"];
    if let Some(i) = states.iter().position(|n| *n == name) {
        return tr.x[i * s..(i + 1) * s].to_vec();
    }
    let i = ["delta_r_c", "delta_s_c", "n_c"].iter().position(|n| *n == name).unwrap();
    tr.inputs[i * s..(i + 1) * s].to_vec()
}

fn times(out: &RunOutput) -> Vec<f64> {
    out.trajectory.as_ref().unwrap().t.clone()
}

/// Channel 0 flies the heading, channel 1 the depth.
fn metric(out: &RunOutput, channel: &str) -> Metrics {
    out.channel_metrics[usize::from(channel == "depth")]
}

#[test]
fn reference_stepping_matches_the_reference_series_to_round_off() {
    let data = reference();
    let m = &data["autopilot_manoeuvre"]["series"];
    // 1 Hz records of a 50 Hz run.
    let out = run_baseline(&manoeuvre("reference", None, 50));
    assert_eq!(times(&out), floats(&m["t"]));
    let names = ["z", "theta", "psi", "u", "delta_r_c", "delta_s_c", "delta_r", "delta_s", "n"];
    for name in names {
        let want = floats(&m[name]);
        let got = series(&out, name);
        let scale = want.iter().fold(0.0f64, |a, w| a.max(w.abs()));
        let worst = got.iter().zip(&want).map(|(g, w)| (g - w).abs()).fold(0.0f64, f64::max) / scale;
        eprintln!("{name:>10}: worst |ours - reference| / max|reference| = {worst:.2e}");
        // Measured: 4.3e-14 at worst (the rudder command), the states below 7e-16.
        assert!(worst <= 1e-12, "{name}: {worst:e}");
    }
    // The clamp of the commands never acted, so the comparison is of the unclamped laws.
    for (j, mm) in out.channel_metrics.iter().enumerate() {
        assert_eq!(mm.saturation_time, 0.0, "channel {j}");
    }
}

#[test]
fn end_values_overshoot_and_fin_peak_are_those_published() {
    let data = reference();
    let fin = &data["autopilot_manoeuvre"]["final"];
    let out = run_baseline(&manoeuvre("reference", None, 1));
    let (depth, heading) = (metric(&out, "depth"), metric(&out, "heading"));
    // 29.73 m and 49.999 deg, as published, and the data's end values to round-off.
    assert!((depth.final_value - 29.73).abs() < 5e-3, "{}", depth.final_value);
    assert!((heading.final_value.to_degrees() - 49.999).abs() < 5e-4, "{}", heading.final_value.to_degrees());
    assert!((depth.final_value - fin["z"].as_f64().unwrap()).abs() < 1e-12);
    assert!((heading.final_value - fin["psi"].as_f64().unwrap()).abs() < 1e-12);
    assert_eq!(depth.overshoot, 0.0);
    assert_eq!(heading.overshoot, 0.0);
    eprintln!("depth {depth:?}\nheading {heading:?}");
    // At most 9.2 deg of stern plane (the actual fin; the peak is at the start of the dive).
    assert!(depth.max_abs_fin.to_degrees() <= 9.2, "{}", depth.max_abs_fin.to_degrees());
    assert!(depth.max_abs_fin.to_degrees() > 9.0, "{}", depth.max_abs_fin.to_degrees());
    // The metrics are those of the recorded series.
    let z = series(&out, "z");
    assert_eq!(depth.final_value, z[z.len() - 1]);
    let ds = series(&out, "delta_s");
    assert_eq!(depth.max_abs_fin, ds.iter().fold(0.0f64, |a, v| a.max(v.abs())));
    let iae: f64 = z.windows(2).map(|w| 0.01 * ((w[0] - 30.0).abs() + (w[1] - 30.0).abs())).sum();
    assert!((depth.iae - iae).abs() < 1e-9 * iae);
    // The fin travel: of the actual fin angle, the servo's output.
    let tv: f64 = ds.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    assert!((depth.fin_total_variation - tv).abs() < 1e-12);
    // Both settle within the band of 2 % of the travel before the end.
    let band_z = 0.02 * 30.0;
    let settled = z.iter().rposition(|v| (v - 30.0).abs() > band_z).unwrap();
    assert!((depth.settling_time - times(&out)[settled + 1]).abs() < 1e-9, "{}", depth.settling_time);
    assert!(heading.settling_time.is_finite() && heading.settling_time < 200.0);
}

#[test]
fn rk4_at_100_hz_ends_near_the_reference_euler_run() {
    let data = reference();
    let fin = &data["autopilot_manoeuvre"]["final"];
    let out = run_baseline(&manoeuvre("rk4", Some(0.01), 50));
    assert_eq!(out.steps, 20_000);
    let (depth, heading) = (metric(&out, "depth"), metric(&out, "heading"));
    let dz = depth.final_value - fin["z"].as_f64().unwrap();
    let dpsi = heading.final_value - fin["psi"].as_f64().unwrap();
    eprintln!("RK4 100 Hz - Euler 50 Hz at t = 200 s: depth {dz:e} m, heading {:e} deg", dpsi.to_degrees());
    // Measured: 5.5e-5 m and -1.5e-6 deg (Euler's error at 50 Hz, mostly decayed by t = 200 s
    // where the vehicle is nearly steady); the bounds leave a factor of about 20 and 70.
    assert!(dz.abs() < 1e-3, "{dz}");
    assert!(dpsi.to_degrees().abs() < 1e-4, "{dpsi}");
    // And the RK4 run is converged in its own step: halving it moves the end by far less.
    let fine = run_baseline(&manoeuvre("rk4", Some(0.005), 100));
    let dz_fine = metric(&fine, "depth").final_value - depth.final_value;
    eprintln!("RK4 200 Hz - RK4 100 Hz: depth {dz_fine:e} m");
    assert!(dz_fine.abs() < 1e-3 * dz.abs().max(1e-6), "{dz_fine}");
    assert_eq!(depth.overshoot, 0.0);
    assert!(depth.max_abs_fin.to_degrees() <= 9.3);
}

#[test]
fn runs_are_deterministic() {
    let cfg = manoeuvre("rk4", None, 10);
    let a = run_baseline(&cfg);
    let b = run_baseline(&cfg);
    assert_eq!(a, b);
    assert_eq!(a.steps, 20_000, "RK4 at half the sample time");
}

fn invalid_field(r: Result<RunOutput, Error>) -> String {
    match r {
        Err(Error::Invalid { field, .. }) => field,
        other => panic!("expected an Invalid error, got {:?}", other.map(|o| o.steps)),
    }
}

#[test]
fn bad_gains_and_settings_are_errors_naming_the_field() {
    let mut cfg = manoeuvre("rk4", None, 10);
    cfg["solver"]["t_final"] = json!(1.0);
    let with = |path: &[&str], v: Value| {
        let mut c = cfg.clone();
        let mut at = &mut c;
        for p in path {
            at = match p.parse::<usize>() {
                Ok(i) => &mut at[i],
                Err(_) => &mut at[*p],
            };
        }
        *at = v;
        invalid_field(fly(&c))
    };
    assert_eq!(with(&["channels", "1", "gains"], json!({"kp_theta": -1.0})), "channels[1].gains.kp_theta");
    assert_eq!(with(&["channels", "1", "gains"], json!({"t_z": 0.0})), "channels[1].gains.t_z");
    assert_eq!(with(&["channels", "0", "gains"], json!({"phi_b": 0.0})), "channels[0].gains.phi_b");
    assert_eq!(with(&["channels", "1", "setpoint"], json!(-1.0)), "channels[1].setpoint");
    assert_eq!(with(&["profiles", "0"], json!({"type": "constant", "value": 0.1})), "profiles[0]");
    assert_eq!(with(&["solver", "dt"], json!(0.008)), "channels[0].sample_time");
    let mut c = cfg.clone();
    c["solver"]["stepping"] = json!("reference");
    c["solver"]["dt"] = json!(0.01);
    assert_eq!(invalid_field(fly(&c)), "solver.dt");
    assert_eq!(with(&["solver", "t_final"], json!(1.005)), "solver.t_final");
    assert_eq!(with(&["channels", "0", "sample_time"], json!(-0.02)), "channels[0].sample_time");
    assert_eq!(with(&["profiles", "2"], json!({"type": "constant", "value": 2000.0})), "profiles[2].value");
    // The run's length as the vehicle functions check it, before the run is built.
    assert!(matches!(frsmc_core::vehicle::check_run_length(1.01, 0.02, "sample_time", 0.01),
        Err(Error::Invalid { ref field, .. }) if field == "t_final"));
    assert!(matches!(frsmc_core::vehicle::check_run_length(1.0, 0.02, "sample_time", 0.015),
        Err(Error::Invalid { ref field, .. }) if field == "dt"));
    assert!(matches!(frsmc_core::vehicle::check_run_length(1.0, -0.02, "sample_time", 0.01),
        Err(Error::Invalid { ref field, .. }) if field == "sample_time"));
    // Unknown gains are refused by the schema.
    let err = serde_json::from_str::<BaselineConfig>(r#"{"depth": {"kp": 1.0}}"#).unwrap_err();
    assert!(err.to_string().contains("unknown field `kp`"), "{err}");
}

#[test]
fn a_pitch_of_90_degrees_ends_the_run_as_diverged() {
    // Without the inner pitch loop and with almost no restoring moment, a start with a large
    // pitch rate pitches the vehicle over until the Euler kinematics are singular.
    let mut cfg = manoeuvre("rk4", None, 10);
    cfg["channels"][1]["gains"] = json!({"kp_theta": 0.0, "kd_theta": 0.0, "ki_theta": 0.0, "k_w": 0.0});
    let mut x = vec![0.0; 15];
    x[6] = 2.0;
    x[10] = 4.0; // a pitch rate that the unpowered pitch loop does not stop
    cfg["x0"] = json!(x);
    cfg["plant"]["vehicle"]["r_g"] = json!([0.0, 0.0, 1e-4]);
    match fly(&cfg) {
        Err(Error::Diverged { t, reason, .. }) => {
            assert!(reason.contains("90 deg"), "{reason}");
            assert!(t > 0.0 && t < 200.0);
        }
        other => panic!("expected divergence, got {:?}", other.map(|o| o.steps)),
    }
}
