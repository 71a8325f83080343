"""Fit plant parameters to logged joint data with ``mujoco.sysid``: open-loop replay of the logged
torques, box-bounded least squares, confidence intervals, and what the data cannot separate.

Replay: each recording's torques drive the identification model open loop, held constant over each
sample interval (mrrsim's torques are a zero-order hold at the control rate; sysid's own replay
would interpolate them linearly), from the recording's first measured angles. Open loop is the
default and the only replay here: it needs nothing of the controller that produced the log (a real
robot's controller, its filters and timing, are rarely known), and every residual is the plant's
own. Its initial state is not measured exactly (the encoder is noisy, rates are not logged or
are filtered), so each recording's initial angles and rates are fitted too, as nuisance
parameters: an error there would otherwise drift through the whole replay and bias the plant's.

Residual: measured minus replayed angles, rad, at the logged times (the replayed state is read
after each physics step, at its own time; a ``jointpos`` sensor in a rollout is computed before the
step, one step late, so the state is used instead). Intervals are sysid's
(:func:`mujoco.sysid.calculate_intervals`), from the Jacobian at the optimum and the residual's
variance. A parameter is reported **not separable** from another where their estimates'
correlation reaches :data:`CORRELATED`, and **not identified** where its interval is wider than
half its bounds; neither is fitted: the identified robot keeps its value.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import logging
from typing import Callable

import mujoco
import numpy as np
from mujoco import rollout, sysid
from mujoco.sysid import SignalType, TimeSeries

from mrrsim.identify.logs import JointLog
from mrrsim.identify.plant import PlantModel

#: Estimates correlated this closely cannot be told apart by the data (the exact confounds, such as
#: armature and rotor inertia, reach 1; friction and damping under a rate that never reverses
#: about 0.9995; a multisine that reverses keeps them below 0.96).
CORRELATED = 0.999
_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS


@dataclasses.dataclass(frozen=True)
class Estimate:
    """One fitted parameter: its nominal (the robot's) value, the estimate and its interval."""

    key: str
    """The parameter's key (``joints.joint1.friction``, ``payload.mass``)."""
    unit: str
    """Its unit."""
    nominal: float
    """The robot's value, before the fit."""
    value: float
    """The estimate."""
    interval: float
    """Half-width of the (1 − α) confidence interval; inf where the data say nothing."""
    status: str
    """``identified``, ``not separable from …`` or ``not identified``."""

    @property
    def identified(self) -> bool:
        """Whether the data identify it (``status`` is ``identified``)."""
        return self.status == "identified"

    @property
    def kept(self) -> float:
        """The value the identified robot takes: the estimate if identified, else the nominal."""
        return self.value if self.identified else self.nominal


@dataclasses.dataclass
class _Recording:
    """One log made ready for replay: its held torques, its measured angles, its initial state."""

    log: JointLog
    control: TimeSeries
    measured: TimeSeries
    initial_state: np.ndarray
    qpos_adr: np.ndarray
    dof_adr: np.ndarray
    nq: int
    name: str

    def state(self, params: sysid.ParameterDict) -> np.ndarray:
        """The initial state, its controlled joints' angles and rates from the nuisance parameters."""
        out = self.initial_state.copy()
        for k, (q, v) in enumerate(zip(self.qpos_adr, self.dof_adr)):
            out[1 + q] = params[f"initial.{self.name}.q{k}"].value[0]
            out[1 + self.nq + v] = params[f"initial.{self.name}.qd{k}"].value[0]
        return out


@dataclasses.dataclass
class FitResult:
    """The fit: estimates, residuals before and after, and the replays for the figure."""

    estimates: list[Estimate]
    """One per fitted parameter, in the bounds' order."""
    initial: dict[str, float]
    """The fitted initial angles and rates of each recording (nuisance parameters)."""
    rms_before: np.ndarray
    """RMS of the angle residual per recording and joint with the robot's values, rad."""
    rms_after: np.ndarray
    """The same with the fitted values, rad."""
    alpha: float
    """α of the (1 − α) confidence intervals."""
    condition: float
    """Condition number of the Jacobian at the optimum, its columns in units of the bounds' widths."""
    logs: list[JointLog]
    """The recordings fitted."""
    replay_before: list[np.ndarray]
    """Each recording replayed with the robot's values, q (T, J)."""
    replay_after: list[np.ndarray]
    """The same with the fitted values."""
    labels: list[str]
    """The controlled joints' labels, in order."""
    sysid: dict = dataclasses.field(repr=False, default_factory=dict)
    """What sysid's report needs: ``models_sequences``, ``initial_params``, ``opt_params``,
    ``residual_fn``, ``opt_result``."""

    def plot(self, path):
        """Measured against replayed q per joint, before and after the fit; saved to ``path``.

        Parameters
        ----------
        path
            The PNG to write.
        """
        from mrrsim.identify.figure import fit_figure

        return fit_figure(self, path)


def _recording(plant: PlantModel, log: JointLog, name: str, model: mujoco.MjModel) -> tuple[_Recording, list]:
    dt = model.opt.timestep
    steps = int(round((log.t[-1] - log.t[0]) / dt)) + 1
    times = np.linspace(log.t[0], log.t[-1], steps)
    # The torques as the robot applied them, each from its own sample time; half a step early, so that
    # a logged time a little late (a ROS stamp rounded to the nanosecond) still starts on its step.
    held = TimeSeries(log.t - 0.5 * dt, log.tau).interpolate(times, "zoh")
    control = np.zeros((steps, model.nu))
    for k, j in enumerate(plant.readout.joints):
        control[:, j.actuator_id] = held[:, k]
    qpos_adr = np.array([j.qpos_adr for j in plant.readout.joints])
    dof_adr = np.array([j.dof_adr for j in plant.readout.joints])
    data = mujoco.MjData(model)
    data.qpos[qpos_adr] = log.q[0]
    initial = np.empty(mujoco.mj_stateSize(model, _STATE))
    mujoco.mj_getState(model, data, initial, _STATE)
    initial[0] = log.t[0]
    n = min(len(log.t), 5)
    rates = log.qd[0] if log.qd is not None else np.polyfit(log.t[:n] - log.t[0], log.q[:n], 1)[0]
    mapping = {f"{name}_qpos": (SignalType.MjStateQPos, np.array([k])) for k, name in enumerate(plant.joint_names)}
    recording = _Recording(
        log,
        TimeSeries(times, control, TimeSeries.compute_all_control_mapping(model)),
        TimeSeries(log.t, log.q, mapping),
        initial,
        qpos_adr,
        dof_adr,
        model.nq,
        name,
    )
    span = np.ptp(log.q, axis=0) + 0.01
    nuisance = [
        sysid.Parameter(f"initial.{name}.q{k}", log.q[0, k], log.q[0, k] - 0.1 * span[k], log.q[0, k] + 0.1 * span[k])
        for k in range(len(plant.labels))
    ] + [
        sysid.Parameter(f"initial.{name}.qd{k}", rates[k], rates[k] - 1.0, rates[k] + 1.0) for k in range(len(plant.labels))
    ]
    return recording, nuisance


def _residual_fn(plant: PlantModel, model: mujoco.MjModel, recordings: list[_Recording]) -> Callable:
    """``fn(x, params, return_pred_all=False)`` as sysid's :func:`~mujoco.sysid.optimize` and its
    report call it: one residual array per recording ((m,) for a vector ``x``, (m, k) for k columns)."""
    data = [mujoco.MjData(model) for _ in range(2)]

    def fn(x: np.ndarray, params: sysid.ParameterDict, return_pred_all: bool = False):
        columns = x.reshape(-1, 1) if x.ndim == 1 else x
        models, states = [], [[] for _ in recordings]
        for c in range(columns.shape[1]):
            params.update_from_vector(columns[:, c])
            models.append(sysid.apply_param_modifiers(params, plant.spec))
            for r, rec in enumerate(recordings):
                states[r].append(rec.state(params))
        residuals, preds, records = [], [], []
        for r, rec in enumerate(recordings):
            control = np.repeat(rec.control.data[None, :-1], len(models), axis=0)
            state, _ = rollout.rollout(models, data, np.array(states[r]), control)
            times = state[0, :, 0]
            keep = rec.log.t > rec.log.t[0]
            columns_out, predicted = [], []
            for c in range(len(models)):
                q = np.column_stack([np.interp(rec.log.t[keep], times, state[c, :, 1 + a]) for a in rec.qpos_adr])
                predicted.append(q)
                columns_out.append((rec.log.q[keep] - q).ravel())
            residuals.append(np.column_stack(columns_out) if x.ndim > 1 else columns_out[0])
            if return_pred_all:
                t = rec.log.t[keep]
                preds.append([TimeSeries(t, predicted[0], rec.measured.signal_mapping)])
                records.append([TimeSeries(t, rec.log.q[keep], rec.measured.signal_mapping)])
        return residuals, preds, records

    return fn


def _status(keys: list[str], covariance: np.ndarray, intervals: np.ndarray) -> list[str]:
    """Each parameter's status (``covariance`` and ``intervals`` in units of the bounds' widths)."""
    deviation = np.sqrt(np.abs(np.diag(covariance)))
    with np.errstate(divide="ignore", invalid="ignore"):
        correlation = covariance / np.outer(deviation, deviation)
    status = []
    for i in range(len(keys)):
        tied = [keys[j] for j in range(len(keys)) if j != i and abs(correlation[i, j]) >= CORRELATED]
        if tied:
            status.append(f"not separable from {', '.join(tied)}")
        else:
            status.append("identified" if intervals[i] < 0.5 else "not identified")
    return status


@contextlib.contextmanager
def quiet_sysid():
    """sysid's chatter off: the optimiser's per-iteration lines (its verbosity cannot be passed, as
    ``optimize`` takes the keyword itself) and absl's warnings about sensors the fit does not use."""
    absl = logging.getLogger("absl")
    level = absl.level
    absl.setLevel(logging.ERROR)
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            yield
    finally:
        absl.setLevel(level)


def _rms(residuals: list[np.ndarray], n_joints: int) -> np.ndarray:
    return np.array([np.sqrt(np.mean(r.reshape(-1, n_joints) ** 2, axis=0)) for r in residuals])


def fit(
    plant: PlantModel,
    logs: list[JointLog],
    bounds: dict[str, tuple[float, float]],
    alpha: float = 0.05,
    max_iters: int = 100,
) -> FitResult:
    """Fit the parameters ``bounds`` names (keys of ``plant``, expanded) to ``logs``.

    Parameters
    ----------
    plant
        The identification model.
    logs
        The recordings to fit.
    bounds
        (low, high) per parameter key, in its unit (``*`` expanded).
    alpha
        α of the (1 − α) confidence intervals.
    max_iters
        The optimiser's iterations at most.
    """
    model = plant.spec.compile()
    params = sysid.ParameterDict()
    for key, (low, high) in bounds.items():
        params.add(plant.parameter(key, low, high))
    recordings = []
    for i, log in enumerate(logs):
        recording, nuisance = _recording(plant, log, f"r{i}", model)
        recordings.append(recording)
        for p in nuisance:
            params.add(p)
    fn = _residual_fn(plant, model, recordings)
    initial_params = params.copy()
    with quiet_sysid():
        opt_params, result = sysid.optimize(params, fn, optimizer="mujoco", verbose=False, max_iters=max_iters)
    before, replay_before, _ = fn(initial_params.as_vector(), initial_params.copy(), return_pred_all=True)
    after, replay_after, _ = fn(result.x, opt_params, return_pred_all=True)
    covariance, intervals = sysid.calculate_intervals(after, result.jac, alpha=alpha)
    keys = list(bounds)
    n = len(keys)
    status = _status(keys, covariance[:n, :n], intervals[:n])
    x = np.asarray(result.x)
    width = [high - low for low, high in bounds.values()]  # the solver's unit of each (PlantModel.parameter)
    estimates = [
        Estimate(k, plant.unit(k), plant.nominal[k], float(x[i] * width[i]), float(intervals[i] * width[i]), status[i])
        for i, k in enumerate(keys)
    ]
    with quiet_sysid():
        models_sequences = [
            sysid.ModelSequences(
                "robot", plant.spec, [r.log.source for r in recordings], [r.initial_state for r in recordings],
                [r.control for r in recordings], [r.measured for r in recordings], allow_missing_sensors=True,
            )
        ]
    return FitResult(
        estimates,
        {name: float(v) for name, v in zip(opt_params.keys()[n:], x[n:])},
        _rms(before, len(plant.labels)),
        _rms(after, len(plant.labels)),
        alpha,
        float(np.linalg.cond(np.asarray(result.jac)[:, :n])),
        logs,
        [p[0].data for p in replay_before],
        [p[0].data for p in replay_after],
        plant.labels,
        {"models_sequences": models_sequences, "initial_params": initial_params, "opt_params": opt_params,
         "residual_fn": fn, "opt_result": result},
    )
