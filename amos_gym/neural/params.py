"""Every number of the controller by name, with its default, bounds, module group and source.

A :class:`ParameterSet` is what the networks compile against and what evolution searches:
``to_vector(groups)`` / ``from_vector(x, groups)`` convert a chosen subset of module groups to
and from a flat vector, and ``stack`` turns a population of such vectors into full parameter
rows, one per individual. JSON files of named values (``amos-gym/params-v1``) are the
exchange format between evolution, policies and benchmarks.
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

FORMAT = "amos-gym/params-v1"


@dataclass(frozen=True)
class Parameter:
    """One named number. ``source``: "paper", "lineage" (the AMOSII code line), "derived",
    "trained" (computed by this project) or "chosen" (this project's choice, see ``doc``)."""

    name: str
    default: float
    low: float
    high: float
    source: str
    doc: str

    @property
    def group(self) -> str:
        return self.name.split(".", 1)[0]


def _p(name: str, default: float, low: float, high: float, source: str, doc: str) -> Parameter:
    return Parameter(name, float(default), float(low), float(high), source, doc)


def _np3_trained() -> dict[str, float]:
    text = resources.files("amos_gym.data").joinpath("np3_weights.json").read_text()
    return {k: float(v) for k, v in json.loads(text)["weights"].items()}


NP3_WEIGHT_NAMES = (
    "np3.w_h1_l2", "np3.w_h1_r2", "np3.b_h1",
    "np3.w_h2_l2", "np3.w_h2_r2", "np3.b_h2",
    "np3.w_o_h1", "np3.w_o_h2", "np3.b_o",
)  # fmt: skip


def read_json(source: str | Path, fmt: str) -> dict:
    """A JSON object of format ``fmt`` from a file path or the JSON text itself."""
    text = str(source)
    if not text.lstrip().startswith("{"):
        text = Path(source).read_text()
    data = json.loads(text)
    if data.get("format") != fmt:
        hint = " (an evolved controller: load it with from_best / load_best)"
        raise ValueError(
            f"not an {fmt} file (format = {data.get('format')!r})"
            + (hint if data.get("format") == "amos-gym/best" else "")
        )
    return data


@lru_cache(maxsize=1)
def default_parameters() -> tuple[Parameter, ...]:
    """The parameter table of the paper's controller (documented in docs/parameters.md)."""
    np3 = _np3_trained()
    table = [
        # CPG, Sect. 3.1 and Eqs. 5-7. W_ij is the synapse from neuron j to neuron i.
        _p("cpg.w11", 1.5, 1.0, 2.5, "paper", "H1 self-connection"),
        _p("cpg.w22", 1.5, 1.0, 2.5, "paper", "H2 self-connection"),
        _p("cpg.w12", 0.4, 0.0, 1.5, "paper", "H2 -> H1"),
        _p("cpg.w21", -0.4, -1.5, 0.0, "paper", "H1 -> H2"),
        _p("cpg.b1", 0.01, -0.1, 0.1, "paper", "H1 bias"),
        _p("cpg.b2", 0.01, -0.1, 0.1, "paper", "H2 bias"),
        _p("cpg.mod_w11", 0.5, 0.0, 1.0, "paper", "Eq. 5: gain of o_NP2 on W11"),
        _p("cpg.mod_w22", 0.5, 0.0, 1.0, "paper", "Eq. 5: gain of o_NP2 on W22"),
        _p("cpg.mod_w12", 1.0, 0.0, 2.0, "paper", "Eq. 6: gain of o_NP2 on W12"),
        _p("cpg.mod_w21", -1.0, -2.0, 0.0, "paper", "Eq. 7: gain of o_NP2 on W21"),
        # PSN, Sect. 3.3.
        _p("psn.w_h3_i3", -1.0, -3.0, 0.0, "lineage", "I3 -> H3 (H3 is on when I3 = 0)"),
        _p("psn.b_h3", 1.0, 0.0, 3.0, "lineage", "H3 bias"),
        _p("psn.w_h4_i3", 1.0, 0.0, 3.0, "lineage", "I3 -> H4"),
        _p("psn.b_h4", 0.0, -1.0, 1.0, "lineage", "H4 bias"),
        _p("psn.w_in", 0.5, 0.1, 1.0, "paper", "H1/H2 -> H5..H8"),
        _p("psn.w_inhib", -5.0, -10.0, -1.0, "paper", "H3/H4 -> H5..H8 inhibition"),
        _p("psn.w_shift", 0.5, 0.1, 1.0, "paper", "H5..H8 -> H9..H12"),
        _p("psn.b_shift", 0.5, 0.0, 1.0, "paper", "H9..H12 bias (shifts -1 to 0)"),
        _p("psn.w_out", 3.0, 1.0, 5.0, "paper", "H9..H12 -> H13, H14"),
        _p("psn.b_out", -1.35, -3.0, 0.0, "paper", "H13, H14 bias"),
        # VRN, Sect. 3.2 (one per side; the same numbers for both).
        _p("vrn.A", 1.7246, 0.5, 3.0, "paper", "h1 (x, y) and h3 (x), h4 (y) weight"),
        _p("vrn.B", -2.48285, -4.0, -1.0, "paper", "bias of h1..h4"),
        _p("vrn.C", -1.7246, -3.0, -0.5, "paper", "h2 (x, y) and h3 (y), h4 (x) weight"),
        _p("vrn.x_gain", 1.75, 0.5, 3.0, "lineage", "H14 -> x (tanh unit)"),
        _p(
            "vrn.y_gain", 1.0, 0.2, 5.0, "chosen",
            "I4/I5 -> y (linear unit). The lineage's 5 (through tanh) saturates y at "
            "|I| = 0.3 and flattens curve walking (Figs. 11, 15); 1.0 keeps it graded",
        ),
        _p("vrn.out_w", 0.5, 0.1, 1.0, "lineage", "h1, h2 (+) and h3, h4 (-) -> output"),
        # Motor layer, Sect. 3.4 ("chosen intuitively", tuned in simulation).
        _p("motor.tc_gain", -2.5, -5.0, 0.0, "lineage", "VRN -> TC, times the tripod sign s"),
        _p("motor.tc_bias", 0.0, -1.0, 1.0, "chosen", "TC bias: no offset"),
        _p("motor.ctr_gain", 5.0, 0.0, 10.0, "lineage", "H14 -> CTr, times s"),
        _p("motor.ctr_bias", -0.5, -2.0, 1.0, "lineage", "CTr bias"),
        _p(
            "motor.fti_gain", 2.2, 0.0, 6.0, "lineage",
            "H13 -> FTi, times s and the side sign (left +, right -; paper note 8)",
        ),
        _p("motor.fti_bias", -0.5, -2.0, 1.0, "lineage", "FTi bias"),
        _p(
            "motor.fti_i2", -5.0, -10.0, 0.0, "chosen",
            "I2 -> FTi: I2 = 1 holds the FTi joints flexed (Sect. 3.3); from the trial design",
        ),
        _p("motor.reflex_tc_front", 10.0, 0.0, 20.0, "lineage", "I1 -> TR1, TL1 (note 7)"),
        _p("motor.reflex_tc", -10.0, -20.0, 0.0, "lineage", "I1 -> the other TC joints"),
        _p("motor.reflex_ctr", 10.0, 0.0, 20.0, "lineage", "I1 -> all CTr joints"),
        _p("motor.reflex_fti", 10.0, 0.0, 20.0, "lineage", "I1 -> all FTi joints"),
        # NP1, NP2: hysteresis neurons, Eqs. 3-4.
        _p("np1.w", 7.2, 4.0, 12.0, "paper", "NP1 self-connection"),
        _p("np1.theta", -6.0, -10.0, -2.0, "paper", "NP1 bias"),
        _p("np1.c", 6.0, 2.0, 10.0, "paper", "UD -> NP1"),
        _p("np2.w", 8.6, 4.0, 12.0, "paper", "NP2 self-connection"),
        _p("np2.theta", -6.0, -10.0, -2.0, "paper", "NP2 bias"),
        _p("np2.c", 6.0, 2.0, 10.0, "paper", "IR_RP -> NP2"),
        # NP3: XNOR network with hysteresis inputs, Sect. 6.2.
        _p("np3.hyst_w", 8.6, 4.0, 12.0, "chosen", "input hysteresis self-weight, as NP2"),
        _p("np3.hyst_theta", -6.0, -10.0, -2.0, "chosen", "input hysteresis bias, as NP2"),
        _p("np3.hyst_c", 6.0, 2.0, 10.0, "chosen", "IR_L2/IR_R2 -> input neuron, as NP2"),
        *(
            _p(k, np3[k], np3[k] - 10.0, np3[k] + 10.0, "trained",
               "XNOR weight, backpropagation (lr 0.7), amos_gym/data/np3_weights.json")
            for k in NP3_WEIGHT_NAMES
        ),
        # NP4: minimal recurrent controller, Sect. 6.2.
        _p("np4.w_in", 7.0, 2.0, 12.0, "paper", "mean IR input -> output neuron"),
        _p("np4.w_self", 5.4, 2.0, 8.0, "paper", "self-connection"),
        _p("np4.w_mutual", -3.55, -6.0, 0.0, "paper", "mutual inhibition"),
        _p("np4.bias", 0.0, -2.0, 1.0, "paper", "bias (0 in the paper; see docs)"),
        *_reflex_table(),
        *_bjc_table(),
    ]  # fmt: skip
    return tuple(table)


# The leg reflexes and the backbone-joint control (AMOS II; neural/reflexes.py, backbone.py).
# Only networks built with reflexes use them. [W] = Goldschmidt's AONC code, [M] = the reactive
# BJC code, as cited in shared/reference/amos2_reflexes.md (file:line). Steps there are at
# 10 Hz: an increment k per step becomes k * 10/25, a leak l becomes l ** (10/25), and the
# increment into a leaky unit k (1 - l') / (1 - l) (same time constant and fixed point).
_R = 10 / 25  # AMOS II sim steps per step of this project's 25 Hz control


def _reflex_table() -> list[Parameter]:
    elev_leak = 0.5**_R
    return [
        _p("reflex.contact_on", 0.05, 0.0, 0.5, "lineage",
           "foot on ground above this share of the half-stance load (weight / (n_legs / 2)), "
           "as rollout.metrics.CONTACT_ON: [W] NPL:135-147 binarises m = 1 - 2 raw at 0.9, "
           "i.e. contact above 0.05 of the normalised contact"),
        _p("reflex.fs_in", 5.0, 1.0, 10.0, "lineage",
           "binarised contact m -> foot signal fs = tanh(5 m + 2 fs) ([W] NPL:135-147); fs "
           "follows m within a step at either rate, so no rescaling"),
        _p("reflex.fs_self", 2.0, 0.0, 4.0, "lineage", "fs self-connection ([W] NPL:135-147)"),
        _p("reflex.stance_gain", 30.0, 5.0, 100.0, "chosen",
           "steepness of the stance detectors sigmoid(-gain s H14 + bias) (and on H14 delayed "
           "2 steps, reflexes.SENSE_DELAY): near 0 / 1 outside +-0.1 around the threshold"),
        _p("reflex.stance_bias", 30.0 * (math.atanh(-0.7) + 0.5) / 5.0, -10.0, 10.0, "derived",
           "stance when s H14 < bias / gain = -0.073: the reference's stance test m_CTr < -0.7 "
           "([W] NLC:364-375) through the default CTr neuron tanh(5 s H14 - 0.5)"),
        _p("reflex.search_rate", 1.0 * _R, 0.0, 2.0, "derived",
           "searching reflex: A += rate (fs + 1) per stance step (from 2 steps into it: the "
           "foot signal's lag), reset at swing "
           "([W] forwardmodel.cpp:109,118,137: A += |e| per 10 Hz step, times 10/25)"),
        _p("reflex.search_ctr", 3.0, 0.0, 8.0, "chosen",
           "searching reflex, motor stage (neural/motor_stage.py): the CTr target is lowered by "
           "search_ctr k A degrees, k = 115/110 (front, middle) or 115/150 (hind), times 0.5 on "
           "the front legs ([W] motormapping.cpp:139-156, NLC:469-475: delta = k A degrees, "
           "the CTr range shifted down), into the env's ctr_reach below the walking range. The "
           "reference's 1 gives an unloaded middle foot about 9 degrees by the end of the "
           "gait's 15-step stance (A about 8), 3 about 25. On the train terrains the gains 0 to 4 "
           "are within the seed spread on WD06 and cost WD08 a few percent "
           "(docs/reflexes_sweeps.md re-measures 0, 1 and 3); 3 is the smallest gain with which "
           "the foot loads the floor of the 4 cm hole within the stance (the scene test)"),
        _p("reflex.search_fti", 3.0, 0.0, 8.0, "chosen",
           "searching reflex, motor stage: the FTi target is extended by search_fti A degrees "
           "(0.5 on the front legs; the reference's k_FTi = 1, [W] motormapping.cpp:139-156): "
           "as search_ctr (the two together keep the tibia about vertical while the foot "
           "reaches down)"),
        _p("reflex.swing_gain", 60.0, 5.0, 200.0, "chosen",
           "steepness of the swing detector sigmoid(gain s H14' + bias) of the elevation reflex "
           "(H14' = H14 delayed 2 steps, reflexes.SENSE_DELAY, the lag of the foot signal)"),
        _p("reflex.swing_bias", -24.0, -60.0, 0.0, "chosen",
           "swing when s H14' > -bias / gain = 0.4: the raised middle of the swing (the CTr "
           "drive stays near 0.45 there for about 8 steps), which opens after the foot signal "
           "has seen the lift-off and closes 5 steps before the CTr neuron lowers the foot; "
           "stands for the reference's 'TC pre-motor rising' ([W] NLC:491-504)"),
        _p("reflex.elev_steps", 6.0, 1.0, 10.0, "chosen",
           "steps in a row of foot contact during the swing that trigger the elevation reflex. "
           "The reference triggers at once (one 10 Hz step); the paper gait's swinging feet "
           "scuff flat ground for 1 to 3 steps in a row and block edges for more, so 6 (0.24 "
           "s): best of 2..8 in the development sweep on the train terrains (with elev_leak 0 "
           "and the former SENSE_DELAY 3); at the final delay 4 and 6 are within the seed "
           "spread and 8 loses at the 0.25 obstacle (docs/reflexes_sweeps.md)"),
        _p("reflex.elev_in", 1.0, 0.0, 2.0, "lineage",
           "elevation trace y = x + 0.5 y: trigger x weight ([W] NPL:173-187)"),
        _p("reflex.elev_leak", 0.0, 0.0, 0.95, "chosen",
           "elevation trace leak: no hold after the trigger ends. The reference's 0.5 per 10 "
           f"Hz step ([W] NPL:173-187) ** (10/25) = {elev_leak:.3f} held the leg up about 11 "
           "steps (0.43 s), "
           "into the next stance (a 15-step stance at 25 Hz), so it stalled the robot on the "
           "train terrains (docs/reflexes_sweeps.md re-measures 0.758, 0.3 and 0)"),
        _p("reflex.elev_gain", 200.0, 20.0, 400.0, "chosen",
           "steepness of the elevation output sigmoid(gain y + bias) (a step in the reference)"),
        _p("reflex.elev_bias", -10.0, -40.0, 0.0, "derived",
           "elevation on while y > -bias / gain = 0.05 ([W] NPL:173-187), with elev_gain 200 "
           "(about 5e-5 at rest)"),
        _p("reflex.elev_ctr", 1.0, -1.0, 1.0, "lineage",
           "elevation reflex, motor stage: the CTr target goes (blended by ER in [0, 1]) to this "
           "level of the env's extended CTr range, 1 = its top (walking top + ctr_reach above): "
           "the reference's CTr := 1.0 ([W] motormapping.cpp:181-196)"),
        _p("reflex.elev_fti", 0.7, -1.0, 1.0, "lineage",
           "elevation reflex, motor stage: the FTi target goes (blended by ER) to this level of "
           "the FTi walking range, the reference's FTi := 0.7 ([W] NLC:495-500)"),
        _p("reflex.elev_tc", 0.0, -2.0, 0.0, "chosen",
           "elevation reflex, motor stage: TC activation + elev_tc ER (back). The reference's "
           "TC -= 0.8 ([W] NLC:495-500, with its condition TC angle > 0.4) lost progress on the "
           "train terrains (docs/reflexes_sweeps.md re-measures it), so 0: lift only"),
    ]  # fmt: skip


def _bjc_table() -> list[Parameter]:
    leak = 0.95**_R
    return [
        _p("bjc.ir_leak", 0.9**_R, 0.0, 0.99, "derived",
           "N0 = leak N0 + (1 - leak) rho mean(IR_FR, IR_FL): the front-IR stand-in for [M]'s "
           "US preprocessing z = 0.1 rho p + 0.9 z ([M] NPL:296-456), 0.9 ** (10/25)"),
        _p("bjc.rho", 2.0, 0.0, 5.0, "lineage",
           "N0's steady-state gain on the mean front IR: [M]'s fixed rho = 2.0 ([M] NPL:296-456)"),
        _p("bjc.w_n0", -10.0, -20.0, 0.0, "lineage",
           "N0 -> N1, N2, N3 ([W] BackboneJointControl.cpp:20-56)"),
        _p("bjc.w_n1", -10.0, -20.0, 0.0, "lineage",
           "N1 -> N2, N3 ([W] BackboneJointControl.cpp:20-56)"),
        _p("bjc.b_23", 0.8, 0.0, 2.0, "lineage",
           "N2, N3 bias ([W] BackboneJointControl.cpp:20-56)"),
        _p("bjc.leak", leak, 0.5, 0.999, "derived",
           "N4, N5 self-connection: 0.95 per 10 Hz step ([W] BackboneJointControl.cpp:20-56) "
           "** (10/25)"),
        _p("bjc.w_in", 0.05 * (1.0 - leak) / 0.05, 0.0, 0.2, "derived",
           "N1, N2, N3 -> N4 (-, +, -) and N4 -> N5: 0.05 ([W] BackboneJointControl.cpp:20-56) "
           "times (1 - leak') / (1 - 0.95), the same time constant and fixed point at 25 Hz"),
        _p("bjc.w_out", 1.0, 0.0, 3.0, "lineage",
           "N0, N5 -> BJ: N6 = o0 + o5 ([W] NLC:306,602), through tanh to bound BJ in [-1, 1]"),
    ]  # fmt: skip


class ParameterSet:
    """Named parameter values over a fixed table of :class:`Parameter` specs."""

    def __init__(
        self,
        values: Mapping[str, float] | None = None,
        specs: Sequence[Parameter] | None = None,
    ) -> None:
        self.specs: tuple[Parameter, ...] = tuple(specs or default_parameters())
        self.names: tuple[str, ...] = tuple(p.name for p in self.specs)
        self._index = {n: i for i, n in enumerate(self.names)}
        self.values = np.array([p.default for p in self.specs])
        for k, v in (values or {}).items():
            self[k] = v

    # -- mapping access -------------------------------------------------------------------
    def __getitem__(self, name: str) -> float:
        return float(self.values[self._lookup(name)])

    def __setitem__(self, name: str, value: float) -> None:
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"parameter {name!r} must be finite, got {value!r}")
        self.values[self._lookup(name)] = v

    def __contains__(self, name: object) -> bool:
        return name in self._index

    def __len__(self) -> int:
        return len(self.names)

    def _lookup(self, name: str) -> int:
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"unknown parameter {name!r}; see docs/parameters.md") from None

    def copy(self) -> ParameterSet:
        other = ParameterSet(specs=self.specs)
        other.values = self.values.copy()
        return other

    def to_dict(self) -> dict[str, float]:
        return {n: float(v) for n, v in zip(self.names, self.values, strict=True)}

    # -- groups and vectors ---------------------------------------------------------------
    @property
    def groups(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(p.group for p in self.specs))

    def indices(self, groups: Iterable[str] | None = None) -> np.ndarray:
        if groups is None:
            return np.arange(len(self.names))
        groups = [groups] if isinstance(groups, str) else list(groups)
        unknown = set(groups) - set(self.groups)
        if unknown:
            raise ValueError(f"unknown parameter groups {sorted(unknown)}; valid: {self.groups}")
        return np.array([i for i, p in enumerate(self.specs) if p.group in groups], dtype=int)

    def names_of(self, groups: Iterable[str] | None = None) -> tuple[str, ...]:
        return tuple(self.names[i] for i in self.indices(groups))

    def bounds(self, groups: Iterable[str] | None = None) -> tuple[np.ndarray, np.ndarray]:
        idx = self.indices(groups)
        return (
            np.array([self.specs[i].low for i in idx]),
            np.array([self.specs[i].high for i in idx]),
        )

    def to_vector(self, groups: Iterable[str] | None = None) -> np.ndarray:
        return self.values[self.indices(groups)].copy()

    def from_vector(self, x: np.ndarray, groups: Iterable[str] | None = None) -> ParameterSet:
        """A copy with the parameters of ``groups`` replaced by ``x``."""
        other = self.copy()
        other.values = self.stack(np.asarray(x, dtype=float)[None], groups)[0]
        return other

    def stack(self, x: np.ndarray, groups: Iterable[str] | None = None) -> np.ndarray:
        """Full parameter rows (B, P) from a population ``x`` of shape (B, k) over ``groups``."""
        idx = self.indices(groups)
        x = np.asarray(x, dtype=float)
        if x.ndim != 2 or x.shape[1] != len(idx):
            raise ValueError(f"expected a population of shape (B, {len(idx)}), got {x.shape}")
        if not np.all(np.isfinite(x)):
            raise ValueError("parameter vector contains NaN or inf")
        rows = np.repeat(self.values[None], len(x), axis=0)
        rows[:, idx] = x
        return rows

    # -- JSON -----------------------------------------------------------------------------
    def to_json(self, path: str | Path | None = None, **meta: object) -> str:
        text = json.dumps({"format": FORMAT, **meta, "values": self.to_dict()}, indent=2)
        if path is not None:
            Path(path).write_text(text + "\n")
        return text

    @classmethod
    def from_json(cls, source: str | Path) -> ParameterSet:
        """Load named values from a JSON file path or string; unknown names are errors."""
        values = read_json(source, FORMAT).get("values")
        if not isinstance(values, dict):
            raise ValueError("parameter file has no 'values' object")
        return cls.from_named(values, "parameter file")

    @classmethod
    def from_named(cls, values: Mapping[str, float], where: str) -> ParameterSet:
        """The defaults with ``values`` set; unknown names are errors, values outside the
        bounds a warning (``where`` names the source in both)."""
        ps = cls()
        unknown = [k for k in values if k not in ps]
        if unknown:
            raise ValueError(f"unknown parameter names in {where}: {unknown}")
        for k, v in values.items():
            ps[k] = v
        ps.warn_out_of_bounds(where)
        return ps

    def out_of_bounds(self) -> list[str]:
        """Names of the parameters whose value lies outside their bounds."""
        return [
            p.name for p, v in zip(self.specs, self.values, strict=True) if not p.low <= v <= p.high
        ]

    def warn_out_of_bounds(self, where: str = "parameters") -> None:
        """A warning naming every value outside its parameter's bounds (evolution never
        proposes one; a hand-edited file or a preset may hold one on purpose)."""
        bad = self.out_of_bounds()
        if bad:
            detail = ", ".join(
                f"{n} = {self[n]:g} (bounds [{self.specs[self._index[n]].low:g}, "
                f"{self.specs[self._index[n]].high:g}])"
                for n in bad
            )
            warnings.warn(f"{where}: outside the bounds: {detail}", UserWarning, stacklevel=3)
