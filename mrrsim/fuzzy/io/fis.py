"""MATLAB Fuzzy Logic Toolbox ``.fis`` files in and out: type-1 Sugeno and interval type-2 Sugeno.

The format is MathWorks' (``readfis``/``writeFIS``; the ``sugfis`` and ``sugfistype2`` objects,
https://www.mathworks.com/help/fuzzy/readfis.html, .../writefis.html, .../sugfistype2.html,
.../fismftype2.html): an INI-like text of ``[System]``, ``[Input<k>]``, ``[Output1]`` and
``[Rules]`` sections, ``Key=value`` lines, ``MF<k>='name':'type',[params]`` lines, and one rule
per line, ``i₁ … iₙ, o (weight) : connection``; ``%`` and ``#`` start comments. fuzzylite and
FuzzyR read and write the same text. What a :class:`~mrrsim.fuzzy.io.sugeno.SugenoSystem` holds
is read; the rest is refused with one :class:`FuzzyFileError` naming the file, the line and the
feature (nothing is approximated):

- ``Type='sugeno'`` only. Mamdani is refused: mrrsim's engines are TSK (the closed loop's laws
  are linear in the rule consequents), and a centroid over a sampled output universe would be a
  second inference path with nothing in the thesis to check it against.
- One output. ``DefuzzMethod`` ``wtaver`` (``wtsum`` is refused: every mrrsim engine normalises
  by the firing strengths). ``OrMethod``, ``ImpMethod`` and ``AggMethod`` are kept for writing
  back; a Sugeno output does not depend on them (MathWorks: a Sugeno FIS's implication is the
  product with a crisp output, its aggregation the sum).
- OR rules, weights other than 1, NOT (negative) and don't-care (0) antecedents are refused.
- Interval type 2: ``TypeReductionMethod`` in ``[System]`` makes the system type 2, and each
  input MF carries its lower MF as a second bracket, ``[upper params],[scale lag]`` or
  ``[scale lag_left lag_right]``. That text is a reading: the MathWorks pages define
  ``LowerScale`` and ``LowerLag`` but do not show how a file writes them.
- Infinities are written ``inf`` (MATLAB's ``inf`` is its ``Inf``; fuzzylite reads only ``inf``).
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Sequence

from mrrsim.fuzzy.io.sugeno import (
    AND_METHODS,
    INPUT_MFS,
    TYPE_REDUCTION,
    FuzzyFileError,
    Membership,
    Rule,
    SugenoSystem,
    Variable,
    input_set,
)


# --- reading -------------------------------------------------------------------------------------

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?[iI]nf"
_MF_LINE = re.compile(r"^MF(\d+)\s*=\s*'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\](?:\s*,\s*\[([^\]]*)\])?\s*$")
_RULE_LINE = re.compile(r"^([^,]+),([^(]+)\(([^)]*)\)\s*:\s*(\S+)\s*$")


def _numbers(text: str, where: str) -> tuple[float, ...]:
    tokens = [t for t in re.split(r"[\s,;]+", text.strip()) if t]
    if not all(re.fullmatch(_NUMBER, t) for t in tokens):
        raise FuzzyFileError(f"{where}: not a list of numbers: [{text}]")
    return tuple(float(t) for t in tokens)


def _index(value: float, where: str) -> int:
    if value != int(value):
        raise FuzzyFileError(f"{where}: an MF index must be a whole number, got {value}")
    return int(value)


class _Reader:
    """The sections of a .fis text, each key with its line number."""

    def __init__(self, text: str, source: str) -> None:
        self.source = source
        self.sections: list[tuple[str, int, dict[str, tuple[str, int]], list[tuple[str, int]]]] = []
        for number, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            if not line or line[0] in "%#":
                continue
            if re.fullmatch(r"\[[^\]]+\]", line):
                self.sections.append((line[1:-1].strip(), number, {}, []))
                continue
            if not self.sections:
                raise FuzzyFileError(f"{self.where(number)}: text before the first [section]: {line!r}")
            name, _, keys, lines = self.sections[-1]
            if name == "Rules" or line.startswith("MF"):
                lines.append((line, number))
            elif "=" in line:
                key, _, value = line.partition("=")
                if key.strip() in keys:
                    raise FuzzyFileError(f"{self.where(number)}: {key.strip()} given twice in [{name}]")
                keys[key.strip()] = (value.strip(), number)
            else:
                raise FuzzyFileError(f"{self.where(number)}: neither Key=value nor an MF line: {line!r}")

    def where(self, line: int) -> str:
        return f"{self.source}:{line}"

    def section(self, name: str) -> tuple[int, dict[str, tuple[str, int]], list[tuple[str, int]]]:
        found = [s for s in self.sections if s[0] == name]
        if not found:
            raise FuzzyFileError(f"{self.source}: no [{name}] section")
        if len(found) > 1:
            raise FuzzyFileError(f"{self.where(found[1][1])}: a second [{name}] section")
        return found[0][1:]

    def value(
        self, keys: dict[str, tuple[str, int]], key: str, line: int, default: str | None = None
    ) -> tuple[str, int]:
        if key not in keys:
            if default is None:
                raise FuzzyFileError(f"{self.where(line)}: the section has no {key}=")
            return default, line
        value, number = keys[key]
        return (value[1:-1] if len(value) >= 2 and value[0] == value[-1] == "'" else value), number

    def integer(self, keys: dict[str, tuple[str, int]], key: str, line: int) -> int:
        value, number = self.value(keys, key, line)
        if not re.fullmatch(r"\d+", value):
            raise FuzzyFileError(f"{self.where(number)}: {key} must be a whole number, got {value!r}")
        return int(value)

    def variable(self, name: str, output: bool, n_inputs: int, interval: bool) -> Variable:
        line, keys, lines = self.section(name)
        label, _ = self.value(keys, "Name", line)
        span_text, span_line = self.value(keys, "Range", line)
        bracket = re.fullmatch(r"\[([^\]]*)\]", span_text)
        span = () if bracket is None else _numbers(bracket.group(1), self.where(span_line))
        if len(span) != 2 or not span[0] <= span[1]:
            raise FuzzyFileError(f"{self.where(span_line)}: Range must be [low high] with low <= high, got {span_text}")
        count = self.integer(keys, "NumMFs", line)
        numbered = [self.membership(text, number, output, n_inputs, interval) for text, number in lines]
        numbers = [k for k, _ in numbered]
        mfs = [mf for _, mf in numbered]
        if numbers != list(range(1, count + 1)):
            raise FuzzyFileError(f"{self.where(line)}: [{name}] says NumMFs={count} but numbers its MFs {numbers}")
        return Variable(label, span, tuple(mfs))

    def membership(self, text: str, line: int, output: bool, n_inputs: int, interval: bool) -> tuple[int, Membership]:
        """An MF line's number k (of ``MF<k>=``) and its MF, checked."""
        where = self.where(line)
        match = _MF_LINE.match(text)
        if match is None:
            raise FuzzyFileError(f"{where}: not an MF line MF<k>='name':'type',[params]: {text!r}")
        number, label, kind, params_text, lower_text = match.groups()
        params = _numbers(params_text, where)
        lower = None if lower_text is None else _numbers(lower_text, where)
        expected = {"constant": 1, "linear": n_inputs + 1} if output else INPUT_MFS
        if kind not in expected:
            known = ", ".join(expected)
            what = "output" if output else "input"
            raise FuzzyFileError(f"{where}: {what} MF type {kind!r} is not supported (mrrsim reads {known})")
        if len(params) != expected[kind]:
            raise FuzzyFileError(f"{where}: {kind} takes {expected[kind]} parameters, got {len(params)}")
        if output and lower is not None:
            raise FuzzyFileError(f"{where}: a Sugeno output MF is crisp; it has no lower MF")
        if not output and interval != (lower is not None):
            need = "needs its lower MF [scale lag]" if interval else "has a lower MF in a type-1 system"
            raise FuzzyFileError(f"{where}: input MF {label!r} {need}")
        if lower is not None and len(lower) not in (2, 3):
            raise FuzzyFileError(
                f"{where}: the lower MF is [scale lag] or [scale lag_left lag_right], got {list(lower)}"
            )
        mf = Membership(label, kind, params, lower)
        if not output:
            try:
                input_set(mf)
            except (ValueError, TypeError) as err:
                raise FuzzyFileError(f"{where}: {kind} {list(params)}: {err}") from None
        elif not all(math.isfinite(p) for p in params):
            raise FuzzyFileError(f"{where}: output MF parameters must be finite, got {list(params)}")
        return int(number), mf

    def rule(self, text: str, line: int, inputs: Sequence[Variable], output: Variable) -> Rule:
        where = self.where(line)
        match = _RULE_LINE.match(text)
        if match is None:
            raise FuzzyFileError(f"{where}: not a rule 'i1 ... in, o (weight) : connection': {text!r}")
        antecedent = [_index(v, where) for v in _numbers(match.group(1), where)]
        consequent = [_index(v, where) for v in _numbers(match.group(2), where)]
        weight, connection = _numbers(match.group(3), where), match.group(4)
        if len(antecedent) != len(inputs) or len(consequent) != 1:
            raise FuzzyFileError(f"{where}: a rule names {len(inputs)} input MFs and 1 output MF, got {text!r}")
        if connection not in ("1", "2"):
            raise FuzzyFileError(f"{where}: the connection is 1 (AND) or 2 (OR), got {connection!r}")
        if connection == "2" and len(inputs) > 1:
            raise FuzzyFileError(f"{where}: OR rules are not supported (mrrsim's rule base is AND rules only)")
        if weight != (1.0,):
            raise FuzzyFileError(f"{where}: rule weight {list(weight)} is not supported (mrrsim's rules weigh 1)")
        for k, (index, variable) in enumerate(zip(antecedent, inputs)):
            if index == 0:
                raise FuzzyFileError(f"{where}: don't-care antecedents (0) are not supported (input {k + 1})")
            if index < 0:
                raise FuzzyFileError(f"{where}: NOT antecedents (negative indices) are not supported (input {k + 1})")
            if index > len(variable.mfs):
                raise FuzzyFileError(f"{where}: input {k + 1} has {len(variable.mfs)} MFs, the rule names MF {index}")
        if not 1 <= consequent[0] <= len(output.mfs):
            raise FuzzyFileError(f"{where}: the output has {len(output.mfs)} MFs, the rule names MF {consequent[0]}")
        return Rule(tuple(antecedent), consequent[0])


#: [System]'s method keys: MATLAB's default for a Sugeno FIS, what mrrsim reads, the SugenoSystem field.
_METHODS = (
    ("AndMethod", "prod", tuple(AND_METHODS), "and_method"),
    ("OrMethod", "probor", ("probor", "max"), "or_method"),
    ("ImpMethod", "prod", ("prod", "min"), "imp_method"),
    ("AggMethod", "sum", ("sum", "max"), "agg_method"),
    ("DefuzzMethod", "wtaver", ("wtaver",), "defuzz_method"),
    ("TypeReductionMethod", None, tuple(TYPE_REDUCTION), "type_reduction"),
)


def _system_section(reader: _Reader) -> tuple[int, dict[str, tuple[str, int]], dict[str, str | None]]:
    """[System]: its line, its keys, and the methods it names (type_reduction None: type 1)."""
    line, keys, _ = reader.section("System")
    kind, kind_line = reader.value(keys, "Type", line)
    if kind.lower() != "sugeno":
        raise FuzzyFileError(
            f"{reader.where(kind_line)}: Type={kind!r} is not supported: mrrsim evaluates Sugeno (TSK) systems only, "
            "the kind its closed-loop laws are linear in"
        )
    if reader.integer(keys, "NumOutputs", line) != 1:
        raise FuzzyFileError(f"{reader.where(keys['NumOutputs'][1])}: mrrsim's fuzzy systems have one output")
    methods: dict[str, str | None] = {}
    for key, default, allowed, field in _METHODS:
        if default is None and key not in keys:
            methods[field] = None
            continue
        value, number = reader.value(keys, key, line, default)
        if value not in allowed:
            raise FuzzyFileError(
                f"{reader.where(number)}: {key}={value!r} is not supported (mrrsim reads {', '.join(allowed)})"
            )
        methods[field] = value
    return line, keys, methods


def parse_fis(text: str, source: str = "<fis>") -> SugenoSystem:
    """The Sugeno system of a ``.fis`` text; ``source`` names it in errors.

    Parameters
    ----------
    text
        The ``.fis`` text.
    source
        Its name in errors (its file).
    """
    reader = _Reader(text, source)
    line, keys, methods = _system_section(reader)
    n_inputs = reader.integer(keys, "NumInputs", line)
    interval = methods["type_reduction"] is not None
    inputs = tuple(reader.variable(f"Input{k}", False, n_inputs, interval) for k in range(1, n_inputs + 1))
    output = reader.variable("Output1", True, n_inputs, interval)
    rules_line, _, lines = reader.section("Rules")
    rules = tuple(reader.rule(text, number, inputs, output) for text, number in lines)
    if not rules:
        raise FuzzyFileError(f"{reader.where(rules_line)}: the [Rules] section is empty")
    if "NumRules" in keys and reader.integer(keys, "NumRules", line) != len(rules):
        raise FuzzyFileError(
            f"{reader.where(keys['NumRules'][1])}: NumRules={keys['NumRules'][0]} but {len(rules)} rules follow"
        )
    known = {"System", "Rules", "Output1"} | {f"Input{k}" for k in range(1, n_inputs + 1)}
    extra = [s for s in reader.sections if s[0] not in known]
    if extra:
        raise FuzzyFileError(
            f"{reader.where(extra[0][1])}: unexpected section [{extra[0][0]}] (NumInputs={n_inputs}, one output)"
        )
    label, _ = reader.value(keys, "Name", line, "fis")
    return SugenoSystem(label, inputs, output, rules, **methods)


def read_fis(path: str | Path) -> SugenoSystem:
    """The Sugeno system in the ``.fis`` file at ``path``.

    Parameters
    ----------
    path
        A ``.fis`` file.
    """
    path = Path(path)
    return parse_fis(path.read_text(), str(path))


# --- writing -------------------------------------------------------------------------------------


def _number(value: float) -> str:
    """The shortest text that reads back as ``value`` exactly; infinities as ``inf``, which MATLAB
    (``inf`` is its ``Inf``) and fuzzylite (which does not read ``Inf``) both read."""
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def _bracket(values: Sequence[float]) -> str:
    return "[" + " ".join(_number(v) for v in values) + "]"


def format_fis(fis: SugenoSystem, comment: str = "") -> str:
    """The ``.fis`` text of ``fis`` (every number written to read back exactly), ``comment``'s
    lines first as ``%`` comments.

    Parameters
    ----------
    fis
        The system.
    comment
        Text written first, each line a ``%`` comment.
    """
    lines = [f"% {line}".rstrip() for line in comment.splitlines()] + [
        "[System]",
        f"Name='{fis.name}'",
        "Type='sugeno'",
        f"Version={'2.0' if fis.type_reduction is None else '3.0'}",
        f"NumInputs={len(fis.inputs)}",
        "NumOutputs=1",
        f"NumRules={len(fis.rules)}",
        f"AndMethod='{fis.and_method}'",
        f"OrMethod='{fis.or_method}'",
        f"ImpMethod='{fis.imp_method}'",
        f"AggMethod='{fis.agg_method}'",
        f"DefuzzMethod='{fis.defuzz_method}'",
    ]
    if fis.type_reduction is not None:
        lines.append(f"TypeReductionMethod='{fis.type_reduction}'")
    sections = [(f"Input{k}", v) for k, v in enumerate(fis.inputs, start=1)] + [("Output1", fis.output)]
    for title, variable in sections:
        lines += [
            "",
            f"[{title}]",
            f"Name='{variable.name}'",
            f"Range={_bracket(variable.range)}",
            f"NumMFs={len(variable.mfs)}",
        ]
        for k, mf in enumerate(variable.mfs, start=1):
            lower = "" if mf.lower is None else "," + _bracket(mf.lower)
            lines.append(f"MF{k}='{mf.name}':'{mf.kind}',{_bracket(mf.params)}{lower}")
    lines += ["", "[Rules]"]
    lines += [" ".join(str(i) for i in rule.antecedent) + f", {rule.consequent} (1) : 1" for rule in fis.rules]
    return "\n".join(lines) + "\n"


def write_fis(fis: SugenoSystem, path: str | Path, comment: str = "") -> Path:
    """Write ``fis`` to ``path`` as a ``.fis`` file; returns the path.

    Parameters
    ----------
    fis
        The system.
    path
        The file to write.
    comment
        Text written first, each line a ``%`` comment.
    """
    path = Path(path)
    path.write_text(format_fis(fis, comment))
    return path
