"""IEEE 1855-2016 Fuzzy Markup Language (FML) in and out: type-1 TSK systems.

The elements are the standard's XML schema (namespace ``http://www.ieee1855.org``) as JFML, its
reference implementation, reads and writes them (Soto-Hidalgo et al., "JFML: A Java Library to
Design Fuzzy Logic Systems According to the IEEE Std 1855-2016", IEEE Access 2018): a
``<fuzzySystem>`` with a ``<knowledgeBase>`` of ``<fuzzyVariable type="input">`` (``domainleft``,
``domainright``, ``<fuzzyTerm>`` s with one shape element each) and one ``<tskVariable
type="output" combination="WA">`` of ``<tskTerm order="0|1">`` with ``<tskValue>`` s (the
constant first, then one coefficient per input in the knowledge base's order: JFML's
``TskTermType.evaluateLinearFunction``), then a ``<tskRuleBase>`` of ``<tskRule>`` s, each an
``<antecedent>`` of ``<clause>`` s (``<variable>``, ``<term>``) and a ``<tskConsequent>``.

Shapes read, with their MATLAB equivalents in :class:`SugenoSystem`: ``triangularShape`` (a, b,
c) → trimf, ``trapezoidShape`` (a, b, c, d) → trapmf, ``gaussianShape`` (c, σ) → gaussmf,
``leftLinearShape`` (a, b) → a left shoulder trapmf [-inf -inf a b], ``rightLinearShape`` (a, b) →
trapmf [a b inf inf]; a ``trapezoidShape`` whose edge is vertical at its variable's domain edge
(a = b = ``domainleft``, c = d = ``domainright``, as JFML writes a shoulder) is that shoulder,
which is the same membership on the domain. Refused, each by a :class:`FuzzyFileError` naming
the element: other shapes (FML has no generalized bell or two-sided Gaussian, so a system with gbellmf or gauss2mf
cannot be written either), ``complement="true"`` terms, clause modifiers, rules that are not
``connector="and"`` of weight 1 over every input, a ``combination`` other than ``WA``, Mamdani and
Tsukamoto rule bases, and type 2: IEEE 1855-2016 defines no type-2 sets, and no documented
extension of it was found, so an IT2 system has no FML form here.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from mrrsim.fuzzy.io.sugeno import FuzzyFileError, Membership, Rule, SugenoSystem, Variable, input_set

NAMESPACE = "http://www.ieee1855.org"
#: FML's AND methods ↔ MATLAB's.
_AND = {"PROD": "prod", "MIN": "min"}
#: FML shape → (parameter count, MATLAB type, the MATLAB parameters of FML's).
_SHAPES = {
    "triangularShape": (3, "trimf", lambda p: p),
    "trapezoidShape": (4, "trapmf", lambda p: p),
    "gaussianShape": (2, "gaussmf", lambda p: (p[1], p[0])),
    "leftLinearShape": (2, "trapmf", lambda p: (-float("inf"), -float("inf"), p[0], p[1])),
    "rightLinearShape": (2, "trapmf", lambda p: (p[0], p[1], float("inf"), float("inf"))),
}


def _local(tag: str) -> str:
    return tag.rpartition("}")[2]


def _children(element: ET.Element, name: str) -> list[ET.Element]:
    return [child for child in element if _local(child.tag) == name]


def _one(element: ET.Element, name: str, where: str) -> ET.Element:
    found = _children(element, name)
    if len(found) != 1:
        raise FuzzyFileError(f"{where}: needs one <{name}>, has {len(found)}")
    return found[0]


def _float(element: ET.Element, attribute: str, where: str) -> float:
    value = element.get(attribute)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise FuzzyFileError(f"{where}: {attribute}={value!r} is not a number") from None


def _domain_edges(params: tuple[float, ...], domain: tuple[float, float]) -> tuple[float, ...]:
    """A trapezoid's vertical edge at its variable's domain edge (a = b = domainleft, or c = d =
    domainright, as JFML writes a shoulder) as that shoulder: on the domain, where FML defines the
    variable, its membership is the shoulder's (1 from the edge on). Anything else is left as given."""
    a, b, c, d = params
    if a == b == domain[0]:
        a = b = -math.inf
    if c == d == domain[1]:
        c = d = math.inf
    return (a, b, c, d)


def _term(element: ET.Element, where: str, domain: tuple[float, float]) -> Membership:
    name = element.get("name", "")
    where = f"{where} <fuzzyTerm name={name!r}>"
    if element.get("complement", "false").lower() != "false":
        raise FuzzyFileError(f"{where}: complement terms are not supported")
    if len(element) != 1:
        raise FuzzyFileError(f"{where}: a term holds one shape element")
    shape = _local(element[0].tag)
    if shape not in _SHAPES:
        raise FuzzyFileError(f"{where}: shape <{shape}> is not supported (mrrsim reads {', '.join(_SHAPES)})")
    count, kind, convert = _SHAPES[shape]
    params = tuple(_float(element[0], f"param{k}", where) for k in range(1, count + 1))
    converted = tuple(convert(params))
    mf = Membership(name, kind, _domain_edges(converted, domain) if shape == "trapezoidShape" else converted)
    try:
        input_set(mf)
    except ValueError as err:
        raise FuzzyFileError(f"{where}: <{shape}> {list(params)}: {err}") from None
    return mf


def _domain(element: ET.Element, where: str) -> tuple[float, float]:
    span = (_float(element, "domainleft", where), _float(element, "domainright", where))
    if not span[0] <= span[1]:
        raise FuzzyFileError(f"{where}: domainleft must not exceed domainright, got {span}")
    return span


def _output(element: ET.Element, n_inputs: int, where: str) -> Variable:
    where = f"{where} <tskVariable name={element.get('name')!r}>"
    if element.get("combination", "WA") != "WA":
        raise FuzzyFileError(f"{where}: combination={element.get('combination')!r} is not supported (mrrsim reads WA)")
    mfs = []
    for term in _children(element, "tskTerm"):
        label, order = term.get("name", ""), term.get("order")
        try:
            values = tuple(float(v.text) for v in _children(term, "tskValue"))
        except (TypeError, ValueError):
            raise FuzzyFileError(f"{where} <tskTerm name={label!r}>: a tskValue is not a number") from None
        expected = {"0": 1, "1": n_inputs + 1}.get(order)
        if expected is None or len(values) != expected:
            raise FuzzyFileError(
                f"{where} <tskTerm name={label!r}>: order 0 has one tskValue, order 1 one per input and the "
                f"constant first ({n_inputs + 1}); got order={order!r} with {len(values)}"
            )
        mfs.append(
            Membership(label, "constant", values)
            if order == "0"
            else Membership(label, "linear", (*values[1:], values[0]))
        )
    span = (
        (_float(element, "domainleft", where), _float(element, "domainright", where))
        if "domainleft" in element.attrib
        else (0.0, 0.0)
    )
    return Variable(element.get("name", ""), span, tuple(mfs))


def _rule(element: ET.Element, inputs: list[Variable], output: Variable, where: str) -> Rule:
    where = f"{where} <tskRule name={element.get('name')!r}>"
    clauses = _children(_one(element, "antecedent", where), "clause")
    if len(clauses) > 1 and element.get("connector", "and") != "and":
        raise FuzzyFileError(f"{where}: connector={element.get('connector')!r} rules are not supported (AND only)")
    if float(element.get("weight", "1")) != 1.0:
        raise FuzzyFileError(f"{where}: weight={element.get('weight')} is not supported (mrrsim's rules weigh 1)")
    chosen = {}
    for clause in clauses:
        if clause.get("modifier") is not None:
            raise FuzzyFileError(f"{where}: clause modifiers are not supported")
        variable, term = (_one(clause, k, where).text.strip() for k in ("variable", "term"))
        chosen[variable] = term
    if set(chosen) != {v.name for v in inputs}:
        missing = sorted({v.name for v in inputs} - set(chosen))
        raise FuzzyFileError(
            f"{where}: a rule names a term of every input (mrrsim's rule base is complete); missing {missing}"
        )
    antecedent = []
    for variable in inputs:
        names = [mf.name for mf in variable.mfs]
        if chosen[variable.name] not in names:
            raise FuzzyFileError(f"{where}: input {variable.name!r} has no term {chosen[variable.name]!r}")
        antecedent.append(names.index(chosen[variable.name]) + 1)
    then = _one(_one(_one(element, "tskConsequent", where), "tskThen", where), "tskClause", where)
    term = _one(then, "term", where).text.strip()
    names = [mf.name for mf in output.mfs]
    if term not in names:
        raise FuzzyFileError(f"{where}: output {output.name!r} has no term {term!r}")
    return Rule(tuple(antecedent), names.index(term) + 1)


def parse_fml(text: str, source: str = "<fml>") -> SugenoSystem:
    """The type-1 TSK system of an FML document; ``source`` names it in errors.

    Parameters
    ----------
    text
        The FML document.
    source
        Its name in errors (its file).
    """
    try:
        root = ET.fromstring(text)
    except ET.ParseError as err:
        raise FuzzyFileError(f"{source}:{err.position[0]}: not well-formed XML ({err})") from None
    if _local(root.tag) != "fuzzySystem":
        raise FuzzyFileError(f"{source}: the root element is <fuzzySystem>, got <{_local(root.tag)}>")
    knowledge = _one(root, "knowledgeBase", source)
    variables = [v for v in knowledge if _local(v.tag) in ("fuzzyVariable", "tskVariable")]
    inputs, outputs = [], []
    for element in variables:
        where = f"{source}: <{_local(element.tag)} name={element.get('name')!r}>"
        if element.get("type") == "input":
            if _local(element.tag) != "fuzzyVariable":
                raise FuzzyFileError(f"{where}: an input is a <fuzzyVariable>")
            domain = _domain(element, where)
            terms = tuple(_term(t, where, domain) for t in _children(element, "fuzzyTerm"))
            inputs.append(Variable(element.get("name", ""), domain, terms))
        elif _local(element.tag) == "tskVariable":
            outputs.append(element)
        else:
            raise FuzzyFileError(f"{where}: mrrsim reads TSK systems, whose output is a <tskVariable>")
    if len(outputs) != 1 or not inputs:
        raise FuzzyFileError(f"{source}: mrrsim's fuzzy systems have inputs and one <tskVariable> output")
    output = _output(outputs[0], len(inputs), source)
    bases = [b for b in root if _local(b.tag).endswith("RuleBase")]
    if len(bases) != 1 or _local(bases[0].tag) != "tskRuleBase":
        raise FuzzyFileError(f"{source}: needs one <tskRuleBase>, has {[_local(b.tag) for b in bases]}")
    base = bases[0]
    and_method = base.get("andMethod", "PROD").upper()
    if and_method not in _AND:
        raise FuzzyFileError(f"{source} <tskRuleBase>: andMethod={and_method!r} is not supported (PROD or MIN)")
    rules = tuple(_rule(r, inputs, output, source) for r in _children(base, "tskRule"))
    if not rules:
        raise FuzzyFileError(f"{source} <tskRuleBase>: no rules")
    return SugenoSystem(root.get("name", "fml"), tuple(inputs), output, rules, and_method=_AND[and_method])


def read_fml(path: str | Path) -> SugenoSystem:
    """The type-1 TSK system in the FML file at ``path``.

    Parameters
    ----------
    path
        An FML file (``.xml`` or ``.fml``).
    """
    path = Path(path)
    return parse_fml(path.read_text(), str(path))


def _shape(mf: Membership, system: str) -> ET.Element:
    """The shape element of a type-1 input MF, or a FuzzyFileError saying it has none."""
    p, shape = mf.params, None
    if mf.lower is None and mf.kind == "trimf":
        shape, values = "triangularShape", p
    elif mf.lower is None and mf.kind == "gaussmf":
        shape, values = "gaussianShape", (p[1], p[0])
    elif mf.lower is None and mf.kind == "trapmf":
        left, right = math.isinf(p[0]), math.isinf(p[3])
        if not (left and right):
            shape, values = (
                ("leftLinearShape", p[2:]) if left else ("rightLinearShape", p[:2]) if right else ("trapezoidShape", p)
            )
    if shape is None:
        raise FuzzyFileError(f"{system}: term {mf.name!r} ({mf.kind}{', IT2' if mf.lower else ''}) has no FML shape")
    return ET.Element(shape, {f"param{k}": repr(float(v)) for k, v in enumerate(values, start=1)})


def format_fml(system: SugenoSystem, comment: str = "") -> str:
    """The FML document of a type-1 ``system`` (every number written to read back exactly), with
    ``comment`` as an XML comment first.

    Parameters
    ----------
    system
        A type-1 system.
    comment
        Text written first, as an XML comment.
    """
    if system.type_reduction is not None:
        raise FuzzyFileError(f"{system.name}: IEEE 1855 FML has no type-2 systems")
    root = ET.Element("fuzzySystem", {"xmlns": NAMESPACE, "name": system.name})
    knowledge = ET.SubElement(root, "knowledgeBase")
    for variable in system.inputs:
        low, high = variable.range
        element = ET.SubElement(
            knowledge,
            "fuzzyVariable",
            {"name": variable.name, "domainleft": repr(low), "domainright": repr(high), "type": "input"},
        )
        for mf in variable.mfs:
            term = ET.SubElement(element, "fuzzyTerm", {"name": mf.name, "complement": "false"})
            term.append(_shape(mf, system.name))
    low, high = system.output.range
    output = ET.SubElement(
        knowledge,
        "tskVariable",
        {
            "name": system.output.name,
            "domainleft": repr(low),
            "domainright": repr(high),
            "type": "output",
            "combination": "WA",
        },
    )
    for mf in system.output.mfs:
        term = ET.SubElement(output, "tskTerm", {"name": mf.name, "order": "0" if mf.kind == "constant" else "1"})
        for value in mf.params if mf.kind == "constant" else (mf.params[-1], *mf.params[:-1]):
            ET.SubElement(term, "tskValue").text = repr(float(value))
    and_method = {v: k for k, v in _AND.items()}[system.and_method]
    base = ET.SubElement(
        root, "tskRuleBase", {"name": "rules", "andMethod": and_method, "activationMethod": and_method}
    )
    for k, rule in enumerate(system.rules, start=1):
        element = ET.SubElement(base, "tskRule", {"name": f"rule{k}", "connector": "and", "weight": "1.0"})
        antecedent = ET.SubElement(element, "antecedent")
        for variable, index in zip(system.inputs, rule.antecedent):
            clause = ET.SubElement(antecedent, "clause")
            ET.SubElement(clause, "variable").text = variable.name
            ET.SubElement(clause, "term").text = variable.mfs[index - 1].name
        then = ET.SubElement(ET.SubElement(ET.SubElement(element, "tskConsequent"), "tskThen"), "tskClause")
        ET.SubElement(then, "variable").text = system.output.name
        ET.SubElement(then, "term").text = system.output.mfs[rule.consequent - 1].name
    ET.indent(root)
    note = f"<!-- {comment.replace('--', '- -')} -->\n" if comment else ""
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + note + ET.tostring(root, encoding="unicode") + "\n"


def write_fml(system: SugenoSystem, path: str | Path, comment: str = "") -> Path:
    """Write a type-1 ``system`` to ``path`` as FML; returns the path.

    Parameters
    ----------
    system
        A type-1 system.
    path
        The file to write.
    comment
        Text written first, as an XML comment.
    """
    path = Path(path)
    path.write_text(format_fml(system, comment))
    return path
