//! The path: straight legs between waypoints, each with its azimuth, its horizontal length,
//! its depth profile and its propeller command, derived once when the guidance is built and
//! held in a fixed-size table of at most [`MAX_LEGS`] legs (no heap).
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

use super::{GuidanceError, WaypointField};
use crate::math::Elementary;

/// The most waypoints a mission may have: a survey of 63 lawnmower lines (two waypoints a
/// line, 126 and a start), with the legs' table 127 x 88 bytes = 11 kB of the vehicle's memory.
pub const MAX_WAYPOINTS: usize = 128;

/// The most legs: one fewer than the waypoints.
pub const MAX_LEGS: usize = MAX_WAYPOINTS - 1;

/// One waypoint in NED (m), with the propeller command of the leg that starts there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// North (m).
    pub north: f64,
    /// East (m).
    pub east: f64,
    /// Depth (m, down, >= 0).
    pub depth: f64,
    /// Propeller command (rpm, > 0) of the leg from here to the next waypoint.
    pub rpm: f64,
}

/// When the active leg ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "snake_case"))]
pub enum SwitchRule {
    /// Inside the circle of acceptance (radius `acceptance_radius`) of the next waypoint. A
    /// vehicle that turns wider than the circle misses it and circles back.
    Circle,
    /// Past the plane normal to the leg at `acceptance_radius` before the next waypoint: the
    /// along-track distance still to go is below the radius (MSS `ALOSpsi.m`'s criterion). It
    /// cannot be missed.
    #[default]
    NormalPlane,
}

/// One straight leg from waypoint k to waypoint k + 1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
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
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackErrors {
    /// Along-track distance from the leg's start (m).
    pub along: f64,
    /// Cross-track error (m), positive to starboard of the leg.
    pub cross: f64,
    /// Vertical error: depth below the leg's depth profile at `along` (m).
    pub vertical: f64,
}

impl Leg {
    const ZERO: Leg = Leg {
        start: [0.0; 2],
        end: [0.0; 2],
        azimuth: 0.0,
        cos: 1.0,
        sin: 0.0,
        length: 1.0,
        depth: [0.0; 2],
        rpm: 0.0,
    };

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

/// The legs of a mission, in a fixed-size table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Path {
    legs: [Leg; MAX_LEGS],
    len: usize,
}

impl Path {
    /// Checks the waypoints and builds the legs between them. `radius` is the acceptance
    /// radius: a leg must be longer (the switching criterion of MSS's `ALOSpsi.m`, otherwise
    /// a leg is over before it starts).
    ///
    /// # Errors
    /// [`GuidanceError::WaypointCount`] outside 2..=[`MAX_WAYPOINTS`];
    /// [`GuidanceError::Waypoint`] for a coordinate that is not finite, a negative depth or
    /// an rpm not finite and > 0 (in the waypoints' order, north, east, depth, rpm);
    /// [`GuidanceError::LegTooShort`] for a waypoint not more than `radius` from the one
    /// before, horizontally.
    pub fn new<E: Elementary>(waypoints: &[Waypoint], radius: f64) -> Result<Path, GuidanceError> {
        let count = waypoints.len();
        if !(2..=MAX_WAYPOINTS).contains(&count) {
            return Err(GuidanceError::WaypointCount { count });
        }
        for (index, w) in waypoints.iter().enumerate() {
            for (field, value) in
                [(WaypointField::North, w.north), (WaypointField::East, w.east), (WaypointField::Depth, w.depth)]
            {
                if !value.is_finite() {
                    return Err(GuidanceError::Waypoint { index, field, value });
                }
            }
            if w.depth < 0.0 {
                return Err(GuidanceError::Waypoint { index, field: WaypointField::Depth, value: w.depth });
            }
            if !(w.rpm.is_finite() && w.rpm > 0.0) {
                return Err(GuidanceError::Waypoint { index, field: WaypointField::Rpm, value: w.rpm });
            }
        }
        let mut path = Path { legs: [Leg::ZERO; MAX_LEGS], len: 0 };
        for (k, (a, b)) in waypoints.iter().zip(waypoints.iter().skip(1)).enumerate() {
            let (dn, de) = (b.north - a.north, b.east - a.east);
            let length = E::hypot(dn, de);
            if length == 0.0 || length <= radius {
                return Err(GuidanceError::LegTooShort { index: k + 1, length });
            }
            let Some(slot) = path.legs.get_mut(k) else {
                return Err(GuidanceError::WaypointCount { count });
            };
            *slot = Leg {
                start: [a.north, a.east],
                end: [b.north, b.east],
                azimuth: E::atan2(de, dn),
                cos: dn / length,
                sin: de / length,
                length,
                depth: [a.depth, b.depth],
                rpm: a.rpm,
            };
            path.len = k + 1;
        }
        Ok(path)
    }

    /// The legs.
    #[inline]
    #[must_use]
    pub fn legs(&self) -> &[Leg] {
        self.legs.get(..self.len).unwrap_or(&[])
    }

    /// Leg `k` (`k` below [`Path::len`]; the table's last entry past it).
    #[inline]
    #[must_use]
    pub fn leg(&self, k: usize) -> &Leg {
        &self.legs[k.min(MAX_LEGS - 1)]
    }

    /// The number of legs (>= 1).
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Never: a path has at least one leg.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}
