"""Recording: run directories, results.json and tables (MCAP and Rerun follow)."""

from mrrsim.record.results import new_run_dir, provenance, write_run

__all__ = ["new_run_dir", "provenance", "write_run"]
