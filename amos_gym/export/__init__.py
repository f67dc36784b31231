"""Export a controller as an ONNX model or as dependency-free C (``amos export``).

:func:`~amos_gym.export.interface.load` resolves a network (``paper``, ``paper-sensor``, a
params-v1 file or a ``best.json``) to an :class:`~amos_gym.export.interface.ExportedController`
(the interface and the numbers of one step, from the compiled network);
:func:`~amos_gym.export.onnx.write_onnx` and :func:`~amos_gym.export.c.write_c` write it.
``docs/export.md`` describes the interface.
"""

from amos_gym.export.interface import ExportedController, ExportError, from_controller, load

__all__ = ["ExportError", "ExportedController", "from_controller", "load"]
