"""The module figures (paper Figs. 7-10, 18e-f, 20c): the CLI, their data and the notebook."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.cli import main
from amos_gym.figures import data as D
from tests import REPO

NOTEBOOK = REPO / "notebooks" / "01_neural_modules.ipynb"


# -- the CLI and the PNG files ------------------------------------------------------------
def test_amos_figures_writes_valid_pngs(tmp_path, capsys):
    from matplotlib.image import imread

    from amos_gym.figures import FIGURES

    assert main(["figures", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out.split()
    assert len(FIGURES) == 6
    for name in FIGURES:
        path = tmp_path / name
        assert path.is_file(), name
        assert str(path) in printed
        assert path.stat().st_size > 30_000, name
        img = imread(path)
        assert img.ndim == 3 and img.shape[0] > 300 and img.shape[1] > 600, (name, img.shape)
        rgb = img[..., :3]
        assert rgb.std() > 0.05, name  # not a blank canvas
        assert (rgb.min(axis=-1) < 0.5).mean() > 0.01, name  # has drawn ink


# -- Fig. 7: frequency sweep and Eqs. 5-7 -------------------------------------------------
@pytest.fixture(scope="module")
def fig07() -> D.FrequencySweep:
    return D.fig07_data()


def test_weight_sets_a_to_k_are_eqs_5_to_7():
    sets = D.weight_sets()
    assert sets.shape == (11, 4)
    np.testing.assert_allclose(sets[0], [1.5, 1.5, 0.4, -0.4])
    np.testing.assert_allclose(sets[-1], [2.0, 2.0, 1.4, -1.4])
    o = np.linspace(0, 1, 11)
    np.testing.assert_allclose(sets[:, 0], 1.5 + 0.5 * o)
    np.testing.assert_allclose(sets[:, 2], 0.4 + o)
    np.testing.assert_allclose(sets[:, 3], -0.4 - o)


def test_weight_sweep_is_continuous_and_matches_modulation(fig07):
    w = fig07.weights
    assert len(fig07.t) == 11 * D.SEGMENT
    changes = np.flatnonzero(np.any(np.diff(w, axis=0) != 0, axis=1)) + 1
    np.testing.assert_array_equal(changes, np.arange(1, 11) * D.SEGMENT)
    assert np.all(np.diff(w[:, 0]) >= 0) and np.all(np.diff(w[:, 3]) <= 0)
    np.testing.assert_allclose(fig07.h1, D.modulated_sweep(), atol=1e-9)
    assert np.abs(np.diff(fig07.h1)).max() < 1.0  # no jump at the segment borders


def test_frequency_rises_from_a_to_k(fig07):
    f = fig07.set_freq_hz
    assert np.all(np.diff(f) > 0)
    assert f[0] == pytest.approx(0.785, abs=0.02)  # about 0.8 Hz (Sect. 3.1)
    assert f[-1] / f[0] >= 2.5  # escape: o_NP2 = 1
    assert np.all(np.diff(fig07.set_amplitude) > 0)  # amplitude rises slightly
    assert np.all(np.diff(fig07.mod_freq_hz) > 0)
    assert fig07.mod_freq_hz[-1] >= 2.5 * fig07.mod_freq_hz[0]
    peaks = fig07.spec_freq[np.argmax(fig07.set_spectra, axis=1)]
    np.testing.assert_allclose(peaks, f, atol=0.03)


# -- Figs. 8-10 ---------------------------------------------------------------------------
def test_fig08_cpg_numbers():
    d = D.cpg_outputs()
    assert 31.0 <= d["period"] <= 33.0
    assert d["lead_rad"] == pytest.approx(np.pi / 2, abs=0.1)
    assert 0.85 < d["amplitude"] < 1.0


def test_fig09_vrn_phase_flip_and_surface():
    d = D.vrn_outputs()
    np.testing.assert_allclose(d["out"][:, 0], -d["out"][:, 1], atol=1e-12)
    lag = 2  # x -> h1..h4 -> out: two steps (one per layer)
    assert np.corrcoef(d["out"][lag:, 0], d["x"][:-lag, 0])[0, 1] > 0.95  # y = +1: in phase
    s = D.vrn_surface(n=21)
    mid = 10
    np.testing.assert_allclose(s["out"][mid, :], 0.0, atol=1e-12)  # y = 0
    np.testing.assert_allclose(s["out"][:, mid], 0.0, atol=1e-12)  # x = 0
    xy = s["x"] * s["y"]
    assert np.all(np.sign(s["out"][xy != 0]) == np.sign(xy[xy != 0]))
    r = D.vrn_amplitude_ratio(0.3)
    assert 0.1 < r["vrn"] < 0.5 and 0.2 < r["tc"] <= 0.5


def test_fig10_psn_swaps_phase():
    lead = D.psn_outputs()["lead_h13_h14"]
    np.testing.assert_allclose(np.abs(lead), np.pi / 2, atol=0.2)
    assert np.sign(lead[0]) == -np.sign(lead[1])


# -- Figs. 18e-f, 20c, Table 2 ------------------------------------------------------------
def test_fig18_switching_points():
    h = D.np_hysteresis()
    assert float(h["NP2"]["switch_on"]) == pytest.approx(0.49, abs=0.02)
    assert float(h["NP2"]["switch_off"]) == pytest.approx(0.06, abs=0.015)
    assert float(h["NP1"]["switch_off"]) == pytest.approx(0.26, abs=0.02)
    assert float(h["NP1"]["switch_on"]) > float(h["NP1"]["switch_off"]) + 0.2
    width = {k: float(r["switch_on"] - r["switch_off"]) for k, r in h.items()}
    assert width["NP2"] > width["NP1"]  # wider hysteresis for the larger self-weight


def test_fig20c_np4_hysteresis_domains():
    d = D.np4_hysteresis()
    i1, on, off = d["i1"], d["switch_on"], d["switch_off"]
    assert np.all(on > off)
    low, high, zero = i1 < -0.1, i1 > 0.1, i1 == 0.0
    np.testing.assert_allclose(on[low], -0.02, atol=0.02)
    np.testing.assert_allclose(off[low], -0.99, atol=0.02)
    np.testing.assert_allclose(on[high], 0.99, atol=0.02)
    np.testing.assert_allclose(off[high], 0.02, atol=0.02)
    assert np.all(on[zero] - off[zero] > 1.5)  # o2 switches o1 off: the widest loop
    assert np.all(d["o1_up"][:, low] < -0.9) and np.all(d["o1_up"][:, high] > 0.9)


def test_np3_truth_table():
    t = D.np3_truth_table()
    want = (t[:, 0] == t[:, 1]).astype(float)
    assert np.all(np.abs(t[:, 2] - want) <= 0.1)


def test_key_numbers():
    k = D.key_numbers()
    assert k["cpg_freq_hz"] == pytest.approx(0.8, abs=0.03)
    assert k["escape_freq_ratio"] >= 2.5
    assert k["np2_switch_on"] == pytest.approx(0.49, abs=0.02)
    assert all(np.isfinite(v) for v in k.values())


# -- the notebook -------------------------------------------------------------------------
def test_notebook_is_clean_and_runs(run_notebook):
    _, text = run_notebook(NOTEBOOK, timeout=120)
    assert "escape frequency ratio" in text and "NP2: switch on" in text
