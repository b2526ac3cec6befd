# %% [markdown]
# # Case 3 from Python: NFTSMC-WNN against a PD controller written in Python
#
# The paper's Case 3: the controllers' model is 80 % of the real one (`kappa = 0.8`) and an
# external torque disturbs every joint. We run the scenario's own controllers (NFTSMC and
# NFTSMC-WNN), then a computed-torque PD controller written below in twenty lines of Python,
# in the same Rust simulator, and compare them.
#
# Run it as a script (`python case3_python_pd.py`; headless with `MPLBACKEND=Agg`, the figure goes
# to `case3_python_pd.png` in the working directory), or cell by cell in an editor that understands `# %%`.
# `SPACEARM_EXAMPLE_DURATION=5` shortens the run.

# %%
import os

import numpy as np

import spacearm

duration = float(os.environ.get("SPACEARM_EXAMPLE_DURATION", "20"))
overrides = {"sim.duration": duration}
if duration < 20:
    overrides["metrics.window"] = [duration / 4, duration]
print(spacearm.presets())
print(spacearm.scenario("case3")["description"])

# %%
# The scenario's own controllers, on all cores, with the GIL released.
results = spacearm.run("case3", set=overrides)
for label, run in results.items():
    print(f"{label:12s} {run.status:8s} t_c = {run.metrics['convergence_time']}")


# %%
# A controller written in Python. docs/SPEC.md §3's computed-torque PD baseline,
# tau = D0 (qddot_d - Kd edot - Kp e) + H0 qdot, with the controllers' nominal model (D0, H0).
class PythonPD:
    """Computed-torque PD on the nominal model."""

    label = "Python PD"

    def __init__(self, scenario, kp=25.0, kd=10.0):
        self.nominal = spacearm.model(scenario, set=overrides, nominal=True)
        self.kp, self.kd = kp, kd

    def reset(self):
        pass  # no internal state

    def update(self, t, q, qdot, q_d, qdot_d, qddot_d):
        d0, h0 = self.nominal.mass_and_coriolis(q, qdot)
        e, edot = q - q_d, qdot - qdot_d
        return d0 @ (qddot_d - self.kd * edot - self.kp * e) + h0 @ qdot


# %%
# One more run beside the built-ins: same plant, disturbance, reference, sampling and metrics.
pd = PythonPD("case3")
results = spacearm.run("case3", set=overrides, controller=pd)
ours, wnn = results["Python PD"], results["NFTSMC-WNN"]
print(f"{'metric':18s} {'coordinate':>10s} {'NFTSMC-WNN':>12s} {'Python PD':>12s}")
for metric in ("convergence_time", "rmse", "iae", "energy", "peak_torque"):
    for i in range(results.n):
        a, b = wnn.metrics[metric][i], ours.metrics[metric][i]
        fmt = lambda v: "-" if v is None else f"{v:.4g}"  # noqa: E731
        print(f"{metric:18s} {i:>10d} {fmt(a):>12s} {fmt(b):>12s}")

# %%
# Plots (matplotlib is optional).
try:
    import matplotlib

    if not os.environ.get("DISPLAY") and not os.environ.get("MPLBACKEND"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
    print("matplotlib is not installed: pip install matplotlib for the figures")

if plt is not None:
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for run, style in ((wnn, "-"), (ours, "--")):
        for i in range(results.n):
            color = f"C{i}"
            axes[0].semilogy(run.t, np.abs(run.e[:, i]) + 1e-12, style, color=color, label=f"{run.label} e{i}")
            axes[1].plot(run.t, run.tau[:, i], style, color=color, label=f"{run.label} tau{i}")
    axes[0].set_ylabel("|e| (rad)")
    axes[1].set_ylabel("tau (N·m)")
    axes[1].set_ylim(-300, 300)
    axes[1].set_xlabel("t (s)")
    axes[0].legend(ncol=2, fontsize=7)
    fig.suptitle("Case 3: NFTSMC-WNN (solid) and a PD controller in Python (dashed)")
    fig.tight_layout()
    if matplotlib.get_backend().lower() == "agg":
        path = os.path.abspath("case3_python_pd.png")
        fig.savefig(path, dpi=100)
        print(f"figure written to {path}")
    else:
        plt.show()
