"""
A small Monte Carlo study of the steering loop
==============================================

How robust is the steering design (made at eta = 2 without current) to the speed and the
current it meets? 200 runs with the speed ratio eta drawn uniformly in [1, 3] and the
current Vc in [0, 1], run in parallel in the Rust core, metrics only.
"""

import frsmc
import frsmc.paper
import matplotlib.pyplot as plt
import numpy as np

rng = np.random.default_rng(2009)
n = 200
eta = rng.uniform(1.0, 3.0, n)
current = rng.uniform(0.0, 1.0, n)
batch = frsmc.simulate_batch(
    [frsmc.paper.paper_steering(eta=e, current=v) for e, v in zip(eta, current, strict=True)],
    workers=2,
)
print(f"{len(batch)} runs, {batch.n_failed} failed")

error = 1e3 * batch.metrics["max_abs_error"]  # mrad
rudder = batch.metrics["max_abs_u"]
sigma = batch.metrics["max_abs_sigma"]

fig, (ax_u, ax_s) = plt.subplots(1, 2, figsize=(9, 4))
points = ax_u.scatter(eta, rudder, c=current, cmap="viridis", s=18)
fig.colorbar(points, ax=ax_u, label="ocean current Vc")
ax_u.set_xlabel("speed ratio eta")
ax_u.set_ylabel("max |delta_r| (rad)")
ax_u.set_title("peak rudder")
points = ax_s.scatter(current, sigma, c=eta, cmap="plasma", s=18)
fig.colorbar(points, ax=ax_s, label="speed ratio eta")
ax_s.axhline(0.05, color="k", linestyle=":", linewidth=1.0)
ax_s.annotate("boundary layer Phi = 0.05", (0.02, 0.051), fontsize=8, va="bottom")
ax_s.set_xlabel("ocean current Vc")
ax_s.set_ylabel("max |sigma|")
ax_s.set_title("distance from the sliding surface")
for ax in (ax_u, ax_s):
    ax.grid(True, alpha=0.3)
fig.tight_layout()

# %%
# The tracking error hardly moves: across all 200 runs the peak error stays within a few
# thousandths of a milliradian of 19.13 mrad (it is set by the sliding dynamics, which
# the design fixes), while the rudder the loop needs to stay there grows with the speed
# and the current. A run whose ``|sigma|`` leaves the boundary layer gets the full switching
# gain.

print(
    f"max |psi - psi_d|: {error.min():.4f} to {error.max():.4f} mrad; "
    f"max |delta_r|: {rudder.min():.2f} to {rudder.max():.2f} rad; "
    f"{int(np.sum(sigma > 0.05))} runs left the boundary layer"
)
