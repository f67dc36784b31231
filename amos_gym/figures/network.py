"""Draw a whole controller network: the paper's, a parameter file's or an evolved one.

The view follows the paper's drawings of the whole controller (Figs. 26-28): one column per
module, left to right in the order of the signal flow (:data:`MODULE_ORDER`: sensors,
preprocessing NP1..NP4, the inputs I1..I5, CPG, PSN, VRN, the reflexes, the motor layer), each
module a labelled box. A neuron's marker shows its transfer function, its colour its module.
Each synapse is an arrow whose width grows linearly with ``|w|`` and whose colour is its sign
(red excitatory, blue inhibitory, grey zero); self-connections are loops; the synaptic
modulations (Eqs. 5-7) are dotted grey arrows from the modulator to the modulated neuron.
Weights are the numbers the controller runs with: the network is compiled against its
:class:`~amos_gym.neural.ParameterSet` (:meth:`Network.compile`, ``CompiledNetwork.weights``),
so a parameter reference is drawn as its value.

Against a starting network (``start``; for an ENS3 ``best.json`` the robot's sensor-driven
network with the run's emptied modules, see :func:`start_network`), what structure evolution
changed is marked: added neurons have a thick green outline (and a green label), added
synapses are dashed over a green halo; removed neurons are grey ghosts with a dashed outline in
their old place, removed synapses grey dotted arrows. :func:`diff` gives the names.

Layout: networkx's ``multipartite_layout`` with the module as the layer. It is the maintained
implementation of exactly this column layout (layers in a given order, the nodes of a layer
spread evenly and centred), pure Python (pip installs it, no system packages, unlike Graphviz's
``dot``, which is not installed here), and networkx also draws the arrows. A self-loop is a
patch of its own, to the left of its neuron (networkx sizes loops by the extent of all edges
drawn together, which makes them vanish or swamp the column). The columns are then spread wider
than networkx's square scaling so that the labels fit. Matplotlib draws; the figure is saved as
SVG, PNG or PDF by the extension (:func:`save`).

Sources (:func:`resolve`, also ``amos show``): ``"paper"`` (the locomotion network of Figs.
26/27: I1..I5 and the modulation NP2 are inputs), ``"paper-sensor"`` (the sensor-driven network
of Fig. 28: sensors and NP1..NP4 feed I1..I5), a :class:`~amos_gym.neural.Network`, a params-v1
file (drawn on the paper's topology, sensor-driven unless ``topology="locomotion"``), a
``best.json`` (CMA-ES: its values on the paper's topology of its task; ENS3: its own network,
marked against its start) or a JSON file of ``Network.to_dict`` data.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from amos_gym.neural.best import FORMAT as BEST_FORMAT
from amos_gym.neural.best import Best, load_best
from amos_gym.neural.graph import Network
from amos_gym.neural.network import build_network
from amos_gym.neural.params import FORMAT as PARAMS_FORMAT
from amos_gym.neural.params import ParameterSet

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

#: the named networks of :func:`resolve` (and ``amos show``)
PAPER_NETWORKS = {
    "paper": "the paper's locomotion network (Figs. 26/27; I1..I5 and NP2 are inputs)",
    "paper-sensor": "the paper's sensor-driven network (Fig. 28; sensors -> NP1..NP4 -> I1..I5)",
}
TOPOLOGIES = ("locomotion", "sensor")
#: the columns, left to right; a module not listed goes just before the motor layer
MODULE_ORDER = (
    "sensors", "np1", "np2", "np3", "np4", "inputs", "cpg", "psn", "vrn", "reflex", "bjc", "motor",
)  # fmt: skip
MODULE_LABELS = {
    "sensors": "sensors", "np1": "NP1", "np2": "NP2", "np3": "NP3", "np4": "NP4",
    "inputs": "inputs", "cpg": "CPG", "psn": "PSN", "vrn": "VRN", "reflex": "reflexes",
    "bjc": "backbone", "motor": "motor layer", "": "(no module)",
}  # fmt: skip
MARKERS = {"input": "s", "linear": "D", "tanh": "o", "sigmoid": "^"}
EXCITATORY, INHIBITORY, ZERO = "#d62728", "#1f5fbf", "#888888"
ADDED, REMOVED = "#1a9e3a", "#b0b0b0"
MIN_WIDTH, MAX_WIDTH = 0.3, 3.5
NODE_SIZE = 90
COLUMN_GAP = 4.0  # column spacing in units of the neuron spacing


@dataclass(frozen=True)
class NetworkDiff:
    """What structure evolution changed: neuron names and synapse keys ``(pre, post)``."""

    added_neurons: tuple[str, ...]
    removed_neurons: tuple[str, ...]
    added_synapses: tuple[tuple[str, str], ...]
    removed_synapses: tuple[tuple[str, str], ...]

    def __bool__(self) -> bool:
        return any((self.added_neurons, self.removed_neurons, self.added_synapses,
                    self.removed_synapses))  # fmt: skip


def diff(start: Network, evolved: Network) -> NetworkDiff:
    """The neurons and synapses that ``evolved`` has and ``start`` lacks (added) and the reverse
    (removed), each sorted."""
    return NetworkDiff(
        tuple(sorted(evolved.neurons.keys() - start.neurons.keys())),
        tuple(sorted(start.neurons.keys() - evolved.neurons.keys())),
        tuple(sorted(evolved.synapses.keys() - start.synapses.keys())),
        tuple(sorted(start.synapses.keys() - evolved.synapses.keys())),
    )


@dataclass
class View:
    """What :func:`draw_network` draws: a network, the values of its parameters, the network
    it is compared with (None: nothing marked) and a title."""

    network: Network
    params: ParameterSet
    start: Network | None = None
    title: str = ""


def _legs(robot: str) -> int:
    from amos_gym.robots import get_robot

    return get_robot(robot).n_legs


def paper_network(robot: str = "wd06", sensor_driven: bool = False, reflexes: Any = False):
    """The paper's network of ``robot`` (``wd06`` / ``wd08``)."""
    return build_network(_legs(robot), sensor_driven=sensor_driven, reflexes=reflexes)[0]


def start_network(best: Best, path: str | Path | None = None) -> tuple[Network, str]:
    """The network an ENS3 run started from, and a phrase naming it: the robot's sensor-driven
    network (as ``evolve.ens3.ENS3.create`` builds it) with the run's emptied modules, read
    from the ``best.json`` meta (``search.empty``) or the run's ``config.yaml`` beside
    ``path``. Without either, the paper's sensor-driven network itself."""
    net = paper_network(best.robot, sensor_driven=True)
    empty = (best.meta.get("search") or {}).get("empty")
    if empty is None and path is not None:
        cfg = Path(path).parent / "config.yaml"
        if cfg.is_file():
            from amos_gym.config import load_yaml

            empty = (load_yaml(cfg).get("search") or {}).get("empty")
    if not empty:
        return net, "the paper's sensor-driven network"
    from amos_gym.neural.emptied import empty_modules

    empty = [empty] if isinstance(empty, str) else list(empty)
    return empty_modules(net, empty), f"the paper's sensor-driven network, {'/'.join(empty)} empty"


def _read(path: Path) -> dict:
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such file (nor one of {', '.join(PAPER_NETWORKS)})")
    try:
        data = json.loads(path.read_text())
    except (ValueError, UnicodeDecodeError) as e:
        raise ValueError(f"{path}: not a JSON file ({e})") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: not a network, parameter or best.json file (not an object)")
    return data


def resolve(
    source: Network | Best | str | Path,
    *,
    robot: str | None = None,
    params: ParameterSet | str | Path | None = None,
    start: Network | None = None,
    topology: str | None = None,
) -> View:
    """The :class:`View` of ``source`` (see the module docstring for the sources).

    ``robot`` picks the paper's network of ``"paper"``/``"paper-sensor"``/a params file
    (default ``wd06``); a ``best.json`` of another robot is an error. ``params`` (a
    ParameterSet or a params-v1 file) replaces the source's values; ``start`` replaces the
    network the evolved one is compared with. ``topology`` (``locomotion`` / ``sensor``)
    chooses the paper's network a params file or a CMA-ES ``best.json`` is drawn on.
    Unreadable input raises FileNotFoundError / ValueError naming the file.
    """
    if topology is not None and topology not in TOPOLOGIES:
        raise ValueError(f"topology must be one of {TOPOLOGIES}, got {topology!r}")
    if isinstance(params, str | Path):
        params = ParameterSet.from_json(params)
    auto_start: Network | None = None
    if isinstance(source, Network):
        view = View(source, ParameterSet(), title="network")
    elif isinstance(source, Best):
        view, auto_start = _from_best(source, None, robot, topology)
    elif str(source) in PAPER_NETWORKS:
        r = robot or "wd06"
        sensor = str(source) == "paper-sensor"
        view = View(paper_network(r, sensor), ParameterSet(), title=f"{source} ({r})")
    else:
        path = Path(source)
        data = _read(path)
        fmt = data.get("format")
        if fmt == BEST_FORMAT:
            try:
                best = load_best(path)
            except (KeyError, ValueError) as e:
                raise ValueError(f"{path}: {e}") from None
            view, auto_start = _from_best(best, path, robot, topology)
        elif fmt == PARAMS_FORMAT:
            try:
                ps = ParameterSet.from_json(path)
            except (KeyError, ValueError) as e:
                raise ValueError(f"{path}: {e}") from None
            r = robot or "wd06"
            net = paper_network(r, sensor_driven=topology != "locomotion")
            view = View(net, ps, title=f"{path.name} ({r})")
        elif fmt is None and "neurons" in data and "synapses" in data:
            try:
                net = Network.from_dict({"modulations": [], **data})
            except ValueError as e:
                raise ValueError(f"{path}: {e}") from None
            view = View(net, ParameterSet(), title=path.name)
        else:
            raise ValueError(
                f"{path}: neither a parameter file (format {PARAMS_FORMAT!r}) nor a best.json "
                f"(format {BEST_FORMAT!r}) nor network data (neurons, synapses); its format is "
                f"{fmt!r}"
            )
    if params is not None:
        view.params = params
    if start is not None:
        view.start = start
    elif auto_start is not None:
        view.start = auto_start
    _check_params(view)
    return view


def _from_best(
    best: Best, path: Path | None, robot: str | None, topology: str | None
) -> tuple[View, Network | None]:
    name = path.name if path is not None else "best"
    if robot is not None and robot != best.robot:
        raise ValueError(f"{path or 'the best.json'} was evolved for {best.robot}, not {robot}")
    if best.network is not None:
        start, phrase = start_network(best, path)
        title = f"{name} ({best.robot}, ENS3): changes against {phrase}"
        return View(best.network, best.params, title=title), start
    task = best.meta.get("task") or {}
    sensor = task.get("controller") == "sensor" if topology is None else topology == "sensor"
    net = paper_network(best.robot, sensor, task.get("reflexes", False))
    searched = best.meta.get("searched")
    what = f"{best.meta.get('strategy', 'evolved')} values" + (
        f" of {', '.join(searched)}" if isinstance(searched, list) else ""
    )
    return View(net, best.params, title=f"{name} ({best.robot}): {what}"), None


def _check_params(view: View) -> None:
    missing = view.network.params_used() - set(view.params.names)
    if missing:
        raise ValueError(f"the network uses parameters without values: {sorted(missing)}")


# -- numbers and layout ------------------------------------------------------------------------
def synapse_weights(
    net: Network, params: ParameterSet | None = None
) -> dict[tuple[str, str], float]:
    """Every synapse's weight as the controller runs it (through :meth:`Network.compile`)."""
    ps = params or ParameterSet()
    compiled = net.compile(ps.names, ())
    w = compiled.weights(ps.values)
    return {k: float(v) for k, v in zip(compiled.syn_keys, w, strict=True)}


def edge_width(weight: float, w_max: float) -> float:
    """Line width of a synapse: linear in ``|weight|``, ``MIN_WIDTH`` at 0, ``MAX_WIDTH`` at
    ``w_max`` (the largest ``|w|`` of the drawing)."""
    return MIN_WIDTH + (MAX_WIDTH - MIN_WIDTH) * min(abs(weight) / max(w_max, 1e-12), 1.0)


def edge_colour(weight: float) -> str:
    return EXCITATORY if weight > 0 else INHIBITORY if weight < 0 else ZERO


def module_rank(module: str) -> float:
    """The column of ``module``: its place in :data:`MODULE_ORDER`; others before the motor."""
    if module in MODULE_ORDER:
        return float(MODULE_ORDER.index(module))
    return MODULE_ORDER.index("motor") - 0.5


def _modules(nets: list[Network]) -> dict[str, list[str]]:
    """module -> its neurons in order (the first network's order, then the others' new ones)."""
    out: dict[str, list[str]] = {}
    seen: set[str] = set()
    for net in nets:
        for n in net.neurons.values():
            if n.name not in seen:
                seen.add(n.name)
                out.setdefault(n.module, []).append(n.name)
    return dict(sorted(out.items(), key=lambda kv: (module_rank(kv[0]), kv[0])))


def to_networkx(net: Network, params: ParameterSet | None = None, start: Network | None = None):
    """``net`` as a networkx ``DiGraph``: nodes with ``module``, ``transfer`` and ``layer`` (the
    column, :func:`module_rank` order), edges with ``weight`` (the number the controller runs
    with). With ``start``, its neurons and synapses missing from ``net`` are in the graph too,
    with ``removed=True`` (every other node and edge has ``removed=False``)."""
    import networkx as nx

    g = nx.DiGraph()
    nets = [start, net] if start is not None else [net]
    every = {**(start.neurons if start is not None else {}), **net.neurons}
    for layer, names in enumerate(_modules(nets).values()):
        for n in names:
            nrn = every[n]
            g.add_node(n, module=nrn.module, transfer=nrn.transfer, layer=layer,
                       removed=n not in net.neurons)  # fmt: skip
    for k, w in synapse_weights(net, params).items():
        g.add_edge(*k, weight=w, removed=False)
    if start is not None:
        for k, w in synapse_weights(start, params).items():
            if k not in net.synapses:
                g.add_edge(*k, weight=w, removed=True)
    return g


def layout(net: Network, start: Network | None = None) -> dict[str, tuple[float, float]]:
    """Neuron -> (x, y): networkx's ``multipartite_layout`` of :func:`to_networkx` with its
    ``layer`` (the module's column, in :data:`MODULE_ORDER`) as the layers; the neurons of
    ``start`` missing from ``net`` (the removed ones) in their place. Neighbouring neurons of a
    column are 1 apart, columns :data:`COLUMN_GAP`; y grows upwards, so a column reads top-down
    in the network's order."""
    import networkx as nx

    g = to_networkx(net, start=start)
    # the layers as lists in the graph's order (a string subset_key groups them into sets)
    layers: dict[int, list[str]] = {}
    for n, layer in g.nodes(data="layer"):
        layers.setdefault(layer, []).append(n)
    pos = nx.multipartite_layout(g, subset_key=layers, align="vertical")
    xy = np.array([pos[n] for n in g.nodes])
    # undo networkx's scaling to [-1, 1] (the same factor on both axes)
    xs = np.unique(np.round(xy[:, 0], 9))
    step = float(np.diff(xs).min()) if len(xs) > 1 else 1.0
    if len(xs) == 1:  # one column: the neuron spacing is the y step
        ys = np.unique(np.round(xy[:, 1], 9))
        step = float(np.diff(ys).min()) if len(ys) > 1 else 1.0
    return {n: (COLUMN_GAP * p[0] / step, -p[1] / step) for n, p in pos.items()}


# -- drawing -----------------------------------------------------------------------------------
def draw_network(
    net_or_path: Network | Best | str | Path,
    ax: Axes | None = None,
    params: ParameterSet | str | Path | None = None,
    start: Network | None = None,
    *,
    robot: str | None = None,
    topology: str | None = None,
    title: str | None = None,
    labels: bool = True,
) -> Figure:
    """Draw a controller (see :func:`resolve` for the arguments) and return its Figure.

    Every artist has a gid, so that a test or a reader of the SVG can find it:
    ``synapse:PRE->POST`` (``added-synapse:``, ``removed-synapse:`` for the marked ones),
    ``modulation:MOD->POST``, ``neurons:TRANSFER`` / ``neurons-added:TRANSFER`` /
    ``neurons-removed:TRANSFER`` (one collection each), ``module:NAME`` (the boxes).
    """
    import matplotlib.pyplot as plt
    import networkx as nx
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch
    from matplotlib.path import Path as MplPath

    view = resolve(net_or_path, robot=robot, params=params, start=start, topology=topology)
    net, ps, start_net = view.network, view.params, view.start
    d = diff(start_net, net) if start_net is not None else NetworkDiff((), (), (), ())
    pos = layout(net, start_net)
    weights = synapse_weights(net, ps)
    removed_w = {}
    if d.removed_synapses:
        start_w = synapse_weights(start_net, ps)
        removed_w = {k: start_w[k] for k in d.removed_synapses}
    w_max = max((abs(w) for w in (*weights.values(), *removed_w.values())), default=1.0)
    modules = _modules([start_net, net] if start_net is not None else [net])

    if ax is None:
        rows = max(len(v) for v in modules.values())
        width = min(max(1.6 * len(modules) + 3.0, 8.0), 40.0)
        height = min(max(0.3 * rows + 2.0, 5.0), 40.0)
        fig, ax = plt.subplots(figsize=(width, height))
    fig = ax.figure
    cmap = plt.get_cmap("tab20")
    colours = {m: cmap(i % 20) for i, m in enumerate(modules)}

    # module boxes
    for m, names in modules.items():
        x = pos[names[0]][0]
        ys = [pos[n][1] for n in names]
        box = FancyBboxPatch(
            (x - 1.2, min(ys) - 0.8), 2.4 + 0.9 * labels, max(ys) - min(ys) + 1.6,
            boxstyle="round,pad=0.1,rounding_size=0.4", facecolor=(*colours[m][:3], 0.10),
            edgecolor=(*colours[m][:3], 0.7), linewidth=1.0, zorder=0,
        )  # fmt: skip
        box.set_gid(f"module:{m}")
        ax.add_patch(box)
        ax.text(x + 0.45 * labels, max(ys) + 1.2, MODULE_LABELS.get(m, m), ha="center",
                va="bottom", fontsize=9, fontweight="bold")  # fmt: skip

    g = nx.DiGraph()
    g.add_nodes_from(pos)
    added_syn = set(d.added_synapses)

    def edges(keys, ws, gid, style, colour=None, alpha=0.85, extra=0.0):
        loops = [i for i, k in enumerate(keys) if k[0] == k[1]]
        rest = [i for i, k in enumerate(keys) if k[0] != k[1]]
        if rest:
            arts = nx.draw_networkx_edges(
                g, pos, edgelist=[keys[i] for i in rest], ax=ax,
                width=[edge_width(ws[i], w_max) + extra for i in rest],
                edge_color=[colour or edge_colour(ws[i]) for i in rest], style=style,
                alpha=alpha, arrows=True, arrowstyle="-|>", arrowsize=6, node_size=NODE_SIZE,
                connectionstyle="arc3,rad=0.12",
            )  # fmt: skip
            for i, a in zip(rest, arts, strict=True):
                a.set_gid(f"{gid}:{keys[i][0]}->{keys[i][1]}")
        for i in loops:  # networkx sizes loops by the whole edge list's extent: drawn here
            x, y = pos[keys[i][0]]
            loop = FancyArrowPatch(
                path=MplPath(
                    [(x - 0.12, y + 0.1), (x - 1.0, y + 0.75), (x - 1.0, y - 0.75),
                     (x - 0.12, y - 0.1)],
                    [MplPath.MOVETO, MplPath.CURVE4, MplPath.CURVE4, MplPath.CURVE4],
                ),
                arrowstyle="-|>", mutation_scale=6, linewidth=edge_width(ws[i], w_max) + extra,
                color=colour or edge_colour(ws[i]), linestyle=style, alpha=alpha, zorder=1,
            )  # fmt: skip
            loop.set_gid(f"{gid}:{keys[i][0]}->{keys[i][1]}")
            ax.add_patch(loop)

    plain = [k for k in weights if k not in added_syn]
    edges(plain, [weights[k] for k in plain], "synapse", "solid")
    added = [k for k in weights if k in added_syn]
    edges(added, [weights[k] for k in added], "added-halo", "solid", ADDED, 0.3, 3.0)
    edges(added, [weights[k] for k in added], "added-synapse", "dashed")
    rem = list(removed_w)
    edges(rem, [removed_w[k] for k in rem], "removed-synapse", "dotted", REMOVED, 0.9)
    mods = list(dict.fromkeys((m.modulator, m.post) for m in net.modulations))
    if mods:
        arts = nx.draw_networkx_edges(
            g, pos, edgelist=mods, ax=ax, width=0.8, edge_color=ZERO, style=(0, (1, 2)),
            arrows=True, arrowstyle="-|>", arrowsize=5, node_size=NODE_SIZE,
            connectionstyle="arc3,rad=-0.2",
        )  # fmt: skip
        for k, a in zip(mods, arts, strict=True):
            a.set_gid(f"modulation:{k[0]}->{k[1]}")

    # neurons, one collection per (kind, transfer)
    added_n, removed_n = set(d.added_neurons), set(d.removed_neurons)
    every = {**(start_net.neurons if start_net is not None else {}), **net.neurons}
    for kind in ("neurons", "neurons-added", "neurons-removed"):
        for transfer, marker in MARKERS.items():
            names = [
                n for n, nrn in every.items()
                if nrn.transfer == transfer and
                {"neurons-added": n in added_n, "neurons-removed": n in removed_n}.get(
                    kind, n not in added_n and n not in removed_n)
            ]  # fmt: skip
            if not names:
                continue
            if kind == "neurons-removed":
                face, edge, lw, ls = "#eeeeee", REMOVED, 1.2, "dashed"
            else:
                face = [colours[every[n].module] for n in names]
                edge, lw, ls = (
                    (ADDED, 2.4, "solid") if kind == "neurons-added" else ("k", 0.6, "solid")
                )
            coll = nx.draw_networkx_nodes(
                g, pos, nodelist=names, node_shape=marker, node_size=NODE_SIZE, ax=ax,
                node_color=face, edgecolors=edge, linewidths=lw,
            )  # fmt: skip
            coll.set_linestyle(ls)
            coll.set_gid(f"{kind}:{transfer}")
            coll.set_zorder(3)
    if labels:
        for n, (x, y) in pos.items():
            colour = REMOVED if n in removed_n else ADDED if n in added_n else "k"
            ax.text(x + 0.35, y, n, fontsize=5.5, ha="left", va="center", color=colour,
                    zorder=4)  # fmt: skip

    handles = [
        Line2D([], [], color=EXCITATORY, lw=2, label="excitatory (w > 0)"),
        Line2D([], [], color=INHIBITORY, lw=2, label="inhibitory (w < 0)"),
        Line2D([], [], color="k", lw=MAX_WIDTH, label=f"|w| = {w_max:.3g} (width ∝ |w|)"),
        Line2D([], [], color=ZERO, lw=0.8, ls=(0, (1, 2)), label="synaptic modulation"),
    ]
    handles += [
        Line2D([], [], ls="", marker=m, color="w", markeredgecolor="k", markersize=6, label=t)
        for t, m in MARKERS.items()
    ]
    if start_net is not None:
        handles += [
            Line2D([], [], ls="", marker="o", color="w", markeredgecolor=ADDED, mew=2.4,
                   markersize=7, label=f"added neuron ({len(d.added_neurons)})"),
            Line2D([], [], color="k", lw=1.2, ls="dashed",
                   label=f"added synapse ({len(d.added_synapses)})"),
            Line2D([], [], ls="", marker="o", color="#eeeeee", markeredgecolor=REMOVED,
                   markersize=7, label=f"removed neuron ({len(d.removed_neurons)})"),
            Line2D([], [], color=REMOVED, lw=1.2, ls="dotted",
                   label=f"removed synapse ({len(d.removed_synapses)})"),
        ]  # fmt: skip
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7,
              frameon=False)  # fmt: skip
    ax.set_title(title if title is not None else view.title, fontsize=10)
    ax.set_aspect("auto")
    ax.axis("off")
    ax.autoscale_view()
    return fig


def save(fig: Figure, path: str | Path) -> Path:
    """Write ``fig`` to ``path`` (SVG, PNG or PDF by the extension)."""
    path = Path(path)
    if path.suffix.lower() not in (".svg", ".png", ".pdf"):
        raise ValueError(f"{path}: the output must end in .svg, .png or .pdf")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=150, bbox_inches="tight")
    return path


def diff_of(source: Any, **kwargs: Any) -> NetworkDiff:
    """:func:`diff` of the view of ``source`` against its start (empty without one)."""
    view = resolve(source, **kwargs)
    if view.start is None:
        return NetworkDiff((), (), (), ())
    return diff(view.start, view.network)


__all__ = [
    "MODULE_ORDER",
    "PAPER_NETWORKS",
    "NetworkDiff",
    "View",
    "diff",
    "diff_of",
    "draw_network",
    "edge_width",
    "layout",
    "resolve",
    "save",
    "start_network",
    "synapse_weights",
    "to_networkx",
]
