"""ISEE-like evolution of the amos-gym controllers (parameters and structure).

From a shell: ``amos evolve CONFIG.yaml`` (:mod:`evolve.cli`); from Python:
:func:`evolve.api.evolve`. Configs: :mod:`evolve.config`; strategies: :mod:`evolve.strategies`
and :mod:`evolve.ens3`; run folders: :mod:`evolve.run`; ``docs/evolution.md``:
:mod:`evolve.report`.
"""
