"""Evolution can search the reflex weights: a task runs the controller with reflexes, whose
``reflex`` parameters then change what it does; a config names the groups and the preset."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.neural import ParameterSet
from amos_gym.rollout.evaluate import Task, evaluate
from evolve.config import resolve
from evolve.run import make_task
from evolve.space import SearchSpace


def test_a_task_with_reflexes_evaluates_candidates_over_the_reflex_group():
    ps = ParameterSet()
    lo, hi = ps.bounds(["reflex"])
    x = ps.to_vector(["reflex"])
    names = ps.names_of(["reflex"])
    strong = x.copy()
    strong[names.index("reflex.elev_steps")] = lo[names.index("reflex.elev_steps")]  # at once
    strong[names.index("reflex.contact_on")] = hi[names.index("reflex.contact_on")]
    pop = np.stack([x, strong])
    task = Task("AmosWD06-v0", 1.0, "forward", reflexes="legs")
    ev = evaluate(task, pop, [0], threads=1, groups=["reflex"])
    paper = evaluate(Task("AmosWD06-v0", 1.0, "forward"), pop, [0], threads=1, groups=["reflex"])
    assert paper.fitness[0] == paper.fitness[1]  # without reflexes the group does nothing
    assert ev.fitness[0] != ev.fitness[1]  # with them, its values matter


def test_an_evolve_config_names_the_reflex_preset_and_groups():
    cfg = resolve(
        {
            "task": {"env_id": "AmosWD06-v0", "seconds": 1.0, "reflexes": "legs"},
            "search": {"params": ["reflex", "bjc"]},
        }
    )
    assert make_task(cfg, ParameterSet()).reflexes == "legs"
    space = SearchSpace(cfg.search.params)
    assert {n.split(".")[0] for n in space.names} == {"reflex", "bjc"}
    assert resolve({"task": {"env_id": "AmosWD06-v0"}}).task.reflexes is False
    with pytest.raises(Exception, match="reflexes"):
        resolve({"task": {"env_id": "AmosWD06-v0", "reflexes": "sometimes"}})
    with pytest.raises(ValueError, match="drive_backbone"):
        Task("AmosWD06-v0", 1.0, "forward", reflexes="all")
