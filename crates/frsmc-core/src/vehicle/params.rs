//! The vehicle's parameters: a plain serde configuration with the REMUS 100 values as its
//! default (Fossen 2021, section 8.4.2; propeller and drag from Allen et al. 2000), validated
//! once into the constants the derivative needs ([`Derived`]).
//!
//! Every hull quantity that Fossen derives from the prolate spheroid (mass, inertia, added
//! mass, the cross-flow coefficient) is an `Option`: `None` keeps the derivation, so that a
//! user who changes the length or the diameter gets a consistent vehicle, and a value replaces
//! it for a vehicle whose mass properties are known.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Parameters of a torpedo-shaped AUV with a tail rudder, stern planes and one propeller.
/// SI units, radians, rpm. The default is the REMUS 100.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleConfig {
    /// Hull length L (m).
    pub length: f64,
    /// Hull diameter (m).
    pub diameter: f64,
    /// Water density (kg/m^3).
    pub rho: f64,
    /// Acceleration of gravity (m/s^2).
    pub gravity: f64,
    /// Mass (kg); `None`: the water displaced by the prolate spheroid, 4/3 pi rho a b^2.
    pub mass: Option<f64>,
    /// Moments of inertia about the CG [Ix, Iy, Iz] (kg m^2); `None`: the uniform spheroid,
    /// Ix = 2/5 m b^2, Iy = Iz = 1/5 m (a^2 + b^2).
    pub inertia: Option<[f64; 3]>,
    /// Centre of gravity relative to the body origin (m, body axes, z down).
    pub r_g: [f64; 3],
    /// Centre of buoyancy relative to the body origin (m).
    pub r_b: [f64; 3],
    /// Buoyancy (N); `None`: equal to the weight (neutrally buoyant).
    pub buoyancy: Option<f64>,
    /// Added-mass diagonal [X_udot, Y_vdot, Z_wdot, K_pdot, M_qdot, N_rdot] as positive
    /// numbers; `None`: Lamb's k-factors of the spheroid and `roll_added_inertia` Ix in roll.
    pub added_mass: Option<[f64; 6]>,
    /// Added inertia in roll as a fraction of Ix (used when `added_mass` is `None`).
    pub roll_added_inertia: f64,
    /// Axial drag coefficient on the frontal area pi b^2 (Allen et al. 2000).
    pub drag_coefficient: f64,
    /// Hull reference area as a fraction of L * diameter (S = 0.7 L diameter).
    pub hull_area_ratio: f64,
    /// Oswald efficiency of the hull seen as a wing.
    pub oswald_efficiency: f64,
    /// 2-D cross-flow drag coefficient; `None`: Hoerner's curve at B/(2T) = 1/2.
    pub crossflow_drag: Option<f64>,
    /// Number of strip widths L/strips in the cross-flow integral (strips + 1 strips are summed,
    /// as in the reference implementation), 1 to [`MAX_CROSSFLOW_STRIPS`].
    pub crossflow_strips: u64,
    /// Linear damping time constants in surge, sway, heave, yaw (s).
    pub t_surge: f64,
    /// See `t_surge`.
    pub t_sway: f64,
    /// See `t_surge`.
    pub t_heave: f64,
    /// See `t_surge`.
    pub t_yaw: f64,
    /// Relative damping ratio in roll.
    pub zeta_roll: f64,
    /// Relative damping ratio in pitch.
    pub zeta_pitch: f64,
    /// Linear surge and sway damping fade with exp(-damping_fade U_r) (1/(m/s)).
    pub damping_fade: f64,
    /// Rudder area (m^2).
    pub rudder_area: f64,
    /// Rudder lift coefficient (1/rad).
    pub rudder_lift: f64,
    /// Rudder x position (m); `None`: the tail, -L/2.
    pub rudder_x: Option<f64>,
    /// Stern-plane area (m^2).
    pub stern_area: f64,
    /// Stern-plane lift coefficient (1/rad).
    pub stern_lift: f64,
    /// Stern-plane x position (m); `None`: the tail, -L/2.
    pub stern_x: Option<f64>,
    /// Rudder travel limit (rad).
    pub rudder_max: f64,
    /// Stern-plane travel limit (rad).
    pub stern_max: f64,
    /// Propeller speed limit (rpm).
    pub rpm_max: f64,
    /// Fin servo time constant (s).
    pub t_fin: f64,
    /// Propeller time constant (s).
    pub t_propeller: f64,
    /// Propeller diameter (m).
    pub propeller_diameter: f64,
    /// Thrust deduction number t.
    pub thrust_deduction: f64,
    /// Advance speed over vehicle speed, Va = (1 - w) U.
    pub advance_ratio: f64,
    /// Advance number at which the linear KT, KQ fits end.
    pub ja_max: f64,
    /// Thrust coefficient at J = 0.
    pub kt_0: f64,
    /// Torque coefficient at J = 0.
    pub kq_0: f64,
    /// Thrust coefficient at J = ja_max.
    pub kt_max: f64,
    /// Torque coefficient at J = ja_max.
    pub kq_max: f64,
    /// Factor on the propeller roll moment (the reference's 1/10 "to match experiments").
    pub roll_moment_scale: f64,
    /// Ocean-current speed (m/s).
    pub current_speed: f64,
    /// Direction the current flows to, in NED (rad).
    pub current_direction: f64,
}

impl Default for VehicleConfig {
    fn default() -> Self {
        let fin = 0.00665; // one fin, m^2; the rudder and the stern planes are fin pairs
        VehicleConfig {
            length: 1.6,
            diameter: 0.19,
            rho: 1026.0,
            gravity: 9.81,
            mass: None,
            inertia: None,
            r_g: [0.0, 0.0, 0.02],
            r_b: [0.0, 0.0, 0.0],
            buoyancy: None,
            added_mass: None,
            roll_added_inertia: 0.3,
            drag_coefficient: 0.42,
            hull_area_ratio: 0.7,
            oswald_efficiency: 0.7,
            crossflow_drag: None,
            crossflow_strips: 20,
            t_surge: 20.0,
            t_sway: 20.0,
            t_heave: 20.0,
            t_yaw: 1.0,
            zeta_roll: 0.3,
            zeta_pitch: 0.8,
            damping_fade: 3.0,
            rudder_area: 2.0 * fin,
            rudder_lift: 0.5,
            rudder_x: None,
            stern_area: 2.0 * fin,
            stern_lift: 0.7,
            stern_x: None,
            rudder_max: 15f64.to_radians(),
            stern_max: 15f64.to_radians(),
            rpm_max: 1525.0,
            t_fin: 0.1,
            t_propeller: 1.0,
            propeller_diameter: 0.14,
            thrust_deduction: 0.1,
            advance_ratio: 0.944,
            ja_max: 0.6632,
            kt_0: 0.4566,
            kq_0: 0.0700,
            kt_max: 0.1798,
            kq_max: 0.0312,
            roll_moment_scale: 0.1,
            current_speed: 0.0,
            current_direction: 0.0,
        }
    }
}

/// The most cross-flow strips a vehicle may have. The reference implementation uses 20; the
/// strip sum converges to the integral as O(1/strips^2), so at 1000 strips (1.6 mm on the
/// REMUS 100) it is within 1e-6 of the integral, far below the accuracy of the cross-flow model
/// itself (Hoerner's curve read to two digits). The derivative costs the same for any count
/// (prefix sums), but each vehicle keeps 32 bytes a strip: the bound keeps a vehicle small.
pub const MAX_CROSSFLOW_STRIPS: u64 = 1000;

/// The mass of a vehicle within this factor of the water its hull displaces, either way. A
/// solid steel hull is 7.8 times its water, a hollow hull rarely below a tenth: outside
/// 1e-3 .. 1e3 the numbers cannot describe a vehicle and the model's equilibria (the trim)
/// would fail for reasons far from the typo that caused them.
pub const MASS_RATIO_BOUND: f64 = 1e3;

/// Everything the derivative needs, computed once from a valid [`VehicleConfig`].
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    /// Rigid-body mass (kg).
    pub mass: f64,
    /// Inertia about the CG [Ix, Iy, Iz].
    pub inertia: [f64; 3],
    /// Rigid-body mass matrix about the body origin, H(r_g)^T MRB_CG H(r_g).
    pub m_rb: Matrix6<f64>,
    /// Added-mass diagonal.
    pub added_mass: Vector6<f64>,
    /// M = MRB + MA.
    pub m_total: Matrix6<f64>,
    /// M^-1.
    pub m_inv: Matrix6<f64>,
    /// Linear damping diagonal before the surge/sway fade.
    pub damping: Vector6<f64>,
    /// Natural frequencies in roll and pitch (rad/s).
    pub omega_roll: f64,
    /// See `omega_roll`.
    pub omega_pitch: f64,
    /// Weight and buoyancy (N).
    pub weight: f64,
    /// See `weight`.
    pub buoyancy: f64,
    /// Hull reference area S (m^2).
    pub hull_area: f64,
    /// Parasitic drag coefficient on S.
    pub cd_0: f64,
    /// Hull lift slope and induced-drag factor 1/(pi e AR).
    pub cl_alpha: f64,
    /// See `cl_alpha`.
    pub induced_drag: f64,
    /// 2-D cross-flow drag coefficient.
    pub cd_2d: f64,
    /// Rudder and stern-plane x positions (m).
    pub x_rudder: f64,
    /// See `x_rudder`.
    pub x_stern: f64,
}

/// Hoerner's 2-D cross-flow drag coefficient against B/(2T) (Fossen 2021, digitised curve, the
/// 20 points of the reference implementation; linear interpolation, held flat outside).
#[must_use]
pub fn hoerner(b_over_2t: f64) -> f64 {
    const X: [f64; 20] = [
        0.0109, 0.1766, 0.3530, 0.4519, 0.4728, 0.4929, 0.4933, 0.5585, 0.6464, 0.8336, 0.9880, 1.3081, 1.6392, 1.8600,
        2.3129, 2.6000, 3.0088, 3.4508, 3.7379, 4.0031,
    ];
    const Y: [f64; 20] = [
        1.9661, 1.9657, 1.8976, 1.7872, 1.5837, 1.2786, 1.2108, 1.0836, 0.9986, 0.8796, 0.8284, 0.7599, 0.6914, 0.6571,
        0.6307, 0.5962, 0.5868, 0.5859, 0.5599, 0.5593,
    ];
    if b_over_2t <= X[0] {
        return Y[0];
    }
    for i in 1..X.len() {
        if b_over_2t <= X[i] {
            return Y[i - 1] + (Y[i] - Y[i - 1]) * (b_over_2t - X[i - 1]) / (X[i] - X[i - 1]);
        }
    }
    Y[X.len() - 1]
}

/// S(a), the skew matrix with S(a) c = a x c.
#[must_use]
pub(crate) fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// Added mass of a prolate spheroid with semi-axes a > b from Lamb's k-factors (Fossen 2021,
/// section 8.4.2): [m k1, m k2, m k2, -, k' Iy, k' Iy] (the roll entry is filled by the caller).
fn lamb_added_mass(a: f64, b: f64, m: f64, iy: f64) -> [f64; 6] {
    let e = (1.0 - (b / a).powi(2)).sqrt();
    let log = ((1.0 + e) / (1.0 - e)).ln();
    let alpha_0 = 2.0 * (1.0 - e * e) / e.powi(3) * (0.5 * log - e);
    let beta_0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e.powi(3)) * log;
    let k1 = alpha_0 / (2.0 - alpha_0);
    let k2 = beta_0 / (2.0 - beta_0);
    let k_prime = e.powi(4) * (beta_0 - alpha_0) / ((2.0 - e * e) * (2.0 * e * e - (2.0 - e * e) * (beta_0 - alpha_0)));
    [m * k1, m * k2, m * k2, 0.0, k_prime * iy, k_prime * iy]
}

fn name(prefix: &str, field: &str) -> String {
    if prefix.is_empty() {
        field.to_string()
    } else {
        format!("{prefix}.{field}")
    }
}

struct Check<'a> {
    prefix: &'a str,
}

impl Check<'_> {
    fn bad(&self, field: &str, value: impl std::fmt::Display, reason: &str) -> Error {
        Error::invalid(name(self.prefix, field), value, reason)
    }
    fn finite(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.bad(field, v, "must be a finite number"))
        }
    }
    fn positive(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.bad(field, v, "must be a finite number > 0"))
        }
    }
    fn non_negative(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.bad(field, v, "must be a finite number >= 0"))
        }
    }
    fn vec3(&self, field: &str, v: &[f64; 3]) -> Result<Vector3<f64>> {
        for (i, x) in v.iter().enumerate() {
            self.finite(&format!("{field}[{i}]"), *x)?;
        }
        Ok(Vector3::from_column_slice(v))
    }
}

impl VehicleConfig {
    /// Validates every field and computes the derived constants. Errors name the field as
    /// `prefix.field` (just `field` when `prefix` is empty) with its value.
    pub fn derive(&self, prefix: &str) -> Result<Derived> {
        let c = Check { prefix };
        let length = c.positive("length", self.length)?;
        let diameter = c.positive("diameter", self.diameter)?;
        let rho = c.positive("rho", self.rho)?;
        let g = c.positive("gravity", self.gravity)?;
        let (a, b) = (length / 2.0, diameter / 2.0);
        let displaced = 4.0 / 3.0 * PI * rho * a * b * b;
        let mass = match self.mass {
            Some(m) => {
                let m = c.positive("mass", m)?;
                let ratio = m / displaced;
                if !(1.0 / MASS_RATIO_BOUND..=MASS_RATIO_BOUND).contains(&ratio) {
                    return Err(c.bad(
                        "mass",
                        format!("{m:e}"),
                        &format!(
                            "must lie within a factor {MASS_RATIO_BOUND:e} of the {displaced} kg of water the hull \
                             displaces (4/3 pi rho (length/2) (diameter/2)^2), as any vehicle's does"
                        ),
                    ));
                }
                m
            }
            None => displaced,
        };
        let inertia = match self.inertia {
            Some(i) => {
                for (k, v) in i.iter().enumerate() {
                    c.positive(&format!("inertia[{k}]"), *v)?;
                }
                i
            }
            None => {
                let iy = 0.2 * mass * (a * a + b * b);
                [0.4 * mass * b * b, iy, iy]
            }
        };
        let r_g = c.vec3("r_g", &self.r_g)?;
        let r_b = c.vec3("r_b", &self.r_b)?;
        // The restoring moments of roll and pitch, and their natural frequencies, need the
        // CG below the CB (z positive down).
        if r_g[2] <= r_b[2] {
            return Err(c.bad(
                "r_g[2]",
                r_g[2],
                &format!("the centre of gravity must lie below the centre of buoyancy (r_g[2] > r_b[2] = {})", r_b[2]),
            ));
        }
        let weight = mass * g;
        let buoyancy = match self.buoyancy {
            Some(v) => c.positive("buoyancy", v)?,
            None => weight,
        };
        let roll_ratio = c.non_negative("roll_added_inertia", self.roll_added_inertia)?;
        let added = match self.added_mass {
            Some(am) => {
                for (k, v) in am.iter().enumerate() {
                    c.non_negative(&format!("added_mass[{k}]"), *v)?;
                }
                am
            }
            None => {
                if diameter >= length {
                    return Err(c.bad(
                        "diameter",
                        diameter,
                        &format!(
                            "Lamb's added mass needs a slender spheroid, diameter < length = {length}; give added_mass"
                        ),
                    ));
                }
                let mut am = lamb_added_mass(a, b, mass, inertia[1]);
                am[3] = roll_ratio * inertia[0];
                am
            }
        };
        let added_mass = Vector6::from_column_slice(&added);

        // MRB about the CO from MRB about the CG, H(r_g)^T MRB_CG H(r_g) (Fossen 2021, ch. 3).
        let mrb_cg = Matrix6::from_diagonal(&Vector6::new(mass, mass, mass, inertia[0], inertia[1], inertia[2]));
        let mut h = Matrix6::identity();
        h.fixed_view_mut::<3, 3>(0, 3).copy_from(&skew(&r_g).transpose());
        let m_rb = h.transpose() * mrb_cg * h;
        let m_total = m_rb + Matrix6::from_diagonal(&added_mass);
        // M is symmetric; it must be positive definite for the model to be a mechanical system.
        if m_total.cholesky().is_none() {
            return Err(c.bad("mass", mass, "the mass matrix MRB + MA is not positive definite"));
        }
        let m_inv = m_total.try_inverse().ok_or_else(|| c.bad("mass", mass, "the mass matrix MRB + MA is singular"))?;

        let bg = weight * r_g[2] - buoyancy * r_b[2];
        if bg <= 0.0 {
            return Err(c.bad("buoyancy", buoyancy, "W z_g - B z_b must be > 0 for roll and pitch stability"));
        }
        let omega_roll = (bg / m_total[(3, 3)]).sqrt();
        let omega_pitch = (bg / m_total[(4, 4)]).sqrt();

        let t_surge = c.positive("t_surge", self.t_surge)?;
        let t_sway = c.positive("t_sway", self.t_sway)?;
        let t_heave = c.positive("t_heave", self.t_heave)?;
        let t_yaw = c.positive("t_yaw", self.t_yaw)?;
        let zeta_roll = c.non_negative("zeta_roll", self.zeta_roll)?;
        let zeta_pitch = c.non_negative("zeta_pitch", self.zeta_pitch)?;
        c.non_negative("damping_fade", self.damping_fade)?;
        let damping = Vector6::new(
            m_total[(0, 0)] / t_surge,
            m_total[(1, 1)] / t_sway,
            m_total[(2, 2)] / t_heave,
            m_total[(3, 3)] * 2.0 * zeta_roll * omega_roll,
            m_total[(4, 4)] * 2.0 * zeta_pitch * omega_pitch,
            m_total[(5, 5)] / t_yaw,
        );

        let cd = c.non_negative("drag_coefficient", self.drag_coefficient)?;
        let area_ratio = c.positive("hull_area_ratio", self.hull_area_ratio)?;
        let oswald = c.positive("oswald_efficiency", self.oswald_efficiency)?;
        let hull_area = area_ratio * length * diameter;
        let cd_0 = cd * PI * b * b / hull_area;
        // The hull as a wing of span `diameter` (Beard and McLain 2012, in Fossen's forceLiftDrag).
        let aspect = diameter * diameter / hull_area;
        let cl_alpha = PI * aspect / (1.0 + (1.0 + (aspect / 2.0).powi(2)).sqrt());
        let induced_drag = 1.0 / (PI * oswald * aspect);
        let cd_2d = match self.crossflow_drag {
            Some(v) => c.non_negative("crossflow_drag", v)?,
            // B = T = diameter: B/(2T) = 1/2.
            None => hoerner(diameter / (2.0 * diameter)),
        };
        if !(1..=MAX_CROSSFLOW_STRIPS).contains(&self.crossflow_strips) {
            return Err(c.bad(
                "crossflow_strips",
                self.crossflow_strips,
                &format!(
                    "must be a whole number from 1 to {MAX_CROSSFLOW_STRIPS} (the reference uses 20; more strips \
                     than that cannot make the cross-flow model more accurate)"
                ),
            ));
        }

        c.non_negative("rudder_area", self.rudder_area)?;
        c.finite("rudder_lift", self.rudder_lift)?;
        let x_rudder = match self.rudder_x {
            Some(x) => c.finite("rudder_x", x)?,
            None => -a,
        };
        c.non_negative("stern_area", self.stern_area)?;
        c.finite("stern_lift", self.stern_lift)?;
        let x_stern = match self.stern_x {
            Some(x) => c.finite("stern_x", x)?,
            None => -a,
        };
        c.positive("rudder_max", self.rudder_max)?;
        c.positive("stern_max", self.stern_max)?;
        c.positive("rpm_max", self.rpm_max)?;
        c.positive("t_fin", self.t_fin)?;
        c.positive("t_propeller", self.t_propeller)?;
        c.positive("propeller_diameter", self.propeller_diameter)?;
        let t = c.non_negative("thrust_deduction", self.thrust_deduction)?;
        if t >= 1.0 {
            return Err(c.bad("thrust_deduction", t, "must be < 1"));
        }
        c.non_negative("advance_ratio", self.advance_ratio)?;
        c.positive("ja_max", self.ja_max)?;
        c.finite("kt_0", self.kt_0)?;
        c.finite("kq_0", self.kq_0)?;
        c.finite("kt_max", self.kt_max)?;
        c.finite("kq_max", self.kq_max)?;
        c.finite("roll_moment_scale", self.roll_moment_scale)?;
        c.non_negative("current_speed", self.current_speed)?;
        c.finite("current_direction", self.current_direction)?;

        Ok(Derived {
            mass,
            inertia,
            m_rb,
            added_mass,
            m_total,
            m_inv,
            damping,
            omega_roll,
            omega_pitch,
            weight,
            buoyancy,
            hull_area,
            cd_0,
            cl_alpha,
            induced_drag,
            cd_2d,
            x_rudder,
            x_stern,
        })
    }
}
