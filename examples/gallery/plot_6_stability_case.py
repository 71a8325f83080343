"""
A stability case: the inverted pendulum of Sec. 3.4
===================================================

Case study b of Chapter 3: an inverted pendulum's two-rule TS model under an IT2 TS controller
with m′ = 1, n′ = 0.9. The thesis's reduced set of LMIs H_t (3.114) with (3.137) is feasible,
but it is not a proof: the sound vertex condition over all G_ijl (3.110) is infeasible, since
vertex G211 is itself unstable. The certificate families that use the membership functions
(Pólya over the weights they reach, cell by cell; a regional one; bounds on the weight products)
prove the loop globally quadratically stable. ``mrrsim stability configs/stability/case_b.yaml``
runs the same and writes the report and figures.
"""

import matplotlib.pyplot as plt

from mrrsim.config import read_with_overrides
from mrrsim.resources import configs_dir
from mrrsim.stability.cases import run_case

name, report = run_case(*read_with_overrides(configs_dir() / "stability" / "case_b.yaml"))

# %%
# The report: the thesis's condition and the sound one at the thesis's P and ours, the
# falsification at random states, and every certificate family with its levels and its
# sampled check of V̇ < 0 at 10⁵ states with the real membership functions.

text = report.markdown()
print(text[: text.index("The T1 controller's loop")])

# %%
# Table 3.2's responses: x₁(t) from the thesis's three initial angles under the four
# controllers (the linear one loses the two larger angles), the analogue of Fig. 3.7.

fig, axes = plt.subplots(1, 3, figsize=(13, 3.5), sharey=True)
for k, (ax, x0) in enumerate(zip(axes, report.case.initial_angles)):
    for controller, responses in report.responses.items():
        response = responses[k]
        ax.plot(response.t, response.x1, lw=1, label=controller)
    ax.set(title=f"x₁(0) = {x0:g} rad", xlabel="t (s)", ylim=(-0.5, 1.8))
axes[0].set_ylabel("x₁ (rad)")
axes[-1].legend()
fig.tight_layout()
plt.show()
