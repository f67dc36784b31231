"""The tests mirror the package tree (``tests/envs/`` for ``amos_gym/envs/``, ...)."""

from pathlib import Path

#: The repository root.
REPO = Path(__file__).resolve().parent.parent
