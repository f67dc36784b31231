"""The code version that a generated document names."""

from __future__ import annotations

import subprocess
from pathlib import Path


def code_version() -> str:
    """``git describe --always --dirty`` of the package's checkout ("unknown" without git)."""
    try:
        out = subprocess.run(
            ["git", "describe", "--always", "--dirty"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() or "unknown"
