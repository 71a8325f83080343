"""Where the compensator u_e matters: MSE with and without it, on the paper suite and beyond.

    python scripts/compensator_effect.py [--duration 60] [--only NAME ...]
    python scripts/compensator_effect.py --hour

For each condition, the paper suite's controllers run beside a copy of each fuzzy controller with
the default compensator (``compensator: {}``), PD as the baseline. Conditions: the paper suite
(90°, 0.05 Hz), a 0.2 Hz sine of 90° (also under 0.1° of encoder noise), a 0.5 Hz sine of 45° (at 90° and 0.5 Hz every controller,
PD included, leaves the joints' 12.6 rad/s rate limit: the robot cannot follow it), a multi-sine,
the 10 kg payload, and the three-joint robot (Λ of its third joint = its second's), the last two
also at 0.2 Hz.

Printed per robot: max ‖f₂‖ = max ‖V_m(q, q̇)(q̇_d + Λ_SI e)‖ along the PD run (N·m; what u_e is to
approximate), the MSE (deg²) per joint of each fuzzy controller without → with u_e, and, as (b)
of the issue asks, the online weights' error: the RMS of ‖f₂ − u_e‖ over the run's last quarter
against the RMS of ‖f₂‖ there (f₂ from MuJoCo along the compensated run's own trajectory), and how
much of that miss a multiple of the gravity torque G(q) explains.
"""

from __future__ import annotations

import argparse
import platform
import time

import mujoco
import numpy as np

from mrrsim.config import validate
from mrrsim.config.experiment import ExperimentConfig
from mrrsim.config.overrides import set_key
from mrrsim.control.compensator import CompensatorConfig
from mrrsim.experiment.coriolis_fit import f2_along
from mrrsim.experiment.suite import plan, run_batches
from mrrsim.resources import configs_dir
from mrrsim.robot import RobotReadout
from mrrsim.sweep.points import resolved_base

MULTISINE = {
    "kind": "multisine",
    "components": [
        {"amplitude_deg": 45.0, "frequency_hz": 0.1},
        {"amplitude_deg": 20.0, "frequency_hz": 0.35, "phase_deg": [0.0, 90.0]},
        {"amplitude_deg": 8.0, "frequency_hz": 0.8, "phase_deg": [45.0, 0.0]},
    ],
}
THREE_JOINTS = {
    "robots": ["three_joint"],
    "controllers.T1 varying.lambda": [0.5, 0.4, 0.4],
    "controllers.IT2 varying.lambda": [1.0, 1.9, 1.9],
}
CONDITIONS = {
    "paper": {},
    "sine 0.2 Hz": {"reference.frequency_hz": 0.2},
    "sine 0.2 Hz, 0.1° noise": {"reference.frequency_hz": 0.2, "sensor.noise_std_deg": 0.1},
    "sine 0.5 Hz, 45°": {"reference.frequency_hz": 0.5, "reference.amplitude_deg": 45.0},
    "multi-sine": {"reference": MULTISINE},
    "payload 10 kg": {"robots.*.modules.payload.params.mass": 10.0},
    "payload 10 kg, 0.2 Hz": {"robots.*.modules.payload.params.mass": 10.0, "reference.frequency_hz": 0.2},
    "three joints": THREE_JOINTS,
    "three joints, 0.2 Hz": {**THREE_JOINTS, "reference.frequency_hz": 0.2},
}
SUFFIX = " + u_e"


def condition(assignments: dict, duration: float) -> ExperimentConfig:
    """The paper suite with ``assignments`` and a compensated copy of each fuzzy controller."""
    inside_robots = {k: v for k, v in assignments.items() if k.startswith("robots.")}
    before = {k: v for k, v in assignments.items() if k not in inside_robots}
    data = resolved_base(configs_dir() / "paper_handtuned.yaml", {"sim.duration": duration, **before})
    for key, value in inside_robots.items():  # reach the standard robots' modules, written out
        set_key(data, key, value)
    controllers = []
    for c in data["controllers"]:
        controllers.append(c)
        if c["type"] != "pd":
            controllers.append({**c, "name": c["name"] + SUFFIX, "compensator": {}})
    data["controllers"] = controllers
    return validate(data, ExperimentConfig, "compensator_effect")


def online_error(model, result, lam: np.ndarray) -> tuple[float, float, tuple[float, float] | None]:
    """RMS ‖f₂ − u_e‖ and RMS ‖f₂‖ over the run's last quarter (N·m), and the multiple k of the
    gravity torque G(q) that fits u_e − f₂ there by least squares with the share of ‖u_e − f₂‖² it
    explains (None without gravity)."""
    _, _, _, f2 = f2_along(model, result, lam)
    last = slice(3 * len(f2) // 4, None)
    miss = result.trace.controller["u_e"][last] - f2[last]
    gravity = gravity_along(model, result.trace.q[last])
    rms = float(np.sqrt(np.mean(np.sum(miss**2, axis=-1))))
    size = float(np.sqrt(np.mean(np.sum(f2[last] ** 2, axis=-1))))
    if not np.any(gravity):
        return rms, size, None
    k = np.sum(miss * gravity) / np.sum(gravity**2)
    return rms, size, (float(k), float(1.0 - np.sum((miss - k * gravity) ** 2) / np.sum(miss**2)))


def gravity_along(model, q: np.ndarray) -> np.ndarray:
    """G(q) in N·m at each sample of joint angles q (N, J): MuJoCo's bias force at rest."""
    robot = RobotReadout.from_model(model)
    data = mujoco.MjData(model)
    out = np.empty(q.shape)
    for n, angles in enumerate(q):
        data.qpos[robot.qpos_adr], data.qvel[:] = angles, 0.0
        mujoco.mj_forward(model, data)
        out[n] = data.qfrc_bias[robot.dof_adr]
    return out


def hour_long() -> None:
    """An hour at 0.2 Hz under 0.1° of encoder noise: IT2 varying without and with u_e, MSE and RMS τ
    per 5-minute interval (first, best, last), the soak suite's checks of creep and chatter."""
    config = condition(
        {"reference.frequency_hz": 0.2, "sensor.noise_std_deg": 0.1, "window.interval": 300.0},
        3600.0,
    )
    keep = [c for c in config.controllers if c.name in ("PD", "IT2 varying", "IT2 varying" + SUFFIX)]
    config = config.model_copy(update={"controllers": keep})
    start = time.perf_counter()
    results = [r for batch in run_batches(config, True) for r in batch]
    print(f"\nan hour at 0.2 Hz, 0.1° noise, {len(results)} runs in {time.perf_counter() - start:.0f} s")
    print("| robot | controller | joint | MSE first / best / last 5 min (deg²) | last / best | RMS τ last (N·m) |")
    print("|---|---|---|---|---|---|")
    for r in results:
        if r.intervals is None:
            print(f"| {r.robot} | {r.controller} | – | failed: {r.failure} | | |")
            continue
        mse, rms = r.intervals.mse_deg2, r.intervals.rms_torque
        for j in range(mse.shape[1]):
            first, best, last = mse[0, j], mse[:, j].min(), mse[-1, j]
            print(
                f"| {r.robot} | {r.controller} | {j + 1} | {first:.4g} / {best:.4g} / {last:.4g} | "
                f"{last / best:.3f} | {rms[-1, j]:.3g} |"
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    parser.add_argument("--only", nargs="*", default=None, help="conditions to run (default: all)")
    parser.add_argument("--hour", action="store_true", help="only the hour-long noisy run (hour_long)")
    args = parser.parse_args()
    if args.hour:
        hour_long()
        return
    print(
        f"mujoco {mujoco.__version__}, numpy {np.__version__}, Python {platform.python_version()}, {args.duration:g} s runs"
    )
    print(
        "MSE in deg² per joint, without → with u_e (ratio); online: RMS ‖f₂ − u_e‖ / RMS ‖f₂‖ over the last quarter\n"
    )
    print(
        "| condition | robot | max ‖f₂‖ (N·m) | controller | MSE without u_e | MSE with u_e | with / without "
        "| online ‖f₂ − u_e‖ / ‖f₂‖ | share of ‖u_e − f₂‖² that k·G(q) explains |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for name, assignments in CONDITIONS.items():
        if args.only and name not in args.only:
            continue
        config = condition(assignments, args.duration)
        labels, batches = plan(config)
        model_of = {labels[r]: m for b in batches for (r, _), m in zip(b.pairs, b.models)}
        start = time.perf_counter()
        results = [r for batch in run_batches(config, False, planned=(labels, batches)) for r in batch]
        wall = time.perf_counter() - start
        by = {(r.robot, r.controller): r for r in results}
        for robot in labels:
            model = model_of[robot]
            n_joints = RobotReadout.from_model(model).n_joints
            lam = CompensatorConfig().lam(config.tuning, n_joints, "compensator")
            pd = by[robot, config.baseline]
            f2_max = "–" if pd.failure else f"{np.linalg.norm(f2_along(model, pd, lam)[3], axis=-1).max():.3g}"
            for c in config.controllers:
                if c.type == "pd" or c.name.endswith(SUFFIX):
                    continue
                plain, comp = by[robot, c.name], by[robot, c.name + SUFFIX]
                cells = []
                for r in (plain, comp):
                    cells.append(
                        f"failed: {r.failure}"
                        if r.metrics is None
                        else " / ".join(f"{v:.4g}" for v in r.metrics.mse_deg2)
                    )
                if plain.metrics is not None and comp.metrics is not None:
                    ratio = " / ".join(f"{v:.2f}" for v in comp.metrics.mse_deg2 / plain.metrics.mse_deg2)
                    miss, size, share = online_error(model, comp, lam)
                    online = f"{miss:.3g} / {size:.3g} = {miss / size:.2f}"
                    explained = "–" if share is None else f"{100 * share[1]:.0f} % (k = {share[0]:.2f})"
                else:
                    ratio = online = explained = "–"
                print(
                    f"| {name} | {robot} | {f2_max} | {c.name} | {cells[0]} | {cells[1]} | {ratio} | {online} | {explained} |"
                )
        print(f"<!-- {name}: {len(results)} runs in {wall:.1f} s -->")


if __name__ == "__main__":
    main()
