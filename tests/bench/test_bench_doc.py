"""docs/benchmark.md holds what the full benchmark run measured: its tables are the report of
the committed results folder, and the paper's rows are measured again here."""

from __future__ import annotations

import re

import numpy as np

from amos_gym.bench import report
from tests import REPO

DOC = REPO / "docs" / "benchmark.md"
FULL = REPO / "docs" / "benchmark" / "full"


def _between(text: str, tag: str) -> str:
    m = re.search(rf"<!-- {tag} -->\n(.*?)\n<!-- /{tag} -->", text, re.S)
    assert m, f"docs/benchmark.md has no {tag} block"
    return m.group(1).strip()


def test_doc_tables_are_the_committed_full_run() -> None:
    res = report.load(FULL)
    assert res["profile"] == "full" and res["complete"]
    assert res["budget"] <= 300_000 and len(res["config"]["train_seeds"]) >= 3
    assert res["config"]["evaluation"]["episodes"] >= 10
    text = DOC.read_text()
    assert _between(text, "table") == report.table(res["config"], res["results"]).strip()
    assert res["command"] in text and res["code_version"] in text


def test_doc_paper_rows_are_measured_again() -> None:
    """The hand-set controller needs no training: its nominal rows are re-run here."""
    from amos_gym.bench import suite
    from amos_gym.neural import ParameterSet
    from amos_gym.rollout import evaluate

    res = report.load(FULL)
    cfg = res["config"]
    job = suite.Job("wd06_walk", "paper", None)
    task = suite.eval_task(cfg, job, dict(cfg["tasks"]["wd06_walk"]["env_kwargs"]))
    seeds, opts = suite.heldout(cfg, task)
    ev = evaluate(task, [ParameterSet()], seeds, options=opts)
    want = res["results"]["wd06_walk"]["paper"]["conditions"]["nominal"]
    for m in ("episode_return", "forward_velocity", "cost_of_transport"):
        v = ev.metrics[m][0]
        np.testing.assert_allclose([v.mean(), v.std()], want[m], rtol=1e-9, err_msg=m)
