"""Experiments that measure the paper's claims in simulation."""
