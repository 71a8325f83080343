"""A tracking controller as dependency-free C99: the law's kernels in C over the workspace that the
compiled path packs, its parameters baked in as constants.

The C (``c/kernels.c``, one file) is a second implementation of each kernel of
:mod:`mrrsim.control.kernels` and :mod:`mrrsim.fuzzy.kernels`, on purpose: it is a product for
another platform. Three things keep the two from drifting apart:

- the C reads the same flat arrays the kernels read (the controller's ``tracking`` floats and
  layout, each law member's ``values`` and ``layout``), copied here from a controller after its
  :meth:`~mrrsim.control.tracking.TrackingController.reset`, so no parameter is packed twice;
- every index and code the C uses (``E``, ``THETA``, ``N_RULES``, the engines' and membership
  functions' codes) is ``#define``\\ d here from the Python kernels' own constants;
- :data:`C_KERNELS` maps each compiled kernel to its C function; a law whose kernel has none is
  refused by name, and tests/control/test_export_c.py runs every registered controller type and
  engine tick by tick against the compiled path.

The API (``controller.h``): ``mrrsim_init``/``mrrsim_reset`` (the state as after mrrsim's reset:
Θ = Θ₀, Ŵ = 0, the rate filter fresh), ``mrrsim_step(c, t, q_meas, tau_out)`` at the control
rate, the state in one caller-owned ``mrrsim_controller``; no heap, no dependency beyond
``<math.h>``. ``tau_out`` is saturated at the joints' torque limits; ``c->tau_command`` keeps
the command before saturation. Double precision, or float (``precision="float"``).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Sequence

import numpy as np

from mrrsim.control import kernels as ck
from mrrsim.control.baseline import KINDS
from mrrsim.control.reference import PointToPoint
from mrrsim.control.tracking import TrackingController
from mrrsim.control.layout import INDICES
from mrrsim.fuzzy.engines import ENGINE_CODES
from mrrsim.fuzzy.membership import kernel_codes

#: Each compiled kernel and its C call (``linear``: the fuzzy tick for engines linear in the rule outputs).
C_KERNELS = {
    ck.pd_tick: "pd_tick(t, q, c->tracking, c->tracking_layout, c->values{k}, LAYOUT{k})",
    ck.joint_tick: "joint_tick(t, q, c->tracking, c->tracking_layout, c->values{k}, LAYOUT{k})",
    ck.fuzzy_linear_tick: "fuzzy_tick(t, q, c->tracking, c->tracking_layout, c->values{k}, LAYOUT{k}, 1)",
    ck.fuzzy_reduced_tick: "fuzzy_tick(t, q, c->tracking, c->tracking_layout, c->values{k}, LAYOUT{k}, 0)",
}

#: The Python constants the C names, by module: the tracking layout, PD's and the fuzzy law's.
#: Every #define of the C: the workspaces' indices (mrrsim.control.layout), the engines' and the
#: membership classes' kernel codes, each from where it is declared.
_DEFINES = {
    **INDICES,
    **{f"ENGINE_{name}": code for name, code in ENGINE_CODES.items()},
    **{f"MF_{name}": code for name, code in kernel_codes().items()},
}
_MATH = ("SIN", "COS", "EXP", "SQRT", "POW", "FABS", "RINT", "TANH")
#: The fuzzy kernels, whose layouts carry the rule base's sizes.
_FUZZY = (ck.fuzzy_linear_tick, ck.fuzzy_reduced_tick)


class ExportError(ValueError):
    """A controller the C export cannot write, and why."""


def _literal(value: float) -> str:
    """A double's C literal that reads back exactly (C99's INFINITY and NAN for those)."""
    if np.isnan(value):
        return "NAN"
    return repr(float(value)) if np.isfinite(value) else ("INFINITY" if value > 0 else "-INFINITY")


def _floats(name: str, values: np.ndarray) -> str:
    body = ",".join(_literal(v) for v in np.ravel(values))
    return f"static const real_t {name}[{max(np.size(values), 1)}] = {{{body or '0'}}};"


def _ints(name: str, values: np.ndarray) -> str:
    body = ",".join(str(int(v)) for v in np.ravel(values))
    return f"static const idx {name}[{max(np.size(values), 1)}] = {{{body or '0'}}};"


def c_sources(
    controller: TrackingController, torque_limit: Sequence[float], comment: str, precision: str = "double"
) -> dict[str, str]:
    """``controller.h``, ``controller.c``, ``harness.c`` and ``Makefile`` for ``controller``, reset
    for one batch row (the angles of one robot) with a MultiSine (a sine is one) or PointToPoint
    reference and a rate estimator the kernels run; ``torque_limit`` (N·m per joint)
    saturates the output; ``comment`` heads both files."""
    if precision not in ("double", "float"):
        raise ExportError(f"precision is 'double' or 'float', got {precision!r}")
    runner = controller.runner
    if runner is None or runner.batch != 1:
        raise ExportError("export a TrackingController reset for one batch row: reset(q) with q of shape (J,)")
    given = runner.tracking_layout[ck.TRACK_COMPONENTS] == 0  # the reference is not the kernels' MultiSine
    if given and not isinstance(controller.reference, PointToPoint):
        raise ExportError(
            f"the reference {type(controller.reference).__name__} has no C export (the kernels' MultiSine and "
            "PointToPoint have)"
        )
    members = runner.members
    missing = [m for m in members if m.kernel not in C_KERNELS]
    if missing:
        law = missing[0].law if missing[0].kernel is None else missing[0].kernel
        raise ExportError(f"the law {getattr(law, '__name__', type(law).__name__)} has no C export")
    if runner.needs:
        member = next(m for m in members if m.needs)
        codes = {code: name for name, (code, _) in KINDS.items()}
        name = codes[int(member.layout[ck.JL_KIND])] if member.kernel is ck.joint_tick else "user's"
        raise ExportError(
            f"the {name} law needs the robot's model ({', '.join(sorted(runner.needs))}), which the C export does "
            "not carry: export a model-free law (PD, PID, sliding mode without uses_model, the fuzzy laws)"
        )
    joints = runner.n_joints
    limits = np.broadcast_to(np.asarray(torque_limit, dtype=float), (joints,))
    sizes = {"MAX_JOINTS": joints, "MAX_RULES": 1, "MAX_ATOMS": 1, "MAX_PAIRS": 1, "MAX_FEATURES": 1}
    for m in members:
        if m.kernel in _FUZZY:
            for key, flag in (("MAX_RULES", ck.N_RULES), ("MAX_ATOMS", ck.N_ATOMS)):
                sizes[key] = max(sizes[key], int(m.layout[flag]))
            sizes["MAX_PAIRS"] = max(sizes["MAX_PAIRS"], int(m.layout[ck.N_PAIRS]))
            sizes["MAX_FEATURES"] = max(sizes["MAX_FEATURES"], int(m.layout[ck.N_FEATURES]))
    law = members[0]
    theta = 2 * int(law.layout[ck.N_RULES]) if law.kernel in _FUZZY and law.layout[ck.ADAPTS] else 0
    header = _header(comment, precision, joints, sizes, [m.values.size for m in members], runner, theta)
    reference = _point_to_point(controller.reference) if given else ""
    source = _source(comment, members, runner, limits, _private(precision, sizes), reference)
    source += _parts(law.kernel, theta)
    return {"controller.h": header, "controller.c": source, "harness.c": HARNESS, "Makefile": MAKEFILE}


def _header(comment: str, precision: str, joints: int, sizes: dict, member_sizes: list[int], runner, theta: int) -> str:
    """The public header: only ``mrrsim_``-prefixed names, so that it can sit in a robot's firmware."""
    members = "\n".join(f"    mrrsim_real values{k}[{size}];" for k, size in enumerate(member_sizes))
    return f"""/* {comment}
 *
 * mrrsim_init / mrrsim_reset: the state as after mrrsim's reset (Θ = Θ₀, Ŵ = 0, the rate filter fresh).
 * mrrsim_step(c, t, q_meas, tau_out): one control tick at time t (s) with the measured joint angles (rad);
 * tau_out gets the joint torques (N·m) saturated at the torque limits, c->tau_command the command before
 * saturation. It returns 0, or 1 + the joint whose input no lower membership function covers.
 * Generated by mrrsim; do not edit: export again. */
#ifndef MRRSIM_CONTROLLER_H
#define MRRSIM_CONTROLLER_H

#define MRRSIM_JOINTS {joints}
#define MRRSIM_PERIOD {float(runner.tracking[ck.PERIOD])!r}
typedef {"float" if precision == "float" else "double"} mrrsim_real;
typedef long long mrrsim_index;

typedef struct {{
    mrrsim_real tracking[{runner.tracking.size}];
    mrrsim_index tracking_layout[{runner.tracking_layout.size}];
{members}
    mrrsim_real tau_command[MRRSIM_JOINTS];
}} mrrsim_controller;

void mrrsim_init(mrrsim_controller *c);
void mrrsim_reset(mrrsim_controller *c);
int mrrsim_step(mrrsim_controller *c, mrrsim_real t, const mrrsim_real q_meas[MRRSIM_JOINTS],
                mrrsim_real tau_out[MRRSIM_JOINTS]);
/* For a host's foreign-function call (Python's ctypes) in either precision: the struct's size, the
 * joints, and mrrsim_step on doubles, the command before saturation into command_out. */
unsigned long mrrsim_size(void);
int mrrsim_joints(void);
int mrrsim_step_double(mrrsim_controller *c, double t, const double *q_meas, double *tau_out, double *command_out);
/* The law's parts at the last step, per joint: u_PD, u_fuzzy and u_e (zero where the law has none), and
 * Θ (J × MRRSIM_THETA, row-major; MRRSIM_THETA is 0 where Θ does not adapt). */
#define MRRSIM_THETA {theta}
void mrrsim_parts(const mrrsim_controller *c, double *u_pd, double *u_fuzzy, double *u_e, double *theta);

#endif
"""


def _private(precision: str, sizes: dict) -> str:
    """controller.c's own names: the real and index types, the math of its precision, the scratch sizes."""
    single = precision == "float"
    math_names = "\n".join(f"#define {n} {n.lower()}{'f' if single else ''}" for n in _MATH)
    return "\n".join(
        [
            "#include <math.h>",
            "typedef mrrsim_real real_t;",
            "typedef mrrsim_index idx;",
            math_names,
            f"#define TINY {'1.17549435e-38f' if single else '2.2250738585072014e-308'}",
            *(f"#define {k} {v}" for k, v in sizes.items()),
        ]
    )


def _source(comment: str, members, runner, limits: np.ndarray, private: str, reference: str) -> str:
    defines = [f"#define {name} {value}" for name, value in _DEFINES.items()]
    tables = [_floats("TRACKING0", runner.tracking), _ints("TRACKING_LAYOUT0", runner.tracking_layout)]
    tables.append(_floats("TORQUE_LIMIT", limits))
    for k, m in enumerate(members):
        tables += [_floats(f"VALUES{k}", m.values), _ints(f"LAYOUT{k}", m.layout)]
    copies = "\n".join(
        f"    for (idx i = 0; i < {m.values.size}; i++) c->values{k}[i] = VALUES{k}[i];" for k, m in enumerate(members)
    )
    calls = "\n".join(
        f"    status = {C_KERNELS[m.kernel].format(k=k)};\n    if (status) return status;"
        for k, m in enumerate(members)
    )
    kernels = resources.files("mrrsim.control").joinpath("c/kernels.c").read_text()
    return f"""/* {comment} */
#include "controller.h"
{private}

{chr(10).join(defines)}

{chr(10).join(tables)}

{kernels}
{reference}
void mrrsim_reset(mrrsim_controller *c) {{
    (void)pd_tick; (void)joint_tick; (void)fuzzy_tick;  /* each export calls the kernels its law has */
    for (idx i = 0; i < {runner.tracking.size}; i++) c->tracking[i] = TRACKING0[i];
    for (idx i = 0; i < {runner.tracking_layout.size}; i++) c->tracking_layout[i] = TRACKING_LAYOUT0[i];
{copies}
    for (idx j = 0; j < MRRSIM_JOINTS; j++) c->tau_command[j] = 0.0;
}}

void mrrsim_init(mrrsim_controller *c) {{ mrrsim_reset(c); }}

int mrrsim_step(mrrsim_controller *c, mrrsim_real t, const mrrsim_real q_meas[MRRSIM_JOINTS],
                mrrsim_real tau_out[MRRSIM_JOINTS]) {{
    const real_t *q = q_meas;
    int status = 0;
{"    point_to_point(t, c->tracking, c->tracking_layout);" if reference else ""}
{calls}
    c->tracking_layout[TRACK_FRESH] = 0;
    for (idx j = 0; j < MRRSIM_JOINTS; j++) {{
        real_t u = c->tracking[c->tracking_layout[TAU] + j], limit = TORQUE_LIMIT[j];
        c->tau_command[j] = u;
        tau_out[j] = u > limit ? limit : (u < -limit ? -limit : u);
    }}
    return status;
}}

unsigned long mrrsim_size(void) {{ return (unsigned long)sizeof(mrrsim_controller); }}

int mrrsim_joints(void) {{ return MRRSIM_JOINTS; }}

int mrrsim_step_double(mrrsim_controller *c, double t, const double *q_meas, double *tau_out, double *command_out) {{
    real_t q[MRRSIM_JOINTS], tau[MRRSIM_JOINTS];
    for (idx j = 0; j < MRRSIM_JOINTS; j++) q[j] = (real_t)q_meas[j];
    int status = mrrsim_step(c, (real_t)t, q, tau);
    for (idx j = 0; j < MRRSIM_JOINTS; j++) {{ tau_out[j] = tau[j]; command_out[j] = c->tau_command[j]; }}
    return status;
}}
"""


def write_inputs(t: np.ndarray, q: np.ndarray, path: Path) -> Path:
    """The harness's input file: a line "t,q_1,…,q_J" per tick (t in s, q in rad), every digit kept."""
    path.write_text("".join(",".join(repr(float(v)) for v in (tk, *qk)) + "\n" for tk, qk in zip(t, q)))
    return path


def _point_to_point(reference: PointToPoint) -> str:
    """The minimum-jerk reference (:class:`~mrrsim.control.reference.PointToPoint`) in C, its start,
    goal, duration and t0 baked in: q_d, q̇_d and q̈_d into the controller's floats before the kernels
    run, as the Runner writes them in Python (its operations in NumPy's order)."""
    return f"""{_floats("P2P_START", reference.start)}
{_floats("P2P_GOAL", reference.goal)}
static void point_to_point(real_t t, real_t *tracking, const idx *tl) {{
    real_t s = (t - {_literal(reference.t0)}) / {_literal(reference.duration)};
    s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
    int inside = s > 0 && s < 1;
    real_t shape = POW(s, 3.0) * (10 - 15 * s + 6 * (s * s));
    real_t rate = inside ? 30 * (s * s) * ((1 - s) * (1 - s)) / {_literal(reference.duration)} : 0.0;
    real_t acceleration = inside ? 60 * s * (1 - s) * (1 - 2 * s) / {_literal(reference.duration ** 2)} : 0.0;
    for (idx j = 0; j < MRRSIM_JOINTS; j++) {{
        real_t delta = P2P_GOAL[j] - P2P_START[j];
        tracking[tl[Q_D] + j] = P2P_START[j] + delta * shape;
        tracking[tl[QD_D] + j] = delta * rate;
        tracking[tl[QDD_D] + j] = delta * acceleration;
    }}
}}
"""


def _parts(kernel, theta: int) -> str:
    """mrrsim_parts for a one-row law: PD's u_PD, a joint-space baseline's u_PD, or the fuzzy law's
    u_PD, u_fuzzy, u_e and Θ."""
    if kernel is ck.pd_tick:
        body = "u_pd[j] = c->values0[LAYOUT0[PD_U] + j]; u_fuzzy[j] = 0.0; u_e[j] = 0.0;"
    elif kernel is ck.joint_tick:
        body = "u_pd[j] = c->values0[LAYOUT0[JL_U_PD] + j]; u_fuzzy[j] = 0.0; u_e[j] = 0.0;"
    else:
        body = (
            "u_pd[j] = c->values0[LAYOUT0[U_PD] + j]; u_fuzzy[j] = c->values0[LAYOUT0[U_FUZZY] + j]; "
            "u_e[j] = LAYOUT0[COMPENSATED] ? c->values0[LAYOUT0[U_E] + j] : 0.0;"
        )
    copy = f"for (idx k = 0; k < {theta}; k++) theta[j * {theta} + k] = c->values0[LAYOUT0[THETA] + j * {theta} + k];"
    return f"""
void mrrsim_parts(const mrrsim_controller *c, double *u_pd, double *u_fuzzy, double *u_e, double *theta) {{
    for (idx j = 0; j < MRRSIM_JOINTS; j++) {{
        {body}
        {copy if theta else "(void)theta;"}
    }}
}}
"""


HARNESS = r"""/* The host harness: one tick per CSV line "t,q_1,...,q_J" on stdin, one line
 * "t,tau_1..J,command_1..J,u_pd_1..J,u_fuzzy_1..J,u_e_1..J,theta_1..(J*MRRSIM_THETA)" on stdout
 * (17 significant digits). */
#include <stdio.h>
#include "controller.h"

int main(void) {
    mrrsim_controller c;
    mrrsim_real q[MRRSIM_JOINTS], tau[MRRSIM_JOINTS];
    double t, value, u_pd[MRRSIM_JOINTS], u_fuzzy[MRRSIM_JOINTS], u_e[MRRSIM_JOINTS];
    double theta[MRRSIM_JOINTS * MRRSIM_THETA + 1];
    mrrsim_init(&c);
    while (scanf(" %lf", &t) == 1) {
        for (int j = 0; j < MRRSIM_JOINTS; j++) {
            if (scanf(" ,%lf", &value) != 1) return 2;
            q[j] = (mrrsim_real)value;
        }
        int status = mrrsim_step(&c, (mrrsim_real)t, q, tau);
        if (status) { fprintf(stderr, "uncovered input at joint %d, t = %.17g\n", status - 1, t); return 3; }
        printf("%.17g", t);
        for (int j = 0; j < MRRSIM_JOINTS; j++) printf(",%.17g", (double)tau[j]);
        for (int j = 0; j < MRRSIM_JOINTS; j++) printf(",%.17g", (double)c.tau_command[j]);
        mrrsim_parts(&c, u_pd, u_fuzzy, u_e, theta);
        for (int j = 0; j < MRRSIM_JOINTS; j++) printf(",%.17g", u_pd[j]);
        for (int j = 0; j < MRRSIM_JOINTS; j++) printf(",%.17g", u_fuzzy[j]);
        for (int j = 0; j < MRRSIM_JOINTS; j++) printf(",%.17g", u_e[j]);
        for (int k = 0; k < MRRSIM_JOINTS * MRRSIM_THETA; k++) printf(",%.17g", theta[k]);
        printf("\n");
    }
    return 0;
}
"""

MAKEFILE = """# The host build: make; ./harness < inputs.csv > commands.csv
CC ?= cc
CFLAGS ?= -std=c99 -O2 -Wall -Wextra
harness: harness.c controller.c controller.h
\t$(CC) $(CFLAGS) -o harness harness.c controller.c -lm
libcontroller.so: controller.c controller.h
\t$(CC) $(CFLAGS) -fPIC -shared -o libcontroller.so controller.c -lm
"""
