//! Every refusal of `SimConfig::validate` (and of the JSON schema): each one names the field by
//! its path, in the message and in `Error::field`, and `simulate` refuses the same way without
//! running (and without panicking).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{diving, steering};
use frsmc_core::{
    simulate, Disturbance, Error, GainConfig, Profile, Reference, SimConfig, SurfaceKind, Switching, TunerConfig,
};
use serde_json::Value;

/// Applies `mutate` to the paper's steering config and checks that it is refused naming `field`.
fn refused(what: &str, field: &str, mutate: impl FnOnce(&mut SimConfig)) {
    refused_from(steering(2.0), what, field, mutate);
}

fn refused_from(mut cfg: SimConfig, what: &str, field: &str, mutate: impl FnOnce(&mut SimConfig)) {
    assert!(cfg.validate().is_ok(), "{what}: the base config must be valid");
    mutate(&mut cfg);
    let e = cfg.validate().err().unwrap_or_else(|| panic!("{what}: accepted"));
    let msg = e.to_string();
    assert!(msg.contains(field), "{what}: message {msg:?} does not name {field:?}");
    match &e {
        Error::Invalid { .. } | Error::Shape { .. } => {
            assert_eq!(e.field(), Some(field), "{what}: field() of {msg:?}");
        }
        Error::TooLarge { .. } | Error::OutOfMemory { .. } => assert_eq!(e.field(), Some("record")),
        Error::Diverged { .. } | Error::Interrupted { .. } => {
            panic!("{what}: validate cannot diverge or be interrupted")
        }
    }
    assert_eq!(simulate(&cfg).err(), Some(e), "{what}: simulate must refuse the same way");
}

fn fuzzy_tuner(cfg: &mut SimConfig) -> &mut TunerConfig {
    match &mut cfg.law.gain {
        GainConfig::Fuzzy { tuner, .. } => tuner,
        _ => panic!("the paper's law is fuzzy"),
    }
}

fn set_k(cfg: &mut SimConfig, k0v: f64, k_minv: f64, k_maxv: f64) {
    match &mut cfg.law.gain {
        GainConfig::Fuzzy { k0, k_min, k_max, .. } => {
            *k0 = k0v;
            *k_min = k_minv;
            *k_max = k_maxv;
        }
        _ => panic!("the paper's law is fuzzy"),
    }
}

#[test]
fn shapes() {
    refused("A with 2 rows of 3", "plant.a", |c| {
        c.plant.a.pop();
    });
    refused("A empty", "plant.a", |c| c.plant.a.clear());
    refused("A too large", "plant.a", |c| c.plant.a = vec![vec![0.0; 13]; 13]);
    refused("A ragged", "plant.a", |c| {
        c.plant.a[1].pop();
    });
    refused("A_o with 2 rows", "plant.a_nominal", |c| {
        c.plant.a_nominal.as_mut().unwrap().pop();
    });
    refused("A_o ragged", "plant.a_nominal", |c| c.plant.a_nominal.as_mut().unwrap()[2].push(0.0));
    refused("b too short", "plant.b", |c| {
        c.plant.b.pop();
    });
    refused("c too long", "plant.c", |c| c.plant.c.push(0.0));
    refused("g too short", "surface.g", |c| {
        c.surface.g.pop();
    });
    refused("x0 too short", "x0", |c| c.x0 = Some(vec![0.0, 0.0]));
    refused("alpha too short", "law.gain.alpha", |c| {
        c.law.gain = GainConfig::Bound { alpha: vec![1.0, 1.0], alpha_w: 0.0, alpha_0: 0.0 };
    });
    refused("disturbance vector too short", "disturbances[0].vector", |c| {
        c.disturbances[0] = Disturbance::Constant { vector: vec![1.0] };
    });
    refused("sum of sines of unequal lengths", "disturbances[1].profile.omegas", |c| {
        c.disturbances.push(Disturbance::Profile {
            vector: vec![0.0, 1.0, 0.0],
            profile: Profile::SumOfSines { amplitudes: vec![1.0, 2.0], omegas: vec![1.0], phases: None },
        });
    });
}

#[test]
fn non_finite_values_in_every_array() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        refused("NaN in A", "plant.a[1][2]", |c| c.plant.a[1][2] = bad);
        refused("NaN in A_o", "plant.a_nominal[0][1]", |c| c.plant.a_nominal.as_mut().unwrap()[0][1] = bad);
        refused("NaN in b", "plant.b[1]", |c| c.plant.b[1] = bad);
        refused("NaN in c", "plant.c[2]", |c| c.plant.c[2] = bad);
        refused("NaN in g", "surface.g[0]", |c| c.surface.g[0] = bad);
        refused("NaN lambda", "surface.lambda", |c| c.surface.lambda = bad);
        refused("NaN in x0", "x0[1]", |c| c.x0 = Some(vec![0.0, bad, 0.0]));
        refused("NaN in the current's vector", "disturbances[0].vector[0]", |c| {
            c.disturbances[0] = common::current(2.0, 0.5);
            if let Disturbance::StateSine { vector, .. } = &mut c.disturbances[0] {
                vector[0] = bad;
            }
        });
        refused("NaN current amplitude", "disturbances[0].amplitude", |c| {
            if let Disturbance::StateSine { amplitude, .. } = &mut c.disturbances[0] {
                *amplitude = bad;
            }
        });
        refused("NaN current phase", "disturbances[0].phase", |c| {
            if let Disturbance::StateSine { phase, .. } = &mut c.disturbances[0] {
                *phase = bad;
            }
        });
        refused("NaN reference amplitude", "reference.amplitude", |c| {
            c.reference =
                Reference::RaisedSine { amplitude: bad, duration: 35.0, switch_time: None, hold: None, offset: 0.0 };
        });
        refused("NaN fixed gain", "law.gain.k", |c| c.law.gain = GainConfig::Fixed { k: bad });
        refused("NaN k0", "law.gain.k0", |c| set_k(c, bad, 0.0, 50.0));
        refused("NaN k_max", "law.gain.k_max", |c| set_k(c, 0.0, 0.0, bad));
        refused("NaN tuner scale", "law.gain.tuner.dk_scale", |c| fuzzy_tuner(c).dk_scale = bad);
        refused("NaN tuner set", "law.gain.tuner.dg_sets[3]", |c| fuzzy_tuner(c).dg_sets[3][1] = bad);
        refused("NaN pulse height", "disturbances[0].profile.value", |c| {
            c.disturbances = vec![Disturbance::Profile {
                vector: vec![1.0, 0.0, 0.0],
                profile: Profile::Pulse { start: 1.0, end: 2.0, value: bad },
            }];
        });
        refused("NaN dt", "solver.dt", |c| c.solver.dt = bad);
        refused("NaN t_final", "solver.t_final", |c| c.solver.t_final = bad);
    }
}

#[test]
fn plant_and_surface() {
    refused("b = 0", "plant.b", |c| c.plant.b = vec![0.0; 3]);
    // g^T b = 0.15 * 0.12 + 0.12 * (-0.15) = 0.
    refused("g^T b = 0", "surface.g", |c| c.surface.g = vec![0.15, 0.12, -88.0]);
    refused("g = 0", "surface.g", |c| c.surface.g = vec![0.0; 3]);
    refused("classic surface with lambda", "surface.lambda", |c| c.surface.kind = SurfaceKind::Classic);
    let e = {
        let mut c = steering(2.0);
        c.surface.g = vec![0.15, 0.12, -88.0];
        c.validate().unwrap_err().to_string()
    };
    assert!(e.contains("g^T b"), "{e}");
}

/// `g^T b` is zero only to within the rounding of the dot product (issue 25, item 17): a fast
/// design's g ~ 6e12 orthogonal to b, with `g^T b = 1` exactly, is a valid surface (a
/// norm-based bound, `1e-12 |g|_1 |b|_1`, refused it); a cancellation to rounding is not.
#[test]
fn g_tb_is_zero_only_to_within_rounding() {
    let b = [0.0, 0.0, 0.0, 1.0];
    assert!(frsmc_core::check_gb("surface.g", &[6.026e12, 7.91e8, 4.6e4, 1.0], &b).is_ok());
    let e = frsmc_core::check_gb("surface.g", &[1.0, 0.0, 0.0, 0.0], &b).unwrap_err();
    assert_eq!(e.field(), Some("surface.g"));
    assert!(e.to_string().contains("zero to within the rounding"), "{e}");
    // (0.1 + 0.2) - 0.3 is 5.6e-17, not 0: within n eps sum |g_i b_i| of it
    let e = frsmc_core::check_gb("g", &[0.1, 0.2, -0.3], &[1.0, 1.0, 1.0]).unwrap_err();
    assert!(e.to_string().contains("g^T b"), "{e}");
    assert!(frsmc_core::check_gb("g", &[1.0, f64::NAN], &[1.0, 1.0]).is_err());
    assert!(frsmc_core::check_gb("g", &[1.0], &[1.0, 1.0]).is_err());
}

#[test]
fn solver_and_record() {
    refused("dt = 0", "solver.dt", |c| c.solver.dt = 0.0);
    refused("dt < 0", "solver.dt", |c| c.solver.dt = -0.001);
    refused("t_final = 0", "solver.t_final", |c| c.solver.t_final = 0.0);
    refused("t_final < dt", "solver.t_final", |c| c.solver.t_final = 0.0005);
    refused("t_final not a multiple of dt", "solver.t_final", |c| c.solver.t_final = 60.0005);
    refused("divergence bound 0", "solver.divergence_bound", |c| c.solver.divergence_bound = 0.0);
    refused("sample_time not a multiple of dt", "law.sample_time", |c| c.law.sample_time = 0.0105);
    refused("sample_time below dt", "law.sample_time", |c| c.law.sample_time = 0.0004);
    refused("sample_time <= 0", "law.sample_time", |c| c.law.sample_time = -0.01);
    refused("record.every = 0", "record.every", |c| c.record.every = 0);
    refused("settling band 0", "metrics.settling_band", |c| c.metrics.settling_band = 0.0);
    let e = {
        let mut c = steering(2.0);
        c.solver.t_final = 60.0005;
        c.validate().unwrap_err().to_string()
    };
    assert!(e.contains("whole multiple of solver.dt"), "{e}");
}

#[test]
fn record_too_large() {
    // 60 001 samples x 11 signals x 8 bytes = 5.3 MB.
    refused("max_bytes small", "record.max_bytes", |c| c.record.max_bytes = 1_000_000);
    // 10^10 steps would need 880 GB: refused before any allocation, with the default limit.
    refused("a huge run", "record.max_bytes", |c| {
        c.solver.dt = 1e-6;
        c.solver.t_final = 1e4;
    });
    // Decimation brings it within the limit.
    let mut c = steering(2.0);
    c.record.max_bytes = 1_000_000;
    c.record.every = 100;
    assert!(c.validate().is_ok());
    c.record.every = 1;
    c.record.trajectory = false;
    assert!(c.validate().is_ok());
}

#[test]
fn law() {
    refused("k_min > k_max", "law.gain.k_max", |c| set_k(c, 10.0, 10.0, 5.0));
    refused("k_min < 0", "law.gain.k_min", |c| set_k(c, 0.0, -1.0, 5.0));
    refused("k0 outside", "law.gain.k0", |c| set_k(c, 60.0, 0.0, 50.0));
    refused("negative boundary layer", "law.switching.boundary_layer", |c| {
        c.law.switching = Switching::Saturation { boundary_layer: -0.05 };
    });
    refused("zero boundary layer", "law.switching.boundary_layer", |c| {
        c.law.switching = Switching::Saturation { boundary_layer: 0.0 };
    });
    refused("negative fixed gain", "law.gain.k", |c| c.law.gain = GainConfig::Fixed { k: -1.0 });
    refused("negative alpha", "law.gain.alpha[1]", |c| {
        c.law.gain = GainConfig::Bound { alpha: vec![1.0, -1.0, 0.0], alpha_w: 0.0, alpha_0: 0.0 };
    });
    refused("negative alpha_w", "law.gain.alpha_w", |c| {
        c.law.gain = GainConfig::Bound { alpha: vec![1.0, 1.0, 0.0], alpha_w: -0.5, alpha_0: 0.0 };
    });
    refused("negative alpha_0", "law.gain.alpha_0", |c| {
        c.law.gain = GainConfig::Bound { alpha: vec![1.0, 1.0, 0.0], alpha_w: 0.5, alpha_0: -1.0 };
    });
    refused("max_abs = 0", "law.actuator.max_abs", |c| c.law.actuator.max_abs = Some(0.0));
    refused("max_rate < 0", "law.actuator.max_rate", |c| c.law.actuator.max_rate = Some(-1.0));
}

#[test]
fn tuner() {
    refused("rule out of range", "law.gain.tuner.rules[1][2]", |c| fuzzy_tuner(c).rules[1][2] = 7);
    refused("a rule row missing", "law.gain.tuner.rules", |c| {
        fuzzy_tuner(c).rules.pop();
    });
    refused("a rule row too short", "law.gain.tuner.rules[2]", |c| {
        fuzzy_tuner(c).rules[2].pop();
    });
    refused("no G sets", "law.gain.tuner.g_sets", |c| {
        let t = fuzzy_tuner(c);
        t.g_sets.clear();
        t.rules.clear();
    });
    refused("too many DK sets", "law.gain.tuner.dk_sets", |c| fuzzy_tuner(c).dk_sets = vec![[-1.0, 0.0, 1.0]; 10]);
    refused("a triangle out of order", "law.gain.tuner.g_sets[0]", |c| fuzzy_tuner(c).g_sets[0] = [0.5, 0.2, 0.9]);
    refused("a triangle outside the universe", "law.gain.tuner.dk_sets[6]", |c| {
        fuzzy_tuner(c).dk_sets[6] = [2.0, 3.0, 4.0]
    });
    refused("an empty universe", "law.gain.tuner.dg_universe", |c| fuzzy_tuner(c).dg_universe = [1.0, 1.0]);
    refused("a reversed universe", "law.gain.tuner.dk_universe", |c| fuzzy_tuner(c).dk_universe = [1.0, -1.0]);
    refused("sigma scale 0", "law.gain.tuner.sigma_scale", |c| fuzzy_tuner(c).sigma_scale = 0.0);
    refused("dsigma scale < 0", "law.gain.tuner.dsigma_scale", |c| fuzzy_tuner(c).dsigma_scale = -0.05);
}

#[test]
fn reference_and_disturbances() {
    refused("duration 0", "reference.duration", |c| {
        c.reference =
            Reference::RaisedSine { amplitude: 1.0, duration: 0.0, switch_time: None, hold: None, offset: 0.0 };
    });
    refused("negative switch time", "reference.switch_time", |c| {
        c.reference =
            Reference::RaisedSine { amplitude: 1.0, duration: 35.0, switch_time: Some(-1.0), hold: None, offset: 0.0 };
    });
    refused("table not increasing", "reference.t[2]", |c| {
        c.reference = Reference::Table { t: vec![0.0, 1.0, 1.0], y: vec![0.0, 1.0, 2.0] };
    });
    refused("table of unequal lengths", "reference.y", |c| {
        c.reference = Reference::Table { t: vec![0.0, 1.0], y: vec![0.0] };
    });
    refused("empty table", "reference.t", |c| c.reference = Reference::Table { t: vec![], y: vec![] });
    refused("current on a state that does not exist", "disturbances[0].state", |c| {
        if let Disturbance::StateSine { state, .. } = &mut c.disturbances[0] {
            *state = 3;
        }
    });
    refused("negative current speed", "disturbances[0].amplitude", |c| {
        if let Disturbance::StateSine { amplitude, .. } = &mut c.disturbances[0] {
            *amplitude = -0.5;
        }
    });
    refused_from(diving(2.0, 0.0, true), "pulse ending before it starts", "disturbances[0].profile.end", |c| {
        if let Disturbance::Profile { profile: Profile::Pulse { end, .. }, .. } = &mut c.disturbances[0] {
            *end = 50.0;
        }
    });
}

// ---------------------------------------------------------------------------------------
// The JSON schema (what the Python layer and scenario files hand over)
// ---------------------------------------------------------------------------------------

fn to_json(cfg: &SimConfig) -> Value {
    serde_json::to_value(cfg).unwrap()
}

fn at<'a>(v: &'a mut Value, path: &[&str]) -> &'a mut Value {
    path.iter().fold(v, |v, k| match k.parse::<usize>() {
        Ok(i) => &mut v[i],
        Err(_) => &mut v[*k],
    })
}

#[test]
fn json_round_trip() {
    // Through a JSON value (as pythonize hands a config over) every number is kept exactly.
    // (Through JSON text, serde_json without its `float_roundtrip` feature may move a float by
    // one ulp, e.g. 156.26984126984127 -> 156.2698412698413; nothing here parses text.)
    for cfg in [steering(1.0), diving(3.0, -0.1, true)] {
        let back: SimConfig = serde_json::from_value(to_json(&cfg)).unwrap();
        assert_eq!(back, cfg);
    }
    // Defaults fill what a minimal scenario leaves out.
    let mut v = to_json(&steering(2.0));
    for k in ["disturbances", "x0", "record", "metrics"] {
        v.as_object_mut().unwrap().remove(k);
    }
    at(&mut v, &["solver"]).as_object_mut().unwrap().remove("divergence_bound");
    at(&mut v, &["law", "gain"]).as_object_mut().unwrap().remove("tuner");
    let cfg: SimConfig = serde_json::from_value(v).unwrap();
    assert!(cfg.disturbances.is_empty());
    assert_eq!(cfg.record.every, 1);
    assert_eq!(cfg.solver.divergence_bound, 1e6);
    assert!(cfg.validate().is_ok());
}

#[test]
fn json_unknown_fields_are_refused_naming_the_key() {
    let places: [(&[&str], &str); 15] = [
        (&[], "unknown_top"),
        (&["plant"], "unknown_plant"),
        (&["surface"], "unknown_surface"),
        (&["law"], "unknown_law"),
        (&["law", "gain"], "unknown_gain"),
        (&["law", "gain", "tuner"], "unknown_tuner"),
        (&["law", "switching"], "unknown_switching"),
        (&["law", "actuator"], "unknown_actuator"),
        (&["reference"], "unknown_reference"),
        (&["disturbances", "0"], "unknown_disturbance"),
        (&["solver"], "unknown_solver"),
        (&["record"], "unknown_record"),
        (&["metrics"], "unknown_metrics"),
        (&["disturbances", "1", "profile"], "unknown_profile"),
        (&["disturbances", "1"], "unknown_profile_term"),
    ];
    let mut base = steering(2.0);
    base.disturbances
        .push(Disturbance::Profile { vector: vec![1.0, 0.0, 0.0], profile: Profile::Step { time: 1.0, value: 0.1 } });
    for (path, key) in places {
        let mut v = to_json(&base);
        at(&mut v, path)
            .as_object_mut()
            .unwrap_or_else(|| panic!("{path:?} is not an object"))
            .insert(key.into(), 1.into());
        let e = serde_json::from_value::<SimConfig>(v).err().unwrap_or_else(|| panic!("{key} at {path:?} accepted"));
        let msg = e.to_string();
        assert!(msg.contains(&format!("unknown field `{key}`")), "{path:?}: {msg}");
    }
    // An unknown variant names the tag.
    let mut v = to_json(&base);
    at(&mut v, &["law", "gain"])["type"] = "magic".into();
    let msg = serde_json::from_value::<SimConfig>(v).unwrap_err().to_string();
    assert!(msg.contains("unknown variant `magic`"), "{msg}");
    // A missing required field is named.
    let mut v = to_json(&base);
    at(&mut v, &["solver"]).as_object_mut().unwrap().remove("dt");
    let msg = serde_json::from_value::<SimConfig>(v).unwrap_err().to_string();
    assert!(msg.contains("missing field `dt`"), "{msg}");
}
