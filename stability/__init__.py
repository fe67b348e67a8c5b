"""Numeric side of swarmstab: the SymPy-to-NumPy bridge, evaluations and the CLI."""
