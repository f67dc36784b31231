"""Named controller variants of the experiments, as parameter presets.

- ``paper``: the paper's parameters (``docs/parameters.md``), unchanged;
- ``np4_bias``: :func:`np4_unlocked`, **a deviation from the paper**: a bias of
  :data:`NP4_BIAS` on both NP4 neurons;
- ``ablation``: :func:`amos_gym.neural.ablation.threshold_ablation`, NP3 and NP4 as memoryless
  thresholds at the paper's switch-on levels.

Why ``np4_bias``: NP4 switches on near a side-mean reading of 0.49 but off only below about
0.004, because the inactive neuron's output -1, through the mutual weight -3.55, excites the
active one (``../shared/reference/controller_facts.md``, feasibility notes). A ray that sees
nothing must therefore read exactly 0. Under the envs' sensor noise it reads
``max(N(0, sigma^2), 0)`` (mean ~0.02 at sigma 0.05), and an NP4 that has switched on stays on:
the robot spins in place. A bias of -1 moves the switch-off level above the noise floor. The
paper's controller stays the default everywhere; this preset is opt-in.
"""

from __future__ import annotations

from collections.abc import Callable

from amos_gym.control.policies import ParamsArg, load_params
from amos_gym.neural import ParameterSet
from amos_gym.neural.ablation import threshold_ablation

#: Bias of both NP4 neurons in :func:`np4_unlocked` (the paper's is 0).
NP4_BIAS = -1.0


def np4_unlocked(params: ParamsArg = None, bias: float = NP4_BIAS) -> ParameterSet:
    """``params`` (the paper's by default) with ``np4.bias = bias``: NP4 can switch off again
    under clipped sensor noise. A deviation from the paper (see the module docstring)."""
    ps = load_params(params).copy()
    ps["np4.bias"] = float(bias)
    return ps


def paper(params: ParamsArg = None) -> ParameterSet:
    """The paper's parameters (or ``params``), as a copy."""
    return load_params(params).copy()


def ablation(params: ParamsArg = None) -> ParameterSet:
    """:func:`~amos_gym.neural.ablation.threshold_ablation` of ``params``."""
    return threshold_ablation(load_params(params))


#: Variant name -> preset (a function of the base parameters).
VARIANTS: dict[str, Callable[[ParamsArg], ParameterSet]] = {
    "paper": paper,
    "np4_bias": np4_unlocked,
    "ablation": ablation,
}


def variant(name: str, params: ParamsArg = None) -> ParameterSet:
    """The parameters of the named variant of :data:`VARIANTS`."""
    if name not in VARIANTS:
        raise ValueError(f"unknown variant {name!r}; use one of {', '.join(VARIANTS)}")
    return VARIANTS[name](params)
