"""The controller as dependency-free C: one header and one source file (C99, ``<math.h>``).

``write_c(ex, "amos_controller.c")`` writes ``amos_controller.c`` and ``amos_controller.h``:

- ``void amos_reset(amos_real *state)``: the rest state (the controller's ``reset()``);
- ``void amos_step(const amos_real *in, amos_real *state, amos_real *out)``: one control step
  (1 / 25 s) from the inputs ``in[AMOS_N_INPUTS]``; ``state[AMOS_N_STATE]`` is updated in
  place; the motor outputs go to ``out[AMOS_N_OUTPUTS]``;
- ``amos_input_names``, ``amos_output_names``, ``amos_state_names``: the names, in order.

``amos_real`` is ``double`` (``float`` with ``float32``). The weights are constants in the
code: one statement per synapse, in the order of ``amos_gym.neural.runner`` (the synapses by
presynaptic name, the bias, the modulated synapses ``(g o_m) o_p``; sigmoid neurons
accumulate ``a / 2`` and output ``(tanh(a / 2) + 1) / 2``), so that the C step repeats the
NumPy runner's arithmetic (up to the C library's ``tanh``).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from amos_gym.export.interface import ExportedController


def _lit(v: float, float32: bool) -> str:
    if float32:
        return repr(float(np.float32(v))) + "f"
    return repr(float(v))


def _names(name: str, values) -> str:
    body = ",\n".join(f'    "{v}"' for v in values)
    return f"const char *const {name}[] = {{\n{body}\n}};\n"


def header_comment(ex: ExportedController, dtype: str) -> str:
    """The interface as a C comment (the same fields as the ONNX ``metadata_props``)."""
    lines = [
        f"AMOS controller step, exported by amos-gym ({ex.controller} controller of {ex.robot})",
        "",
        f"One call of amos_step is one control step of 1/{ex.step_hz} s ({ex.step_hz} Hz).",
        f"Numbers: {dtype}. Inputs are not checked: sensors and contacts in [0, 1].",
        "",
        f"in[{ex.n_inputs}]:",
    ]
    lines += [f"  {k:3d}  {n}" for k, n in enumerate(ex.input_names)]
    if ex.fixed_inputs:
        lines.append(f"fixed input units (pattern {ex.pattern}): {json.dumps(ex.fixed_inputs)}")
    lines += ["", f"out[{ex.n_outputs}] (after the motor stage: {ex.stage is not None}):"]
    lines += [f"  {k:3d}  {n}" for k, n in enumerate(ex.output_names)]
    lines += ["", f"state[{ex.n_state}]: the outputs of the computed neurons:"]
    lines += [
        f"  {k:3d}  {n} ({t}), rest {ex.rest_state[k]!r}"
        for k, (n, t) in enumerate(zip(ex.state_names, ex.transfers, strict=True))
    ]
    meta = ex.metadata(dtype)
    lines += ["", "metadata:"]
    lines += [
        f"  {k}: {v}"
        for k, v in meta.items()
        if k not in ("inputs", "outputs", "state", "rest_state")
    ]
    text = "\n".join(" * " + x if x else " *" for x in lines).replace("*/", "* /")
    return "/*\n" + text + "\n */\n"


def c_sources(
    ex: ExportedController, header_name: str = "amos_controller.h", float32: bool = False
) -> tuple[str, str]:
    """(header text, source text) of ``ex``."""
    dtype = "float32" if float32 else "float64"
    real = "float" if float32 else "double"
    tanh = "tanhf" if float32 else "tanh"
    guard = "AMOS_CONTROLLER_H"
    comment = header_comment(ex, dtype)
    h = [
        comment,
        f"#ifndef {guard}",
        f"#define {guard}",
        "",
        f"typedef {real} amos_real;",
        "",
        f"#define AMOS_N_INPUTS {ex.n_inputs}",
        f"#define AMOS_N_STATE {ex.n_state}",
        f"#define AMOS_N_OUTPUTS {ex.n_outputs}",
        f"#define AMOS_STEP_HZ {ex.step_hz}",
        "",
        "extern const char *const amos_input_names[AMOS_N_INPUTS];",
        "extern const char *const amos_output_names[AMOS_N_OUTPUTS];",
        "extern const char *const amos_state_names[AMOS_N_STATE];",
        "",
        "/* the rest state (the controller's reset()) */",
        "void amos_reset(amos_real *state);",
        "/* one control step: in[AMOS_N_INPUTS], state[AMOS_N_STATE] (updated in place),",
        "   out[AMOS_N_OUTPUTS] */",
        "void amos_step(const amos_real *in, amos_real *state, amos_real *out);",
        "",
        f"#endif /* {guard} */",
        "",
    ]
    L = lambda v: _lit(v, float32)  # noqa: E731
    n_units, nin = len(ex.unit_names), ex.n_units_in
    rest = ",\n".join(f"    {L(v)}" for v in ex.rest_state)
    c = [
        comment,
        "#include <math.h>",
        f'#include "{header_name}"',
        "",
        _names("amos_input_names", ex.input_names),
        _names("amos_output_names", ex.output_names),
        _names("amos_state_names", ex.state_names),
        f"static const amos_real amos_rest[AMOS_N_STATE] = {{\n{rest}\n}};",
        "",
        "void amos_reset(amos_real *state)",
        "{",
        "    int i;",
        "    for (i = 0; i < AMOS_N_STATE; ++i) state[i] = amos_rest[i];",
        "}",
        "",
        "void amos_step(const amos_real *in, amos_real *state, amos_real *out)",
        "{",
        f"    amos_real o[{n_units}];",
        "    amos_real a;",
        "    int i;",
    ]
    if ex.stage is not None:
        c.append("    amos_real qc, qf, e;")
    c.append("    /* o = [input units, previous state] */")
    ix = {n: k for k, n in enumerate(ex.input_names)}
    for k, name in enumerate(ex.unit_names[:nin]):
        if name in ix:
            c.append(f"    o[{k}] = in[{ix[name]}]; /* {name} */")
        else:
            c.append(f"    o[{k}] = {L(ex.fixed_inputs[name])}; /* {name} (fixed) */")
    c.append(f"    for (i = 0; i < AMOS_N_STATE; ++i) o[{nin} + i] = state[i];")
    for i, name in enumerate(ex.state_names):
        tr = ex.transfers[i]
        half = 0.5 if tr == "sigmoid" else 1.0  # exact in binary floating point
        c.append(f"    /* state[{i}] = {name} ({tr}) */")
        syn = ex.synapses[i]
        if syn:
            terms = [f"{L(w * half)} * o[{j}]" for j, w in syn]
            c.append(f"    a = {terms[0]};")
            c += [f"    a += {t};" for t in terms[1:]]
            c.append(f"    a += {L(ex.bias[i] * half)};")
        else:
            c.append(f"    a = {L(ex.bias[i] * half)};")
        for m, p, g in ex.modulations[i]:
            c.append(f"    a += ({L(g * half)} * o[{m}]) * o[{p}];")
        if tr == "linear":
            c.append(f"    state[{i}] = a;")
        elif tr == "tanh":
            c.append(f"    state[{i}] = {tanh}(a);")
        else:
            c.append(f"    state[{i}] = ({tanh}(a) + {L(1.0)}) * {L(0.5)};")
    c.append("    /* the motor neurons */")
    for k, (name, j) in enumerate(zip(ex.output_names, ex.output_index, strict=True)):
        c.append(f"    out[{k}] = state[{int(j)}]; /* {name} */")
    s = ex.stage
    if s is not None:
        c.append("    /* the reflexes' motor stage (amos_gym.neural.motor_stage) */")
        top = s.x_mid + s.x_half * s.elev_ctr
        q_f = s.f_mid + s.f_half * s.elev_fti
        for leg in s.legs:
            names = ", ".join(ex.output_names[x] for x in (leg.t, leg.c, leg.f))
            c.append(f"    /* {names} */")
            c.append(f"    qc = {L(s.c_mid)} + {L(s.c_half)} * out[{leg.c}];")
            c.append(f"    qf = {L(s.f_mid)} + {L(s.f_half)} * out[{leg.f}];")
            if leg.sr >= 0:
                c.append(f"    qc = qc - {L(leg.k_ctr * s.search_ctr)} * state[{leg.sr}];")
                c.append(f"    qf = qf + {L(leg.front * s.search_fti)} * state[{leg.sr}];")
            if leg.er >= 0:
                c.append(f"    e = state[{leg.er}];")
                c.append(f"    qc = qc + e * ({L(top)} - qc);")
                c.append(f"    qf = qf + e * ({L(q_f)} - qf);")
                c.append(f"    out[{leg.t}] = out[{leg.t}] + e * {L(s.elev_tc)};")
            c.append(f"    out[{leg.c}] = (qc - {L(s.x_mid)}) / {L(s.x_half)};")
            c.append(f"    out[{leg.f}] = (qf - {L(s.f_mid)}) / {L(s.f_half)};")
    c += ["}", ""]
    return "\n".join(h), "\n".join(c)


def write_c(ex: ExportedController, path: str | Path, float32: bool = False) -> tuple[Path, Path]:
    """Write ``path`` (the source) and the header beside it (same stem, ``.h``)."""
    path = Path(path)
    header = path.with_suffix(".h")
    h, c = c_sources(ex, header.name, float32)
    header.write_text(h)
    path.write_text(c)
    return path, header
