"""MJCF models shipped with mrrsim (data only; see README.md here)."""
