"""The weight-search strategies: CMA-ES (with IPOP/BIPOP restarts) and random search."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from evolve.strategies import CMAES, RandomSearch
from tests import REPO


def _sphere(x: np.ndarray) -> float:
    return -float(np.sum((np.asarray(x) - 0.7) ** 2))


def _run(s, gens: int, f=_sphere):
    for _ in range(gens):
        s.tell([f(x) for x in s.ask()])
    return s


def test_cmaes_maximises_inside_the_unit_cube() -> None:
    s = _run(CMAES(np.full(4, 0.2), sigma0=0.3, seed=1), 60)
    assert s.best_f > -1e-4
    np.testing.assert_allclose(s.best_x, 0.7, atol=0.02)
    for x in s.ask():
        assert np.all((x >= 0) & (x <= 1))


def test_cmaes_beats_random_search_on_the_same_budget() -> None:
    cma = _run(CMAES(np.full(6, 0.5), sigma0=0.2, popsize=8, seed=0), 25)
    rnd = _run(RandomSearch(6, popsize=8, seed=0), 25)
    assert cma.best_f > rnd.best_f


@pytest.mark.parametrize("restarts", ["ipop", "bipop"])
def test_restarts_and_exact_state_round_trip(restarts: str) -> None:
    flat = lambda x: 1.0  # noqa: E731  (a flat fitness: cma stops at once, so it restarts)
    s = _run(CMAES(np.full(3, 0.5), sigma0=0.2, popsize=6, seed=2, restarts=restarts), 12, flat)
    assert s.n_restarts >= 2
    if restarts == "ipop":
        assert s.large_popsize == 6 * 2**s.n_restarts
    a = CMAES(np.full(3, 0.5), sigma0=0.2, popsize=6, seed=3, restarts=restarts)
    _run(a, 5)
    clone = CMAES.from_state(pickle.loads(pickle.dumps(a.state())))
    xa, xb = _run(a, 5).ask(), _run(clone, 5).ask()
    assert all(np.array_equal(p, q) for p, q in zip(xa, xb, strict=True))


def test_bad_input() -> None:
    with pytest.raises(ValueError, match=r"sigma0: must be > 0"):
        CMAES(np.zeros(3), sigma0=0.0)
    with pytest.raises(ValueError, match="restarts"):
        CMAES(np.zeros(3), restarts="sometimes")
    s = CMAES(np.full(3, 0.5))
    with pytest.raises(ValueError, match="before ask"):
        s.tell([0.0])
    s.ask()
    with pytest.raises(ValueError, match="fitness values for"):
        s.tell([0.0])
    with pytest.raises(ValueError, match="NaN"):
        s.tell([np.nan] * s.default_popsize)


def test_one_interface_and_a_registry_by_name() -> None:
    """Every strategy is registered under its config name, with the same methods; the config's
    strategy section is the union of their Settings; a run never asks which one it holds."""
    import inspect

    from evolve.config import resolve
    from evolve.ens3 import ENS3
    from evolve.strategies import STRATEGIES, Strategy

    assert STRATEGIES == {"random": RandomSearch, "cmaes": CMAES, "ens3": ENS3}
    for name, cls in STRATEGIES.items():
        assert issubclass(cls, Strategy) and not inspect.isabstract(cls)
        assert cls.Settings().name == name
        task = {"env_id": "AmosWD06-v0", "controller": "sensor" if name == "ens3" else "forward"}
        cfg = resolve({"task": task, "strategy": {"name": name}})
        assert type(cfg.strategy) is cls.Settings
    run_py = (REPO / "evolve" / "run.py").read_text()
    assert "structure" not in run_py and '"ens3"' not in run_py and '"cmaes"' not in run_py


@pytest.mark.parametrize("cls", [CMAES, RandomSearch])
def test_leader_is_the_generation_best_and_tell_returns_none(cls) -> None:
    s = CMAES(np.full(3, 0.5), popsize=6, seed=1) if cls is CMAES else RandomSearch(3, 6, 1)
    xs = s.ask()
    f = [_sphere(x) for x in xs]
    assert s.tell(f) is None
    x, fx = s.leader()
    i = int(np.argmax(f))
    assert np.array_equal(x, xs[i]) and fx == f[i] and s.rank_key(x, fx) == (f[i],)
    assert s.phenotype(x) is x  # without a problem, a candidate is its unit point
