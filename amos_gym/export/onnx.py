"""The controller as an ONNX model, built with the ``onnx`` helper API (no tracing).

Inputs ``inputs`` (batch, n_inputs) and ``state`` (batch, n_state); outputs ``motors``
(batch, n_outputs) and ``next_state`` (batch, n_state): one control step (1 / 25 s) of
:class:`~amos_gym.export.interface.ExportedController`, whose names, sizes and rest state
the model's ``metadata_props`` carry (``docs/export.md``).

The graph: ``o = Concat(inputs [placed among the fixed inputs], state)``, ``a = o W^T + B``,
the modulated synapses ``a += ((g o_m) o_p) S`` (Gather, Mul, a 0/1 MatMul onto their
posts), then ``Identity`` / ``Tanh`` / ``Sigmoid`` on the state's transfer blocks (the
neurons are ordered by transfer) and ``Concat``; the motors are a ``Gather`` of the new state,
mapped by the reflexes' motor stage (elementwise Mul / Add / Sub / Div on the legs' columns,
put back with 0/1 MatMuls) when the controller has one.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from amos_gym.export.interface import ExportedController

OPSET = 17
IR_VERSION = 8  # readable by onnxruntime >= 1.13


def build_model(ex: ExportedController, float32: bool = False):
    """The ``onnx.ModelProto`` of ``ex`` (float64, or float32 with ``float32``)."""
    import onnx
    from onnx import TensorProto, helper, numpy_helper

    dt = np.float32 if float32 else np.float64
    et = TensorProto.FLOAT if float32 else TensorProto.DOUBLE
    nodes, inits = [], []

    def const(name: str, value, dtype=dt) -> str:
        inits.append(numpy_helper.from_array(np.asarray(value, dtype=dtype), name))
        return name

    def node(op: str, ins: list[str], out: str, **attrs) -> str:
        nodes.append(helper.make_node(op, ins, [out], name=out, **attrs))
        return out

    nin = ex.n_units_in
    # o = [input units, state]: the model inputs placed among the fixed ones
    u = "inputs"
    if ex.fixed_inputs or not np.array_equal(ex.input_unit_index(), np.arange(nin)):
        place = np.zeros((ex.n_inputs, nin))
        place[np.arange(ex.n_inputs), ex.input_unit_index()] = 1.0
        fixed = np.zeros(nin)
        ix = {n: i for i, n in enumerate(ex.unit_names)}
        for name, v in ex.fixed_inputs.items():
            fixed[ix[name]] = v
        u = node("MatMul", ["inputs", const("place_inputs", place)], "units_placed")
        u = node("Add", [u, const("fixed_inputs", fixed)], "units_in")
    o = node("Concat", [u, "state"], "o", axis=1)
    a = node("MatMul", [o, const("W_T", ex.dense_weights().T)], "syn_sum")
    a = node("Add", [a, const("B", ex.bias)], "a_bias")
    m, p, g, post = ex.modulation_arrays()
    if len(g):
        om = node("Gather", [o, const("mod_src", m, np.int64)], "o_mod", axis=1)
        op = node("Gather", [o, const("mod_pre", p, np.int64)], "o_pre", axis=1)
        t = node("Mul", [om, const("mod_gain", g)], "g_o_mod")
        t = node("Mul", [t, op], "mod_terms")
        scatter = np.zeros((len(g), ex.n_state))
        scatter[np.arange(len(g)), post] = 1.0
        t = node("MatMul", [t, const("mod_post", scatter)], "mod_sum")
        a = node("Add", [a, t], "a")
    parts = []
    ops = {"linear": "Identity", "tanh": "Tanh", "sigmoid": "Sigmoid"}
    for k, (tr, lo, hi) in enumerate(ex.blocks()):
        starts, ends = const(f"start{k}", [lo], np.int64), const(f"end{k}", [hi], np.int64)
        sl = node("Slice", [a, starts, ends, const(f"axis{k}", [1], np.int64)], f"a_{tr}{k}")
        parts.append(node(ops[tr], [sl], f"o_{tr}{k}"))
    if len(parts) == 1:
        node("Identity", parts, "next_state")
    else:
        node("Concat", parts, "next_state", axis=1)
    motors = node(
        "Gather",
        ["next_state", const("motor_index", ex.output_index, np.int64)],
        "motor_neurons" if ex.stage is not None else "motors",
        axis=1,
    )
    if ex.stage is not None:
        _motor_stage(ex, node, const, motors)

    meta = ex.metadata("float32" if float32 else "float64")
    inputs = [
        helper.make_tensor_value_info("inputs", et, ["batch", ex.n_inputs]),
        helper.make_tensor_value_info("state", et, ["batch", ex.n_state]),
    ]
    outputs = [
        helper.make_tensor_value_info("motors", et, ["batch", ex.n_outputs]),
        helper.make_tensor_value_info("next_state", et, ["batch", ex.n_state]),
    ]
    graph = helper.make_graph(nodes, "amos_controller_step", inputs, outputs, inits)
    graph.doc_string = (
        f"One 1/{ex.step_hz} s step of the {ex.controller} controller of {ex.robot}: "
        f"inputs {list(ex.input_names)}, state of {ex.n_state} neuron outputs, "
        f"motors {list(ex.output_names)}"
    )
    model = helper.make_model(
        graph,
        opset_imports=[helper.make_opsetid("", OPSET)],
        producer_name="amos-gym",
        doc_string=graph.doc_string,
    )
    model.ir_version = IR_VERSION
    helper.set_model_props(model, meta)
    onnx.checker.check_model(model, full_check=True)
    return model


def _motor_stage(ex: ExportedController, node, const, motors: str) -> None:
    """The reflexes' motor stage (:mod:`amos_gym.neural.motor_stage`) on the legs' columns,
    in the controller's order of operations."""
    s = ex.stage
    assert s is not None
    legs, n_state, n_out = s.legs, ex.n_state, ex.n_outputs

    def cols(name: str, idx) -> str:
        return node("Gather", [motors, const(f"{name}_cols", list(idx), np.int64)], name, axis=1)

    def select(name: str, idx) -> str:  # state columns (a zero column for a missing unit)
        sel = np.zeros((n_state, len(legs)))
        for k, i in enumerate(idx):
            if i >= 0:
                sel[i, k] = 1.0
        return node("MatMul", ["next_state", const(f"{name}_sel", sel)], name)

    mt = cols("m_T", [leg.t for leg in legs])
    mc = cols("m_C", [leg.c for leg in legs])
    mf = cols("m_F", [leg.f for leg in legs])
    sr = select("SR", [leg.sr for leg in legs])
    er = select("ER", [leg.er for leg in legs])
    qc = node(
        "Add",
        [const("c_mid", s.c_mid), node("Mul", [const("c_half", s.c_half), mc], "qc0_h")],
        "qc0",
    )
    qf = node(
        "Add",
        [const("f_mid", s.f_mid), node("Mul", [const("f_half", s.f_half), mf], "qf0_h")],
        "qf0",
    )
    # searching: qc -= (k_CTr search_ctr) A, qf += (f_front search_fti) A
    k_c = [leg.k_ctr * s.search_ctr for leg in legs]
    k_f = [leg.front * s.search_fti for leg in legs]
    qc = node("Sub", [qc, node("Mul", [const("k_search_ctr", k_c), sr], "sr_c")], "qc1")
    qf = node("Add", [qf, node("Mul", [const("k_search_fti", k_f), sr], "sr_f")], "qf1")
    # elevation: q += E (q_top - q); TC += E elev_tc
    top = s.x_mid + s.x_half * s.elev_ctr
    q_f = s.f_mid + s.f_half * s.elev_fti
    dc = node("Sub", [const("q_top", top), qc], "dc")
    qc = node("Add", [qc, node("Mul", [er, dc], "er_c")], "qc2")
    df = node("Sub", [const("q_fti", q_f), qf], "df")
    qf = node("Add", [qf, node("Mul", [er, df], "er_f")], "qf2")
    mt = node("Add", [mt, node("Mul", [er, const("elev_tc", s.elev_tc)], "er_t")], "m_T2")
    # back to actions
    mc = node(
        "Div",
        [node("Sub", [qc, const("x_mid", s.x_mid)], "qc3"), const("x_half", s.x_half)],
        "m_C2",
    )
    mf = node(
        "Div",
        [node("Sub", [qf, const("f_mid2", s.f_mid)], "qf3"), const("f_half2", s.f_half)],
        "m_F2",
    )
    keep = np.ones(n_out)
    out = node("Mul", [motors, const("keep", keep_cols(keep, legs))], "kept")
    for name, col, v in (("T", "t", mt), ("C", "c", mc), ("F", "f", mf)):
        put = np.zeros((len(legs), n_out))
        for k, leg in enumerate(legs):
            put[k, getattr(leg, col)] = 1.0
        out = node(
            "Add",
            [out, node("MatMul", [v, const(f"put_{name}", put)], f"put{name}")],
            "motors" if name == "F" else f"with_{name}",
        )


def keep_cols(keep: np.ndarray, legs) -> np.ndarray:
    """1 on the motor columns the stage leaves alone, 0 on those it rewrites."""
    keep = keep.copy()
    for leg in legs:
        keep[[leg.t, leg.c, leg.f]] = 0.0
    return keep


def write_onnx(ex: ExportedController, path: str | Path, float32: bool = False) -> Path:
    """Write the ONNX model of ``ex`` to ``path``; returns the path."""
    import onnx

    path = Path(path)
    onnx.save_model(build_model(ex, float32), str(path))
    return path
