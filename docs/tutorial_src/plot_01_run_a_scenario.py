"""
Run a scenario, read its result
===============================

A scenario file says what is simulated (the ground, the time, the noise, the success criterion)
and which controller file runs; ``simulate`` runs it and returns a ``RunResult``: the outcome,
the recorded series and the summary, all from the simulated world.
"""

# %%
# Load the shipped ``flat`` scenario, shortened to 10 s, and run it with its own controller
# file (``controllers/walk.toml``, the paper's laws).
import matplotlib.pyplot as plt
import numpy as np

import biped_sim

scenario = biped_sim.load_scenario("flat", seconds=10.0)
result = biped_sim.simulate(scenario)
print(result.outcome, result.success)

# %%
# The summary is the judge's: steps, distance, clearance and the CoP's tracking, measured on the
# simulated bodies and the load cells before noise, whatever controller ran. Its fields are
# listed in the reference (Results).
s = result.summary
print(f"{s.steps} steps, {s.distance_m:.3f} m, swing clearance >= {s.min_swing_clearance_mm:.1f} mm")
print(f"double-support CoP against P_d: {s.cop_ds_rms_mm:.1f} mm RMS")
print("criterion missed:", s.unmet)

# %%
# The series are arrays, one row per control period (1 kHz). ``true_cop`` is the centre of
# pressure of the eight cells before noise; ``cop_in_sole`` the same in each sole's frame;
# ``cop`` is what the controller computed from the noisy, filtered cells; ``p_d`` its lateral
# reference, in the frame of sole ``p_d_sole``; ``support`` the true support (0 double, 1 left,
# 2 right, 3 none).
series = result.series
print({name: values.shape for name, values in series.items()})

# %%
# Plot the lateral CoP against ``P_d`` over two seconds of walking, both in the frame of the
# sole ``P_d`` is set in, as the judge compares them.
t = series["time"]
window = (t >= 6.0) & (t < 8.0)
in_p_d_sole = series["cop_in_sole"][np.arange(len(t)), series["p_d_sole"]]
fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 4.5))
top.plot(t[window], 1000 * in_p_d_sole[window, 1], label="true CoP (y)")
top.plot(t[window], 1000 * series["cop"][window, 1], label="controller's CoP (y)", alpha=0.7)
top.plot(t[window], 1000 * series["p_d"][window], "k--", label="$P_d$")
top.set_ylabel("lateral CoP [mm]")
top.legend(loc="upper right", fontsize=8)
bottom.plot(t[window], series["load_raw"][window].reshape(-1, 2, 4).sum(axis=2))
bottom.set_ylabel("load per foot [N]")
bottom.set_xlabel("time [s]")
bottom.legend(["left", "right"], fontsize=8)
fig.tight_layout()

# %%
# The same figure for any run, from the command line: ``biped-sim run flat --seconds 10 --plot
# walk.png``; and the run's summary as JSON: ``--json walk.json`` (or ``biped_sim.write_json``).
