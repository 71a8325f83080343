"""A plugin for the reset-timing tests: the example PID, its every build (and the process it is
built in), reset and first call written to the file $MRRSIM_RESET_LOG (one line each, from any
process: a Dask worker's too)."""

import multiprocessing
import os
from pathlib import Path
from typing import Literal

from mrrsim.control import register_controller
from mrrsim.plugins import load_plugin

pid = load_plugin(str(Path(__file__).resolve().parents[2] / "examples" / "plugins" / "pid_controller.py"))


def _log(*fields) -> None:
    with open(os.environ["MRRSIM_RESET_LOG"], "a") as log:
        log.write(" ".join(map(str, fields)) + "\n")


class CountingPID(pid.PID):
    def __init__(self, *gains):
        super().__init__(*gains)
        self.key, self.called = f"{os.getpid()}:{id(self)}", False
        _log("built", self.key, *self.kp.shape)
        _log("in", self.key, multiprocessing.current_process().name.replace(" ", "_"))

    def reset(self, batch, n_joints):
        _log("reset", self.key, batch, n_joints)
        super().reset(batch, n_joints)

    def __call__(self, e, e_dot, dt):
        if not self.called:
            self.called = True
            _log("call", self.key, *e.shape)
        return super().__call__(e, e_dot, dt)


class CountingPIDController(pid.PIDController):
    type: Literal["counting_pid"]


register_controller(
    "counting_pid", CountingPIDController, lambda rows, n: CountingPID(*pid.gains(rows, n)), stack_key=lambda row: ()
)
