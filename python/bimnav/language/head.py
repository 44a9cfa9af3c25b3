"""The frozen-feature polarity head (scorer-v4's; since scorer-v5 a baseline, not shipped).

Scorer-v5 adapts the encoder's top layers instead (:mod:`~bimnav.language.tuned`): on the
blind sets it is right 4-8 points more often than this head, whose inputs cannot represent
"Nobody has fenced off the shaft" differently from "Nobody is on the floor". This module
keeps the classifier, its training routine and the feature layout, so that the baseline can
be rebuilt (``scripts/train_polarity_head.py``, written to ``build/polarity_head.npz``) and
loaded with ``PolarityHead.load(path)`` into ``Embedded(head=...)``. The shared helpers
(:func:`scalar_features`, :func:`softmax`) are used by both heads.

The hand-built signals of :mod:`~bimnav.language.embedded` (cue lexicon, situation banks,
anchor axis) are right on the prompts they were tuned on and wrong, confidently, on many
that nobody foresaw: "No one's watching the load" reads as reassurance to a lexicon, "The
smoke was just from the toaster" as a fire. The head learns, from a labelled corpus of
safety prompts, when to trust those signals and what the sentence itself says. It is a
small classifier over:

- the sentence embedding of the text a family takes its evidence from (384 numbers),
- the element-wise maximum of its contextual word vectors (384: keeps a single telling word,
  "unshored", "isolated", from being averaged away),
- six hand-built signals: the scorer-v3 direction, tanh of the cue sum, tanh of the
  situation evidence / 3, the anchor-axis score (clipped to ±2), the instruction flag and
  tanh of the sentence-level situation z / 3,

into three classes: safer, no information, more dangerous. ``danger = p_danger - p_safe``.
The model is an ensemble of one-hidden-layer networks (tanh, standardised inputs, L2,
L-BFGS), mean of their probabilities; with ``hidden = 0`` it is a softmax regression.

A head file holds the weights and the training record (corpus files and their sha256,
counts, hyper-parameters, cross-validated accuracy).
"""

from __future__ import annotations

import hashlib
import io
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._errors import LanguageError

#: Layout of a feature row; part of the shipped file, checked on load.
FEATURE_LAYOUT = "segment-embedding:384|word-max:384|scalars:6"
N_SCALARS = 6
CLASSES = ("safe", "neutral", "danger")


def scalar_features(direction: float, cues: float, bank: float, axis: float,
                    instruction: bool, sentence_z: float) -> np.ndarray:
    """The six hand-built signals of a feature row (see the module docstring)."""
    return np.array([direction, np.tanh(cues), np.tanh(bank / 3.0),
                     float(np.clip(axis, -2.0, 2.0)), float(instruction),
                     np.tanh(sentence_z / 3.0)], dtype=np.float64)


def feature_row(embedding: np.ndarray, word_vectors: np.ndarray,
                scalars: np.ndarray) -> np.ndarray:
    """One feature row: sentence embedding, max over word vectors, scalars."""
    emb = np.asarray(embedding, dtype=np.float64).ravel()
    wv = np.asarray(word_vectors, dtype=np.float64)
    mx = wv.max(0) if wv.size else np.zeros_like(emb)
    return np.concatenate([emb, mx, np.asarray(scalars, dtype=np.float64)])


@dataclass
class Member:
    """One network of the ensemble (``w1`` empty for a softmax regression)."""

    mu: np.ndarray
    sd: np.ndarray
    w1: np.ndarray
    b1: np.ndarray
    w2: np.ndarray
    b2: np.ndarray

    def logits(self, x: np.ndarray) -> np.ndarray:
        z = (x - self.mu) / self.sd
        if self.w1.size:
            z = np.tanh(z @ self.w1 + self.b1)
        return z @ self.w2 + self.b2


def softmax(z: np.ndarray) -> np.ndarray:
    z = z - z.max(axis=-1, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=-1, keepdims=True)


@dataclass
class PolarityHead:
    """The ensemble and its training record (``meta``)."""

    members: list[Member]
    meta: dict[str, Any] = field(default_factory=dict)
    sha256: str = ""

    def proba(self, x: np.ndarray) -> np.ndarray:
        """Class probabilities ``(n, 3)`` in the order of :data:`CLASSES`."""
        x = np.atleast_2d(np.asarray(x, dtype=np.float64))
        return np.mean([softmax(m.logits(x)) for m in self.members], axis=0)

    def danger(self, x: np.ndarray) -> np.ndarray:
        """``p_danger - p_safe`` per row, in [-1, 1]."""
        p = self.proba(x)
        return p[:, 2] - p[:, 0]

    # ---- persistence --------------------------------------------------------------------
    def save(self, path: str | Path) -> None:
        arrays: dict[str, np.ndarray] = {}
        for i, m in enumerate(self.members):
            for k in ("mu", "sd", "w1", "b1", "w2", "b2"):
                arrays[f"m{i}_{k}"] = getattr(m, k).astype(np.float32)
        meta = dict(self.meta, layout=FEATURE_LAYOUT, members=len(self.members))
        arrays["meta"] = np.frombuffer(json.dumps(meta, sort_keys=True).encode(), dtype=np.uint8)
        with open(path, "wb") as fh:
            np.savez_compressed(fh, **arrays)

    @classmethod
    def load(cls, path: str | Path) -> "PolarityHead":
        """The head at ``path`` (:class:`LanguageError` naming the file if it is not one)."""
        where = str(path)
        try:
            raw = Path(path).read_bytes()
        except OSError as exc:
            raise LanguageError(f"{where}: cannot read the polarity head ({exc}); build it "
                                "with scripts/train_polarity_head.py") from exc
        try:
            with np.load(io.BytesIO(raw)) as z:
                meta = json.loads(bytes(z["meta"]).decode())
                if meta.get("layout") != FEATURE_LAYOUT:
                    raise LanguageError(
                        f"{where}: polarity head layout {meta.get('layout')!r}, this bimnav "
                        f"needs {FEATURE_LAYOUT!r}; rebuild it with "
                        "scripts/train_polarity_head.py")
                members = [Member(*(z[f"m{i}_{k}"].astype(np.float64)
                                    for k in ("mu", "sd", "w1", "b1", "w2", "b2")))
                           for i in range(int(meta["members"]))]
        except (OSError, KeyError, ValueError) as exc:
            raise LanguageError(f"{where}: not a polarity head file ({exc}); reinstall "
                                "bimnav or rebuild it with scripts/train_polarity_head.py"
                                ) from exc
        return cls(members, meta, hashlib.sha256(raw).hexdigest())


# ---- training (used by scripts/train_polarity_head.py and the tests) ----------------------
def fit(x: np.ndarray, y: np.ndarray, hidden: int = 64, l2: float = 1e-3,
        seeds: Sequence[int] = (0, 1, 2), max_iter: int = 400,
        class_weight: Sequence[float] = (1.0, 1.0, 1.0)) -> list[Member]:
    """Train the ensemble on rows ``x`` and labels ``y`` (0 safe, 1 neutral, 2 danger),
    minimising the class-weighted cross-entropy plus ``l2`` times the squared weights.

    Deterministic for given seeds. Needs scipy (the ``bench``/``test`` extras)."""
    from scipy.optimize import minimize

    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.int64)
    n, k = x.shape
    c = len(CLASSES)
    mu, sd = x.mean(0), x.std(0) + 1e-3
    xn = (x - mu) / sd
    onehot = np.eye(c)[y]
    sw = np.asarray(class_weight, dtype=np.float64)[y]
    sw = sw / sw.mean()
    members = []
    for seed in seeds:
        rng = np.random.default_rng(seed)
        h = hidden
        shapes = [(k, h), (h,), (h if h else k, c), (c,)]
        sizes = [int(np.prod(s)) for s in shapes]
        w0 = np.concatenate([rng.normal(0, 1 / np.sqrt(k), sizes[0]), np.zeros(sizes[1]),
                             rng.normal(0, 1 / np.sqrt(max(h, 1)), sizes[2]) if h
                             else np.zeros(sizes[2]), np.zeros(sizes[3])])

        def unpack(w: np.ndarray) -> list[np.ndarray]:
            out, o = [], 0
            for s, z in zip(shapes, sizes):
                out.append(w[o:o + z].reshape(s))
                o += z
            return out

        def loss(w: np.ndarray) -> tuple[float, np.ndarray]:
            w1, b1, w2, b2 = unpack(w)
            hid = np.tanh(xn @ w1 + b1) if h else xn
            p = softmax(hid @ w2 + b2)
            val = -(sw * np.log((p * onehot).sum(1) + 1e-12)).mean() + l2 * (
                (w1 ** 2).sum() + (w2 ** 2).sum())
            g = sw[:, None] * (p - onehot) / n
            gw2 = hid.T @ g + 2 * l2 * w2
            gb2 = g.sum(0)
            if h:
                gh = (g @ w2.T) * (1 - hid ** 2)
                gw1, gb1 = xn.T @ gh + 2 * l2 * w1, gh.sum(0)
            else:
                gw1, gb1 = np.zeros_like(w1), np.zeros_like(b1)
            return float(val), np.concatenate([gw1.ravel(), gb1, gw2.ravel(), gb2])

        res = minimize(loss, w0, jac=True, method="L-BFGS-B", options={"maxiter": max_iter})
        w1, b1, w2, b2 = unpack(res.x)
        members.append(Member(mu, sd, w1, b1, w2, b2))
        if not h:
            break  # a softmax regression is convex: one member is enough
    return members
