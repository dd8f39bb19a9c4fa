//! The simulator's side of SIL: the core's [`Link`] to a controller process over UDP
//! ([`UdpLink`], which spawns the process and ends it), and to the controller in this process
//! ([`InProcess`], the same adapter without sockets).

use std::ffi::OsString;
use std::io::Read;
use std::net::UdpSocket;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use frsmc_core::model::link::{Link, LinkAnswer, LinkSample};
use frsmc_law::Signals;

use crate::adapter::Adapter;
use crate::packet::{self, Answer, Packet, Sample, MAX_PACKET, MAX_VALUES};

/// How often a wait for the controller looks at its process.
const WAKE: Duration = Duration::from_millis(20);

fn answer_of(a: &Answer) -> LinkAnswer {
    let [u, u_command, u_nominal, u_switch, sigma, k, z] = a.values;
    LinkAnswer {
        signals: Signals { y: 0.0, sigma, u, u_nominal, u_switch, k, limited: a.limited, u_command },
        z,
        status: a.status,
    }
}

/// The controller stepped in this process: the seam's own check (a SIL run over it equals
/// the in-process run) without a socket.
pub struct InProcess(Adapter);

impl InProcess {
    /// # Errors
    /// The controller file's reason.
    pub fn new(controller: &[u8]) -> Result<Self, String> {
        Adapter::load(controller).map(InProcess)
    }
}

fn sample_of(s: &LinkSample<'_>) -> Result<Sample, String> {
    let n = s.measurements.len();
    if n > MAX_VALUES {
        return Err(format!("{n} measurements, more than a packet's {MAX_VALUES}"));
    }
    let mut values = [0.0; MAX_VALUES];
    values[..n].copy_from_slice(s.measurements);
    let channel = u8::try_from(s.channel).map_err(|_| format!("channel {} beyond a packet's 255", s.channel))?;
    if s.arrived.len() != n {
        return Err(format!("{n} measurements with {} arrived flags", s.arrived.len()));
    }
    let mut arrived = [false; MAX_VALUES];
    arrived[..n].copy_from_slice(s.arrived);
    Ok(Sample { channel, seq: s.seq, t: s.t, reference: s.reference, speed: s.speed, fin: s.fin, n, values, arrived })
}

impl Link for InProcess {
    fn exchange(&mut self, s: &LinkSample<'_>) -> Result<LinkAnswer, String> {
        Ok(answer_of(&self.0.step(&sample_of(s)?)))
    }
}

/// The controller process over UDP on the loopback: spawned by [`UdpLink::spawn`], stopped
/// (a stop packet, then killed if it lingers) when the link is dropped.
pub struct UdpLink {
    sock: UdpSocket,
    child: Child,
    /// The longest wait for one answer.
    timeout: Duration,
    file: PathBuf,
    out: [u8; MAX_PACKET],
    buf: [u8; MAX_PACKET],
}

impl UdpLink {
    /// Spawns `command` (the controller process: `frsmc-sil-controller`, or any program
    /// speaking the packets) with `--controller FILE --parent ADDR` appended, the controller
    /// file written to a temporary file, and waits up to `startup` for its hello.
    ///
    /// # Errors
    /// Why the controller did not start: the command, its exit and its stderr.
    pub fn spawn(
        command: &[OsString],
        controller: &[u8],
        timeout: Duration,
        startup: Duration,
    ) -> Result<Self, String> {
        let (program, args) = command.split_first().ok_or("the controller command is empty")?;
        let sock = UdpSocket::bind(("127.0.0.1", 0)).map_err(|e| format!("bind 127.0.0.1: {e}"))?;
        let addr = sock.local_addr().map_err(|e| e.to_string())?;
        let file = std::env::temp_dir().join(format!("frsmc-sil-{}-{}.frsmc", std::process::id(), addr.port()));
        std::fs::write(&file, controller).map_err(|e| format!("write {}: {e}", file.display()))?;
        let child = Command::new(program)
            .args(args)
            .arg("--controller")
            .arg(&file)
            .arg("--parent")
            .arg(addr.to_string())
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn();
        let child = match child {
            Ok(c) => c,
            Err(e) => {
                std::fs::remove_file(&file).ok();
                return Err(format!("cannot start the controller {}: {e}", program.to_string_lossy()));
            }
        };
        let mut link = UdpLink { sock, child, timeout, file, out: [0; MAX_PACKET], buf: [0; MAX_PACKET] };
        link.sock.set_read_timeout(Some(WAKE)).map_err(|e| e.to_string())?;
        let start = Instant::now();
        loop {
            match link.sock.recv_from(&mut link.buf) {
                Ok((len, from)) => {
                    if let Some(v) = packet::foreign_hello(&link.buf[..len]) {
                        return Err(format!(
                            "the controller speaks SIL packet layout version {v}; this simulator speaks {}",
                            packet::VERSION
                        ));
                    }
                    if let Ok(Packet::Hello { .. }) = packet::read(&link.buf[..len]) {
                        link.sock.connect(from).map_err(|e| format!("connect to the controller at {from}: {e}"))?;
                        return Ok(link);
                    }
                }
                Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {}
                Err(e) => return Err(format!("waiting for the controller's hello: {e}")),
            }
            if let Some(why) = link.exited() {
                return Err(format!("the controller exited before it said hello: {why}"));
            }
            if start.elapsed() >= startup {
                return Err(format!("the controller did not say hello within {} s", startup.as_secs_f64()));
            }
        }
    }

    /// Its exit status and stderr, once it has exited.
    fn exited(&mut self) -> Option<String> {
        let status = self.child.try_wait().ok().flatten()?;
        let mut err = String::new();
        if let Some(e) = self.child.stderr.as_mut() {
            e.read_to_string(&mut err).ok();
        }
        let err = err.trim();
        Some(if err.is_empty() { format!("{status}") } else { format!("{status}: {err}") })
    }
}

impl Link for UdpLink {
    fn exchange(&mut self, s: &LinkSample<'_>) -> Result<LinkAnswer, String> {
        let sample = sample_of(s)?;
        let n = packet::write_sample(
            &mut self.out,
            sample.channel,
            s.seq,
            s.t,
            s.reference,
            s.speed,
            s.fin,
            s.measurements,
            &sample.arrived[..sample.n],
        );
        let start = Instant::now();
        let gone = |link: &mut Self| {
            // a refused send or read is a closed port: give the process a moment to be reaped
            let until = Instant::now() + Duration::from_millis(500);
            loop {
                if let Some(why) = link.exited() {
                    return format!("the controller process exited ({why})");
                }
                if Instant::now() >= until {
                    return "the controller is not listening (its port is closed)".into();
                }
                std::thread::sleep(WAKE);
            }
        };
        if self.sock.send(&self.out[..n]).is_err() {
            return Err(gone(self));
        }
        loop {
            match self.sock.recv(&mut self.buf) {
                Ok(len) => match packet::read(&self.buf[..len]) {
                    Ok(Packet::Answer(a)) if a.seq == s.seq && a.channel == sample.channel => return Ok(answer_of(&a)),
                    // a late answer to an earlier sample, or noise: not this sample's
                    Ok(_) | Err(_) => {}
                },
                Err(e) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => {}
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => return Err(gone(self)),
                Err(e) => return Err(format!("recv: {e}")),
            }
            if let Some(why) = self.exited() {
                return Err(format!("the controller process exited ({why})"));
            }
            if start.elapsed() >= self.timeout {
                return Err(format!("the controller did not answer within {} s", self.timeout.as_secs_f64()));
            }
        }
    }
}

impl Drop for UdpLink {
    fn drop(&mut self) {
        let n = packet::write_control(&mut self.out, None);
        self.sock.send(&self.out[..n]).ok();
        let until = Instant::now() + Duration::from_secs(1);
        while self.child.try_wait().ok().flatten().is_none() {
            if Instant::now() >= until {
                self.child.kill().ok();
                self.child.wait().ok();
                break;
            }
            std::thread::sleep(WAKE);
        }
        std::fs::remove_file(&self.file).ok();
    }
}
