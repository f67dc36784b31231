"""Training of the NP3 XNOR network by backpropagation (paper Sect. 6.2, Table 2).

2 inputs (the filtered IR_L2 and IR_R2 signals), 2 hidden and 1 output neuron, all logistic
(Eq. 4), trained online with plain backpropagation of the squared error at learning rate 0.7.
One "step" of the paper's 2000 is one pass over the four patterns of Table 2 (the per-pattern
reading does not reach the truth table). If the truth table (outputs >= 0.9 or <= 0.1) is not
reached after ``epochs`` passes, training goes on up to ``max_epochs`` and says so.
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import numpy as np

# Table 2: (I_NP3_L2, I_NP3_R2) -> o_NP3
XNOR_X = np.array([[1.0, 1.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
XNOR_T = np.array([1.0, 0.0, 0.0, 1.0])
SEED = 0


def _sig(x: np.ndarray) -> np.ndarray:
    return 1.0 / (1.0 + np.exp(-x))


def xnor_forward(w: dict[str, float], x: np.ndarray) -> np.ndarray:
    """Static output of the XNOR net for inputs x of shape (..., 2) = (L2, R2)."""
    h1 = _sig(w["np3.w_h1_l2"] * x[..., 0] + w["np3.w_h1_r2"] * x[..., 1] + w["np3.b_h1"])
    h2 = _sig(w["np3.w_h2_l2"] * x[..., 0] + w["np3.w_h2_r2"] * x[..., 1] + w["np3.b_h2"])
    return _sig(w["np3.w_o_h1"] * h1 + w["np3.w_o_h2"] * h2 + w["np3.b_o"])


def truth_table_reached(out: np.ndarray, tol: float = 0.1) -> bool:
    return bool(np.all(np.abs(out - XNOR_T) <= tol))


def train_np3(
    seed: int = SEED, lr: float = 0.7, epochs: int = 2000, max_epochs: int = 50_000
) -> dict:
    """Train the XNOR net from a seeded uniform(-1, 1) initialisation; return a record."""
    rng = np.random.default_rng(seed)
    w1 = rng.uniform(-1.0, 1.0, (2, 2))  # hidden x input
    b1 = rng.uniform(-1.0, 1.0, 2)
    w2 = rng.uniform(-1.0, 1.0, 2)
    b2 = float(rng.uniform(-1.0, 1.0))
    done = 0
    while True:
        for _ in range(epochs if done == 0 else 500):
            for x, t in zip(XNOR_X, XNOR_T, strict=True):
                h = _sig(w1 @ x + b1)
                y = _sig(w2 @ h + b2)
                dy = (y - t) * y * (1.0 - y)
                dh = dy * w2 * h * (1.0 - h)
                w2 -= lr * dy * h
                b2 -= lr * dy
                w1 -= lr * np.outer(dh, x)
                b1 -= lr * dh
            done += 1
        weights = {
            "np3.w_h1_l2": w1[0, 0], "np3.w_h1_r2": w1[0, 1], "np3.b_h1": b1[0],
            "np3.w_h2_l2": w1[1, 0], "np3.w_h2_r2": w1[1, 1], "np3.b_h2": b1[1],
            "np3.w_o_h1": w2[0], "np3.w_o_h2": w2[1], "np3.b_o": b2,
        }  # fmt: skip
        weights = {k: float(v) for k, v in weights.items()}
        out = xnor_forward(weights, XNOR_X)
        if truth_table_reached(out) or done >= max_epochs:
            break
    return {
        "seed": seed,
        "learning_rate": lr,
        "epochs_requested": epochs,
        "epochs": done,
        "reached_in_requested_epochs": done == epochs and truth_table_reached(out),
        "truth_table_outputs": [float(v) for v in out],
        "weights": weights,
    }


def shipped_record() -> dict:
    text = resources.files("amos_gym.data").joinpath("np3_weights.json").read_text()
    return json.loads(text)


def write_record(record: dict, path: str | Path) -> None:
    Path(path).write_text(json.dumps(record, indent=2) + "\n")
