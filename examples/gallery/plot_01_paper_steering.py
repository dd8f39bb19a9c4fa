"""
The paper's steering loop (Figs. 6 and 7)
=========================================

The heading autopilot of Kuo, Huang & Yu (2009) follows the ramp-and-hold reference of
eq. (19), 0 to pi/2 rad in 35 s, in an ocean current of Vc = 0.5, at three speeds: the
speed ratio eta = 1, 2, 3. The surface is designed once, by root locus on the nominal plant
(eta = 2, zeta = 0.95, wn = 7 rad/s); at eta = 1 and 3 the true plant differs from it.
"""

import frsmc
import frsmc.paper
import matplotlib.pyplot as plt

runs = {eta: frsmc.simulate(frsmc.paper.paper_steering(eta=eta)) for eta in (1.0, 2.0, 3.0)}

fig, (ax_psi, ax_err, ax_u) = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
for eta, run in runs.items():
    ax_psi.plot(run.t, run.y, label=f"eta = {eta:g}")
    ax_err.plot(run.t, 1e3 * (run.y - run.y_ref), label=f"eta = {eta:g}")
    ax_u.plot(run.t, run.u, label=f"eta = {eta:g}")
ax_psi.plot(run.t, run.y_ref, "k--", linewidth=1.0, label="reference psi_d, eq. (19)")
ax_psi.set_ylabel("heading psi (rad)")
ax_psi.legend(loc="lower right")
ax_err.set_ylabel("error psi - psi_d (mrad)")
ax_u.set_ylabel("rudder delta_r (rad)")
ax_u.set_xlabel("time t (s)")
for ax in (ax_psi, ax_err, ax_u):
    ax.grid(True, alpha=0.3)
fig.suptitle("FRSMC steering, ocean current Vc = 0.5")
fig.tight_layout()

# %%
# The numbers behind the figure. The three error curves lie on top of each other: in the
# sliding mode the error follows the designed dynamics eig(A_eq), whatever the speed, so
# the peak error is 0.019 rad at every eta, with no overshoot and no steady-state error.
# What changes with the speed is the rudder it takes: the faster vehicle (eta = 3) turns
# faster on its own and meets the current through a larger coupling, so the controller
# works harder, as the paper's Fig. 7 shows. The short rudder peak at the start is the
# integral surface pulling the loop onto the reference from rest.

for eta, run in runs.items():
    m = run.metrics()
    print(
        f"eta = {eta:g}: max |e| = {m['max_abs_error']:.4f} rad, "
        f"overshoot = {m['overshoot']:.1e} rad, final error = {m['final_error']:.1e} rad, "
        f"max |delta_r| = {m['max_abs_u']:.3f} rad"
    )
