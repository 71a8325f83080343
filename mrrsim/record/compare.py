"""An experiment-level Rerun recording that overlays the controllers: ``compare.rrd`` in a run directory.

Each run's own ``.rrd`` uses the same entity paths, so two runs cannot share a plot. This file
holds one recording (``<run directory>/compare``) built from the run's MCAP files (which carry every
series, :mod:`mrrsim.record.reader`), on the ``sim_time`` timeline (s):

- ``/<robot>/joint{j}/error/<controller>``: e = q_d − q, deg (the figures' unit);
- ``/<robot>/joint{j}/torque/<controller>``: the applied τ, N·m.

Each controller keeps the colour it has in the figures (matplotlib's ``C0``, ``C1``, … in the
config's order). The default blueprint has a tab per robot and, per joint, the controllers' errors
in one plot above their torques in another.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from mrrsim.record.reader import RecordedRun, read_run
from mrrsim.record.rerun_file import APPLICATION, TIMELINE
from mrrsim.record.results import slug

COMPARE = "compare.rrd"


def _order(runs: list[RecordedRun]) -> tuple[list[str], list[str], dict[str, int]]:
    """Robots and controllers in the config's order, and each robot's joint count."""
    config = runs[0].config
    controllers = [c["name"] for c in config["controllers"]]
    joints = {r.robot: r.trace.q.shape[1] for r in runs}
    robots = list(dict.fromkeys(run.robot for run in runs))
    return robots, controllers, joints


def blueprint(robots: list[str], joints: dict[str, int]) -> rrb.Blueprint:
    """A tab per robot; per joint a column of the controllers' errors over their torques."""
    tabs = [
        rrb.Horizontal(
            *[
                rrb.Vertical(
                    rrb.TimeSeriesView(origin=f"/{slug(robot)}/joint{j}/error", name=f"{robot} joint {j}: e (deg)"),
                    rrb.TimeSeriesView(origin=f"/{slug(robot)}/joint{j}/torque", name=f"{robot} joint {j}: τ (N·m)"),
                )
                for j in range(1, joints[robot] + 1)
            ],
            name=robot,
        )
        for robot in robots
    ]
    return rrb.Blueprint(rrb.Tabs(*tabs), rrb.TimePanel(timeline=TIMELINE))


def write_comparison(paths: list[Path], out: Path) -> Path:
    """Write ``out`` (an .rrd) from the MCAP files ``paths`` of one run directory; returns ``out``."""
    runs = [read_run(p) for p in paths]
    if not runs:
        raise ValueError("no recordings to compare")
    robots, controllers, joints = _order(runs)
    out = Path(out)
    rec = rr.RecordingStream(APPLICATION, recording_id=f"{out.parent.name}/compare", send_properties=False)
    rec.save(out, default_blueprint=blueprint(robots, joints))
    rec.send_recording_name(f"{runs[0].config['name']}: controllers compared")
    from matplotlib.colors import to_rgb

    for run in runs:
        index = controllers.index(run.controller) if run.controller in controllers else len(controllers)
        color = np.round(np.array(to_rgb(f"C{index % 10}")) * 255).astype(np.uint8)  # the figures' colour
        time = [rr.TimeColumn(TIMELINE, duration=run.trace.t)]
        for j in range(joints[run.robot]):
            for entity, values in (("error", np.degrees(run.trace.e[:, j])), ("torque", run.trace.tau[:, j])):
                path = f"/{slug(run.robot)}/joint{j + 1}/{entity}/{slug(run.controller)}"
                rec.log(path, rr.SeriesLines(names=[run.controller], colors=[color]), static=True)
                rec.send_columns(path, indexes=time, columns=rr.Scalars.columns(scalars=values))
    rec.flush()
    rec.disconnect()
    return out
