"""The paper's printed tables and prose claims as CSV files (package data)."""
