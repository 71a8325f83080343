"""mrrsim: a MuJoCo workbench for T1 and interval type-2 TSK fuzzy control of modular robots."""

__version__ = "0.1.0"
