"""
An IT2 system with each inference engine
========================================

The 9-rule MacVicar-Whelan base of Tables 4.1–4.2 with the interval type-2 sets of Fig. 4.1
(``macvicar_whelan_rule_base("it2")``), evaluated by every registered inference engine:
Karnik–Mendel and its enhanced and iterative variants (type reduction, Sec. 2.2), the Wu–Mendel
bounds (3.5)–(3.9), the closed-form TSK1–TSK5 (3.25)–(3.29), Nie–Tan and the type-1 weighted
average (2.3). Each is one call on a batch of inputs.
"""

import matplotlib.pyplot as plt
import numpy as np

from mrrsim.fuzzy import ENGINES, FuzzySystem, macvicar_whelan_rule_base

rule_base = macvicar_whelan_rule_base("it2")
params = {"m": 0.45, "n": 0.55, "q": 0.5}  # the paper suite's m, n (Sec. 4.4); q for TSK2/TSK3

# %%
# Every engine at one input, (e_n, ė_n) = (0.3, −0.2), and its parameters. The type-reduction
# engines agree to rounding; the closed forms differ by how they weight the lower and upper
# firing strengths.

point = np.array([0.3, -0.2])
systems = {}
for name, engine in ENGINES.items():
    base = macvicar_whelan_rule_base("t1") if name == "t1" else rule_base
    systems[name] = FuzzySystem(base, name, **{p: params[p] for p in engine.params})
    print(f"{name:>10}  y = {float(systems[name].evaluate(point)):+.5f}   {engine.reference}")

# %%
# The output surfaces y(e_n, ė_n) over the normalised input square, a 101 × 101 grid evaluated
# in one batched call per engine.

grid = np.linspace(-1.0, 1.0, 101)
e_n, e_dot_n = np.meshgrid(grid, grid)
inputs = np.stack([e_n.ravel(), e_dot_n.ravel()], axis=-1)
fig, axes = plt.subplots(2, (len(systems) + 1) // 2, figsize=(13, 5.5), sharex=True, sharey=True)
for ax, (name, system) in zip(axes.flat, systems.items()):
    y = system.evaluate(inputs).reshape(e_n.shape)
    contour = ax.contourf(e_n, e_dot_n, y, levels=21, cmap="RdBu_r")
    ax.set_title(name)
for ax in axes.flat[len(systems) :]:
    ax.set_visible(False)
for ax in axes[-1]:
    ax.set_xlabel("e_n")
for ax in axes[:, 0]:
    ax.set_ylabel("ė_n")
fig.colorbar(contour, ax=axes, label="y")
plt.show()
