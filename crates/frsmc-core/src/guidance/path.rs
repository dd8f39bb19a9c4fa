//! The path: straight legs between waypoints, each with its azimuth, its horizontal length,
//! its depth profile and its propeller command, derived once when the mission is built.
//!
//! The errors are those of the path-tangential frame of Fossen (2021), ch. 12, "path
//! following for straight-line paths": the leg's azimuth pi_p = atan2(e_k+1 - e_k, n_k+1 -
//! n_k) (eq. 12.54), and rotating the position relative to the leg's start by it gives the
//! along-track distance x_e and the cross-track error y_e (eq. 12.55, positive to starboard of
//! the leg, as in the book). The switching rules: the circle of acceptance (eq. 12.52), or
//! MSS's `ALOSpsi.m` criterion `d - x_e < R_switch` (the normal plane; no book equation).
//!
//! Equation numbers: MSS's headers (`ALOSpsi.m`, `ILOSpsi.m`, `LOSchi.m`, `crosstrackWpt.m`)
//! cite papers, not the book's equations; the chapter-12 numbers here are those of NTNU's
//! TTK4190 course code written against Fossen (2021), to be checked against the book.

use super::config::{GuidanceConfig, SwitchRule};
use crate::error::{Error, Result};

/// One straight leg from waypoint k to waypoint k + 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    /// Start (north, east) (m).
    pub start: [f64; 2],
    /// End (north, east) (m).
    pub end: [f64; 2],
    /// Azimuth pi_p of the leg from north (rad).
    pub azimuth: f64,
    /// cos and sin of the azimuth, computed once.
    pub cos: f64,
    /// See `cos`.
    pub sin: f64,
    /// Horizontal length (m).
    pub length: f64,
    /// Depth at the start and at the end (m, down).
    pub depth: [f64; 2],
    /// Propeller command (rpm).
    pub rpm: f64,
}

/// Where the vehicle is relative to a leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackErrors {
    /// Along-track distance from the leg's start (m).
    pub along: f64,
    /// Cross-track error (m), positive to starboard of the leg.
    pub cross: f64,
    /// Vertical error: depth below the leg's depth profile at `along` (m).
    pub vertical: f64,
}

impl Leg {
    /// The along- and cross-track errors of (north, east, depth): the position relative to
    /// the leg's start rotated into the path-tangential frame, R(pi_p)^T (p - p_k) (Fossen
    /// 2021, eq. 12.55 for y_e; x_e its first row, as MSS's `ALOSpsi.m`).
    #[inline]
    #[must_use]
    pub fn errors(&self, north: f64, east: f64, depth: f64) -> TrackErrors {
        let (dn, de) = (north - self.start[0], east - self.start[1]);
        let along = dn * self.cos + de * self.sin;
        let cross = -dn * self.sin + de * self.cos;
        TrackErrors { along, cross, vertical: depth - self.depth_at(along) }
    }

    /// The leg's depth profile at along-track distance `along`: linear from the start's depth
    /// to the end's, held beyond either end.
    #[inline]
    #[must_use]
    pub fn depth_at(&self, along: f64) -> f64 {
        let s = (along / self.length).clamp(0.0, 1.0);
        self.depth[0] + s * (self.depth[1] - self.depth[0])
    }

    /// Whether the leg is done at (north, east) with along-track distance `along`: inside the
    /// circle of acceptance, (n_k+1 - n)^2 + (e_k+1 - e)^2 <= R^2 (Fossen 2021, eq. 12.52), or
    /// past the normal plane, length - x_e <= R (MSS `ALOSpsi.m`).
    #[inline]
    #[must_use]
    pub fn reached(&self, rule: SwitchRule, radius: f64, north: f64, east: f64, along: f64) -> bool {
        match rule {
            SwitchRule::Circle => {
                let (dn, de) = (self.end[0] - north, self.end[1] - east);
                dn * dn + de * de <= radius * radius
            }
            SwitchRule::NormalPlane => self.length - along <= radius,
        }
    }
}

/// Builds the legs of a mission, checking every waypoint. `radius` is the checked acceptance
/// radius: a leg must be longer (the switching criterion of MSS's `ALOSpsi.m`, otherwise a leg
/// is over before it starts).
pub(crate) fn legs(cfg: &GuidanceConfig, radius: f64, max_depth: Option<f64>) -> Result<Vec<Leg>> {
    let wps = &cfg.waypoints;
    if wps.len() < 2 {
        return Err(Error::shape("waypoints", "at least two waypoints", format!("{} waypoints", wps.len())));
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
    let mut out = Vec::new();
    out.try_reserve_exact(wps.len() - 1)
        .map_err(|_| Error::shape("waypoints", "a number of waypoints that fits in memory", wps.len().to_string()))?;
    for (k, pair) in wps.windows(2).enumerate() {
        let (a, b) = (pair[0], pair[1]);
        let (dn, de) = (b.north - a.north, b.east - a.east);
        let length = dn.hypot(de);
        if length == 0.0 {
            let what = if b.depth == a.depth { "equals" } else { "lies straight below or above" };
            return Err(Error::invalid(
                format!("waypoints[{}]", k + 1),
                format!("({}, {}, {})", b.north, b.east, b.depth),
                &format!("{what} waypoints[{k}]: a leg needs a horizontal length"),
            ));
        }
        if length <= radius {
            return Err(Error::invalid(
                format!("waypoints[{}]", k + 1),
                format!("({}, {}, {})", b.north, b.east, b.depth),
                &format!(
                    "is {length} m from waypoints[{k}], not more than guidance.acceptance_radius = {radius} m: the leg \
                     would end where it starts"
                ),
            ));
        }
        let azimuth = de.atan2(dn);
        out.push(Leg {
            start: [a.north, a.east],
            end: [b.north, b.east],
            azimuth,
            cos: dn / length,
            sin: de / length,
            length,
            depth: [a.depth, b.depth],
            rpm: a.rpm.unwrap_or(cfg.rpm),
        });
    }
    Ok(out)
}
