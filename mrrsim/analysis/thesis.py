"""The thesis's printed results, for side-by-side tables: Tables 4.3 and 4.4 (MSE, PIm %).

Keyed by configuration (``parallel`` = configuration 1, ``perpendicular`` = configuration 2)
and controller name as ``configs/paper.yaml`` names them; values per joint. :data:`TABLE_OF` names
each configuration's table.
"""

from __future__ import annotations

TABLE_OF = {"parallel": "4.3", "perpendicular": "4.4"}
"""The thesis's table of each configuration."""

PRINTED_4_3_4_4: dict[str, dict[str, tuple[tuple[str, str], tuple[str, str]]]] = {
    "parallel": {  # Table 4.3: MSE per joint, PIm % per joint ("–" for PD)
        "PD": (("1.2478", "0.3323"), ("–", "–")),
        "T1 fixed": (("0.7682", "0.2572"), ("38.44", "22.61")),
        "T1 varying": (("0.7294", "0.2313"), ("41.55", "30.41")),
        "IT2 fixed": (("0.6098", "0.1851"), ("51.13", "44.29")),
        "IT2 varying": (("0.5124", "0.1724"), ("58.93", "48.12")),
    },
    "perpendicular": {  # Table 4.4
        "PD": (("1.1849", "0.5709"), ("–", "–")),
        "T1 fixed": (("0.7391", "0.5303"), ("37.62", "7.11")),
        "T1 varying": (("0.7344", "0.5129"), ("38.02", "8.34")),
        "IT2 fixed": (("0.6302", "0.5107"), ("46.82", "10.54")),
        "IT2 varying": (("0.5637", "0.4181"), ("52.43", "26.77")),
    },
}
"""Verbatim, as strings, so that each value keeps its printed digits (the audit's rounding)."""


def _number(printed: str) -> float | None:
    return None if printed == "–" else float(printed)


TABLES_4_3_4_4: dict[str, dict[str, tuple[tuple[float, float], tuple[float | None, float | None]]]] = {
    config: {
        controller: (tuple(map(float, mse)), tuple(map(_number, pim)))  # type: ignore[misc]
        for controller, (mse, pim) in rows.items()
    }
    for config, rows in PRINTED_4_3_4_4.items()
}
