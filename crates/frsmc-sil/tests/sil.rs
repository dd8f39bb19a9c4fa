//! Software-in-the-loop (issue 23, item 5) on the reference manoeuvre of three autopilots
//! (their configurations in frsmc-law-ffi's tests/data, written by `VehicleScenario.to_config`):
//! `design_autopilot()` reading its states (`autopilot.json`), on the REMUS 100's sensors
//! with the Kalman filter (`autopilot_kalman.json`: `sensors=REMUS100_SENSORS,
//! estimator="kalman", seed=7`) and that one scheduled on the speed
//! (`autopilot_kalman_scheduled.json`). Lossless and in lock-step, the SIL run equals the
//! in-process run bit for bit, in process and over UDP (the whole 200 s); loss and latency
//! degrade it by the counts they drew; a controller that dies or stalls ends the run with an
//! error naming it, within the bound; a version 1 sample is refused, naming its version.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::cast_precision_loss)]

use std::ffi::OsString;
use std::path::Path;
use std::time::{Duration, Instant};

use frsmc_core::model::link::{Degradation, SharedLink, LOSS_STREAM};
use frsmc_core::rng::Rng;
use frsmc_core::sim::simulate_linked;
use frsmc_core::{simulate_system, Error, RunContext, SystemConfig};
use frsmc_sil::run::identical;
use frsmc_sil::{run, InProcess, SilOptions};

const PLAIN: &str = "autopilot.json";
const KALMAN: &str = "autopilot_kalman.json";
const KALMAN_SCHEDULED: &str = "autopilot_kalman_scheduled.json";
/// `design_autopilot(depth=ENVELOPE_DEPTH_DESIGN, schedule="speed")`: 4 states per channel
/// (the depth channel on the heave block, the heading channel padded to 4 as the core runs it).
const ENVELOPE_SCHEDULED: &str = "autopilot_envelope_scheduled.json";
/// Its heading channel beside the depth channel of the same design with the Kalman filter on
/// `REMUS100_SENSORS` (seed 7): a filter on the heave block's 4 states.
const ENVELOPE_KALMAN: &str = "autopilot_envelope_kalman_scheduled.json";

fn config_of(name: &str, t_final: f64) -> SystemConfig {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../frsmc-law-ffi/tests/data").join(name);
    let mut cfg: SystemConfig = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    cfg.solver.t_final = t_final;
    cfg
}

fn config(t_final: f64) -> SystemConfig {
    config_of(PLAIN, t_final)
}

/// What the file's channels carry: (every channel filters its instruments, every channel is
/// scheduled on the speed).
fn carried(cfg: &SystemConfig) -> (bool, bool) {
    let bytes = frsmc_core::export::export_controller(cfg).unwrap();
    match frsmc_law::controller::AnyController::read(&bytes).unwrap() {
        frsmc_law::controller::AnyController::States3(c) => carries(c.channels()),
        frsmc_law::controller::AnyController::States4(c) => carries(c.channels()),
    }
}

fn carries<const NC: usize>(ch: &[frsmc_law::controller::ChannelSpec<NC>]) -> (bool, bool) {
    (ch.iter().all(|c| c.estimator.is_some()), ch.iter().all(|c| c.law.schedule.is_some()))
}

fn options(extra: &[&str], degradation: Degradation) -> SilOptions {
    let mut controller = vec![OsString::from(env!("CARGO_BIN_EXE_frsmc-sil-controller"))];
    controller.extend(extra.iter().map(OsString::from));
    SilOptions {
        controller,
        degradation,
        timeout: Duration::from_secs(2),
        startup: Duration::from_secs(10),
        compare: true,
    }
}

#[test]
fn the_autopilots_carry_what_their_names_say() {
    assert_eq!(carried(&config_of(PLAIN, 1.0)), (false, false));
    assert_eq!(carried(&config_of(KALMAN, 1.0)), (true, false));
    assert_eq!(carried(&config_of(KALMAN_SCHEDULED, 1.0)), (true, true));
    assert_eq!(carried(&config_of(ENVELOPE_SCHEDULED, 1.0)), (false, true));
    assert_eq!(carried(&config_of(ENVELOPE_KALMAN, 1.0)), (false, true));
    let bytes = frsmc_core::export::export_controller(&config_of(ENVELOPE_SCHEDULED, 1.0)).unwrap();
    let c = frsmc_law::controller::AnyController::read(&bytes).unwrap();
    assert_eq!(c.states_per_channel(), 4);
}

fn in_process_link_is_the_in_process_run(name: &str) {
    let cfg = config_of(name, 20.0);
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    let link = SharedLink::new(Box::new(InProcess::new(&bytes).unwrap()), Degradation::default()).unwrap();
    let sil = simulate_linked(&cfg, &RunContext::default(), &link).unwrap();
    let plain = simulate_system(&cfg, &RunContext::default()).unwrap();
    assert!(identical(&sil, &plain), "{name}");
    let r = link.report();
    assert_eq!(r.samples, vec![1001, 1001]);
    assert_eq!(r.missed, vec![0, 0]);
    // the comparison can fail: one command one ulp off is seen
    let mut off = sil.clone();
    let tr = off.trajectory.as_mut().unwrap();
    tr.u[500] = f64::from_bits(tr.u[500].to_bits() + 1);
    assert!(!identical(&off, &plain));
}

#[test]
fn the_in_process_link_equals_the_in_process_run_bit_for_bit() {
    in_process_link_is_the_in_process_run(PLAIN);
}

#[test]
fn the_in_process_link_of_the_kalman_autopilot_equals_the_in_process_run_bit_for_bit() {
    in_process_link_is_the_in_process_run(KALMAN);
}

#[test]
fn the_in_process_link_of_the_scheduled_kalman_autopilot_equals_the_in_process_run_bit_for_bit() {
    in_process_link_is_the_in_process_run(KALMAN_SCHEDULED);
}

#[test]
fn the_in_process_link_of_the_scheduled_envelope_autopilot_equals_the_in_process_run_bit_for_bit() {
    in_process_link_is_the_in_process_run(ENVELOPE_SCHEDULED);
}

#[test]
fn the_sil_link_sends_what_the_filter_needs() {
    // The seam can fail: a controller fed the fin's command of zero (what the version 1
    // packet sent) instead of the fin over the period differs from the in-process run.
    struct NoFin(InProcess);
    impl frsmc_core::model::link::Link for NoFin {
        fn exchange(
            &mut self,
            s: &frsmc_core::model::link::LinkSample<'_>,
        ) -> Result<frsmc_core::model::link::LinkAnswer, String> {
            self.0.exchange(&frsmc_core::model::link::LinkSample { fin: 0.0, ..*s })
        }
    }
    let cfg = config_of(KALMAN, 20.0);
    let bytes = frsmc_core::export::export_controller(&cfg).unwrap();
    let link = SharedLink::new(Box::new(NoFin(InProcess::new(&bytes).unwrap())), Degradation::default()).unwrap();
    let sil = simulate_linked(&cfg, &RunContext::default(), &link).unwrap();
    let plain = simulate_system(&cfg, &RunContext::default()).unwrap();
    assert!(!identical(&sil, &plain));
}

fn lossless_over_udp(name: &str) {
    // the whole 200 s manoeuvre: 10 001 samples of both channels, 20 002 round trips
    let cfg = config_of(name, 200.0);
    let out = run(&cfg, &RunContext::default(), &options(&[], Degradation::default())).unwrap();
    assert_eq!(out.identical, Some(true), "{name}");
    assert_eq!(out.report.missed, vec![0, 0]);
    assert_eq!(out.report.samples, vec![10_001, 10_001]);
}

#[test]
fn lossless_sil_over_udp_equals_the_in_process_run_bit_for_bit() {
    lossless_over_udp(PLAIN);
}

#[test]
fn lossless_sil_of_the_kalman_autopilot_over_udp_equals_the_in_process_run_bit_for_bit() {
    lossless_over_udp(KALMAN);
}

#[test]
fn lossless_sil_of_the_scheduled_kalman_autopilot_over_udp_equals_the_in_process_run_bit_for_bit() {
    lossless_over_udp(KALMAN_SCHEDULED);
}

#[test]
fn lossless_sil_of_the_scheduled_envelope_autopilot_over_udp_equals_the_in_process_run_bit_for_bit() {
    lossless_over_udp(ENVELOPE_SCHEDULED);
}

#[test]
fn lossless_sil_of_the_envelope_autopilot_with_a_kalman_depth_channel_equals_the_in_process_run() {
    lossless_over_udp(ENVELOPE_KALMAN);
}

fn ten_percent_loss(name: &str) {
    let cfg = config_of(name, 20.0);
    let deg = Degradation { latency: 0, loss: 0.1, seed: 7 };
    let out = run(&cfg, &RunContext::default(), &options(&[], deg)).unwrap();
    let r = &out.report;
    assert_eq!(out.identical, Some(false));
    let tr = out.output.trajectory.as_ref().unwrap();
    let len = tr.len();
    // recorded at every sample (autopilot.json) or at every integration step, two a sample
    let sps = (len - 1) / 1000;
    assert_eq!(len, 1000 * sps + 1);
    for j in 0..2 {
        // the draws, made again from the documented stream
        let mut rng = Rng::for_channel(7 ^ LOSS_STREAM, j);
        let drawn: Vec<u64> = (0..1001u64).filter(|_| rng.uniform() < 0.1).collect();
        assert_eq!(r.lost[j], drawn.len() as u64);
        assert_eq!(r.missed[j], r.lost[j]);
        assert_eq!(r.held[j], drawn);
        // about 10 %: 100 +- 5 sigma (sigma = 9.5)
        assert!((52..=148).contains(&drawn.len()), "{}", drawn.len());
        for &k in &drawn {
            let k = k as usize;
            let u = |i: usize| tr.u[j * len + i * sps].to_bits();
            assert_eq!(u(k), if k == 0 { 0.0f64.to_bits() } else { u(k - 1) }, "channel {j} sample {k} held");
        }
    }
}

#[test]
fn a_ten_percent_loss_reports_the_losses_it_drew_and_holds_the_fins() {
    ten_percent_loss(PLAIN);
}

#[test]
fn a_ten_percent_loss_of_the_kalman_autopilot_reports_the_losses_and_holds_the_fins() {
    ten_percent_loss(KALMAN_SCHEDULED);
}

#[test]
fn a_latency_holds_the_first_samples_then_applies_each_answer_late() {
    for name in [PLAIN, KALMAN] {
        let cfg = config_of(name, 2.0);
        let deg = Degradation { latency: 3, loss: 0.0, seed: 0 };
        let out = run(&cfg, &RunContext::default(), &options(&[], deg)).unwrap();
        assert_eq!(out.report.missed, vec![3, 3]);
        assert_eq!(out.report.held, vec![vec![0, 1, 2], vec![0, 1, 2]]);
        let tr = out.output.trajectory.as_ref().unwrap();
        let sps = (tr.len() - 1) / 100;
        assert!(tr.u[..3 * sps].iter().all(|u| *u == 0.0), "{name}");
        assert_ne!(tr.u[3 * sps], 0.0, "{name}");
    }
}

fn sil_error(extra: &[&str], timeout: Duration) -> (String, Duration) {
    let cfg = config(20.0);
    let mut opts = options(extra, Degradation::default());
    opts.timeout = timeout;
    let start = Instant::now();
    let e = run(&cfg, &RunContext::default(), &opts).unwrap_err();
    let Error::Invalid { field, reason, .. } = &e else { panic!("{e}") };
    assert_eq!(field, "sil");
    (reason.clone(), start.elapsed())
}

#[test]
fn a_controller_that_dies_mid_run_ends_the_run_with_a_clear_error() {
    let (reason, took) = sil_error(&["--exit-after", "100"], Duration::from_secs(5));
    // 100 answers: channels 0 and 1 of samples 0..49; the first unanswered is channel 0's 50th
    assert!(reason.starts_with("channels[0], sample 50 (t = 1 s): the controller"), "{reason}");
    assert!(reason.contains("exited") || reason.contains("not listening"), "{reason}");
    assert!(took < Duration::from_secs(5), "{took:?}");
}

#[test]
fn a_controller_that_stops_answering_times_out() {
    let (reason, took) = sil_error(&["--stall-after", "10"], Duration::from_millis(300));
    assert_eq!(reason, "channels[0], sample 5 (t = 0.1 s): the controller did not answer within 0.3 s");
    assert!(took < Duration::from_secs(5), "{took:?}");
}

#[test]
fn a_controller_that_never_starts_is_named() {
    let cfg = config(1.0);
    let mut opts = options(&[], Degradation::default());
    opts.controller = vec!["sh".into(), "-c".into(), "sleep 5".into(), "sh".into()];
    opts.startup = Duration::from_millis(300);
    let e = run(&cfg, &RunContext::default(), &opts).unwrap_err();
    let Error::Invalid { field, reason, .. } = &e else { panic!("{e}") };
    assert_eq!(field, "sil.controller");
    assert_eq!(reason, "the controller did not say hello within 0.3 s");
}

#[test]
fn a_held_law_is_refused_naming_its_discretization() {
    // the runtime advances eq. (5)'s integral at the samples only: a held law would run
    // without it, and the SIL run would differ from the in-process one
    let mut cfg = config(1.0);
    for ch in &mut cfg.channels {
        if let frsmc_core::SystemChannel::Frsmc(f) = ch {
            f.law.discretization = frsmc_core::config::Discretization::Held;
        }
    }
    // (the export refuses it first, for every use of the controller file, SIL's included)
    let e = frsmc_core::export::export_controller(&cfg).unwrap_err();
    let Error::Invalid { field, value, .. } = &e else { panic!("{e}") };
    assert_eq!((field.as_str(), value.as_str()), ("channels[0].law.discretization", "held"), "{e}");
}

#[test]
fn bad_degradations_are_refused_naming_the_field() {
    let link = || Box::new(InProcess::new(&frsmc_core::export::export_controller(&config(1.0)).unwrap()).unwrap());
    for loss in [1.0, -0.1, f64::NAN] {
        let e = SharedLink::new(link(), Degradation { loss, ..Degradation::default() }).unwrap_err();
        assert!(e.to_string().contains("sil.loss"), "{e}");
    }
}

#[test]
fn a_version_1_sample_is_refused_naming_its_version() {
    use frsmc_sil::packet::{self, Packet, Status, MAX_PACKET};
    let sock = std::net::UdpSocket::bind(("127.0.0.1", 0)).unwrap();
    sock.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    let dir = std::env::temp_dir().join(format!("frsmc-sil-v1-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("autopilot.frsmc");
    std::fs::write(&file, frsmc_core::export::export_controller(&config(1.0)).unwrap()).unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_frsmc-sil-controller"))
        .arg("--controller")
        .arg(&file)
        .arg("--parent")
        .arg(sock.local_addr().unwrap().to_string())
        .spawn()
        .unwrap();
    let mut buf = [0u8; MAX_PACKET];
    let (len, from) = sock.recv_from(&mut buf).unwrap();
    assert!(matches!(packet::read(&buf[..len]), Ok(Packet::Hello { channels: 2 })));
    // a version 1 sample as that layout had it: n = 3 at offset 40, the values at 44
    let mut v1 = vec![0u8; 44 + 27];
    v1[..4].copy_from_slice(b"FSIL");
    v1[4..6].copy_from_slice(&1u16.to_le_bytes());
    v1[6] = 1;
    v1[7] = 1;
    v1[8..16].copy_from_slice(&5u64.to_le_bytes());
    v1[40..44].copy_from_slice(&3u32.to_le_bytes());
    v1[68..71].fill(1);
    sock.send_to(&v1, from).unwrap();
    let (len, _) = sock.recv_from(&mut buf).unwrap();
    let Ok(Packet::Answer(a)) = packet::read(&buf[..len]) else { panic!("not an answer") };
    assert_eq!((a.channel, a.seq, a.status, a.refused_version), (1, 5, Status::Version as u32, 1));
    let n = packet::write_control(&mut buf, None);
    sock.send_to(&buf[..n], from).unwrap();
    assert!(child.wait().unwrap().success());
    std::fs::remove_dir_all(&dir).ok();
}
