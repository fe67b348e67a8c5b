"""The derivation report, built from the code: derivations, validation and reproduction."""
