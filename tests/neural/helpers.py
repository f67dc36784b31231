"""What several of the network tests share."""

from __future__ import annotations

import numpy as np

from amos_gym.neural import LocomotionController


def run(ctrl: LocomotionController, steps: int, signals=(), skip: int = 100, **kw):
    """Step ``ctrl``; return the motor outputs and named signals after ``skip`` steps."""
    motors, sig = [], {k: [] for k in signals}
    for t in range(steps + skip):
        m = ctrl.step(**kw)
        if t >= skip:
            motors.append(m[0].copy())
            for k in signals:
                sig[k].append(ctrl.signal(k)[0])
    return np.array(motors), {k: np.array(v) for k, v in sig.items()}
