"""Atomic writes of a benchmark folder: a file is written next to its place, synced, then
renamed into place, so a run killed at any point leaves the old file or the new one."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any


def replace(tmp: Path, path: Path) -> None:
    """Sync ``tmp`` to disk and rename it onto ``path``."""
    with open(tmp, "rb") as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)


def write_json(path: Path, data: Any, indent: int | None = 1) -> None:
    """``data`` as JSON at ``path`` (parents created), atomically."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=indent))
    replace(tmp, path)
