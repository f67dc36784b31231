"""Cost per step of the exported controllers, and how far they are from the NumPy controller.

For the sensor-driven controller of WD06 and WD08 (reflexes off and ``legs``), over the
1,000 recorded obstacle steps of ``tests/export/data``:

- the max motor-output and state error against the NumPy controller of the ONNX model
  (float64 and float32; for float32 also NP4.o1 / NP4.o2 sign disagreements) and of the C
  step (float64);
- microseconds per step, batch 1: the NumPy controller, the ONNX model in onnxruntime (one
  ``InferenceSession.run`` per step, one thread) and the C step (``cc -O2``), timed both in a
  C loop (the step's own cost) and through ctypes (with Python's call overhead).

Run: ``PYTHONPATH=$PWD python benchmarks/bench_export.py`` (needs onnx, onnxruntime, cc).
"""

from __future__ import annotations

import argparse
import ctypes
import platform
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from amos_gym.export import load
from amos_gym.export.c import write_c
from amos_gym.export.onnx import build_model
from tests.export.helpers import model_inputs, recorded, reference, sensor_controller

LOOP_C = r"""
#include <stdio.h>
#include <time.h>
#include "ctrl.h"
int main(int argc, char **argv) {
    long n = argc > 1 ? atol(argv[1]) : 100000, k;
    amos_real in[AMOS_N_INPUTS], st[AMOS_N_STATE], out[AMOS_N_OUTPUTS], acc = 0;
    struct timespec t0, t1;
    int i;
    for (i = 0; i < AMOS_N_INPUTS; ++i) in[i] = 0.5;
    amos_reset(st);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (k = 0; k < n; ++k) {
        in[0] = (amos_real)(k % 2);  /* the inputs change from step to step */
        amos_step(in, st, out);
        acc += out[0];
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    printf("%.6f %g\n", ((t1.tv_sec - t0.tv_sec) * 1e9 + (t1.tv_nsec - t0.tv_nsec)) / n, acc);
    return 0;
}
"""


def best_of(f, n: int, repeats: int = 5) -> float:
    """Microseconds per call of ``f``: the fastest of ``repeats`` blocks of ``n`` calls."""
    blocks = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(n):
            f()
        blocks.append((time.perf_counter() - t) / n)
    return 1e6 * min(blocks)


def measure(robot: str, reflexes, tmp: Path, n: int) -> dict[str, float]:
    import onnxruntime as ort

    ex = load("paper-sensor", robot=robot, reflexes=reflexes)
    sensors, contacts = recorded(robot)
    x = model_inputs(ex.input_names, sensors, contacts, robot)
    ctrl, _ = sensor_controller(robot, "paper", reflexes)
    ref, ref_state = reference(ctrl, x, ex.input_names)
    row = {}
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = opts.inter_op_num_threads = 1
    for f32 in (False, True):
        dt = np.float32 if f32 else np.float64
        model = build_model(ex, float32=f32).SerializeToString()
        sess = ort.InferenceSession(model, opts, providers=["CPUExecutionProvider"])
        state = ex.rest_state[None].astype(dt)
        outs, states = [], []
        for r in x.astype(dt):
            out, state = sess.run(None, {"inputs": r[None], "state": state})
            outs.append(out[0])
            states.append(state[0])
        outs, states = np.array(outs, float), np.array(states, float)
        tag = "onnx32" if f32 else "onnx64"
        row[f"{tag}_err"] = float(np.abs(outs - ref).max())
        row[f"{tag}_state_err"] = float(np.abs(states - ref_state).max())
        if f32:
            k = [ex.state_names.index(u) for u in ("NP4.o1", "NP4.o2")]
            row["np4_flips"] = int(np.sum((states[:, k] > 0) != (ref_state[:, k] > 0)))
            row["np4_switches"] = int(np.sum(np.diff(np.sign(ref_state[:, k]), axis=0) != 0))
        feed = {"inputs": x[:1].astype(dt), "state": ex.rest_state[None].astype(dt)}
        row[f"{tag}_us"] = best_of(lambda s=sess, f=feed: s.run(None, f), n)
    # C: a shared library for ctypes, and a C loop for the step's own cost
    cc = shutil.which("cc")
    if cc is not None:
        src, _ = write_c(ex, tmp / "ctrl.c")
        so = tmp / f"libctrl_{robot}_{bool(reflexes)}.so"
        subprocess.run(
            [cc, "-std=c99", "-O2", "-shared", "-fPIC", "-o", str(so), str(src), "-lm"], check=True
        )
        lib = ctypes.CDLL(str(so))
        ptr = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")
        lib.amos_step.argtypes, lib.amos_reset.argtypes = [ptr, ptr, ptr], [ptr]
        state, out = np.zeros(ex.n_state), np.zeros(ex.n_outputs)
        lib.amos_reset(state)
        outs = []
        for r in x:
            lib.amos_step(np.ascontiguousarray(r), state, out)
            outs.append(out.copy())
        row["c_err"] = float(np.abs(np.array(outs) - ref).max())
        r0 = np.ascontiguousarray(x[0])
        row["c_ctypes_us"] = best_of(lambda: lib.amos_step(r0, state, out), n)
        (tmp / "loop.c").write_text(
            LOOP_C.replace("#include <time.h>", "#include <stdlib.h>\n#include <time.h>")
        )
        exe = tmp / "loop"
        subprocess.run(
            [cc, "-std=gnu99", "-O2", "-o", str(exe), str(tmp / "loop.c"), str(src), "-lm"],
            check=True,
        )
        runs = [
            subprocess.run(
                [str(exe), str(50 * n)], check=True, capture_output=True, text=True
            ).stdout.split()[0]
            for _ in range(5)
        ]
        row["c_loop_us"] = min(float(v) for v in runs) / 1e3
    sens = x[:1, :8]
    kw = {"contacts": x[:1, 8:]} if reflexes else {}
    row["numpy_us"] = best_of(lambda: ctrl.step(sens, **kw), n)
    row.update(n_state=ex.n_state, n_inputs=ex.n_inputs)
    return row


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--calls", type=int, default=2000, help="calls per timed block")
    args = p.parse_args()
    print(f"{platform.processor() or platform.machine()}, Python {platform.python_version()}")
    cols = (
        "robot",
        "reflexes",
        "inputs",
        "state",
        "onnx64 err",
        "onnx32 err",
        "onnx32 state",
        "NP4 flips / switches",
        "C err",
        "NumPy us",
        "ONNX64 us",
        "ONNX32 us",
        "C us (loop)",
        "C us (ctypes)",
    )
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    with tempfile.TemporaryDirectory() as d:
        for robot in ("wd06", "wd08"):
            for reflexes in (False, "legs"):
                r = measure(robot, reflexes, Path(d), args.calls)
                cells = [
                    robot,
                    reflexes or "off",
                    r["n_inputs"],
                    r["n_state"],
                    f"{r['onnx64_err']:.1e}",
                    f"{r['onnx32_err']:.1e}",
                    f"{r['onnx32_state_err']:.1e}",
                    f"{r['np4_flips']} / {r['np4_switches']}",
                    f"{r.get('c_err', float('nan')):.1e}",
                    f"{r['numpy_us']:.1f}",
                    f"{r['onnx64_us']:.1f}",
                    f"{r['onnx32_us']:.1f}",
                    f"{r.get('c_loop_us', float('nan')):.2f}",
                    f"{r.get('c_ctypes_us', float('nan')):.2f}",
                ]
                print("| " + " | ".join(map(str, cells)) + " |", flush=True)


if __name__ == "__main__":
    main()
