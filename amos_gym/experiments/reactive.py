"""The paper's sensor-driven controller in the loop, Sect. 7: every reactive run, with and
without sensor noise, and the report.

The experiments (each measured once, each episode through :mod:`amos_gym.rollout`):

- reflex (Sect. 7.1, Fig. 21): :mod:`.reactive_reflex`;
- escape (Sects. 6.1, 7.2, Fig. 22): :mod:`.reactive_escape`;
- obstacle avoidance in seeded arenas (Sects. 6.2, 7.3): :mod:`.reactive_obstacles`;
- the scripted scenes of Figs. 23-25 and the gap trap: :mod:`.reactive_scenes`.

:func:`run_all` runs them all into a :class:`~.reactive_report.Report`, which
:mod:`.reactive_report` writes (it imports nothing from here).
``python -m amos_gym.experiments.reactive --markdown > docs/reactive_results.md`` regenerates
the document.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence

from amos_gym.experiments import presets
from amos_gym.experiments import reactive_obstacles as ro
from amos_gym.experiments import reactive_scenes as rs
from amos_gym.experiments.reactive_escape import (
    SHORT_APPROACH_TIME,
    escape_trial,
)
from amos_gym.experiments.reactive_reflex import reflex_trial
from amos_gym.experiments.reactive_report import COMMAND, Report, markdown, summary_table

#: Robots of the reflex and escape trials and of the arena table.
ROBOTS = ("wd06", "wd08")
#: Reset seeds of the reflex and escape trials.
TRIAL_SEEDS = (0, 1, 2)
#: Variants of the scripted scenes and of the gap trap (``persistent`` added there).
SCENE_VARIANTS = ("paper", "np4_bias")
GAP_CONTROLLERS = ("paper", "np4_bias", ro.PERSISTENT)


def _log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def run_all(
    seeds: Sequence[int] = ro.ARENA_SEEDS,
    heldout: Sequence[int] = ro.HELDOUT_SEEDS,
    seconds: float = ro.EPISODE_SECONDS,
    noise: float = ro.NOISE_LEVEL,
    trial_seeds: Sequence[int] = TRIAL_SEEDS,
    robots: Sequence[str] = ROBOTS,
) -> Report:
    """Every reactive experiment without and with sensor noise ``noise`` (about 10 min on
    2 cores with the defaults)."""
    noises = (0.0, float(noise))
    wall: dict[str, float] = {}
    t0 = time.perf_counter()

    def lap(name: str) -> None:
        nonlocal t0
        wall[name] = time.perf_counter() - t0
        _log(f"{name}: {wall[name]:.0f} s")
        t0 = time.perf_counter()

    levels = {v: ro.switch_levels(presets.variant(v)) for v in presets.VARIANTS}
    paper_levels = levels["paper"]
    reflex = [reflex_trial(rb, s, sensor_noise=nz) for nz in noises for rb in robots
              for s in trial_seeds]  # fmt: skip
    escape = [escape_trial(rb, s, sensor_noise=nz, levels=paper_levels) for nz in noises
              for rb in robots for s in trial_seeds]  # fmt: skip
    short = [escape_trial(rb, trial_seeds[0], levels=paper_levels,
                          approach_time=SHORT_APPROACH_TIME) for rb in robots]  # fmt: skip
    lap("reflex and escape")
    arenas = [
        run
        for rb in robots
        for nz in noises
        for run in ro.arena_table(ro.VARIANTS, seeds, rb, seconds, nz)
    ]
    lap("arena table")
    held = [run for nz in noises for run in ro.arena_table(ro.VARIANTS, heldout, "wd06",
                                                           seconds, nz)]  # fmt: skip
    lap("held-out arenas")
    switch_runs = [ro.arena_run(s, v, "wd06", seconds, noise)[0] for v in SCENE_VARIANTS
                   for s in seeds]  # fmt: skip
    switch_runs += [ro.arena_run(s, ro.PERSISTENT, "wd06", seconds, nz)[0] for nz in noises
                    for s in seeds]  # fmt: skip
    lap("arena runs with signals")
    scenes = [rs.scene_trial(k, sensor_noise=nz, variant=v) for v in SCENE_VARIANTS
              for nz in noises for k in rs.SCENES]  # fmt: skip
    gap = [rs.gap_trial(c, sensor_noise=nz) for nz in noises for c in GAP_CONTROLLERS]
    lap("scenes and gap")
    return Report(
        noise=float(noise),
        seconds=float(seconds),
        seeds=tuple(int(s) for s in seeds),
        heldout=tuple(int(s) for s in heldout),
        trial_seeds=tuple(int(s) for s in trial_seeds),
        levels=levels,
        reflex=reflex,
        escape=escape,
        escape_short=short,
        arenas=arenas,
        heldout_arenas=held,
        switch_runs=switch_runs,
        scenes=scenes,
        gap=gap,
        wall_time=wall,
    )


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--markdown", action="store_true", help="print docs/reactive_results.md")
    ap.add_argument("--quick", action="store_true", help="3 arenas x 40 s, 1 seed (a smoke run)")
    ap.add_argument("--noise", type=float, default=ro.NOISE_LEVEL)
    args = ap.parse_args(argv)
    if args.quick:
        rep = run_all(seeds=(0, 1, 2), heldout=(), seconds=40.0, noise=args.noise,
                      trial_seeds=(0,))  # fmt: skip
    else:
        rep = run_all(noise=args.noise)
    if args.markdown:
        cmd = COMMAND
        if args.quick or args.noise != ro.NOISE_LEVEL:
            extra = (" --quick" if args.quick else "") + (
                f" --noise {args.noise:g}" if args.noise != ro.NOISE_LEVEL else ""
            )
            cmd = cmd.replace("--markdown", "--markdown" + extra)
        sys.stdout.write(markdown(rep, cmd))
    else:
        sys.stdout.write(summary_table(ro.summarise(rep.arenas)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
