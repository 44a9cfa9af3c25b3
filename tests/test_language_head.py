"""The frozen-feature polarity head (scorer-v4's, now a baseline): its training routine
against known answers, persistence and bad files."""

from __future__ import annotations

import hashlib
import json

import numpy as np
import pytest

from bimnav import LanguageError
from bimnav.language.head import (FEATURE_LAYOUT, N_SCALARS, PolarityHead, feature_row,
                                  fit, scalar_features, softmax)


def blobs(n: int = 300, k: int = 5, seed: int = 0, noise: int | None = None
          ) -> tuple[np.ndarray, np.ndarray]:
    """Three well separated Gaussian blobs (centres from ``seed``, points from ``noise``):
    any sound classifier gets nearly all of them right."""
    centres = np.random.default_rng(seed).normal(0, 6, (3, k))
    rng = np.random.default_rng(seed if noise is None else noise)
    y = rng.integers(0, 3, n)
    return centres[y] + rng.normal(0, 1, (n, k)), y


@pytest.mark.parametrize("hidden", [0, 8])
def test_fit_separates_blobs(hidden):
    x, y = blobs()
    head = PolarityHead(fit(x, y, hidden=hidden, l2=1e-4, seeds=(0, 1)))
    xt, yt = blobs(seed=0, noise=1)  # the same blobs, points not seen in training
    assert (head.proba(xt).argmax(1) == yt).mean() > 0.98
    p = head.proba(x)
    assert np.allclose(p.sum(1), 1.0) and (p >= 0).all()
    assert np.allclose(head.danger(x), p[:, 2] - p[:, 0])


def test_linear_fit_matches_the_maximum_likelihood_oracle():
    """Softmax regression is convex: L-BFGS must reach the optimum that plain gradient
    descent (an independent, slow oracle) reaches on the same regularised loss."""
    x, y = blobs(120, 3, seed=3)
    x = x + np.random.default_rng(9).normal(0, 4, x.shape)  # overlapping classes
    l2 = 1e-2
    (m,) = fit(x, y, hidden=0, l2=l2)
    xn = (x - m.mu) / m.sd
    onehot = np.eye(3)[y]
    w, b = np.zeros((3, 3)), np.zeros(3)
    for _ in range(20000):
        p = softmax(xn @ w + b)
        g = (p - onehot) / len(y)
        w -= 0.5 * (xn.T @ g + 2 * l2 * w)
        b -= 0.5 * g.sum(0)
    assert np.abs(softmax(xn @ w + b) - softmax(xn @ m.w2 + m.b2)).max() < 1e-3


def test_fit_is_deterministic():
    x, y = blobs(80)
    a = PolarityHead(fit(x, y, hidden=4, seeds=(0,)))
    b = PolarityHead(fit(x, y, hidden=4, seeds=(0,)))
    assert np.array_equal(a.proba(x), b.proba(x))


def test_save_load_round_trip(tmp_path):
    x, y = blobs(60)
    head = PolarityHead(fit(x, y, hidden=4, seeds=(0, 1)), {"note": "t"})
    path = tmp_path / "h.npz"
    head.save(path)
    back = PolarityHead.load(path)
    assert back.meta["note"] == "t" and back.meta["layout"] == FEATURE_LAYOUT
    assert np.abs(back.proba(x) - head.proba(x)).max() < 1e-5  # stored as float32
    assert back.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()


def test_bad_head_files_name_the_file(tmp_path):
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip")
    with pytest.raises(LanguageError, match="junk.npz"):
        PolarityHead.load(junk)
    other = tmp_path / "other.npz"
    np.savez(other, meta=np.frombuffer(json.dumps({"layout": "x", "members": 0}).encode(),
                                       dtype=np.uint8))
    with pytest.raises(LanguageError, match="layout"):
        PolarityHead.load(other)


def test_feature_row_layout():
    emb = np.arange(384.0) / 384
    words = np.stack([np.zeros(384), np.ones(384)])
    row = feature_row(emb, words, scalar_features(0.5, 1.0, 3.0, 5.0, True, 0.0))
    assert row.shape == (384 * 2 + N_SCALARS,)
    assert np.array_equal(row[:384], emb) and (row[384:768] == 1).all()
    assert row[-N_SCALARS:].tolist() == pytest.approx([0.5, np.tanh(1), np.tanh(1), 2.0, 1.0, 0])
    assert feature_row(emb, np.zeros((0, 384)), np.zeros(N_SCALARS))[384:768].sum() == 0
