"""An arithmetic audit of the thesis's derived quantities: every PIm of Tables 4.3/4.4, every EPI
(5.47) of Chapter 5's tables and every RPI (5.48), recomputed from the printed primaries beside it.

Rounding intervals: a printed number stands for every value within half a unit of its last digit
(``0.0940`` for [0.09395, 0.09405]). A derived cell is *consistent* if some primaries within
their intervals give a value within the derived cell's own interval. The improvement
100·(a − b)/a is monotone in a and in b on such a box (a > 0), so its range over the box is the
range over its corners.
"""

from __future__ import annotations

import dataclasses
from decimal import Decimal

from mrrsim.analysis.thesis import PRINTED_4_3_4_4
from mrrsim.robustness.printed import INDICES, TABLES


def interval(printed: str) -> tuple[float, float]:
    """The values a printed number may stand for: ± half a unit in its last printed digit."""
    value = Decimal(printed)
    half = Decimal(5).scaleb(value.as_tuple().exponent - 1)
    return float(value - half), float(value + half)


def improvement(base: str, other: str) -> tuple[float, float, float]:
    """100·(base − other)/base, %, at the printed values, and its (min, max) over their rounding
    intervals: PIm (MSE_PD, MSE_c), EPI (e_T1, e_IT2); RPI (5.48) is −improvement(R_T1, R_IT2)."""
    a, b = float(base), float(other)
    corners = [100 * (x - y) / x for x in interval(base) for y in interval(other)]
    return 100 * (a - b) / a, min(corners), max(corners)


@dataclasses.dataclass(frozen=True)
class Cell:
    """One printed derived value against what its printed primaries imply, %."""

    where: str
    what: str
    quantity: str
    printed: str
    implied: float
    low: float
    high: float

    @property
    def consistent(self) -> bool:
        if self.printed.startswith(">"):
            return self.high > float(self.printed.lstrip("> "))
        low, high = interval(self.printed)
        return low <= self.high and self.low <= high


def cells() -> list[Cell]:
    """Every derived cell the thesis prints in Tables 4.3/4.4 and Chapter 5, in the thesis's order."""
    out = []
    for table, (config, rows) in zip(("4.3", "4.4"), PRINTED_4_3_4_4.items()):
        (pd_mse, _), *others = rows.items()
        for controller, (mse, pim) in others:
            for j in range(2):
                value = improvement(rows["PD"][0][j], mse[j])
                what = f"{controller}, joint {j + 1}"
                out.append(Cell(f"Table {table} ({config})", what, "PIm", pim[j], *value))
    for t in TABLES:
        for column, a, b, printed in zip(t.columns, t.e_t1, t.e_it2, t.epi):
            out.append(Cell(f"Table {t.table}", f"{t.what}, {column}", "EPI", printed, *improvement(a, b)))
    for index in INDICES:
        value, low, high = improvement(index.r_t1, index.r_it2)
        out.append(Cell(index.where, index.what, "RPI", index.rpi, -value, -high, -low))
    return out


def inconsistent_markdown(found: list[Cell] | None = None) -> str:
    """A markdown table of every inconsistent cell of ``found`` (default: all :func:`cells`):
    printed, implied by the printed primaries, and the range those primaries' rounding allows."""
    lines = [
        "| where | cell | quantity | printed (%) | implied (%) | within rounding (%) |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for c in cells() if found is None else found:
        if not c.consistent:
            lines.append(
                f"| {c.where} | {c.what} | {c.quantity} | {c.printed} | {c.implied:.2f} | {c.low:.2f} … {c.high:.2f} |"
            )
    return "\n".join(lines) + "\n"
