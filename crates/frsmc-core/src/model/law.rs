//! The law kinds of a channel: the one place to add one. An FRSMC law (continuous, held or
//! digital, [`FrsmcLaw`]) or a baseline autopilot ([`BaselineAutopilot`]: Fossen's depth PID or
//! heading SMC), or the zigzag manoeuvre's relay on the heading ([`ZigzagLaw`]). Each kind has a validated form ([`Law`]) and a per-run state
//! ([`LawState`], which borrows its law, so that a law and a state of different kinds
//! cannot meet); the channel (`model/channel.rs`) dispatches on it at the sample, the grid
//! point and the RK4 stages. A new kind adds a variant to both and its arms there.

use crate::model::baseline::{BaselineAutopilot, BaselineRun};
use crate::model::frsmc_law::{FrsmcLaw, FrsmcState};
use crate::model::link::LinkedLaw;
use crate::model::zigzag::{ZigzagLaw, ZigzagRun};

/// A channel's validated law.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub(crate) enum Law<const NC: usize> {
    Frsmc(FrsmcLaw<NC>),
    Baseline(BaselineAutopilot),
    Zigzag(ZigzagLaw),
    /// SIL: an FRSMC law whose samples come from a controller over a link (`model/link.rs`).
    Linked(LinkedLaw<NC>),
}

/// A law's state during a run, with the law it belongs to.
#[derive(Debug, Clone, Copy)]
pub(crate) enum LawState<'m, const NC: usize> {
    Frsmc(&'m FrsmcLaw<NC>, FrsmcState),
    Baseline(&'m BaselineAutopilot, BaselineRun),
    Zigzag(&'m ZigzagLaw, ZigzagRun),
    Linked(&'m FrsmcLaw<NC>, FrsmcState, &'m LinkedLaw<NC>),
}

impl<const NC: usize> Law<NC> {
    /// The state at the start of a run.
    pub(crate) fn start(&self) -> LawState<'_, NC> {
        match self {
            Law::Frsmc(l) => LawState::Frsmc(l, l.start()),
            Law::Baseline(b) => LawState::Baseline(b, b.start()),
            Law::Zigzag(z) => LawState::Zigzag(z, z.start()),
            Law::Linked(k) => LawState::Linked(&k.law, k.law.start(), k),
        }
    }
}

impl<const NC: usize> LawState<'_, NC> {
    /// The law's own signals recorded beside the channel's (`law_signals`): the baseline
    /// depth autopilot's filtered demand and pitch command `(z_d, theta_d)`, the heading
    /// autopilot's reference `(psi_d, r_d)`; zeros for the other kinds.
    pub(crate) fn internals(&self) -> [f64; 2] {
        match self {
            LawState::Baseline(b, run) => b.internals(run),
            LawState::Frsmc(..) | LawState::Zigzag(..) | LawState::Linked(..) => [0.0; 2],
        }
    }

    /// Whether the last grid point switched a relay law (the zigzag's rudder).
    #[inline(always)]
    pub(crate) fn switched(&self) -> bool {
        matches!(self, LawState::Zigzag(_, run) if run.switched)
    }
}
