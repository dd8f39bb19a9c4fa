//! The controller process's loop: load the controller file, bind a loopback UDP port, say
//! hello to the simulator (which learns the port from it), then answer each sample packet
//! with the controller's step. Bounded: it returns on a stop packet, after `idle` without a
//! packet, or when its parent process is gone (checked at every read timeout).

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use crate::adapter::Adapter;
use crate::packet::{self, Packet, MAX_PACKET};

/// How often the loop wakes without a packet to check its bounds.
const WAKE: Duration = Duration::from_millis(100);

/// The controller process's settings.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    /// The controller file's bytes.
    pub controller: Vec<u8>,
    /// The simulator's address (on the loopback).
    pub parent: SocketAddr,
    /// Returns after this long without a packet.
    pub idle: Duration,
    /// Fault injection for the tests: exit (as if it crashed) after this many answers.
    pub exit_after: Option<u64>,
    /// Fault injection for the tests: stop answering (but keep its bounds) after this many.
    pub stall_after: Option<u64>,
}

/// Why the loop returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    Stopped,
    Idle,
    ParentGone,
    ExitAfter,
}

/// Runs the controller until one of its bounds; the answers it sent.
///
/// # Errors
/// The controller file's reason, or the socket's error.
pub fn serve(opts: &ServeOptions) -> Result<(Ended, u64), String> {
    let mut adapter = Adapter::load(&opts.controller).map_err(|e| format!("the controller file: {e}"))?;
    let parent_pid = std::os::unix::process::parent_id();
    let sock = UdpSocket::bind(("127.0.0.1", 0)).map_err(|e| format!("bind 127.0.0.1: {e}"))?;
    sock.connect(opts.parent).map_err(|e| format!("connect to {}: {e}", opts.parent))?;
    sock.set_read_timeout(Some(WAKE)).map_err(|e| e.to_string())?;
    let mut out = [0u8; MAX_PACKET];
    let mut buf = [0u8; MAX_PACKET];
    let n = packet::write_control(&mut out, Some(adapter.channels() as u64));
    sock.send(&out[..n]).map_err(|e| format!("hello to {}: {e}", opts.parent))?;
    let mut answered = 0u64;
    let mut last = Instant::now();
    loop {
        let len = match sock.recv(&mut buf) {
            Ok(len) => len,
            Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {
                if std::os::unix::process::parent_id() != parent_pid {
                    return Ok((Ended::ParentGone, answered));
                }
                if last.elapsed() >= opts.idle {
                    return Ok((Ended::Idle, answered));
                }
                continue;
            }
            // the simulator's socket closed: it is gone
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => return Ok((Ended::ParentGone, answered)),
            Err(e) => return Err(format!("recv: {e}")),
        };
        last = Instant::now();
        match packet::read(&buf[..len]) {
            Ok(Packet::Stop) => return Ok((Ended::Stopped, answered)),
            Ok(Packet::Sample(s)) => {
                if opts.stall_after.is_some_and(|k| answered >= k) {
                    continue;
                }
                let a = adapter.step(&s);
                let n = packet::write_answer(&mut out, &a);
                sock.send(&out[..n]).map_err(|e| format!("send: {e}"))?;
                answered += 1;
                if opts.exit_after.is_some_and(|k| answered >= k) {
                    return Ok((Ended::ExitAfter, answered));
                }
            }
            // a sample of another layout: refused, naming its version (packet.rs)
            Err(packet::BadPacket::Version(_)) => {
                if let Some(a) = packet::version_refusal(&buf[..len]) {
                    let n = packet::write_answer(&mut out, &a);
                    sock.send(&out[..n]).map_err(|e| format!("send: {e}"))?;
                }
            }
            // not for a controller, or not a packet: ignored (the simulator times out)
            Ok(_) | Err(_) => {}
        }
    }
}

/// The controller process's command line: `--controller FILE --parent ADDR [--idle SECONDS]
/// [--exit-after N] [--stall-after N]`.
///
/// # Errors
/// The argument that is wrong, and why.
pub fn parse_args(args: &[String]) -> Result<ServeOptions, String> {
    let mut controller = None;
    let mut parent = None;
    let mut opts = ServeOptions {
        controller: Vec::new(),
        parent: SocketAddr::from(([127, 0, 0, 1], 0)),
        idle: Duration::from_secs(10),
        exit_after: None,
        stall_after: None,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{a} needs a value"));
        match a.as_str() {
            "--controller" => controller = Some(value()?.clone()),
            "--parent" => parent = Some(value()?.parse::<SocketAddr>().map_err(|e| format!("--parent: {e}"))?),
            "--idle" => {
                let v = value()?;
                let s: f64 = v.parse().map_err(|_| format!("--idle {v}: not a number of seconds"))?;
                opts.idle = Duration::try_from_secs_f64(s).map_err(|_| format!("--idle {v}: not a duration"))?;
            }
            "--exit-after" => opts.exit_after = Some(value()?.parse().map_err(|e| format!("--exit-after: {e}"))?),
            "--stall-after" => opts.stall_after = Some(value()?.parse().map_err(|e| format!("--stall-after: {e}"))?),
            other => return Err(format!("unknown argument {other}")),
        }
    }
    let path = controller.ok_or("--controller FILE is required")?;
    opts.controller = std::fs::read(&path).map_err(|e| format!("--controller {path}: {e}"))?;
    opts.parent = parent.ok_or("--parent ADDR is required")?;
    if !opts.parent.ip().is_loopback() {
        return Err(format!("--parent {}: SIL runs on the loopback interface", opts.parent));
    }
    Ok(opts)
}
