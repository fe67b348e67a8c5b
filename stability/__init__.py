"""Numeric side of swarmstab: the SymPy-to-NumPy bridge, the swarm simulator, linear analysis."""
