"""ε_N of (4.34) for an experiment config: how well the compensator's RBF basis can approximate
f₂ = V_m(q, q̇)(q̇_d + Λe) along a simulated trajectory.

For each robot the config's baseline controller is simulated (its kept trace: every tick of a
60 s run, every k-th of a longer one); along the true q, q̇, q̇_d and e, f₂ comes from MuJoCo
(:func:`mrrsim.robot.coriolis.coriolis`), and the basis's weights are fitted offline by least
squares. ε_N with u_e is the largest residual ‖f₂ − Ŵ*ᵀψ‖; with u_e omitted (the thesis's
experiments) it is the largest ‖f₂‖ itself. The basis and Λ_SI are those of the first
controller with a compensator, or the default compensator's on the tuning block.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from mrrsim.config.experiment import ExperimentConfig
from mrrsim.control.compensator import CompensatorConfig, RBFBasis
from mrrsim.control.laws import FloatArray
from mrrsim.experiment.suite import RunResult, plan, run_batches
from mrrsim.robot.coriolis import coriolis


@dataclasses.dataclass(frozen=True)
class CoriolisFit:
    """One robot's trajectory fit: samples, max ‖f₂‖ (ε_N without u_e), ε_N of the LS fit, N·m."""

    robot: str
    samples: int
    centres: int
    f2_max: float
    epsilon_n: float

    @property
    def relative(self) -> float:
        """ε_N / max ‖f₂‖."""
        return self.epsilon_n / self.f2_max if self.f2_max > 0 else 0.0


def compensator_of(config: ExperimentConfig) -> tuple[CompensatorConfig, str]:
    """The first controller's compensator (and the controller's name), or the default one ("default")."""
    for c in config.controllers:
        if c.compensated:
            return c.compensator, c.name
    return CompensatorConfig(), "default"


def f2_along(model, result: RunResult, lam: np.ndarray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(q, q̇, w, f₂) along a run's kept trace: true state, w = q̇_d + Λ_SI·e, f₂ = V_m(q, q̇)w from MuJoCo."""
    trace = result.trace
    w = trace.qd_d + lam * trace.e
    return trace.q, trace.qd, w, coriolis(model, trace.q, trace.qd, w)


def fit_compensator(config: ExperimentConfig, progress: bool = False) -> list[CoriolisFit]:
    """Each robot's :class:`CoriolisFit` along its baseline controller's simulated run."""
    compensator, owner = compensator_of(config)
    entry = next(c for c in config.controllers if c.name == config.baseline)
    alone = config.model_copy(update={"controllers": [entry]})
    labels, batches = plan(alone)
    model_of = {labels[r]: m for b in batches for (r, _), m in zip(b.pairs, b.models)}
    tuning = next((c for c in config.controllers if c.name == owner), entry).tuned(config.tuning)
    basis_width = None if compensator.width_deg is None else np.radians(compensator.width_deg)
    out = []
    for result in (r for results in run_batches(alone, progress, planned=(labels, batches)) for r in results):
        if result.failure is not None:
            raise ValueError(f"{result.robot}: the baseline run failed ({result.failure}), so there is no trajectory")
        n_joints = result.trace.q.shape[1]
        lam = compensator.lam(tuning, n_joints, f"controllers[{owner}].compensator")
        q, qd, w, f2 = f2_along(model_of[result.robot], result, lam)
        residual = RBFBasis(n_joints, compensator.centres).fit(q, qd, w, f2, basis_width)[1]
        f2_max = float(np.linalg.norm(f2, axis=-1).max())
        out.append(CoriolisFit(result.robot, len(q), compensator.centres, f2_max, float(residual.max())))
    return out
