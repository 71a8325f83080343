"""The kernels' workspace layout from one source (mrrsim.control.layout): its indices against the
arrays the laws pack, and the C export's #defines against the same table and codes."""

from __future__ import annotations

import gc
import re
from typing import ClassVar

import numpy as np
import pytest

from mrrsim.config import load_experiment
from mrrsim.control import layout
from mrrsim.control.export_c import c_sources
from mrrsim.control.rate import RateFilter
from mrrsim.experiment.c_export import exported_controller
from mrrsim.fuzzy.engines import ENGINE_CODES, ENGINES
from mrrsim.fuzzy.membership import MembershipFunction, Trapezoidal, kernel_codes
from mrrsim.resources import configs_dir


def test_the_leading_floats_are_the_period_and_the_rate_filter_s_coefficients():
    """T, then A (3 × 3), B, C, D, s_q, s_v as RateFilter.coefficients() flattens them."""
    rate = RateFilter(0.01, np.eye(3) * 0.5, np.ones(3), np.ones(3), 0.0, np.zeros(3), np.zeros(3))
    assert layout.TRACK_FLOATS == 1 + rate.coefficients().size == 23
    assert (layout.PERIOD, layout.RATE_A, layout.RATE_B, layout.RATE_D) == (0, 1, 10, 16)


def test_each_group_s_indices_run_on_from_its_header():
    assert [layout.INDICES[i] for i, _ in layout.FUZZY_HEADER] == list(range(len(layout.FUZZY_HEADER)))
    first = [layout.INDICES[i] for i, _ in layout.FUZZY_SEGMENTS]
    assert first == list(range(layout.FUZZY_HEAD, layout.TABLES))
    assert layout.REF == layout.TRACK_HEAD == len(layout.TRACK_HEADER) and layout.PD_KP == layout.PD_HEAD == 2
    with pytest.raises(ValueError, match=r"declares \['KP'\] twice"):
        layout._once({"KP": 0}, {"KP": 3})


def test_the_c_export_defines_every_index_and_code_from_where_it_is_declared():
    """The generated controller.c #defines each layout index, engine code and membership code with
    its value, and no other index name."""
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", ["sensor.rate={kind: lowpass, cutoff_hz: 10.0}"])
    source = c_sources(*exported_controller(config, "IT2 varying", "parallel"), "x")["controller.c"]
    defined = dict(re.findall(r"^#define (\w+) (-?\d+)$", source, flags=re.M))
    expected = {**layout.INDICES, **{f"ENGINE_{k}": v for k, v in ENGINE_CODES.items()},
                **{f"MF_{k}": v for k, v in kernel_codes().items()}}  # fmt: skip
    assert {k: int(defined[k]) for k in expected if k in defined} == expected
    assert {e.kernel[0] for e in ENGINES.values()} <= set(ENGINE_CODES.values())


def test_membership_codes_are_each_class_s_own_and_a_shared_one_is_refused():
    assert kernel_codes()["TRAPEZOID"] == Trapezoidal.kernel_code == 0
    assert sorted(kernel_codes().values()) == list(range(len(kernel_codes())))

    class Twin(MembershipFunction):
        kernel_code: ClassVar[int] = 0
        kernel_name: ClassVar[str] = "TWIN"

    with pytest.raises(ValueError, match="share a kernel name or code"):
        kernel_codes()
    del Twin
    gc.collect()
    assert "TWIN" not in kernel_codes()
