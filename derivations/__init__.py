"""Exact (SymPy) analysis of the paper's sections 2 and 4.

Everything here is derived from the inertial kinematics (1)-(5) and the pursuit law (6)-(11);
nothing numeric is imported. The paper's printed equations live, as printed, in
:mod:`swarmstab.derivations.paper` and are held against the derivation in
:mod:`swarmstab.derivations.errata`.
"""
