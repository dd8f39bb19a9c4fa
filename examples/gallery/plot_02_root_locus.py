"""
The root locus of the steering design (Steps 1-6)
=================================================

The sliding poles of the integral surface, eig(A_eq) of eq. (8), are the closed-loop poles
of a unity-feedback loop around the equivalent open loop G(s) = k_hat z(s) / p_hat(s) of
eq. (9). This script computes that locus independently with NumPy, from the plant and the
designed g alone, and checks that it passes through the designed poles at K = k_hat.
"""

import frsmc
import matplotlib.pyplot as plt
import numpy as np

A = np.array([[-0.54, 0.80, 0.0], [-0.10, -1.08, 0.0], [0.0, 1.0, 0.0]])  # eta = 2
b = np.array([0.12, -0.15, 0.0])
c = np.array([0.0, 0.0, 1.0])
design = frsmc.root_locus_design(A, b, c, zeta=0.95, wn=7.0)
g, lam = design.g, design.lam

# p_hat(s): the characteristic polynomial of the classic loop A_hat_eq of eq. (4), which
# has a root at the origin; z(s) = c^T adj(sI - A) b = det(sI - A + b c^T) - det(sI - A).
A_hat_eq = A - np.outer(b, g @ A) / (g @ b)
p_hat = np.poly(A_hat_eq)
z = np.poly(A - np.outer(b, c)) - np.poly(A)
z = np.trim_zeros(np.where(np.abs(z) < 1e-12, 0.0, z), "f")
k_hat = lam / (g @ b)

# The locus: roots of p_hat(s) + K z(s) for K from 0 to 3 k_hat (k_hat < 0 here, because
# the rudder turns the vehicle the other way: z(s) has a negative leading coefficient).
gains = k_hat * np.linspace(0.0, 3.0, 1500) ** 2
branches = np.array([np.sort_complex(np.roots(np.polyadd(p_hat, K * z))) for K in gains])
at_design = np.roots(np.polyadd(p_hat, k_hat * z))
assert np.allclose(np.sort_complex(at_design), np.sort_complex(design.poles), atol=1e-9)

fig, (ax, zoom) = plt.subplots(1, 2, figsize=(9, 4.2))
for axis in (ax, zoom):
    for i in range(branches.shape[1]):
        axis.plot(branches[:, i].real, branches[:, i].imag, ".", markersize=1.5, color="C0")
    axis.plot(
        np.roots(p_hat).real,
        np.roots(p_hat).imag,
        "x",
        color="k",
        markersize=9,
        label="open-loop poles (roots of p_hat)",
    )
    axis.plot(
        np.roots(z).real,
        np.roots(z).imag,
        "o",
        mfc="none",
        color="k",
        markersize=9,
        label="zero of G_p(s)",
    )
    axis.plot(
        design.poles.real,
        design.poles.imag,
        "*",
        color="C3",
        markersize=12,
        label="designed sliding poles (K = k_hat)",
    )
    axis.axhline(0.0, color="0.6", linewidth=0.8)
    axis.axvline(0.0, color="0.6", linewidth=0.8)
    axis.set_xlabel("real part (1/s)")
    axis.grid(True, alpha=0.3)
ax.set_ylabel("imaginary part (rad/s)")
ax.set_title("root locus of p_hat(s) + K z(s)")
ax.legend(loc="lower left", fontsize=8)
zoom.set_xlim(-1.0, 0.2)
zoom.set_ylim(-0.6, 0.6)
zoom.set_title("near the origin: the pole at 0 leaves; -0.62 cancels the zero")
fig.tight_layout()

# %%
# Steps 1-6 as the design records them:

print(design)
