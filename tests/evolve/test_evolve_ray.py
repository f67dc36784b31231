"""The Ray backend (the ``ray`` extra): same numbers as the serial backend. Slow set."""

from pathlib import Path

import pytest

pytestmark = pytest.mark.slow


def test_ray_backend_matches_serial(tmp_path: Path) -> None:
    ray = pytest.importorskip("ray")
    from evolve.backends import Backend, RayBackend
    from evolve.config import resolve
    from evolve.run import Run
    from tests.evolve.test_evolve import TINY, _figures

    serial = Run.create(resolve(TINY), tmp_path / "serial", Backend())
    serial.run(progress=False)
    try:
        remote = Run.create(resolve(TINY), tmp_path / "ray", RayBackend(workers=2))
        remote.run(progress=False)
    finally:
        ray.shutdown()
    assert _figures(tmp_path / "ray") == _figures(tmp_path / "serial")
    best = [(tmp_path / k / "best.json").read_text() for k in ("ray", "serial")]
    assert best[0] == best[1]
