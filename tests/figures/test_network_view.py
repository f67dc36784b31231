"""The network view (``amos show``, ``draw_network``): every kind of input draws, the modules in
the paper's order, |w| as width and sign as colour, self-loops, evolution's changes marked."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
import yaml
from matplotlib.colors import to_rgb

from amos_gym.cli import main
from amos_gym.figures import network as V
from amos_gym.neural import Network, ParameterSet, build_network
from amos_gym.neural.best import Best
from evolve.ens3 import empty_modules


def _artists(fig) -> dict[str, object]:
    ax = fig.axes[0]
    return {a.get_gid(): a for a in (*ax.patches, *ax.collections) if a.get_gid()}


def _offsets(fig, prefix: str) -> set[tuple[float, float]]:
    """The positions of the neurons drawn in the collections whose gid starts with prefix."""
    out = set()
    for gid, a in _artists(fig).items():
        if gid.startswith(prefix):
            out |= {(round(x, 6), round(y, 6)) for x, y in a.get_offsets()}
    return out


def _at(pos, names) -> set[tuple[float, float]]:
    return {(round(pos[n][0], 6), round(pos[n][1], 6)) for n in names}


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


# -- the paper's networks --------------------------------------------------------------------
@pytest.mark.parametrize("robot, legs", [("wd06", 6), ("wd08", 8)])
@pytest.mark.parametrize("source", ["paper", "paper-sensor"])
def test_the_paper_networks_draw_in_the_paper_order(source, robot, legs) -> None:
    net, motors = build_network(legs, sensor_driven=source == "paper-sensor")
    fig = V.draw_network(source, robot=robot)
    pos = V.layout(net)
    assert set(pos) == set(net.neurons)
    # every neuron and every synapse is drawn, each neuron in its place
    art = _artists(fig)
    assert {f"synapse:{a}->{b}" for a, b in net.synapses} <= set(art)
    assert _offsets(fig, "neurons:") == _at(pos, net.neurons)
    assert set(motors) <= set(net.neurons) and "module:motor" in art
    # columns in the paper's order: inputs < NP1..NP4 < I1..I5 < CPG < PSN < VRN < motor
    by_module: dict[str, list[float]] = {}
    for n in net.neurons.values():
        by_module.setdefault(n.module, []).append(pos[n.name][0])
    order = [m for m in V.MODULE_ORDER if m in by_module]
    assert set(order) == set(by_module)
    for a, b in itertools.pairwise(order):
        assert max(by_module[a]) < min(by_module[b]), (a, b)
    x = {k: p[0] for k, p in pos.items()}
    inputs = [n for n, nrn in net.neurons.items() if nrn.transfer == "input"]
    nps = [n for n, nrn in net.neurons.items() if nrn.module.startswith("np")]
    layers = [inputs, nps, ["H1", "H2"], ["H3", "H14"], ["VRN_L.out", "VRN_R.out"], list(motors)]
    layers = [layer for layer in layers if layer]
    assert len(layers) == (6 if source == "paper-sensor" else 5)
    for a, b in itertools.pairwise(layers):
        assert max(x[n] for n in a) < min(x[n] for n in b)
    # a column reads top-down in the network's order
    assert pos["TR1"][1] > pos["CR1"][1] > pos["FR1"][1]
    assert ("TR4" in net.neurons) == (legs == 8)


def test_edge_width_and_colour_show_the_weight() -> None:
    assert V.edge_width(0.0, 2.0) == V.MIN_WIDTH and V.edge_width(-2.0, 2.0) == V.MAX_WIDTH
    ws = np.linspace(0, 2, 9)
    assert np.all(np.diff([V.edge_width(w, 2.0) for w in ws]) > 0)
    assert V.edge_width(0.5, 2.0) == V.edge_width(-0.5, 2.0)
    net, _ = build_network(6, sensor_driven=True)
    weights = V.synapse_weights(net)
    assert weights[("H1", "H1")] == ParameterSet()["cpg.w11"]  # a reference, resolved
    fig = V.draw_network("paper-sensor")
    art = _artists(fig)
    lw = {k: art[f"synapse:{k[0]}->{k[1]}"].get_linewidth() for k in weights}
    keys = sorted(weights, key=lambda k: abs(weights[k]))
    assert np.all(np.diff([lw[k] for k in keys]) >= 0)  # wider with |w|
    assert lw[keys[-1]] > 3 * lw[keys[0]]
    for k, w in weights.items():
        colour = to_rgb(art[f"synapse:{k[0]}->{k[1]}"].get_edgecolor())
        assert colour == to_rgb(V.EXCITATORY if w > 0 else V.INHIBITORY if w < 0 else V.ZERO)
    assert any(w < 0 for w in weights.values()) and any(w > 0 for w in weights.values())
    # the modulations (Eqs. 5-7) are drawn from the modulator
    assert "modulation:NP2->H1" in art and "modulation:NP2->H2" in art


def test_self_connections_are_loops() -> None:
    net, _ = build_network(6, sensor_driven=True)
    selfs = [k for k in net.synapses if k[0] == k[1]]
    assert {("H1", "H1"), ("H2", "H2"), ("NP4.o1", "NP4.o1"), ("NP1", "NP1")} <= set(selfs)
    fig = V.draw_network(net)
    fig.canvas.draw()
    art = _artists(fig)
    pos = V.layout(net)
    ax = fig.axes[0]
    for a, _ in selfs:
        patch = art[f"synapse:{a}->{a}"]
        verts = ax.transData.inverted().transform(patch.get_path().vertices)
        # a loop: it leaves the neuron and comes back, to its left
        assert verts[:, 0].min() < pos[a][0] - 0.3
        assert verts[:, 1].max() - verts[:, 1].min() > 0.1


# -- files -----------------------------------------------------------------------------------
def test_a_params_file_draws_to_svg_and_png(tmp_path: Path, capsys) -> None:
    ps = ParameterSet()
    ps["cpg.w11"] = 2.2
    ps.to_json(tmp_path / "p.json")
    view = V.resolve(tmp_path / "p.json", robot="wd08")
    assert V.synapse_weights(view.network, view.params)[("H1", "H1")] == pytest.approx(2.2)
    assert "NP3" in view.network.neurons and "TR4" in view.network.neurons  # sensor, WD08
    loco = V.resolve(tmp_path / "p.json", topology="locomotion").network
    assert "NP3" not in loco.neurons
    from matplotlib.image import imread

    for ext in ("svg", "png"):
        out = tmp_path / "fig" / f"net.{ext}"
        assert main(["show", str(tmp_path / "p.json"), "--out", str(out), "--robot", "wd08"]) == 0
        assert capsys.readouterr().out.strip() == str(out)
        assert out.is_file() and out.stat().st_size > 20_000
    svg = (tmp_path / "fig" / "net.svg").read_text()
    assert svg.lstrip().startswith("<?xml") and 'id="synapse:H1-&gt;H1"' in svg
    img = imread(tmp_path / "fig" / "net.png")
    assert img.shape[0] > 300 and img[..., :3].std() > 0.05
    assert main(["show", "paper", "--out", str(tmp_path / "paper.png")]) == 0


def test_a_cmaes_best_json_draws_on_the_paper_network(tmp_path: Path) -> None:
    ps = ParameterSet()
    ps["cpg.w12"] = 1.1
    meta = {"task": {"controller": "forward"}, "strategy": "cmaes", "searched": ["cpg.w12"]}
    Best("wd08", ps, None, meta).to_json(tmp_path / "best.json")
    view = V.resolve(tmp_path / "best.json")
    assert view.start is None and "cmaes" in view.title
    paper, _ = build_network(8)
    assert view.network.to_dict() == paper.to_dict()
    assert V.synapse_weights(view.network, view.params)[("H2", "H1")] == pytest.approx(1.1)
    fig = V.draw_network(tmp_path / "best.json")
    assert not any(g.startswith(("added", "removed", "neurons-")) for g in _artists(fig))
    assert main(["show", str(tmp_path / "best.json"), "--out", str(tmp_path / "b.svg")]) == 0
    with pytest.raises(ValueError, match="evolved for wd08, not wd06"):
        V.resolve(tmp_path / "best.json", robot="wd06")


def _ens3_file(tmp_path: Path) -> tuple[Path, Network, Network]:
    """An ENS3 best.json made by hand: NP3/NP4 emptied, a neuron and a synapse added, a
    synapse removed (and the run's config.yaml beside it, as a run writes it)."""
    full, _ = build_network(6, sensor_driven=True)
    start = empty_modules(full, ["np3", "np4"])
    evolved = start.copy()
    evolved.add_neuron("ens3.n0", "tanh", 0.3, "np3")
    evolved.connect("IR_L2", "ens3.n0", -1.5)
    evolved.remove_synapse("NP3", "I2")
    run = tmp_path / "run"
    run.mkdir()
    Best("wd06", ParameterSet(), evolved, {"searched": "structure", "strategy": "ens3"}).to_json(
        run / "best.json"
    )
    (run / "config.yaml").write_text(yaml.safe_dump({"search": {"empty": ["np3", "np4"]}}))
    return run / "best.json", start, evolved


def test_diff_names_what_evolution_changed(tmp_path: Path) -> None:
    path, start, evolved = _ens3_file(tmp_path)
    assert ("NP3", "I2") in start.synapses
    d = V.diff(start, evolved)
    assert d.added_neurons == ("ens3.n0",) and d.removed_neurons == ()
    assert d.added_synapses == (("IR_L2", "ens3.n0"),)
    assert d.removed_synapses == (("NP3", "I2"),)
    assert V.diff_of(path) == d  # the start: the paper's network with the run's empty modules
    assert not V.diff(start, start) and V.diff(start, start) == V.NetworkDiff((), (), (), ())
    # a removed neuron takes its synapses with it
    less = evolved.copy()
    less.remove_neuron("VRN_R.h4")
    d2 = V.diff(start, less)
    assert d2.removed_neurons == ("VRN_R.h4",)
    gone = {k for k in start.synapses if "VRN_R.h4" in k}
    assert set(d2.removed_synapses) == gone | {("NP3", "I2")}


def test_an_ens3_best_json_draws_with_the_changes_marked(tmp_path: Path) -> None:
    path, start, evolved = _ens3_file(tmp_path)
    less = evolved.copy()
    less.remove_neuron("VRN_R.h4")
    g = V.to_networkx(less, start=start)  # the graph the layout is made from
    assert g.nodes["VRN_R.h4"]["removed"] and not g.nodes["ens3.n0"]["removed"]
    assert g.nodes["ens3.n0"]["module"] == "np3" and g.nodes["ens3.n0"]["transfer"] == "tanh"
    assert g.edges["NP3", "I2"]["removed"] and g.edges["IR_L2", "ens3.n0"]["weight"] == -1.5
    assert g.nodes["ens3.n0"]["layer"] == g.nodes["NP3"]["layer"] < g.nodes["I1"]["layer"]
    fig = V.draw_network(less, start=start)
    art = _artists(fig)
    pos = V.layout(less, start)
    assert _offsets(fig, "neurons-added:") == _at(pos, ["ens3.n0"])
    assert _offsets(fig, "neurons-removed:") == _at(pos, ["VRN_R.h4"])
    assert pos["ens3.n0"][0] == pos["NP3"][0] and pos["VRN_R.h4"][0] == pos["VRN_R.h3"][0]
    added = art["added-synapse:IR_L2->ens3.n0"]
    assert added.get_linestyle() in ("--", "dashed") and "added-halo:IR_L2->ens3.n0" in art
    assert to_rgb(added.get_edgecolor()) == to_rgb(V.INHIBITORY)  # its sign, -1.5
    removed = art["removed-synapse:NP3->I2"]
    assert to_rgb(removed.get_edgecolor()) == to_rgb(V.REMOVED)
    assert "synapse:NP3->I2" not in art
    for k in start.synapses:
        if "VRN_R.h4" in k:
            assert f"removed-synapse:{k[0]}->{k[1]}" in art
    coll = art["neurons-added:tanh"]
    assert to_rgb(coll.get_edgecolor()[0]) == to_rgb(V.ADDED)
    # from the file: the start found through the run's config.yaml
    fig2 = V.draw_network(path)
    assert "np3/np4 empty" in fig2.axes[0].get_title()
    assert "added-synapse:IR_L2->ens3.n0" in _artists(fig2)
    assert main(["show", str(path), "--out", str(tmp_path / "e.png")]) == 0
    # without the config the start is the paper's whole network: the emptied neurons removed
    (path.parent / "config.yaml").unlink()
    d = V.diff_of(path)
    assert "NP3.h1" in d.removed_neurons and "ens3.n0" in d.added_neurons


# -- bad input -------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "content, message",
    [
        (None, "no such file"),
        ('{"format": "something-else", "values": {}}', "neither a parameter file"),
        ("[1, 2]", "not a network, parameter or best.json file"),
        ("not json {", "not a JSON file"),
        ('{"format": "amos-gym/params-v1", "values": {"no.such": 1}}', "unknown parameter"),
    ],
)
def test_bad_input_is_a_clear_error_naming_the_file(tmp_path: Path, capsys, content, message):
    path = tmp_path / "x.json"
    if content is not None:
        path.write_text(content)
    with pytest.raises((OSError, ValueError), match=message) as e:
        V.resolve(path)
    assert str(path) in str(e.value)
    with pytest.raises(SystemExit) as ex:
        main(["show", str(path), "--out", str(tmp_path / "o.svg")])
    assert ex.value.code == 2
    err = capsys.readouterr().err
    assert str(path) in err and message in err
    assert not (tmp_path / "o.svg").exists()


def test_bad_output_and_robot_are_exit_status_2(tmp_path: Path, capsys) -> None:
    with pytest.raises(SystemExit) as ex:
        main(["show", "paper", "--out", str(tmp_path / "o.jpg")])
    assert ex.value.code == 2 and "must end in .svg, .png or .pdf" in capsys.readouterr().err
    with pytest.raises(SystemExit) as ex:
        main(["show", "paper", "--robot", "wd99"])
    assert ex.value.code == 2 and "unknown robot" in capsys.readouterr().err


def test_network_data_files_draw(tmp_path: Path) -> None:
    net, _ = build_network(6)
    (tmp_path / "net.json").write_text(json.dumps(net.to_dict()))
    assert V.resolve(tmp_path / "net.json").network.to_dict() == net.to_dict()
