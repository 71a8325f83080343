"""Recording: run directories, results.json and tables, MCAP and Rerun files, figures."""

from mrrsim.record.results import new_run_dir, provenance, slug, write_run

__all__ = ["new_run_dir", "provenance", "slug", "write_run"]
