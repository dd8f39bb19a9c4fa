//! Software-in-the-loop (issue 23, docs/deploy.md): the vehicle in the simulator, the
//! controller in a separate process around `frsmc-law`, one UDP packet each way per channel
//! and sample on the loopback interface.
//!
//! - [`packet`]: the layout of the packets (little-endian), encoded and decoded here only.
//! - [`adapter`]: the controller file's runtime as the controller process steps it (the one
//!   place that knows the law crate's controller API).
//! - [`serve`]: the controller process's loop, bounded (a stop packet, an idle timeout, the
//!   parent's death).
//! - [`link`]: the simulator's side, the core's `Link` over UDP to a spawned controller, and
//!   the in-process controller behind the same trait.
//! - [`run`]: a SIL run of a configuration, and its comparison with the in-process run.
//! - [`replay`]: a recorded run's samples stepped through a controller file, its commands
//!   compared with the recorded ones.

pub mod adapter;
pub mod link;
pub mod packet;
pub mod replay;
pub mod run;
pub mod serve;

pub use link::{InProcess, UdpLink};
pub use run::{run, SilOptions, SilOutput};
