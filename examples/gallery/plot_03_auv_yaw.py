"""
A vehicle of your own: a 4th-order AUV yaw loop
===============================================

A small torpedo-shaped AUV's heading loop with a first-order rudder servo (state
``[v, r, psi, delta]``, input the commanded rudder ``delta_c``), so the plant is 4th order
and Step 2 places one far pole. The numbers are illustrative (of the order of those
published for REMUS-class vehicles), not a validated model: the design model is linearised
at 1.5 m/s and the true vehicle runs at 1.8 m/s, a 20 % faster and directionally unstable
hull. A wave-like yaw disturbance acts from the start and a steady yaw moment (a sudden
cross-current, say) sets in at t = 20 s. The rudder is limited to 0.35 rad.

The figure compares the full FRSMC law with the nominal law alone (``gain=0.0``): the same
surface and the same u_o of eq. (12), without the switching part that rejects what the
nominal model does not know.
"""

import frsmc
import matplotlib.pyplot as plt
import numpy as np

A_design = np.array(
    [
        [-0.78191, -0.61043, 0.0, 0.28206],
        [-4.50289, -1.23627, 0.0, -1.59581],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, -4.0],
    ]
)
A_true = np.array(
    [
        [-0.93829, -0.73251, 0.0, 0.40616],
        [-5.40347, -1.48352, 0.0, -2.29797],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, -4.0],
    ]
)
b = np.array([0.0, 0.0, 0.0, 4.0])
c = np.array([0.0, 0.0, 1.0, 0.0])

design = frsmc.root_locus_design(A_design, b, c, zeta=0.9, wn=2.0)
print("sliding poles:", np.round(design.poles, 3))

scenario = frsmc.Scenario(
    plant=frsmc.Plant(A_true, b, c, A_nominal=A_design),
    design=design,
    reference=frsmc.RaisedSine(0.25, 10.0),  # 0 -> 0.5 rad in 10 s, then held
    disturbances=(
        # yaw acceleration 0.2 sin(0.5 t) rad/s^2, and 0.3 rad/s^2 from t = 20 s
        frsmc.ProfileDisturbance([0.0, 0.2, 0.0, 0.0], frsmc.Sine(1.0, 0.5)),
        frsmc.ProfileDisturbance([0.0, 0.3, 0.0, 0.0], frsmc.StepProfile(20.0, 1.0)),
    ),
    t_final=30.0,
    max_abs_u=0.35,
    name="AUV yaw, U = 1.8 m/s",
    state_names=("v", "r", "psi", "delta"),
    state_units=("m/s", "rad/s", "rad", "rad"),
    input_name="delta_c",
    input_unit="rad",
    output_name="psi",
)
fuzzy = frsmc.simulate(scenario)
nominal = frsmc.simulate(scenario, gain=0.0)

fig, (ax_psi, ax_err, ax_u, ax_k) = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
ax_psi.plot(fuzzy.t, fuzzy.y_ref, "k--", linewidth=1.0, label="psi_d")
ax_psi.plot(fuzzy.t, fuzzy.y, label="FRSMC (fuzzy-tuned k)")
ax_psi.plot(nominal.t, nominal.y, label="nominal law u_o only")
ax_psi.set_ylabel("heading psi (rad)")
ax_psi.legend(loc="lower right")
ax_err.plot(fuzzy.t, 1e3 * fuzzy.error, label="FRSMC")
ax_err.plot(nominal.t, 1e3 * nominal.error, label="nominal law only")
ax_err.set_ylabel("psi - psi_d (mrad)")
ax_err.legend(loc="upper left", fontsize=8)
ax_u.plot(fuzzy.t, fuzzy.u, label="FRSMC: applied delta_c")
ax_u.plot(nominal.t, nominal.u, label="nominal only: applied delta_c")
for limit in (-0.35, 0.35):
    ax_u.axhline(limit, color="C3", linestyle=":", linewidth=1.0)
ax_u.set_ylabel("rudder command (rad)")
ax_u.legend(loc="lower left", fontsize=8)
ax_k.plot(fuzzy.t, fuzzy.k)
ax_k.set_ylabel("switching gain k (rad)")
ax_k.set_xlabel("time t (s)")
for ax in (ax_psi, ax_err, ax_u, ax_k):
    ax.grid(True, alpha=0.3)
fig.suptitle("AUV heading: design at 1.5 m/s, vehicle at 1.8 m/s (dotted: rudder limits)")
fig.tight_layout()

# %%
# The metrics of the two runs:

for label, run in (("FRSMC", fuzzy), ("nominal only", nominal)):
    m = run.metrics()
    print(
        f"{label:>12}: max |e| = {m['max_abs_error']:.4f} rad, iae = {m['iae']:.4f} rad s, "
        f"at the rudder limit for {m['saturation_time']:.2f} s"
    )
