"""Experiments that hold the derivation against the nonlinear simulator and the paper."""
