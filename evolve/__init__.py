"""ISEE-like evolution of the amos-gym controllers (parameters and structure)."""
