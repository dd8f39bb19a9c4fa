"""
The REMUS 100: FRSMC on a nonlinear 6-DOF vehicle
==================================================

The paper's method on a real vehicle: ``frsmc.vehicles.design_autopilot()`` trims the
REMUS 100 (Fossen 2021, section 8.4.2) at 1525 rpm, linearises it, designs an FRSMC heading
channel on its (v, r, psi) block (rudder) and a depth channel on its (q, theta, z) block
(stern plane) by the Steps 1-6, and flies both on the nonlinear model: the reference
manoeuvre of Fossen's vehicle simulator, from rest, to 30 m of depth and 50 deg of heading
in a 0.5 m/s current. The same run is ``frsmc run examples/remus100_reference_manoeuvre.toml``.

The left column is each channel's output against its shaped reference, the right its fin
(command and actual, after the 0.1 s servo), well inside the +-15 deg stops.
"""

import frsmc
import frsmc.vehicles as fv
import matplotlib.pyplot as plt
import numpy as np

scenario = fv.design_autopilot()
run = frsmc.simulate(scenario)
for name, channel in run.channels.items():
    m = channel.metrics
    print(
        f"{name}: settled in {m['settling_time']:.1f} s, max |fin| "
        f"{np.degrees(m['max_abs_fin']):.2f} deg, fin travel {m['fin_total_variation']:.3f} rad"
    )

fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True, layout="constrained")
for row, (name, scale, unit) in enumerate((("heading", np.degrees, "deg"), ("depth", None, "m"))):
    ch = run.channel(name)
    show = scale or (lambda v: v)
    ax = axes[row, 0]
    ax.plot(run.t, show(ch.y), label=f"{ch.output} - trim")
    ax.plot(run.t, show(ch.y_ref), "--", label="shaped reference")
    ax.set_ylabel(f"{name} ({unit})")
    ax.legend(fontsize="small")
    ax = axes[row, 1]
    fin = ch.input.removesuffix("_c")
    ax.plot(run.t, np.degrees(run[ch.input]), lw=0.8, alpha=0.7, label=f"command {ch.input}")
    ax.plot(run.t, np.degrees(run[fin]), label=f"actual {fin}")
    ax.set_ylabel("fin (deg)")
    ax.legend(fontsize="small")
for ax in axes[-1]:
    ax.set_xlabel("time t (s)")
for ax in axes.flat:
    ax.grid(True, alpha=0.3)
fig.suptitle("REMUS 100, two FRSMC channels on the 6-DOF model")
plt.show()
