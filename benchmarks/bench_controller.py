"""Cost of one 25 Hz step of the full sensor-driven controller (WD06, 18 motors).

Prints microseconds per individual at batch sizes 1, 256 and 1024, with one parameter set
shared by the batch and with one parameter set per individual (a CMA-ES population), and the
ratio to the physics cost of one control step (frame_skip mj_step calls) when a robot model
is available. Run: ``python benchmarks/bench_controller.py``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from amos_gym.neural import ParameterSet, SensorDrivenController


def time_step(batch: int, per_individual: bool, repeats: int) -> float:
    """Seconds per controller step: the fastest of ``repeats`` blocks."""
    ps = ParameterSet()
    params = None
    if per_individual:
        rng = np.random.default_rng(0)
        params = ps.stack(ps.to_vector() + rng.normal(0, 1e-3, (batch, len(ps))))
    ctrl = SensorDrivenController(6, params=params, batch=batch)
    sensors = np.random.default_rng(1).uniform(0, 1, (batch, len(ctrl.sensor_names)))
    n = max(10, 20_000 // batch)
    for _ in range(n):
        ctrl.step(sensors)
    blocks = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(n):
            ctrl.step(sensors)
        blocks.append((time.perf_counter() - t) / n)
    return float(np.min(blocks))  # the least-disturbed block (as timeit recommends)


def physics_step_seconds() -> float | None:
    try:
        import mujoco

        from amos_gym.robots import asset_path, get_robot
    except ImportError:
        return None
    spec = get_robot("wd06")
    model = mujoco.MjModel.from_xml_path(str(asset_path(spec.scene_xml)))
    data = mujoco.MjData(model)
    frame_skip = round(0.04 / model.opt.timestep)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    for _ in range(200):
        mujoco.mj_step(model, data)
    t = time.perf_counter()
    n = 200
    for _ in range(n):
        mujoco.mj_step(model, data, nstep=frame_skip)
    return (time.perf_counter() - t) / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    phys = physics_step_seconds()
    print("| batch | parameters | us / step | us / individual | vs physics step |")
    print("|---:|---|---:|---:|---:|")
    for batch in (1, 256, 1024):
        for per in (False, True):
            dt = time_step(batch, per, args.repeats)
            ratio = f"{dt / batch / phys:.3f}" if phys else "n/a"
            kind = "per individual" if per else "shared"
            print(f"| {batch} | {kind} | {dt * 1e6:.1f} | {dt * 1e6 / batch:.2f} | {ratio} |")
    if phys:
        print(f"\nphysics of one 25 Hz control step (WD06, raw mj_step): {phys * 1e6:.0f} us")


if __name__ == "__main__":
    main()
