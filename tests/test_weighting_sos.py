"""The weighting filters' design without scipy.signal (magspring.metrics._sos) against scipy.signal itself."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from scipy import signal

from magspring.metrics import _sos
from magspring.metrics.weighting import WEIGHTINGS, _analog_zpk, _design_matched_ls, weighting_filter


def _random_zpk(rng, n_pairs: int, n_real: int):
    r = rng.uniform(0.2, 0.98, n_pairs)
    th = rng.uniform(0.05, 3.0, n_pairs)
    pc = r * np.exp(1j * th)
    p = np.concatenate([pc, pc.conj(), rng.uniform(-0.9, 0.95, n_real)])
    zc = rng.uniform(0.1, 1.5, n_pairs) * np.exp(1j * rng.uniform(0.0, 3.1, n_pairs))
    z = np.concatenate([zc, zc.conj(), rng.uniform(-1.0, 1.0, n_real)])
    return z, p, float(rng.uniform(0.1, 3.0))


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("shape", [(1, 0), (2, 1), (3, 2), (0, 3), (4, 0)])
def test_zpk2sos_has_scipys_response(seed, shape):
    rng = np.random.default_rng(seed)
    z, p, k = _random_zpk(rng, *shape)
    f = np.linspace(0.0, 0.5, 400)
    mine = _sos.sos_response(_sos.zpk2sos(z, p, k), f, 1.0)
    _, ref = signal.sosfreqz(signal.zpk2sos(z, p, k), worN=f, fs=1.0)
    np.testing.assert_allclose(mine, ref, rtol=1e-10, atol=1e-12 * np.max(np.abs(ref)))


def test_zpk2sos_with_fewer_zeros_and_a_pure_gain():
    z, p, k = np.array([0.5]), np.array([0.3 + 0.4j, 0.3 - 0.4j, -0.2]), 2.0
    f = np.linspace(0.0, 0.5, 50)
    _, ref = signal.sosfreqz(signal.zpk2sos(z, p, k), worN=f, fs=1.0)
    np.testing.assert_allclose(_sos.sos_response(_sos.zpk2sos(z, p, k), f, 1.0), ref, rtol=1e-12)
    assert _sos.zpk2sos([], [], 3.0).tolist() == [[3.0, 0.0, 0.0, 1.0, 0.0, 0.0]]
    with pytest.raises(ValueError, match="more zeros"):
        _sos.zpk2sos([0.1, 0.2], [0.3], 1.0)
    with pytest.raises(ValueError, match="conjugate pairs"):
        _sos.zpk2sos([], [0.3 + 0.2j, 0.1], 1.0)


@pytest.mark.parametrize("name", sorted(WEIGHTINGS))
@pytest.mark.parametrize("fs", [500.0, 2000.0])
def test_bilinear_and_response_equal_scipys_for_every_weighting(name, fs):
    z, p, k = _analog_zpk(WEIGHTINGS[name], warp_fs=fs)
    zd, pd, kd = _sos.bilinear_zpk(z, p, k, fs)
    zr, pr, kr = signal.bilinear_zpk(z, p, k, fs)
    np.testing.assert_allclose(np.sort_complex(zd), np.sort_complex(zr), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(np.sort_complex(pd), np.sort_complex(pr), rtol=1e-13, atol=1e-13)
    assert kd == pytest.approx(kr, rel=1e-12)
    sos = _design_matched_ls(WEIGHTINGS[name], fs)
    f = np.geomspace(0.05, 0.5 * fs, 300)
    _, ref = signal.sosfreqz(sos, worN=f, fs=fs)
    np.testing.assert_allclose(_sos.sos_response(sos, f, fs), ref, rtol=1e-12)
    filt = weighting_filter(fs, name)
    np.testing.assert_allclose(filt.response(f), signal.sosfreqz(np.array(filt.sos), worN=f, fs=fs)[1], rtol=1e-12)


@pytest.mark.parametrize("fs", [256.0, 500.0, 1000.0])
def test_the_designed_wk_filter_is_scipys_design_to_round_off(fs, monkeypatch):
    """The matched-ls design sectioned by scipy.signal.zpk2sos (the former path) and by _sos: the same filter."""
    import magspring.metrics.weighting as W

    mine = W._design_matched_ls(WEIGHTINGS["Wk"], fs)
    monkeypatch.setattr(W, "zpk2sos", signal.zpk2sos)
    ref = W._design_matched_ls(WEIGHTINGS["Wk"], fs)
    f = np.geomspace(0.01, 0.5 * fs, 500)
    h_ref = signal.sosfreqz(ref, worN=f, fs=fs)[1]
    # near the double zero at DC (|H| ~ 1e-4 at 0.01 Hz) the evaluation of (1 - z^-1)^2 itself loses ~eps / w^2:
    # compare relative to the peak there
    np.testing.assert_allclose(_sos.sos_response(mine, f, fs), h_ref, rtol=1e-10, atol=1e-11 * np.max(np.abs(h_ref)))
    assert weighting_filter(fs, "Wk").design == "matched-ls"


def test_a_simulation_does_not_import_scipy_signal():
    code = ("import sys, magspring as ms; ms.simulate(ms.PaperModel.from_preset('paper-n52'), "
            "ms.Sinusoid(frequency=2.0, amplitude=1.0), 0.2); "
            "print('scipy.signal' in sys.modules, 'scipy.stats' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=600)
    assert out.stdout.split() == ["False", "False"]
