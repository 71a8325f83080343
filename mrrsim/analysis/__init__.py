"""Analysis of traces: tracking metrics and the thesis's tables to compare with."""

from mrrsim.analysis.metrics import Metrics, Window, metrics, pim
from mrrsim.analysis.thesis import TABLES_4_3_4_4

__all__ = ["Metrics", "TABLES_4_3_4_4", "Window", "metrics", "pim"]
