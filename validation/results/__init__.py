"""Cached experiment results of the report, with provenance (package data)."""
