"""The committed results documents hold what their commands measure: a cheap part of each is
regenerated here and compared with the file (the behaviour table: tests/test_behaviour.py; the
parameter table: tests/test_cli.py). ``-m slow`` checks more rows."""

from __future__ import annotations

import pytest

from tests import REPO


def test_reactive_results_reflex_row_is_measured() -> None:
    from amos_gym.experiments.reactive_reflex import reflex_trial
    from amos_gym.experiments.reactive_report import reflex_table

    row = reflex_table([reflex_trial("wd06", seed=0)]).splitlines()[-1]
    assert row in (REPO / "docs" / "reactive_results.md").read_text()


def test_evolution_doc_paper_speed_row_is_measured() -> None:
    from amos_gym.neural import ParameterSet
    from amos_gym.rollout import Task, evaluate
    from evolve.report import SPEED_SEEDS

    ev = evaluate(Task("AmosWD06-v0", 10.0, "forward"), [ParameterSet()], SPEED_SEEDS)
    v = 100 * ev.metrics["forward_velocity"][0]
    cot = ev.metrics["cost_of_transport"][0].mean()
    cell = f"| wd06 | paper | {v.mean():.2f} +- {v.std():.2f} | {cot:.2f} |"
    assert cell in (REPO / "docs" / "evolution.md").read_text()


EVOLUTION_RUNS = REPO / "docs" / "evolution"  # the committed run folders (best.json, ...)


def test_evolution_doc_speed_and_both_robot_rows_are_measured() -> None:
    """Every row of sections 1 and 3, evolved ones included, from the committed run folders."""
    from evolve.report import both_section, speed_section

    text = (REPO / "docs" / "evolution.md").read_text()
    lines = speed_section(EVOLUTION_RUNS) + both_section(EVOLUTION_RUNS)
    lines = [ln for ln in lines if ln.startswith(("| wd0", "| paper", "| evolved"))]
    assert len(lines) == 8 and "(no run" not in "".join(lines)
    for line in lines:
        assert line in text


@pytest.mark.slow
def test_evolution_doc_evolved_obstacle_rows_are_measured() -> None:
    """The CMA-ES and ENS3 rows of the obstacle table and the ENS3 line, from the committed
    run folders."""
    from evolve.report import obstacles_section

    text = (REPO / "docs" / "evolution.md").read_text()
    lines = obstacles_section(EVOLUTION_RUNS)
    evolved = [ln for ln in lines if ln.startswith(("| CMA-ES", "| ENS3", "The ENS3"))]
    assert len(evolved) == 5
    for line in lines:
        assert line in text


@pytest.mark.slow
def test_evolution_doc_obstacle_rows_are_measured() -> None:
    """The hand-set rows of the obstacle table (the evolved ones need the runs' best.json)."""
    from evolve.report import obstacles_section

    text = (REPO / "docs" / "evolution.md").read_text()
    lines = obstacles_section(REPO / "no-runs-here")
    for line in lines:
        if (
            line.startswith("| paper")
            or line.startswith("| np4")
            or line.startswith("| memoryless")
        ):
            assert line in text


def test_terrain_doc_paper_blocks_row_is_measured() -> None:
    """One row of docs/terrain.md (WD06, the paper's gait on 2 cm blocks, every held-out seed)."""
    from amos_gym.experiments import terrain, terrain_report

    p = terrain.run_point(
        "wd06", terrain.Controller("paper"), "blocks", 0.02, 40.0, terrain.SEEDS, terrain.NOISE
    )
    assert terrain_report.point_row(p) in (REPO / "docs" / "terrain.md").read_text()
