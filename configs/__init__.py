"""YAML configs shipped with mrrsim (data only)."""
