//! The path as the configuration states it: every waypoint checked with errors naming the
//! field as written (`waypoints[3].depth`), then handed to `frsmc-law`'s guidance, which builds
//! the legs (their azimuth, length, depth profile and rpm: `frsmc_law::guidance::path`, with
//! the errors of the path-tangential frame, Fossen 2021 eqs. 12.54-12.55, and the switching
//! rules, eq. 12.52) in its fixed-size table of at most [`MAX_WAYPOINTS`] waypoints.

use frsmc_law::guidance::{GuidanceError, Waypoint};
pub use frsmc_law::guidance::{Leg, TrackErrors, MAX_WAYPOINTS};

use super::config::GuidanceConfig;
use crate::error::{Error, Result};

/// Checks the waypoints of `cfg` (each depth against `max_depth`, the vehicle's rated depth)
/// and returns them as the runtime takes them, each with its leg's rpm.
pub(crate) fn waypoints(cfg: &GuidanceConfig, max_depth: Option<f64>) -> Result<Vec<Waypoint>> {
    let wps = &cfg.waypoints;
    if wps.len() < 2 {
        return Err(Error::shape("waypoints", "at least two waypoints", format!("{} waypoints", wps.len())));
    }
    if wps.len() > MAX_WAYPOINTS {
        return Err(Error::shape(
            "waypoints",
            format!(
                "at most {MAX_WAYPOINTS} waypoints (the vehicle's guidance holds its legs in a table of that size)"
            ),
            format!("{} waypoints", wps.len()),
        ));
    }
    for (i, w) in wps.iter().enumerate() {
        for (name, v) in [("north", w.north), ("east", w.east), ("depth", w.depth)] {
            if !v.is_finite() {
                return Err(Error::invalid(format!("waypoints[{i}].{name}"), v, "must be a finite number"));
            }
        }
        if w.depth < 0.0 {
            return Err(Error::invalid(format!("waypoints[{i}].depth"), w.depth, "must be >= 0 (m, down)"));
        }
        if let Some(max) = max_depth {
            if w.depth > max {
                return Err(Error::invalid(
                    format!("waypoints[{i}].depth"),
                    w.depth,
                    &format!("is deeper than the vehicle may go (guidance.max_depth = {max} m)"),
                ));
            }
        }
        if let Some(rpm) = w.rpm {
            if !(rpm.is_finite() && rpm > 0.0) {
                return Err(Error::invalid(format!("waypoints[{i}].rpm"), rpm, "must be a finite number > 0"));
            }
        }
    }
    Ok(wps
        .iter()
        .map(|w| Waypoint { north: w.north, east: w.east, depth: w.depth, rpm: w.rpm.unwrap_or(cfg.rpm) })
        .collect())
}

/// The runtime's refusal as the configuration names it. After [`waypoints`] and the
/// settings' checks only a leg too short reaches here; the rest are named all the same.
pub(crate) fn config_error(e: GuidanceError, cfg: &GuidanceConfig, radius: f64) -> Error {
    match e {
        GuidanceError::LegTooShort { index, length } => {
            let k = index.saturating_sub(1);
            let (Some(a), Some(b)) = (cfg.waypoints.get(k), cfg.waypoints.get(index)) else {
                return Error::invalid("waypoints", index, "names a leg the mission does not have");
            };
            let value = format!("({}, {}, {})", b.north, b.east, b.depth);
            if length == 0.0 {
                let what = if b.depth == a.depth { "equals" } else { "lies straight below or above" };
                Error::invalid(
                    format!("waypoints[{index}]"),
                    value,
                    &format!("{what} waypoints[{k}]: a leg needs a horizontal length"),
                )
            } else {
                Error::invalid(
                    format!("waypoints[{index}]"),
                    value,
                    &format!(
                        "is {length} m from waypoints[{k}], not more than guidance.acceptance_radius = {radius} m: the \
                         leg would end where it starts"
                    ),
                )
            }
        }
        GuidanceError::WaypointCount { count } => {
            Error::shape("waypoints", format!("between 2 and {MAX_WAYPOINTS} waypoints"), format!("{count} waypoints"))
        }
        GuidanceError::Waypoint { index, field, value } => {
            Error::invalid(format!("waypoints[{index}].{}", field.name()), value, "is out of range")
        }
        GuidanceError::Setting { field, value } => {
            Error::invalid(format!("guidance.{}", field.name()), value, "is out of range")
        }
    }
}
