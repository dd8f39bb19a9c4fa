//! The 17-state NPS AUV II of Healey & Lienard (1993, the paper's reference [5]): the 6-DOF
//! equations in prime-scaled hydrodynamic derivatives,
//! `M nu' = tau_control + tau_hydrodynamic + tau_crossflow + tau_hydrostatic`, with a constant
//! ocean current, plus one first-order lag for the rudder, the stern plane, the two bow planes
//! and the propeller. Term by term it is the model of Fossen's MSS
//! (`CRAFT/AUV/models/npsauv.m`, rev. 2025-06-05), quirks included, because that is the public
//! model users compare against; each quirk is marked where it is reproduced (Q1..Q8, numbered
//! as in docs/vehicles.md).
//!
//! frsmc's state order puts position and attitude first, as for the REMUS 100: `x y z phi theta
//! psi u v w p q r delta_r delta_s delta_bp delta_bs n`; the reference's is `u v w p q r x y z
//! phi theta psi ...` with the same names.

// frsmc-law's elementary functions, as the REMUS 100's (remus100.rs).
use frsmc_law::elementary::{cos, sin_cos, F64x4};
use nalgebra::{Matrix6, SVector, Vector6};
use serde::{Deserialize, Serialize};

use super::traits::{Roles, Vehicle};
use crate::dynamics::Dynamics;
use crate::error::{finite, non_negative, Error, Result};

/// Number of states.
pub const STATES: usize = 17;
/// Number of commands.
pub const COMMANDS: usize = 5;

/// State names, in frsmc's order (the reference's names).
pub const STATE_NAMES: [&str; STATES] = [
    "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "delta_r", "delta_s", "delta_bp", "delta_bs",
    "n",
];
/// Command names, in order.
pub const COMMAND_NAMES: [&str; COMMANDS] = ["delta_r_c", "delta_s_c", "delta_bp_c", "delta_bs_c", "n_c"];

/// Where each frsmc state sits in the reference's state vector (`REFERENCE_ORDER[i]` is the
/// reference's index of frsmc's state `i`).
pub const REFERENCE_ORDER: [usize; STATES] = [6, 7, 8, 9, 10, 11, 0, 1, 2, 3, 4, 5, 12, 13, 14, 15, 16];

/// Fin travel (rad): 20 deg for all four planes.
pub const FIN_MAX: f64 = 20.0 * std::f64::consts::PI / 180.0;
/// Propeller speed limit (rpm).
pub const RPM_MAX: f64 = 1500.0;
/// The one actuator time constant of all five actuators (s).
pub const T_ACTUATOR: f64 = 0.1;

/// The vehicle's parameters: only the ocean current (the hull's numbers are the published ones).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NpsAuv2Config {
    /// Speed of the constant ocean current `Vc` (m/s), >= 0.
    pub current_speed: f64,
    /// Direction the current flows to, `betaVc` (rad, NED).
    pub current_direction: f64,
}

// Vehicle data (Healey & Lienard 1993 as in the reference).
const L: f64 = 5.3;
const G: f64 = 9.81;
const Z_G: f64 = 0.061;
const W: f64 = 53400.0;
const RHO: f64 = 1025.0;
const MASS: f64 = W / G;
const I_X: f64 = 2038.0;
const I_Y: f64 = 13587.0;
const I_Z: f64 = 13587.0;
const I_XY: f64 = -13.58;
const I_YZ: f64 = -13.58;
const I_XZ: f64 = -13.58;
const CD_Y: f64 = 0.5;
const CD_Z: f64 = 0.6;
const HX: f64 = 0.53;
const BX: f64 = 0.53;
const CD0: f64 = 0.00385;
const EPS_PROP: f64 = 1e-10;
const EPS_DRAG: f64 = 1e-6;
/// Cross-flow strips: `xL = -L/2 : L/10 : L/2`, both ends included (Q5).
const STRIPS: usize = 11;

// Non-dimensional hydrodynamic derivatives (prime system).
const XPP: f64 = 7.0e-3;
const XQQ: f64 = -1.5e-2;
const XRR: f64 = 4.0e-3;
const XPR: f64 = 7.5e-4;
const XUDOT: f64 = -7.6e-3;
const XWQ: f64 = -2.0e-1;
const XVP: f64 = -3.0e-3;
const XVR: f64 = 2.0e-2;
const XQDS: f64 = 2.5e-2;
const XQDB2: f64 = -1.3e-3;
const XRDR: f64 = -1.0e-3;
const XVV: f64 = 5.3e-2;
const XWW: f64 = 1.7e-1;
const XVDR: f64 = 1.7e-3;
const XWDS: f64 = 4.6e-2;
const XWDB2: f64 = 0.5e-2;
const XDSDS: f64 = -1.0e-2;
const XDRDR: f64 = -1.0e-2;
const XQDSN: f64 = 2.0e-3;
const XWDSN: f64 = 3.5e-3;
const XDSDSN: f64 = -1.6e-3;

const YPDOT: f64 = 1.2e-4;
const YRDOT: f64 = 1.2e-3;
const YPQ: f64 = 4.0e-3;
const YQR: f64 = -6.5e-3;
const YVDOT: f64 = -5.5e-2;
const YP: f64 = 3.0e-3;
const YR: f64 = 3.0e-2;
const YVQ: f64 = 2.4e-2;
const YWP: f64 = 2.3e-1;
const YWR: f64 = -1.9e-2;
const YV: f64 = -1.0e-1;
const YVW: f64 = 6.8e-2;
const YDR: f64 = 2.7e-2;

const ZQDOT: f64 = -6.8e-3;
const ZPP: f64 = 1.3e-4;
const ZPR: f64 = 6.7e-3;
const ZRR: f64 = -7.4e-3;
const ZWDOT: f64 = -2.4e-1;
const ZQ: f64 = -1.4e-1;
const ZVP: f64 = -4.8e-2;
const ZVR: f64 = 4.5e-2;
const ZW: f64 = -3.0e-1;
const ZVV: f64 = -6.8e-2;
const ZDS: f64 = -7.3e-2;
const ZDB2: f64 = -1.3e-2;
const ZQN: f64 = -2.9e-3;
const ZWN: f64 = -5.1e-3;
const ZDSN: f64 = -1.0e-2;

const KPDOT: f64 = -1.0e-3;
const KRDOT: f64 = -3.4e-5;
const KPQ: f64 = -6.9e-5;
const KQR: f64 = 1.7e-2;
const KVDOT: f64 = 1.2e-4;
const KP: f64 = -1.1e-2;
const KR: f64 = -8.4e-4;
const KVQ: f64 = -5.1e-3;
const KWP: f64 = -1.3e-4;
const KWR: f64 = 1.4e-2;
const KV: f64 = 3.1e-3;
const KVW: f64 = -1.9e-1;
const KPN: f64 = -5.7e-4;
// Kdb2 = Kprop = 0 in the reference: their terms vanish and are left out.

const MQDOT: f64 = -1.7e-2;
const MPP: f64 = 5.3e-5;
const MPR: f64 = 5.0e-3;
const MRR: f64 = 2.9e-3;
const MWDOT: f64 = -6.8e-3;
const MUQ: f64 = -6.8e-2;
const MVP: f64 = 1.2e-3;
const MVR: f64 = 1.7e-2;
const MUW: f64 = 1.0e-1;
const MVV: f64 = -2.6e-2;
const MDS: f64 = -4.1e-2;
const MDB2: f64 = 3.5e-3;
const MQN: f64 = -1.6e-3;
const MWN: f64 = -2.9e-3;
const MDSN: f64 = -5.2e-3;

const NPDOT: f64 = -3.4e-5;
const NRDOT: f64 = -3.4e-3;
const NPQ: f64 = -2.1e-2;
const NQR: f64 = 2.7e-3;
const NVDOT: f64 = 1.2e-3;
const NP: f64 = -8.4e-4;
const NR: f64 = -1.6e-2;
const NVQ: f64 = -1.0e-2;
const NWP: f64 = -1.7e-2;
const NWR: f64 = 7.4e-3;
const NV: f64 = -7.4e-3;
const NVW: f64 = -2.7e-2;
const NDR: f64 = -1.3e-2;
// Nprop = 0 in the reference.

/// A validated NPS AUV II.
#[derive(Debug, Clone, PartialEq)]
pub struct NpsAuv2 {
    cfg: NpsAuv2Config,
    m_total: Matrix6<f64>,
    /// `M^-1` from its Cholesky factor, once: `M` is constant (Q8).
    m_inv: Matrix6<f64>,
    r2: f64,
    r3: f64,
    r4: f64,
    r5: f64,
    /// Non-dimensional mass `m = mass / r3`.
    m_nd: f64,
    strip_x: [f64; STRIPS],
    current_n: f64,
    current_e: f64,
}

/// The reference's `sign`: 0 at 0 (unlike `f64::signum`).
#[inline(always)]
fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        v
    }
}

/// The reference's `sat`: `min(max(v, -max), max)`.
#[inline(always)]
fn sat(v: f64, max: f64) -> f64 {
    v.max(-max).min(max)
}

/// The thrust-model constant `Ct1 = 0.008 L^2 / 2`.
const CT1: f64 = 0.008 * L * L / 2.0;

impl NpsAuv2 {
    /// Validates `cfg`; errors name the field as `vehicle.<field>`.
    pub fn new(cfg: &NpsAuv2Config) -> Result<Self> {
        Self::with_prefix(cfg, "vehicle")
    }

    /// As [`NpsAuv2::new`], errors naming `prefix.<field>` (`<field>` for an empty prefix).
    pub fn with_prefix(cfg: &NpsAuv2Config, prefix: &str) -> Result<Self> {
        let name = |f: &str| if prefix.is_empty() { f.to_string() } else { format!("{prefix}.{f}") };
        non_negative(&name("current_speed"), cfg.current_speed)?;
        finite(&name("current_direction"), cfg.current_direction)?;
        // Q4: prime scaling (Fossen, appendix D.2).
        let r2 = 0.5 * RHO * L.powi(2);
        let r3 = 0.5 * RHO * L.powi(3);
        let r4 = 0.5 * RHO * L.powi(4);
        let r5 = 0.5 * RHO * L.powi(5);
        // Rigid-body mass matrix about the CO with r_bg = [0, 0, zG]: m S(r_bg) in the coupling
        // blocks, the inertia with all products -13.58 (Fossen, eq. 3.44).
        let mz = MASS * Z_G;
        #[rustfmt::skip]
        let m_rb = Matrix6::new(
            MASS, 0.0, 0.0, 0.0, mz, 0.0,
            0.0, MASS, 0.0, -mz, 0.0, 0.0,
            0.0, 0.0, MASS, 0.0, 0.0, 0.0,
            0.0, -mz, 0.0, I_X, -I_XY, -I_XZ,
            mz, 0.0, 0.0, -I_XY, I_Y, -I_YZ,
            0.0, 0.0, 0.0, -I_XZ, -I_YZ, I_Z,
        );
        // Q4: MA = r3 Tinv (-derivatives) Tinv, Tinv = diag(1, 1, 1, L, L, L).
        #[rustfmt::skip]
        let ma_nd = Matrix6::new(
            XUDOT, 0.0, 0.0, 0.0, 0.0, 0.0,
            0.0, YVDOT, 0.0, YPDOT, 0.0, YRDOT,
            0.0, 0.0, ZWDOT, 0.0, ZQDOT, 0.0,
            0.0, KVDOT, 0.0, KPDOT, 0.0, KRDOT,
            0.0, 0.0, MWDOT, 0.0, MQDOT, 0.0,
            0.0, NVDOT, 0.0, NPDOT, 0.0, NRDOT,
        );
        let t_inv = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, L, L, L));
        let m_a = (t_inv * (-ma_nd) * t_inv) * r3;
        let m_total = m_rb + m_a;
        let m_inv = m_total
            .cholesky()
            .map(|c| c.inverse())
            .ok_or_else(|| Error::invalid(name("mass"), MASS, "gives a mass matrix that is not positive definite"))?;
        let dx = L / 10.0;
        let strip_x = std::array::from_fn(|i| -L / 2.0 + dx * i as f64);
        let (s, c) = sin_cos(cfg.current_direction);
        Ok(NpsAuv2 {
            m_total,
            m_inv,
            r2,
            r3,
            r4,
            r5,
            m_nd: MASS / r3,
            strip_x,
            current_n: cfg.current_speed * c,
            current_e: cfg.current_speed * s,
            cfg: cfg.clone(),
        })
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &NpsAuv2Config {
        &self.cfg
    }

    /// The mass matrix `M = MRB + MA` (6 x 6, about the CO).
    #[must_use]
    pub fn mass_matrix(&self) -> &Matrix6<f64> {
        &self.m_total
    }

    /// The mass (kg), `W / g`.
    #[must_use]
    pub fn mass(&self) -> f64 {
        MASS
    }

    /// Limits of the five actuators [rudder, stern plane, port bow plane, starboard bow plane
    /// (rad), propeller (rpm)].
    #[must_use]
    pub fn limits(&self) -> [f64; COMMANDS] {
        [FIN_MAX, FIN_MAX, FIN_MAX, FIN_MAX, RPM_MAX]
    }

    /// The propeller's `prop` ratio and the thrust-model argument `Ct + 1` at absolute surge `u`
    /// and shaft speed `n_p` (rad/s).
    ///
    /// Q3: `prop` divides by the **absolute** surge `u + 1e-10`, not by `u_r`.
    #[inline(always)]
    fn prop(u: f64, n_p: f64) -> (f64, f64) {
        let prop = 0.012 * n_p / (u + EPS_PROP);
        (prop, 0.008 * L * L * prop.abs() * prop / 2.0 + 1.0)
    }
}

/// cos(theta) below this is "at +-90 deg" (as for the REMUS 100).
const PITCH_COS_MIN: f64 = 1e-6;

impl Dynamics<STATES, COMMANDS> for NpsAuv2 {
    fn deriv(&self, _t: f64, x: &SVector<f64, STATES>, ui: &SVector<f64, COMMANDS>) -> SVector<f64, STATES> {
        let (phi, theta, psi) = (x[3], x[4], x[5]);
        let (u, v, w, p, q, r) = (x[6], x[7], x[8], x[9], x[10], x[11]);

        // The current in body axes: Vc [cos(betaVc - psi), sin(betaVc - psi)], no vertical part.
        // The three Euler angles' sines and cosines in one lane of four (each lane's bits are
        // those of the scalar function; one evaluation instead of three).
        let (sines, cosines) = sin_cos(F64x4([psi, phi, theta, 0.0]));
        let [spsi, sphi, sth, _] = sines.0;
        let [cpsi, cphi, cth, _] = cosines.0;
        let u_c = self.current_n * cpsi + self.current_e * spsi;
        let v_c = -self.current_n * spsi + self.current_e * cpsi;
        let (u_r, v_r, w_r) = (u - u_c, v - v_c, w);

        // Q2: the actuator states are saturated before they are used and before the lag.
        let lim = self.limits();
        let act: [f64; COMMANDS] = std::array::from_fn(|k| sat(x[12 + k], lim[k]));
        let [delta_r, delta_s, delta_bp, delta_bs, n] = act;
        let n_p = n / 60.0 * 2.0 * std::f64::consts::PI;

        let (r2, r3, r4, r5, m) = (self.r2, self.r3, self.r4, self.r5, self.m_nd);

        // Q3: the propeller. epsilon = -1 at n_p = 0 (sign(0) = 0).
        let (prop, ct_1) = Self::prop(u, n_p);
        let x_prop = CD0 * (prop.abs() * prop - 1.0);
        let epsilon =
            -1.0 + sign(n_p) / sign(u + EPS_PROP) * (ct_1.sqrt() - 1.0) / ((CT1 + 1.0).sqrt() - 1.0 + EPS_PROP);

        let urur = u_r * u_r;
        let tau1 = r3 * (XRDR * u_r * r * delta_r + (XQDS * delta_s + XQDB2 * delta_bp + XQDB2 * delta_bs) * u_r * q)
            + r2 * (XVDR * u_r * v_r * delta_r
                + (XWDS * delta_s + XWDB2 * delta_bs + XWDB2 * delta_bp) * u_r * w_r
                + (XDSDS * delta_s * delta_s + XDRDR * delta_r * delta_r) * urur)
            + r3 * XQDSN * u_r * q * delta_s * epsilon
            + r2 * (XWDSN * u_r * w_r * delta_s + XDSDSN * urur * delta_s * delta_s) * epsilon
            + r2 * urur * x_prop;
        let tau2 = r2 * YDR * urur * delta_r;
        let tau3 = r2 * urur * (ZDS * delta_s + ZDB2 * delta_bs + ZDB2 * delta_bp)
            + r3 * ZQN * u_r * q * epsilon
            + r2 * (ZWN * u_r * w_r + ZDSN * urur * delta_s) * epsilon;
        let tau4 = r4 * KPN * u_r * p * epsilon;
        let tau5 = r4 * MQN * u_r * q * epsilon
            + r3 * (MWN * w_r * u_r + MDSN * urur * delta_s) * epsilon
            + r3 * urur * (MDS * delta_s + MDB2 * delta_bp + MDB2 * delta_bs);
        let tau6 = r3 * urur * NDR * delta_r;

        // Q5: cross-flow drag by 11 strips of width L/10, the pitch moment with `w_r + xL q`.
        let dxl = L / 10.0;
        let (mut cy, mut cz, mut cm, mut cn) = (0.0, 0.0, 0.0, 0.0);
        for &xl in &self.strip_x {
            let sy = v_r + xl * r;
            let sz = w_r - xl * q;
            let ucf = (sy * sy + sz * sz).sqrt() + EPS_DRAG;
            let drag = CD_Y * HX * sy * sy + CD_Z * BX * sz * sz;
            cy += dxl * drag * sy / ucf;
            cz += dxl * drag * sz / ucf;
            // Q5: a plus here where Cz has a minus (the reference corrected Cz's sign only).
            cm += dxl * drag * (w_r + xl * q) / ucf * xl;
            cn += dxl * drag * sy / ucf * xl;
        }
        let half_rho = RHO / 2.0;

        // Q6: restoring forces, W = B, r_bb = 0: only the moment of zG remains (gvect, negated).
        let zw = Z_G * W;
        let g4 = zw * cth * sphi;
        let g5 = zw * sth;

        // Q7: the hydrodynamic terms mix relative velocities with absolute rates and carry the
        // rigid-body Coriolis terms written out (xG = yG = 0 terms dropped).
        let x_h = r2 * (XVV * v_r * v_r + XWW * w_r * w_r)
            + r3 * ((m + XVR) * v_r * r + (XWQ - m) * w_r * q + XVP * v_r * p)
            + r4 * (XQQ * q * q + XRR * r * r + (XPR - m * Z_G / L) * p * r + XPP * p * p);
        let y_h = r2 * (YV * u_r * v_r + YVW * v_r * w_r)
            + r3 * (YP * u_r * p + YR * u_r * r + YVQ * v_r * q + YWP * w_r * p + YWR * w_r * r)
            + r4 * (YPQ * p * q + YQR * q * r)
            - MASS * (u_r * r - w_r * p + Z_G * q * r);
        let z_h = r2 * (ZW * w_r * u_r + ZVV * v_r * v_r)
            + r3 * (ZQ * u_r * q + ZVP * v_r * p + ZVR * v_r * r)
            + r4 * (ZPP * p * p + ZPR * p * r + ZRR * r * r)
            + MASS * (v_r * p - u_r * q - Z_G * (p * p + q * q));
        let k_h = r3 * (KV * u_r * v_r + KVW * v_r * w_r)
            + r4 * (KP * u_r * p + KR * u_r * r + KVQ * v_r * q + KWP * w_r * p + KWR * w_r * r)
            + r5 * (KPQ * p * q + KQR * q * r)
            + (I_Y - I_Z) * q * r
            - I_XY * p * r
            - (r * r - q * q) * I_YZ
            + I_XZ * p * q
            - MASS * (-Z_G * (u_r * r - w_r * p));
        let m_h = r3 * (MUW * u_r * w_r + MVV * v_r * v_r)
            + r4 * (MUQ * u_r * q + MVP * v_r * p + MVR * v_r * r)
            + r5 * (MPP * p * p + MPR * p * r + MRR * r * r)
            - (I_Z - I_X) * p * r
            + I_XY * q * r
            - I_YZ * p * q
            - (p * p - r * r) * I_XZ
            + MASS * (-Z_G * (w_r * q - v_r * r));
        let n_h = r3 * (NV * u_r * v_r + NVW * v_r * w_r)
            + r4 * (NP * u_r * p + NR * u_r * r + NVQ * v_r * q + NWP * w_r * p + NWR * w_r * r)
            + r5 * (NPQ * p * q + NQR * q * r)
            + (I_X - I_Y) * p * q
            + (p * p - q * q) * I_XY
            + I_YZ * p * r
            - I_XZ * q * r;

        let tau = Vector6::new(
            tau1 + x_h,
            tau2 + y_h - half_rho * cy,
            tau3 + z_h - half_rho * cz,
            tau4 + k_h - g4,
            tau5 + m_h - half_rho * cm - g5,
            tau6 + n_h - half_rho * cn,
        );
        // Q1: the current's derivative in body axes [v_c r, -u_c r, 0, 0, 0, 0] is added.
        let nu_dot = Vector6::new(v_c * r, -u_c * r, 0.0, 0.0, 0.0, 0.0) + self.m_inv * tau;

        let mut out = SVector::<f64, STATES>::zeros();
        // Kinematics eta' = J(eta) nu with the absolute nu (Fossen, ch. 2: R_zyx, T_zyx).
        out[0] = cpsi * cth * u + (-spsi * cphi + cpsi * sth * sphi) * v + (spsi * sphi + cpsi * cphi * sth) * w;
        out[1] = spsi * cth * u + (cpsi * cphi + sphi * sth * spsi) * v + (-cpsi * sphi + sth * spsi * cphi) * w;
        out[2] = -sth * u + cth * sphi * v + cth * cphi * w;
        let inv_cth = 1.0 / cth;
        out[3] = p + sphi * sth * inv_cth * q + cphi * sth * inv_cth * r;
        out[4] = cphi * q - sphi * r;
        out[5] = sphi * inv_cth * q + cphi * inv_cth * r;
        out.fixed_rows_mut::<6>(6).copy_from(&nu_dot);
        // Q2: one lag of 0.1 s for all five, on the saturated actuator states.
        for k in 0..COMMANDS {
            out[12 + k] = (ui[k] - act[k]) / T_ACTUATOR;
        }
        out
    }

    fn domain_error(&self, x: &SVector<f64, STATES>) -> Option<String> {
        self.domain_violation(x).map(|(_, reason)| reason)
    }
}

impl Vehicle<STATES, COMMANDS> for NpsAuv2 {
    const NAME: &'static str = "nps_auv2";
    const STATE_NAMES: [&'static str; STATES] = STATE_NAMES;
    const COMMAND_NAMES: [&'static str; COMMANDS] = COMMAND_NAMES;
    const ROLES: Roles = Roles {
        depth: 2,
        pitch: 4,
        heading: 5,
        surge: 6,
        heave: 8,
        pitch_rate: 10,
        yaw_rate: 11,
        rudder: 0,
        stern_plane: 1,
        propeller: 4,
    };
    // No propeller torque (Kprop = 0), so the roll comes out zero; the bow planes stay centred
    // (the stern plane alone trims the pitch).
    const TRIM_FREE: &'static [&'static str] = &["v", "w", "phi", "theta", "delta_r", "delta_s"];

    type Config = NpsAuv2Config;

    fn build(cfg: &NpsAuv2Config, prefix: &str) -> Result<Self> {
        Self::with_prefix(cfg, prefix)
    }

    fn command_limits(&self) -> [f64; COMMANDS] {
        self.limits()
    }

    fn servo(&self) -> String {
        format!("the vehicle's one actuator lag of {T_ACTUATOR} s")
    }

    fn domain_violation(&self, x: &SVector<f64, STATES>) -> Option<(usize, String)> {
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Some((i, format!("state {} = {} is not finite", STATE_NAMES[i], x[i])));
        }
        if cos(x[4]) < PITCH_COS_MIN {
            return Some((
                4,
                format!(
                    "pitch theta = {} rad ({:.3} deg) reached +-90 deg, where the Euler-angle kinematics are singular",
                    x[4],
                    x[4].to_degrees()
                ),
            ));
        }
        // Q3: the reference's thrust model takes sqrt(Ct + 1); with the propeller turning
        // against a fast enough flow Ct < -1 and the reference turns complex.
        let n_p = sat(x[16], RPM_MAX) / 60.0 * 2.0 * std::f64::consts::PI;
        let (prop, ct_1) = Self::prop(x[6], n_p);
        if ct_1 < 0.0 || ct_1.is_nan() {
            return Some((
                6,
                format!(
                    "surge u = {} m/s against propeller n = {} rpm gives the thrust model's Ct + 1 = {ct_1} < 0 \
                     (prop = {prop}): the NPS AUV II's propeller model is undefined there",
                    x[6], x[16]
                ),
            ));
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_matrix_is_symmetric_and_factored() {
        let v = NpsAuv2::new(&NpsAuv2Config::default()).unwrap_or_else(|e| panic!("{e}"));
        let m = v.mass_matrix();
        assert!((m - m.transpose()).abs().max() < 1e-9 * m.abs().max());
        assert!((v.m_inv * m - Matrix6::identity()).abs().max() < 1e-12);
        assert!((v.mass() - 5443.425076452599).abs() < 1e-9);
    }

    #[test]
    fn strips_span_the_hull_both_ends_included() {
        let v = NpsAuv2::new(&NpsAuv2Config::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(v.strip_x.len(), 11);
        assert!((v.strip_x[0] + 2.65).abs() < 1e-15 && (v.strip_x[10] - 2.65).abs() < 1e-14);
    }

    #[test]
    fn sign_is_zero_at_zero() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-3.0), -1.0);
        assert_eq!(sat(0.5, 0.3), 0.3);
    }
}
