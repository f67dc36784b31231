"""Evolution from Python: one call runs (or continues) a run folder and returns its result.

>>> from evolve.api import evolve
>>> res = evolve(config, "runs/x")              # doctest: +SKIP
>>> res.best.params, res.best_path, res.env_steps  # doctest: +SKIP

``config``: an :class:`evolve.config.EvolveConfig` or a mapping of the YAML keys (resolved
through :func:`evolve.config.resolve`, so the same validation as ``amos evolve``).

``resume``:

- ``False`` (default): start a new run in ``out``; a folder that holds a checkpoint already is
  a :class:`FileExistsError`;
- ``True``: continue the checkpoint in ``out`` exactly where it stopped (a finished run returns
  at once, nothing is run again); a folder without a checkpoint is started with ``config``.
  ``config`` must then equal the folder's own config (all but its ``backend`` section, which
  never changes a number), else :class:`evolve.config.ConfigError`.

``backend``: a backend object (:mod:`evolve.backends`) that replaces the config's ``backend``
section (e.g. one process pool shared by many runs); ``progress``: show a progress bar.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from amos_gym.neural.best import Best

if TYPE_CHECKING:
    from evolve.config import EvolveConfig

__all__ = ["EvolveResult", "evolve"]


@dataclass(frozen=True)
class EvolveResult:
    """A finished run: its folder, its ``best.json`` (loaded and its path), the rows of
    ``progress.csv`` (numbers, not text), the evaluation and env-step counts, the wall time and
    the CPU time of this process in the generations (s, all sessions of the run together)."""

    out: Path
    best: Best
    best_path: Path
    progress: list[dict[str, Any]]
    evaluations: int
    env_steps: int
    wall_time: float
    cpu_time: float = 0.0


def evolve(
    config: EvolveConfig | Mapping[str, Any],
    out: str | Path,
    *,
    resume: bool = False,
    backend: Any = None,
    progress: bool = False,
) -> EvolveResult:
    """Run the evolution ``config`` in the folder ``out`` (see the module docstring)."""
    from evolve.config import ConfigError, EvolveConfig, resolve
    from evolve.run import CHECKPOINT, Run

    cfg = config if isinstance(config, EvolveConfig) else resolve(config)
    out = Path(out)
    if resume and (out / CHECKPOINT).is_file():
        _, saved = Run.load_checkpoint(out)
        mine = cfg.model_dump(mode="json", exclude={"backend"})
        theirs = saved.model_dump(mode="json", exclude={"backend"})
        if mine != theirs:
            diff = sorted(k for k in mine if mine[k] != theirs.get(k))
            raise ConfigError(
                f"{out} holds a run of another config (differs in {', '.join(diff)}); "
                "resume it with its own config or choose another folder"
            )
        run = Run.resume(out, backend)
    else:
        run = Run.create(cfg, out, backend)
    best = run.run(progress=progress)
    return EvolveResult(
        out=out,
        best=best,
        best_path=out / "best.json",
        progress=[dict(r) for r in run.rows],
        evaluations=int(run.evaluations),
        env_steps=int(run.env_steps),
        wall_time=float(run.wall),
        cpu_time=float(run.cpu),
    )
