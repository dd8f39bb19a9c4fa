"""An independent NumPy implementation of the REMUS 100 model (Fossen 2021, section 8.4.2),
written from the equations in matrix form, as the tests' oracle for the core's derivative.
Test-only; not part of frsmc."""

from __future__ import annotations

import math

import numpy as np

RHO, G = 1026.0, 9.81
L, DIAM = 1.6, 0.19
A_SEMI, B_SEMI = L / 2, DIAM / 2


def smtrx(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]], dtype=float)


def m2c(m, nu):
    m = 0.5 * (m + m.T)
    d1 = m[:3, :3] @ nu[:3] + m[:3, 3:] @ nu[3:]
    d2 = m[3:, :3] @ nu[:3] + m[3:, 3:] @ nu[3:]
    c = np.zeros((6, 6))
    c[:3, 3:] = -smtrx(d1)
    c[3:, :3] = -smtrx(d1)
    c[3:, 3:] = -smtrx(d2)
    return c


class Model:
    """The REMUS 100 with a constant current (speed vc, direction beta_c in NED)."""

    def __init__(self, vc: float = 0.0, beta_c: float = 0.0) -> None:
        self.vc, self.beta_c = vc, beta_c
        a, b = A_SEMI, B_SEMI
        self.S = 0.7 * L * DIAM
        self.CD_0 = 0.42 * math.pi * b**2 / self.S
        m = 4 / 3 * math.pi * RHO * a * b**2
        ix, iy = 2 / 5 * m * b**2, 1 / 5 * m * (a**2 + b**2)
        r_bg = np.array([0.0, 0.0, 0.02])
        h = np.eye(6)
        h[:3, 3:] = smtrx(r_bg).T
        self.MRB = h.T @ np.diag([m, m, m, ix, iy, iy]) @ h
        self.W = self.B = m * G
        self.r_bg, self.r_bb = r_bg, np.zeros(3)
        e = math.sqrt(1 - (b / a) ** 2)
        lg = math.log((1 + e) / (1 - e))
        alpha0 = 2 * (1 - e**2) / e**3 * (0.5 * lg - e)
        beta0 = 1 / e**2 - (1 - e**2) / (2 * e**3) * lg
        k1, k2 = alpha0 / (2 - alpha0), beta0 / (2 - beta0)
        kp = e**4 * (beta0 - alpha0) / ((2 - e**2) * (2 * e**2 - (2 - e**2) * (beta0 - alpha0)))
        self.MA = np.diag([m * k1, m * k2, m * k2, 0.3 * ix, kp * iy, kp * iy])
        self.M = self.MRB + self.MA
        self.Minv = np.linalg.inv(self.M)
        self.mass = m
        self.w_roll = math.sqrt(self.W * 0.02 / self.M[3, 3])
        self.w_pitch = math.sqrt(self.W * 0.02 / self.M[4, 4])
        # Hoerner at B/(2T) = 0.5 by linear interpolation between the table points 0.4933 and
        # 0.5585 (Fossen's digitised curve).
        x0, x1, y0, y1 = 0.4933, 0.5585, 1.2108, 1.0836
        self.cd2d = y0 + (y1 - y0) * (0.5 - x0) / (x1 - x0)
        self.dmax, self.nmax = math.radians(15), 1525.0

    def rhs(self, x, u):
        x = np.asarray(x, dtype=float)
        eta, nu = x[:6], x[6:12]
        phi, th, psi = eta[3:6]
        uc = self.vc * math.cos(self.beta_c - psi)
        vcb = self.vc * math.sin(self.beta_c - psi)
        nu_c = np.array([uc, vcb, 0, 0, 0, 0])
        dnu_c = np.array([nu[5] * vcb, -nu[5] * uc, 0, 0, 0, 0])
        nr = nu - nu_c
        alpha = math.atan2(nr[2], nr[0])
        U = float(np.linalg.norm(nu[:3]))
        Ur = float(np.linalg.norm(nr[:3]))
        dr, ds, n = (
            float(np.clip(v, -m, m))
            for v, m in zip(x[12:15], (self.dmax, self.dmax, self.nmax), strict=True)
        )
        D, nps = 0.14, n / 60
        va = 0.944 * U
        kt0, kq0, ktm, kqm, jm = 0.4566, 0.07, 0.1798, 0.0312, 0.6632
        if nps > 0:
            xp = RHO * D**4 * (kt0 * abs(nps) * nps + (ktm - kt0) / jm * (va / D) * abs(nps))
            kp = RHO * D**5 * (kq0 * abs(nps) * nps + (kqm - kq0) / jm * (va / D) * abs(nps))
        else:
            xp = RHO * D**4 * kt0 * abs(nps) * nps
            kp = RHO * D**5 * kq0 * abs(nps) * nps
        ca = m2c(self.MA, nr)
        for i, j in ((4, 0), (0, 4), (4, 2), (2, 4), (5, 0), (0, 5), (5, 1), (1, 5)):
            ca[i, j] = 0.0
        c = m2c(self.MRB, nr) + ca
        M = self.M
        dd = np.diag(
            [
                M[0, 0] / 20 * math.exp(-3 * Ur),
                M[1, 1] / 20 * math.exp(-3 * Ur),
                M[2, 2] / 20,
                M[3, 3] * 2 * 0.3 * self.w_roll,
                M[4, 4] * 2 * 0.8 * self.w_pitch,
                M[5, 5] / 1.0,
            ]
        )
        ar = DIAM**2 / self.S
        cl = math.pi * ar / (1 + math.sqrt(1 + (ar / 2) ** 2)) * alpha
        cd = self.CD_0 + cl**2 / (math.pi * 0.7 * ar)
        fd, fl = 0.5 * RHO * Ur**2 * self.S * cd, 0.5 * RHO * Ur**2 * self.S * cl
        tau_ld = np.array(
            [
                math.cos(alpha) * -fd - math.sin(alpha) * -fl,
                0,
                math.sin(alpha) * -fd + math.cos(alpha) * -fl,
                0,
                0,
                0,
            ]
        )
        xs = -L / 2 + np.arange(21) * L / 20
        ucf = np.abs(nr[1] + xs * nr[5]) * (nr[1] + xs * nr[5])
        k = 0.5 * RHO * DIAM * self.cd2d * L / 20
        tau_cf = np.array([0, -k * ucf.sum(), 0, 0, 0, -k * (xs * ucf).sum()])
        sth, cth, sph, cph = math.sin(th), math.cos(th), math.sin(phi), math.cos(phi)
        W, B, rg, rb = self.W, self.B, self.r_bg, self.r_bb
        g = np.array(
            [
                (W - B) * sth,
                -(W - B) * cth * sph,
                -(W - B) * cth * cph,
                -(rg[1] * W - rb[1] * B) * cth * cph + (rg[2] * W - rb[2] * B) * cth * sph,
                (rg[2] * W - rb[2] * B) * sth + (rg[0] * W - rb[0] * B) * cth * cph,
                -(rg[0] * W - rb[0] * B) * cth * sph - (rg[1] * W - rb[1] * B) * sth,
            ]
        )
        urh2, urv2 = nr[0] ** 2 + nr[1] ** 2, nr[0] ** 2 + nr[2] ** 2
        af = 2 * 0.00665
        yr = -0.5 * RHO * urh2 * af * 0.5 * dr
        zs = -0.5 * RHO * urv2 * af * 0.7 * ds
        xr = -0.5 * RHO * urh2 * af * 0.5 * dr**2
        xss = -0.5 * RHO * urv2 * af * 0.7 * ds**2
        tau = np.array([0.9 * xp + xr + xss, yr, zs, kp / 10, -(-L / 2) * zs, (-L / 2) * yr])
        nu_dot = dnu_c + self.Minv @ (tau + tau_ld + tau_cf - (c + dd) @ nr - g)
        sps, cps = math.sin(psi), math.cos(psi)
        R = np.array(
            [
                [cps * cth, -sps * cph + cps * sth * sph, sps * sph + cps * cph * sth],
                [sps * cth, cps * cph + sph * sth * sps, -cps * sph + sth * sps * cph],
                [-sth, cth * sph, cth * cph],
            ]
        )
        T = np.array(
            [[1, sph * sth / cth, cph * sth / cth], [0, cph, -sph], [0, sph / cth, cph / cth]]
        )
        act = np.array([(u[0] - dr) / 0.1, (u[1] - ds) / 0.1, (u[2] - n) / 1.0])
        return np.concatenate([R @ nu[:3], T @ nu[3:], nu_dot, act])
