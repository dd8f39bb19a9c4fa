"""An independent NumPy implementation of the NPS AUV II (Healey & Lienard 1993) as written in
Fossen's MSS (``CRAFT/AUV/models/npsauv.m``), in matrix form (``Smtrx``, ``Rzyx``/``Tzyx``, the
strips as one array, ``np.linalg.solve`` for ``M``), as the tests' oracle for the core's
derivative. Works in the reference's state order ``u v w p q r x y z phi theta psi delta_r
delta_s delta_bp delta_bs n``; :func:`to_frsmc` / :func:`from_frsmc` reorder. Test-only; not
part of frsmc."""

from __future__ import annotations

import math

import numpy as np

L, G, RHO = 5.3, 9.81, 1025.0
W = B = 53400.0
MASS = W / G
R_BG = np.array([0.0, 0.0, 0.061])
R_BB = np.zeros(3)
INERTIA = np.array([[2038.0, 13.58, 13.58], [13.58, 13587.0, 13.58], [13.58, 13.58, 13587.0]])
MAX_U = np.array([math.radians(20)] * 4 + [1500.0])
T_ACT = 0.1

#: frsmc's state i is the reference's state FRSMC_TO_REF[i].
FRSMC_TO_REF = np.array([6, 7, 8, 9, 10, 11, 0, 1, 2, 3, 4, 5, 12, 13, 14, 15, 16])

# The prime-system coefficients, by name.
D = dict(
    Xpp=7.0e-3, Xqq=-1.5e-2, Xrr=4.0e-3, Xpr=7.5e-4, Xudot=-7.6e-3, Xwq=-2.0e-1, Xvp=-3.0e-3,
    Xvr=2.0e-2, Xqds=2.5e-2, Xqdb2=-1.3e-3, Xrdr=-1.0e-3, Xvv=5.3e-2, Xww=1.7e-1, Xvdr=1.7e-3,
    Xwds=4.6e-2, Xwdb2=0.5e-2, Xdsds=-1.0e-2, Xdrdr=-1.0e-2, Xqdsn=2.0e-3, Xwdsn=3.5e-3,
    Xdsdsn=-1.6e-3,
    Ypdot=1.2e-4, Yrdot=1.2e-3, Ypq=4.0e-3, Yqr=-6.5e-3, Yvdot=-5.5e-2, Yp=3.0e-3, Yr=3.0e-2,
    Yvq=2.4e-2, Ywp=2.3e-1, Ywr=-1.9e-2, Yv=-1.0e-1, Yvw=6.8e-2, Ydr=2.7e-2,
    Zqdot=-6.8e-3, Zpp=1.3e-4, Zpr=6.7e-3, Zrr=-7.4e-3, Zwdot=-2.4e-1, Zq=-1.4e-1, Zvp=-4.8e-2,
    Zvr=4.5e-2, Zw=-3.0e-1, Zvv=-6.8e-2, Zds=-7.3e-2, Zdb2=-1.3e-2, Zqn=-2.9e-3, Zwn=-5.1e-3,
    Zdsn=-1.0e-2,
    Kpdot=-1.0e-3, Krdot=-3.4e-5, Kpq=-6.9e-5, Kqr=1.7e-2, Kvdot=1.2e-4, Kp=-1.1e-2, Kr=-8.4e-4,
    Kvq=-5.1e-3, Kwp=-1.3e-4, Kwr=1.4e-2, Kv=3.1e-3, Kvw=-1.9e-1, Kdb2=0.0, Kpn=-5.7e-4,
    Kprop=0.0,
    Mqdot=-1.7e-2, Mpp=5.3e-5, Mpr=5.0e-3, Mrr=2.9e-3, Mwdot=-6.8e-3, Muq=-6.8e-2, Mvp=1.2e-3,
    Mvr=1.7e-2, Muw=1.0e-1, Mvv=-2.6e-2, Mds=-4.1e-2, Mdb2=3.5e-3, Mqn=-1.6e-3, Mwn=-2.9e-3,
    Mdsn=-5.2e-3,
    Npdot=-3.4e-5, Nrdot=-3.4e-3, Npq=-2.1e-2, Nqr=2.7e-3, Nvdot=1.2e-3, Np=-8.4e-4, Nr=-1.6e-2,
    Nvq=-1.0e-2, Nwp=-1.7e-2, Nwr=7.4e-3, Nv=-7.4e-3, Nvw=-2.7e-2, Ndr=-1.3e-2, Nprop=0.0,
)  # fmt: skip


def smtrx(a: np.ndarray) -> np.ndarray:
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]], dtype=float)


def rzyx(phi: float, theta: float, psi: float) -> np.ndarray:
    def rx(a: float) -> np.ndarray:
        return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])

    def ry(a: float) -> np.ndarray:
        return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])

    def rz(a: float) -> np.ndarray:
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])

    return rz(psi) @ ry(theta) @ rx(phi)


def tzyx(phi: float, theta: float) -> np.ndarray:
    sp, cp, ct, tt = math.sin(phi), math.cos(phi), math.cos(theta), math.tan(theta)
    return np.array([[1, sp * tt, cp * tt], [0, cp, -sp], [0, sp / ct, cp / ct]])


def gvect(theta: float, phi: float) -> np.ndarray:
    """Restoring forces of a submerged body: f_g - f_b in BODY, moments r x f about the CO."""
    fg = rzyx(phi, theta, 0.0).T @ np.array([0, 0, W])
    fb = rzyx(phi, theta, 0.0).T @ np.array([0, 0, -B])
    return -np.concatenate([fg + fb, np.cross(R_BG, fg) + np.cross(R_BB, fb)])


def mass_matrix() -> np.ndarray:
    r3 = 0.5 * RHO * L**3
    mrb = np.block([[MASS * np.eye(3), -MASS * smtrx(R_BG)], [MASS * smtrx(R_BG), INERTIA]])
    d = D
    ma = -np.array(
        [
            [d["Xudot"], 0, 0, 0, 0, 0],
            [0, d["Yvdot"], 0, d["Ypdot"], 0, d["Yrdot"]],
            [0, 0, d["Zwdot"], 0, d["Zqdot"], 0],
            [0, d["Kvdot"], 0, d["Kpdot"], 0, d["Krdot"]],
            [0, 0, d["Mwdot"], 0, d["Mqdot"], 0],
            [0, d["Nvdot"], 0, d["Npdot"], 0, d["Nrdot"]],
        ]
    )
    tinv = np.diag([1, 1, 1, L, L, L])
    return mrb + r3 * tinv @ ma @ tinv


def deriv_reference_order(
    x: np.ndarray, ui: np.ndarray, vc: float = 0.0, beta_c: float = 0.0
) -> np.ndarray:
    d = D
    u, v, w, p, q, r = x[:6]
    phi, theta, psi = x[9:12]
    # The current in BODY; its BODY-frame derivative from the yaw rate.
    u_c, v_c = vc * math.cos(beta_c - psi), vc * math.sin(beta_c - psi)
    u_r, v_r, w_r = u - u_c, v - v_c, w
    dnu_c = np.array([v_c * r, -u_c * r, 0, 0, 0, 0])

    act = np.clip(x[12:17], -MAX_U, MAX_U)
    dr, ds, dbp, dbs = act[:4]
    n_p = act[4] * 2 * math.pi / 60

    r2, r3, r4, r5 = (0.5 * RHO * L**k for k in (2, 3, 4, 5))
    m = MASS / r3
    x_g, y_g, z_g = R_BG

    prop = 0.012 * n_p / (u + 1e-10)
    x_prop = 0.00385 * (abs(prop) * prop - 1)
    ct = 0.008 * L**2 * abs(prop) * prop / 2
    ct1 = 0.008 * L**2 / 2
    eps = -1 + np.sign(n_p) / np.sign(u + 1e-10) * (math.sqrt(ct + 1) - 1) / (
        math.sqrt(ct1 + 1) - 1 + 1e-10
    )

    tau_c = np.array(
        [
            r3 * (d["Xrdr"] * u_r * r * dr + (d["Xqds"] * ds + d["Xqdb2"] * (dbp + dbs)) * u_r * q)
            + r2
            * (
                d["Xvdr"] * u_r * v_r * dr
                + (d["Xwds"] * ds + d["Xwdb2"] * (dbs + dbp)) * u_r * w_r
                + (d["Xdsds"] * ds**2 + d["Xdrdr"] * dr**2) * u_r**2
            )
            + r3 * d["Xqdsn"] * u_r * q * ds * eps
            + r2 * (d["Xwdsn"] * u_r * w_r * ds + d["Xdsdsn"] * u_r**2 * ds**2) * eps
            + r2 * u_r**2 * x_prop,
            r2 * d["Ydr"] * u_r**2 * dr,
            r2 * u_r**2 * (d["Zds"] * ds + d["Zdb2"] * (dbs + dbp))
            + r3 * d["Zqn"] * u_r * q * eps
            + r2 * (d["Zwn"] * u_r * w_r + d["Zdsn"] * u_r**2 * ds) * eps,
            r4 * d["Kpn"] * u_r * p * eps
            + r3 * u_r**3 * d["Kprop"]
            + r3 * u_r**2 * d["Kdb2"] * (dbp + dbs),
            r4 * d["Mqn"] * u_r * q * eps
            + r3 * (d["Mwn"] * w_r * u_r + d["Mdsn"] * u_r**2 * ds) * eps
            + r3 * u_r**2 * (d["Mds"] * ds + d["Mdb2"] * (dbp + dbs)),
            r3 * u_r**2 * (d["Nprop"] + d["Ndr"] * dr),
        ]
    )

    # Strip theory: 11 stations from -L/2 to L/2, each of width L/10.
    xl = np.linspace(-L / 2, L / 2, 11)
    sy, sz = v_r + xl * r, w_r - xl * q
    ucf = np.hypot(sy, sz) + 1e-6
    drag = 0.5 * 0.53 * sy**2 + 0.6 * 0.53 * sz**2
    dx = L / 10
    cy = np.sum(dx * drag * sy / ucf)
    cz = np.sum(dx * drag * sz / ucf)
    cm = np.sum(dx * drag * (w_r + xl * q) / ucf * xl)  # the reference's plus sign
    cn = np.sum(dx * drag * sy / ucf * xl)
    tau_cf = RHO / 2 * np.array([0, -cy, -cz, 0, -cm, -cn])

    tau_g = -gvect(theta, phi)

    ix, iy, iz = INERTIA[0, 0], INERTIA[1, 1], INERTIA[2, 2]
    ixy = ixz = iyz = -13.58
    tau_h = np.array(
        [
            r2 * (d["Xvv"] * v_r**2 + d["Xww"] * w_r**2)
            + r3 * ((m + d["Xvr"]) * v_r * r + (d["Xwq"] - m) * w_r * q + d["Xvp"] * v_r * p)
            + r4
            * (
                (m * x_g / L + d["Xqq"]) * q**2
                + (m * x_g / L + d["Xrr"]) * r**2
                - m * y_g / L * p * q
                + (d["Xpr"] - m * z_g / L) * p * r
                + d["Xpp"] * p**2
            ),
            r2 * (d["Yv"] * u_r * v_r + d["Yvw"] * v_r * w_r)
            + r3
            * (
                d["Yp"] * u_r * p
                + d["Yr"] * u_r * r
                + d["Yvq"] * v_r * q
                + d["Ywp"] * w_r * p
                + d["Ywr"] * w_r * r
            )
            + r4 * (d["Ypq"] * p * q + d["Yqr"] * q * r)
            - MASS * (u_r * r - w_r * p + x_g * p * q - y_g * (p**2 + r**2) + z_g * q * r),
            r2 * (d["Zw"] * w_r * u_r + d["Zvv"] * v_r**2)
            + r3 * (d["Zq"] * u_r * q + d["Zvp"] * v_r * p + d["Zvr"] * v_r * r)
            + r4 * (d["Zpp"] * p**2 + d["Zpr"] * p * r + d["Zrr"] * r**2)
            + MASS * (v_r * p - u_r * q + x_g * p * r + y_g * q * r - z_g * (p**2 + q**2)),
            r3 * (d["Kv"] * u_r * v_r + d["Kvw"] * v_r * w_r)
            + r4
            * (
                d["Kp"] * u_r * p
                + d["Kr"] * u_r * r
                + d["Kvq"] * v_r * q
                + d["Kwp"] * w_r * p
                + d["Kwr"] * w_r * r
            )
            + r5 * (d["Kpq"] * p * q + d["Kqr"] * q * r)
            + (iy - iz) * q * r
            - ixy * p * r
            - (r**2 - q**2) * iyz
            + ixz * p * q
            - MASS * (y_g * (v_r * p - u_r * q) - z_g * (u_r * r - w_r * p)),
            r3 * (d["Muw"] * u_r * w_r + d["Mvv"] * v_r**2)
            + r4 * (d["Muq"] * u_r * q + d["Mvp"] * v_r * p + d["Mvr"] * v_r * r)
            + r5 * (d["Mpp"] * p**2 + d["Mpr"] * p * r + d["Mrr"] * r**2)
            - (iz - ix) * p * r
            + ixy * q * r
            - iyz * p * q
            - (p**2 - r**2) * ixz
            + MASS * (x_g * (v_r * p - u_r * q) - z_g * (w_r * q - v_r * r)),
            r3 * (d["Nv"] * u_r * v_r + d["Nvw"] * v_r * w_r)
            + r4
            * (
                d["Np"] * u_r * p
                + d["Nr"] * u_r * r
                + d["Nvq"] * v_r * q
                + d["Nwp"] * w_r * p
                + d["Nwr"] * w_r * r
            )
            + r5 * (d["Npq"] * p * q + d["Nqr"] * q * r)
            + (ix - iy) * p * q
            + (p**2 - q**2) * ixy
            + iyz * p * r
            - ixz * q * r
            - MASS * (x_g * (u_r * r - w_r * p) - y_g * (w_r * q - v_r * r)),
        ]
    )

    nu_dot = dnu_c + np.linalg.solve(mass_matrix(), tau_c + tau_h + tau_cf + tau_g)
    j = np.zeros((6, 6))
    j[:3, :3] = rzyx(phi, theta, psi)
    j[3:, 3:] = tzyx(phi, theta)
    return np.concatenate([nu_dot, j @ x[:6], (ui - act) / T_ACT])


def to_frsmc(x_ref: np.ndarray) -> np.ndarray:
    """A reference-ordered state in frsmc's order."""
    return np.asarray(x_ref, dtype=float)[FRSMC_TO_REF]


def from_frsmc(x: np.ndarray) -> np.ndarray:
    """A frsmc-ordered state in the reference's order."""
    out = np.empty(17)
    out[FRSMC_TO_REF] = np.asarray(x, dtype=float)
    return out


def deriv(x: np.ndarray, ui: np.ndarray, vc: float = 0.0, beta_c: float = 0.0) -> np.ndarray:
    """The derivative in frsmc's state order."""
    return to_frsmc(deriv_reference_order(from_frsmc(x), np.asarray(ui, float), vc, beta_c))
