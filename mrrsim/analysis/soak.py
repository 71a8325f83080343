"""The soak criteria: does a controller hold up over a long noisy run? Judged from the
per-interval metrics of results.json's (and a sweep point's) ``runs``, joint by joint:

- no saturation chatter: RMS torque in the last interval ≤ 1.5 × the baseline's (PD's) on the
  same robot, point and joint;
- no creeping error: MSE in the last interval ≤ 1.2 × the run's best interval;
- no worse than the baseline: MSE in the last interval ≤ the baseline's (PD's) there;
- Θ settled: max |Θ − Θ₀| in the last interval ≤ 1.05 × that in the interval before (only for a
  controller that adapts; 0 after 0 counts as settled).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Sequence

RMS_LIMIT, MSE_LIMIT, BASELINE_MSE_LIMIT, DRIFT_LIMIT = 1.5, 1.2, 1.0, 1.05


@dataclasses.dataclass(frozen=True)
class SoakCheck:
    """One run's joint: the four ratios against their limits (``drift_ratio`` None: nothing adapts)."""

    point: dict[str, Any]
    robot: str
    controller: str
    joint: int
    last_mse: float
    rms_ratio: float
    mse_ratio: float
    baseline_mse_ratio: float
    drift_ratio: float | None

    @property
    def passed(self) -> bool:
        drift_ok = self.drift_ratio is None or self.drift_ratio <= DRIFT_LIMIT
        return (
            self.rms_ratio <= RMS_LIMIT
            and self.mse_ratio <= MSE_LIMIT
            and self.baseline_mse_ratio <= BASELINE_MSE_LIMIT
            and drift_ok
        )


def _ratio(num: float, den: float) -> float:
    if den == 0:
        return 1.0 if num == 0 else math.inf
    return num / den


def soak_checks(records: Sequence[dict[str, Any]], baseline: str) -> list[SoakCheck]:
    """The checks of every run of every record (``{"values": …, "runs": [...]}``); a failed run,
    or one without intervals, fails every check (ratios ∞)."""
    out = []
    for record in records:
        runs = record["runs"]
        base = {r["robot"]: r for r in runs if r["controller"] == baseline and "intervals" in r}
        for r in runs:
            intervals = r.get("intervals")
            joints = len(base[r["robot"]]["intervals"]["rms_torque_nm"][-1]) if r["robot"] in base else 1
            for j in range(joints):
                if r.get("failed") or intervals is None or r["robot"] not in base:
                    out.append(
                        SoakCheck(
                            record["values"],
                            r["robot"],
                            r["controller"],
                            j + 1,
                            math.nan,
                            math.inf,
                            math.inf,
                            math.inf,
                            None,
                        )
                    )
                    continue
                mse = [row[j] for row in intervals["mse_deg2"]]
                rms = intervals["rms_torque_nm"][-1][j]
                reference = base[r["robot"]]["intervals"]
                drift = intervals.get("max_theta_drift")
                out.append(
                    SoakCheck(
                        record["values"],
                        r["robot"],
                        r["controller"],
                        j + 1,
                        mse[-1],
                        _ratio(rms, reference["rms_torque_nm"][-1][j]),
                        _ratio(mse[-1], min(mse)),
                        _ratio(mse[-1], reference["mse_deg2"][-1][j]),
                        None if drift is None or len(drift) < 2 else _ratio(drift[-1][j], drift[-2][j]),
                    )
                )
    return out


def checks_table(checks: Sequence[SoakCheck]) -> str:
    """The checks as a markdown table, failures marked."""
    lines = [
        (
            f"| point | robot | controller | joint | last MSE (deg²) | RMS τ / PD's (≤ {RMS_LIMIT}) | "
            f"MSE / best (≤ {MSE_LIMIT}) | MSE / PD's (≤ {BASELINE_MSE_LIMIT:g}) | "
            f"Θ drift / previous (≤ {DRIFT_LIMIT}) | passes |"
        ),
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in checks:
        point = ", ".join(f"{k} = {v}" for k, v in c.point.items())
        drift = "–" if c.drift_ratio is None else f"{c.drift_ratio:.3f}"
        lines.append(
            f"| {point} | {c.robot} | {c.controller} | {c.joint} | {c.last_mse:.4g} | {c.rms_ratio:.3f} | "
            f"{c.mse_ratio:.3f} | {c.baseline_mse_ratio:.3f} | {drift} | {'yes' if c.passed else '**no**'} |"
        )
    return "\n".join(lines)
