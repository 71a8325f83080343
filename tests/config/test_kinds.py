"""The registry of config kinds (mrrsim.config.kinds.CONFIG_KINDS): every kind told by its own
keys, loaded, checked and driven through its entry."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest
from pydantic import BaseModel

from mrrsim.config import read_yaml
from mrrsim.config.kinds import CONFIG_KINDS, ConfigKind, config_kind, load_config, register_kind, resolve, undetected

ROOT = Path(__file__).resolve().parents[2]
#: Every shipped config document, by the kind its keys tell.
SHIPPED: dict[str | None, list[Path]] = {}
for _path in sorted((ROOT / "configs").rglob("*.yaml")) + sorted((ROOT / "examples").rglob("*.yaml")):
    SHIPPED.setdefault(config_kind(read_yaml(_path)), []).append(_path)


@pytest.mark.parametrize("name", list(CONFIG_KINDS))
def test_every_config_kind_is_told_by_its_marks_loads_and_names_its_check_and_driver(name):
    """Each kind: a shipped config is told to be of it (a selection never empty), loads through
    the registry into its schema, and its check and driver are functions; its marks are its own."""
    kind = CONFIG_KINDS[name]
    assert SHIPPED.get(name), f"no shipped config of kind {name}"
    for path in SHIPPED[name]:
        config = load_config(name, path)
        schema = resolve(kind.schema)
        expected = schema if isinstance(schema, type) else schema(read_yaml(path), str(path))
        assert isinstance(config, expected) and issubclass(expected, BaseModel), path
    for ref in (kind.check, kind.driver):
        assert inspect.isfunction(resolve(ref)), ref
    assert list(inspect.signature(resolve(kind.check)).parameters)[:3] == ["path", "overrides", "plugins"]
    others = {m for other, k in CONFIG_KINDS.items() if other != name for m in k.marks}
    assert not set(kind.marks) & others
    if kind.saved is not None:  # a job's saved config is named after it
        assert kind.saved == f"{name}.yaml" and kind.folder


def test_a_document_with_two_kinds_marks_is_the_kind_tried_first():
    """A calibration has a tuning study's budget: and its own tolerance:; a sweep names a base
    experiment's controllers; detection goes by priority, not by the order of the keys."""
    assert config_kind({"budget": 4, "tolerance": 0.1, "controllers": []}) == "calibrate"
    assert config_kind({"controllers": [], "axes": []}) == "sweep"
    assert config_kind({"controllers": [], "held_out": {}}) == "tune"
    assert config_kind({"name": "x"}) is None and config_kind([1]) is None
    message = undetected("x.yaml")
    for kind in CONFIG_KINDS.values():  # every kind's marks are named, calibrate's included
        assert all(f"{m}:" in message for m in kind.marks), kind.title


def test_a_kind_is_one_entry_and_its_marks_must_be_its_own():
    """A new kind registers with keys of its own and is then told, loaded and listed; one that
    takes another kind's key is refused."""
    kind = ConfigKind("a benchmark", ("candidates",), 25, "mrrsim.config.tune:TuneConfig", "x:y", "x:z")
    register_kind("benchmark_test", kind)
    try:
        assert config_kind({"candidates": [], "budget": 3}) == "benchmark_test"  # before tune's budget:
        assert "a benchmark candidates:" in undetected("x.yaml")
        with pytest.raises(ValueError, match=r"its marks \['budget'\] are another kind's"):
            register_kind("greedy", ConfigKind("greedy", ("budget",), 1, "a:b", "a:b", "a:b"))
    finally:
        CONFIG_KINDS._entries.pop("benchmark_test")
    assert "greedy" not in CONFIG_KINDS


def test_a_calibration_without_its_tolerance_is_told_by_its_protocol_or_sample():
    """tolerance has a default, so a calibration may leave it out: protocol: and sample: are
    calibrate's too (it was read as a tuning study, whose message then suggested 'protocol' for
    protocol)."""
    from mrrsim.config.kinds import config_kind
    from mrrsim.registry import did_you_mean

    assert config_kind({"name": "c", "base": "b.yaml", "budget": 4, "protocol": {}}) == "calibrate"
    assert config_kind({"name": "c", "base": "b.yaml", "budget": 4, "sample": {}}) == "calibrate"
    assert did_you_mean("protocol", ["protocol"]) == "" and did_you_mean("protocl", ["protocol"]) == " (did you mean 'protocol'?)"
