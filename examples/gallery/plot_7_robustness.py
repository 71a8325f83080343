"""
Robust design against input deviations (Chapter 5)
==================================================

Example 4A's unknown function f(u) = sin(u) cos(u) (5.54), sampled at 50 points of [0.5, 2]:
a type-1 TSK fit with three Gaussian sets by least squares and Levenberg–Marquardt, then the
robust IT2 design of Sec. 5.4 (the sets' widths σ_l = s_l·σ and σ_u = s_u·σ and m, n by seeded
differential evolution, maximising the robustness index R (5.27) subject to e_IT2 ≤ e_T1).
At each sampling point the allowance is the largest input deviation that keeps the output's
deviation within ΔY_des (5.24)–(5.26); R is its minimum over the points divided by ΔY_des. At
first order an allowance is ΔY_des over the fit's slope, so R tends to 1 over f's steepest slope,
here 1, as the fit becomes exact.
"""

import matplotlib.pyplot as plt
import numpy as np

from mrrsim.robustness import allowable_deviations, epi, robustness_index, rpi
from mrrsim.robustness.design import design_robust, fit_type1

rng = np.random.default_rng(0)
u = np.sort(rng.uniform(0.5, 2.0, 50))[:, None]
y = np.sin(u[:, 0]) * np.cos(u[:, 0])
dy_des, alpha, beta = 0.05, [1.0], [1.0]

t1 = fit_type1(u, y, sets_per_input=3)
robust = design_robust(u, y, t1, alpha, beta, dy_des=dy_des, iterations=20, population=5)

# %%
# Accuracy (RMS error e on the points) and robustness of both designs, and the indices of
# (5.47) and (5.48). With a fit this accurate, e_IT2 ≤ e_T1 leaves the IT2 design little room,
# and the choice of (5.46) is printed last.

systems = {"T1": robust.t1, "IT2": robust.it2}
allowances = {}
for label, system in systems.items():
    allowances[label] = allowable_deviations(system.base, system.m, system.n, u, dy_des, alpha, beta)
    r = robustness_index(allowances[label], dy_des)[0]
    print(f"{label:>3}: e = {system.error:.2e}, R = {r:.4f}, m = {system.m:.3f}, n = {system.n:.3f}")
print(f"EPI {epi(robust.t1.error, robust.it2.error):+.1f} %, "
      f"RPI {rpi(robust.r_t1[0] * dy_des, robust.r_it2[0] * dy_des):+.2f} %, chosen: {robust.chosen}")
print(f"first-order oracle 1/max|f'| over the points: {1 / np.abs(np.cos(2 * u[:, 0])).max():.4f}")

# %%
# The allowance at every sampling point, beside the first-order oracle: ΔY_des over f's slope.

fig, ax = plt.subplots(figsize=(7, 3.5))
for label, found in allowances.items():
    ax.plot(u[:, 0], found.per_point[:, 0], "o", ms=3, label=f"{label} allowance")
ax.plot(u[:, 0], dy_des / np.abs(np.cos(2 * u[:, 0])), "k-", lw=0.8, label="ΔY_des / |f′(u)|")
ax.set(xlabel="u", ylabel="allowable |Δu|", yscale="log")
ax.legend()
fig.tight_layout()
plt.show()
