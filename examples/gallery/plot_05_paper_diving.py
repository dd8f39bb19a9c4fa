"""
The paper's diving loop (Figs. 10, 11 and 14)
=============================================

The depth autopilot dives 10.6 m along the ramp-and-hold reference of eq. (25) at three
speeds (eta = 1, 2, 3), designed once on the nominal plant (eta = 2, zeta = 0.9,
wn = 0.5 rad/s). From t = 100 s to 120 s a bounded disturbance d(t) = 1 acts on the pitch
rate (w = [0.05, 0, 0]^T d of eq. (2); the paper does not give its shape, this is ours).
The disturbance enters along b, so in the sliding mode it is rejected: depth and pitch stay
put while the stern plane takes it up.
"""

import frsmc
import frsmc.paper
import matplotlib.pyplot as plt

runs = {eta: frsmc.simulate(frsmc.paper.paper_diving(eta=eta)) for eta in (1.0, 2.0, 3.0)}

fig, (ax_z, ax_theta, ax_u) = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
for eta, run in runs.items():
    ax_z.plot(run.t, run.y, label=f"eta = {eta:g}")
    ax_theta.plot(run.t, run.x[1], label=f"eta = {eta:g}")
    ax_u.plot(run.t, run.u, label=f"eta = {eta:g}")
ax_z.plot(run.t, run.y_ref, "k--", linewidth=1.0, label="reference z_d, eq. (25)")
ax_z.set_ylabel("depth z (m)")
ax_z.legend(loc="lower right")
ax_theta.set_ylabel("pitch theta (rad)")
ax_theta.legend(loc="lower right", fontsize=8)
ax_u.set_ylabel("stern plane delta_s (rad)")
ax_u.set_xlabel("time t (s)")
for ax in (ax_z, ax_theta, ax_u):
    ax.axvspan(100.0, 120.0, color="0.9", zorder=0)
    ax.grid(True, alpha=0.3)
ax_u.annotate("disturbance d = 1", (101.0, ax_u.get_ylim()[1]), va="top", fontsize=8)
fig.suptitle("FRSMC diving (grey: the bounded disturbance of Fig. 14)")
fig.tight_layout()

# %%
# The slower vehicle pitches more to follow the same depth profile (the depth rate is
# 1.832 eta theta), as the paper's Fig. 11 says. The depth lags the reference by up to
# 0.75 m during the dive: that is the designed sliding dynamics (wn = 0.5 rad/s), the same
# at every speed. What the disturbance does is measured against the same run without it: a
# fraction of a millimetre, largest at eta = 2, where the nominal plant has needed no
# switching gain yet (k is still 0 when the disturbance starts, so the fuzzy tuner has to
# build it up first: the stern plane's spike at t = 100 s).

for eta, run in runs.items():
    calm = frsmc.simulate(frsmc.paper.paper_diving(eta=eta, disturbance=None))
    moved = abs(run.y - calm.y).max()
    print(
        f"eta = {eta:g}: peak |theta| = {abs(run.x[1]).max():.4f} rad, "
        f"max |z - z_d| = {run.metrics()['max_abs_error']:.2f} m, "
        f"depth moved by the disturbance {1e3 * moved:.3f} mm, "
        f"k at t = 100 s: {run.k[run.t.searchsorted(100.0)]:.3f}"
    )
