"""What every record of a run is written with: atomic files and the code version.

A record (a checkpoint, ``best.json``, ``progress.csv``, a benchmark job) is written next to
its place, synced to disk and renamed into place, so that a run killed at any point leaves
the old file or the new one, never half of one. :func:`code_version` is the version of the
code that a record or a generated document names, :func:`now` the time it is stamped with.
"""

from __future__ import annotations

import datetime
import json
import os
import subprocess
from importlib import metadata
from pathlib import Path
from typing import Any

_ROOT = Path(__file__).resolve().parent.parent  # the checkout (or site-packages)


def replace(tmp: Path, path: Path) -> None:
    """Sync the finished file ``tmp`` to disk and rename it onto ``path``."""
    with open(tmp, "rb") as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)


def atomic_write(path: str | Path, data: bytes | str) -> None:
    """Write ``data`` (text as UTF-8) to ``path`` (parents created) atomically."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(data.encode() if isinstance(data, str) else data)
    replace(tmp, path)


def write_json(path: str | Path, data: Any, indent: int | None = 1) -> None:
    """``data`` as JSON at ``path``, atomically."""
    atomic_write(path, json.dumps(data, indent=indent))


def now() -> str:
    """The time now, UTC, ISO 8601 to the second: what a record's times are stamped with."""
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def code_version() -> str:
    """``git describe --always --dirty`` of the package's checkout, or the installed package's
    version where there is no git checkout."""
    try:
        out = subprocess.run(
            ["git", "describe", "--always", "--dirty"],
            cwd=_ROOT,
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        out = ""
    return out or metadata.version("amos-gym")
