"""Chapter 5's printed results, transcribed verbatim as strings (so that each keeps its printed
digits, which fix its rounding interval): the e and EPI rows of Tables 5.2–5.21 and the R and RPI
the text gives beside them.

A row is one system's printed values per column (per ΔY_des, or per input deviation in Tables
5.13, 5.16, 5.21); a value the table leaves as "–" is absent. ``"> 100"`` is printed so. The
robustness configs' ``thesis:`` blocks hold the same numbers as floats (a test holds them equal).
"""

from __future__ import annotations

import dataclasses


@dataclasses.dataclass(frozen=True)
class PrintedTable:
    """One table: its columns, e of T1 and IT2 and the EPI % (5.47) per column."""

    table: str
    what: str
    columns: tuple[str, ...]
    e_t1: tuple[str, ...]
    e_it2: tuple[str, ...]
    epi: tuple[str, ...]


@dataclasses.dataclass(frozen=True)
class PrintedIndex:
    """R_T1, R_IT2 and RPI % (5.48) as printed, for one column and one input."""

    where: str
    what: str
    r_t1: str
    r_it2: str
    rpi: str


_DY5 = ("ΔY_des = 0.01", "ΔY_des = 0.05", "ΔY_des = 0.1", "ΔY_des = 0.15", "ΔY_des = 0.2")
_DY_2_3 = ("ΔY_des = 0.01", "ΔY_des = 0.03", "ΔY_des = 0.05", "ΔY_des = 0.07", "ΔY_des = 0.1")
_DY_5_19 = ("ΔY_des = 0.05", "ΔY_des = 0.1", "ΔY_des = 0.15")

TABLES: tuple[PrintedTable, ...] = (
    PrintedTable(
        "5.2",
        "Example 1A",
        _DY5,
        ("0.3617", "0.3596", "0.3587", "0.3506", "0.3302"),
        ("0.0940", "0.1014", "0.0942", "0.0839", "0.0837"),
        ("74.00", "71.80", "73.74", "76.08", "74.64"),
    ),
    PrintedTable(
        "5.4",
        "Example 1B",
        _DY5,
        ("0.0531", "0.0534", "0.0542", "0.0556", "0.0576"),
        ("0.0481", "0.0485", "0.0497", "0.0517", "0.0546"),
        ("9.34", "9.13", "8.35", "7.03", "5.23"),
    ),
    PrintedTable(
        "5.5",
        "Example 1B, 100 points",
        _DY5,
        ("0.0436", "0.0445", "0.0463", "0.0488", "0.0521"),
        ("0.0385", "0.0389", "0.0399", "0.0415", "0.0439"),
        ("11.54", "12.68", "13.95", "14.98", "15.70"),
    ),
    PrintedTable(
        "5.7",
        "Example 2",
        _DY_2_3,
        ("0.1491", "0.1491", "0.1499", "0.1615", "0.1763"),
        ("0.1476", "0.1449", "0.1450", "0.1534", "0.1688"),
        ("1.0231", "2.81", "3.26", "5.04", "4.28"),
    ),
    PrintedTable(
        "5.10",
        "Example 3",
        _DY_2_3,
        ("0.0015", "0.0123", "0.0325", "0.0621", "0.1222"),
        ("0.0012", "0.0108", "0.0285", "0.0533", "0.1040"),
        ("15.56", "12.36", "12.43", "14.08", "14.90"),
    ),
    PrintedTable(
        "5.12",
        "Example 4A",
        ("ΔY_des = 0.01", "ΔY_des = 0.05", "ΔY_des = 0.07", "ΔY_des = 0.1"),
        ("0.0032", "0.0138", "0.0181", "0.0234"),
        ("0.0004", "0.0032", "0.0042", "0.0055"),
        ("77.08", "76.59", "76.70", "76.59"),
    ),
    PrintedTable(
        "5.13",
        "Example 4A, deviated inputs",
        ("Δu = 0.01", "Δu = 0.05", "Δu = 0.1"),
        ("0.0037", "0.0135", "0.0368"),
        ("0.0012", "0.0047", "0.0138"),
        ("67.32", "65.21", "62.45"),
    ),
    PrintedTable(
        "5.15",
        "Example 4B",
        _DY_5_19,
        ("0.0185", "0.0220", "0.0278"),
        ("0.0145", "0.0184", "0.0231"),
        ("16.61", "16.57", "16.83"),
    ),
    PrintedTable(
        "5.16",
        "Example 4B, deviated inputs",
        ("Δu = 0.05", "Δu = 0.1", "Δu = 0.15"),
        ("0.0029", "0.0039", "0.0055"),
        ("0.0026", "0.0035", "0.0046"),
        ("10.64", "11.39", "15.35"),
    ),
    PrintedTable(
        "5.19",
        "Example 5, f",
        _DY_5_19,
        ("0.0012", "0.0033", "0.0073"),
        ("1.7380e-4", "6.4067e-4", "0.0016"),
        ("85.20", "80.40", "77.88"),
    ),
    PrintedTable(
        "5.20",
        "Example 5, g",
        _DY_5_19,
        ("0.0015", "0.0057", "0.0201"),
        ("5.3622e-4", "0.0028", "0.0088"),
        ("63.63", "50.95", "59.94"),
    ),
    PrintedTable(
        "5.21",
        "Example 5, deviated inputs",
        ("Δu = 0.01", "Δu = 0.1", "Δu = 0.15"),
        ("0.5297", "0.6896", "0.8007"),
        ("0.3236", "0.6210", "0.5576"),
        ("38.91", "9.95", "30.36"),
    ),
)

_T57 = (  # Table 5.7: per ΔY_des, R and RPI of inputs 1 and 2
    ("0.01", ("0.0114", "0.0166", "45.61"), ("0.0100", "0.0100", "0")),
    ("0.03", ("0.0034", "0.0034", "0"), ("0.0033", "0.0034", "3.03")),
    ("0.05", ("0.0066", "0.0081", "44.26"), ("0.9400", "0.5120", "-45.53")),
    ("0.07", ("0.0021", "0.0067", "> 100"), ("2.8471", "2.6029", "-9.38")),
    ("0.1", ("1", "1", "0"), ("3", "3", "0")),
)
_T510 = (  # Table 5.10: per ΔY_des, R and RPI of inputs 1, 2 and 3
    ("0.01", ("0.0100", "0.0105", "5"), ("0.2600", "0.2600", "0"), ("0.0100", "0.0125", "25")),
    ("0.03", ("0.0027", "0.0029", "7.41"), ("0.2533", "0.2600", "2.6451"), ("0.0025", "0.0028", "12")),
    ("0.05", ("8.9848e-4", "0.0014", "55.82"), ("0.2480", "0.2560", "3.23"), ("0.0011", "0.0014", "27.27")),
    ("0.07", ("0.0014", "0.0025", "78.57"), ("0.2471", "0.2514", "1.74"), ("0.0010", "0.0013", "30")),
    ("0.1", ("0.0020", "0.0027", "35"), ("0.2440", "0.2470", "1.23"), ("0.0016", "0.0051", "> 100")),
)

INDICES: tuple[PrintedIndex, ...] = (
    PrintedIndex("Sec. 5.5, after Table 5.2", "Example 1A", "0.5073", "0.5915", "16.60"),
    PrintedIndex("Sec. 5.5, after Table 5.4", "Example 1B", "0.1098", "0.1109", "1.02"),
    PrintedIndex("Sec. 5.5, after Table 5.5", "Example 1B, 100 points", "0.1093", "0.1091", "-0.22"),
    *(
        PrintedIndex(f"Table 5.7, ΔY_des = {dy}", f"Example 2, input {i + 1}", *cell)
        for dy, *inputs in _T57
        for i, cell in enumerate(inputs)
    ),
    *(
        PrintedIndex(f"Table 5.10, ΔY_des = {dy}", f"Example 3, input {i + 1}", *cell)
        for dy, *inputs in _T510
        for i, cell in enumerate(inputs)
    ),
    PrintedIndex("Sec. 5.5, after Table 5.12", "Example 4A", "0.9984", "1.0016", "0.32"),
    PrintedIndex("Sec. 5.5, after Table 5.15", "Example 4B", "0.2945", "0.2921", "-0.81"),
    PrintedIndex("Sec. 5.5, before Table 5.18", "Example 5, f", "1.5382", "1.5396", "0.1"),
    PrintedIndex("Sec. 5.5, after Table 5.20", "Example 5, g", "1.1573", "1.1655", "1"),
)


def table(name: str) -> PrintedTable:
    """The printed table ``name`` (e.g. ``"5.4"``)."""
    for t in TABLES:
        if t.table == name:
            return t
    raise KeyError(f"no printed Table {name}; have {', '.join(t.table for t in TABLES)}")


def indices(what: str) -> list[PrintedIndex]:
    """The printed R and RPI of ``what`` (a table's ``what``, e.g. ``"Example 2"``): its one index,
    or per ΔY_des and input where the table prints them so (Tables 5.7, 5.10)."""
    return [i for i in INDICES if i.what == what or i.what.startswith(f"{what}, input ")]
