"""``amos export``: the whole controller as an ONNX model (batch axis) and/or dependency-free C.

NETWORK is ``paper`` (the locomotion network; ``--pattern`` fixes I1..I5 at a Table 1
pattern, else they are inputs), ``paper-sensor`` (the sensor-driven network), a params-v1
file (the paper's network with its values; give ``--controller``) or a ``best.json`` (its
values and, when the structure evolved, its network). The interface (input, output and state
order, the 25 Hz step) is in the model's metadata, the C header and ``docs/export.md``.
"""

from __future__ import annotations

import argparse

from amos_gym.commands import _args as A


def _reach(text: str) -> tuple[float, float]:
    from amos_gym.neural.motor_stage import check_reach

    try:
        return check_reach(text.split(","))
    except ValueError as e:
        raise argparse.ArgumentTypeError(f"{e} (as BELOW,ABOVE)") from None


def add_arguments(p: argparse.ArgumentParser) -> None:
    from amos_gym.export.interface import CONTROLLERS
    from amos_gym.neural.network import REFLEX_PRESETS

    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
    p.set_defaults(_parser=p)
    p.add_argument(
        "network", metavar="NETWORK", help="paper, paper-sensor, a params-v1 file or a best.json"
    )
    p.add_argument("--onnx", metavar="FILE", help="write the ONNX model here")
    p.add_argument("--c", metavar="FILE.c", help="write the C source here (and FILE.h beside it)")
    p.add_argument(
        "--robot",
        type=A.robot,
        help=f"robot: {', '.join(A.ROBOT_NAMES)} (default: a best.json's robot, else wd06)",
    )
    p.add_argument(
        "--controller",
        choices=CONTROLLERS,
        help="which network a params-v1 file's values are for (a best.json says it)",
    )
    p.add_argument(
        "--pattern",
        type=A.patterns,
        help="locomotion: fix I1..I5 at this pattern; valid: " + ", ".join(A.PATTERN_NAMES),
    )
    p.add_argument(
        "--reflexes",
        choices=tuple(REFLEX_PRESETS),
        default="off",
        help="leg reflexes / backbone control (they read the foot contacts)",
    )
    p.add_argument(
        "--ctr-reach",
        type=_reach,
        metavar="BELOW,ABOVE",
        help="the env's CTr reach in degrees (default: (35, 10) with leg reflexes, else 0,0)",
    )
    p.add_argument("--float32", action="store_true", help="export float32 instead of float64")


def run(args: argparse.Namespace) -> int:
    from amos_gym.export.interface import ExportError, load

    if not args.onnx and not args.c:
        A.fail(args, "nothing to write: give --onnx FILE and/or --c FILE.c")
    if args.c and not args.c.endswith(".c"):
        A.fail(args, f"argument --c: {args.c!r} must end with .c (the header goes beside it)")
    if args.pattern and "," in args.pattern:
        A.fail(args, f"argument --pattern: one pattern, not a sequence ({args.pattern!r})")
    try:
        ex = load(
            args.network,
            robot=args.robot,
            controller=args.controller,
            pattern=args.pattern,
            reflexes=False if args.reflexes == "off" else args.reflexes,
            ctr_reach=args.ctr_reach,
        )
    except ExportError as e:
        A.fail(args, str(e))
    written = []
    try:
        if args.onnx:
            from amos_gym.export.onnx import write_onnx

            written.append(write_onnx(ex, args.onnx, float32=args.float32))
        if args.c:
            from amos_gym.export.c import write_c

            written += write_c(ex, args.c, float32=args.float32)
    except ImportError as e:
        A.fail(args, f"{e}; install the extra: pip install 'amos-gym[export]'")
    except OSError as e:
        A.fail(args, f"cannot write: {e}")
    dtype = "float32" if args.float32 else "float64"
    print(
        f"{ex.controller} controller of {ex.robot} ({ex.source}, reflexes "
        f"{','.join(ex.reflexes) or 'off'}, {dtype}): {ex.n_inputs} inputs "
        f"{list(ex.input_names)}, state {ex.n_state}, {ex.n_outputs} outputs, "
        f"{ex.step_hz} Hz"
    )
    for path in written:
        print(f"wrote {path}")
    return 0
