"""The tuned polarity head of the embedded scorer (scorer-v5): MiniLM's top layers adapted.

A classifier over frozen sentence features (:mod:`~bimnav.language.head`) cannot learn what
"nobody has fenced off the shaft" means when the mean of its word vectors looks like
"nobody is on the floor": the composition happens in the encoder's attention. This head
adapts the encoder itself, cheaply:

- layers ``0 .. first-1`` of all-MiniLM-L6-v2 run unchanged (the installed, hash-checked
  weights);
- layers ``first .. 5`` run with low-rank updates (LoRA, Hu et al. 2021):
  ``W' = W + (alpha/r)·B·A`` on the query, key, value, attention-output and both
  feed-forward matrices, with their biases and LayerNorms re-learned;
- the masked mean and the masked max of the last states, next to the six hand-built signals
  of :func:`~bimnav.language.head.scalar_features` (standardised), go through one tanh layer
  into three classes: safer, no information, more dangerous. ``danger = p_danger - p_safe``;
- a few such models, trained from different seeds, are averaged (their probabilities): one
  model alone has idiosyncratic confident errors that the others do not share.

Only the updates ship (``bimnav/data/polarity_tuned.npz``, float32, with the training record:
corpus files and their sha256, hyper-parameters, cross-validated figures); they are merged
into copies of the top layers' matrices at load. ``scripts/train_polarity_tuned.py``
rebuilds the file (JAX, a training-only dependency); the forward pass here is numpy, like
the encoder's, and a test checks the two agree.
"""

from __future__ import annotations

import hashlib
import io
import json
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from .._errors import LanguageError
from .encoder import Encoder, attention_bias, layer
from .head import Member as HeadMember
from .head import softmax

TUNED_FILE = "polarity_tuned.npz"
#: Layout of the shipped file; checked on load.
LAYOUT = "minilm-lora|mean+max|scalars:6|tanh|3|ensemble"
#: The matrices of a layer that take a low-rank update.
LORA_TARGETS = ("attention.self.query", "attention.self.key", "attention.self.value",
                "attention.output.dense", "intermediate.dense", "output.dense")
#: Per-layer vectors that are re-learned whole.
FULL_TARGETS = tuple(f"{t}.bias" for t in LORA_TARGETS) + (
    "attention.output.LayerNorm.weight", "attention.output.LayerNorm.bias",
    "output.LayerNorm.weight", "output.LayerNorm.bias")
N_LAYERS = 6
_CLASSIFIER = ("mu", "sd", "w1", "b1", "w2", "b2")


def pooled(x: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Masked mean and masked max of states ``(n, L, d)``: ``(n, 2d)``."""
    m = mask[..., None].astype(x.dtype)
    mean = (x * m).sum(1) / np.maximum(m.sum(1), 1.0)
    mx = np.where(m > 0, x, -np.inf).max(1)
    return np.concatenate([mean, mx], axis=1)


@dataclass
class Member:
    """One adapted model: low-rank updates, re-learned vectors and its classifier."""

    #: Low-rank factors ``{f"{layer}.{target}": (A (r, in), B (out, r))}``, already scaled.
    lora: dict[str, tuple[np.ndarray, np.ndarray]]
    #: Re-learned vectors ``{f"{layer}.{name}": v}`` (biases, LayerNorms).
    full: dict[str, np.ndarray]
    #: The tanh classifier over ``[pooled states (768), signals (6)]``; its standardisation
    #: leaves the pooled part as it is (mean 0, scale 1).
    classifier: HeadMember
    _merged: dict[int, dict[str, np.ndarray]] = field(default_factory=dict, repr=False)

    def merged(self, base: Mapping[str, np.ndarray], first: int
               ) -> dict[int, dict[str, np.ndarray]]:
        """The adapted layers' weights, ``{layer: {name: array}}`` in the encoder's naming
        (computed once per member)."""
        if not self._merged:
            for i in range(first, N_LAYERS):
                p = f"encoder.layer.{i}."
                w: dict[str, np.ndarray] = {}
                for t in LORA_TARGETS:
                    a, b = self.lora[f"{i}.{t}"]
                    w[p + t + ".weight"] = (np.asarray(base[p + t + ".weight"], np.float32)
                                            + (b @ a).astype(np.float32))
                for name in FULL_TARGETS:
                    w[p + name] = self.full[f"{i}.{name}"].astype(np.float32)
                self._merged[i] = w
        return self._merged


@dataclass
class TunedHead:
    """An ensemble of adapted models (mean of their probabilities) and its training record
    (``meta``)."""

    first: int
    members: list[Member]
    meta: dict[str, Any] = field(default_factory=dict)
    sha256: str = ""

    # ---- forward ------------------------------------------------------------------------
    def lower_states(self, encoder: Encoder, segments: Sequence[str],
                     lower: Sequence[np.ndarray | None] | None = None
                     ) -> tuple[np.ndarray, np.ndarray]:
        """The frozen layers' output for ``segments`` and its mask: from ``lower`` (each
        segment's ``Words.lower``, from an encoder whose ``keep_layer`` is :attr:`first`)
        when it has them all, else computed."""
        if lower is not None and len(lower) == len(segments) and all(
                v is not None for v in lower):
            rows = [np.asarray(v, np.float32) for v in lower if v is not None]
            n, L = len(rows), max(len(v) for v in rows)
            x = np.zeros((n, L, rows[0].shape[1]), np.float32)
            mask = np.zeros((n, L), np.int64)
            for j, v in enumerate(rows):
                x[j, :len(v)] = v
                mask[j, :len(v)] = 1
            return x, mask
        return encoder.states(segments, upto=self.first)

    def member_features(self, member: Member, encoder: Encoder, x: np.ndarray,
                        mask: np.ndarray) -> np.ndarray:
        """Pooled states ``(n, 768)`` after ``member``'s adapted layers."""
        merged = member.merged(encoder.w, self.first)
        bias = attention_bias(mask)
        for i in range(self.first, N_LAYERS):
            x = layer(x, bias, merged[i], f"encoder.layer.{i}.")
        return pooled(x, mask).astype(np.float64)

    def features(self, encoder: Encoder, segments: Sequence[str],
                 lower: Sequence[np.ndarray | None] | None = None, member: int = 0
                 ) -> np.ndarray:
        """Pooled adapted states of ``segments`` for one member, ``(n, 768)`` float64."""
        x, mask = self.lower_states(encoder, segments, lower)
        return self.member_features(self.members[member], encoder, x, mask)

    def proba(self, encoder: Encoder, segments: Sequence[str], scalars: np.ndarray,
              lower: Sequence[np.ndarray | None] | None = None) -> np.ndarray:
        """Class probabilities ``(n, 3)`` (safe, neutral, danger) of each segment with its
        hand-built signals ``scalars`` ``(n, 6)``: the members' mean (``lower``: see
        :meth:`lower_states`)."""
        if not len(segments):
            return np.zeros((0, 3))
        sc = np.asarray(scalars, dtype=np.float64)
        x, mask = self.lower_states(encoder, segments, lower)
        return np.mean([softmax(m.classifier.logits(np.concatenate(
            [self.member_features(m, encoder, x, mask), np.atleast_2d(sc)], 1)))
            for m in self.members], axis=0)

    # ---- persistence --------------------------------------------------------------------
    def save(self, path: str | Path) -> None:
        arrays: dict[str, np.ndarray] = {}
        for j, m in enumerate(self.members):
            for k, (a, b) in m.lora.items():
                arrays[f"m{j}/lora_a:{k}"] = a.astype(np.float32)
                arrays[f"m{j}/lora_b:{k}"] = b.astype(np.float32)
            for k, v in m.full.items():
                arrays[f"m{j}/full:{k}"] = v.astype(np.float32)
            for k in _CLASSIFIER:
                arrays[f"m{j}/{k}"] = getattr(m.classifier, k).astype(np.float32)
        meta = dict(self.meta, layout=LAYOUT, first=self.first, members=len(self.members))
        arrays["meta"] = np.frombuffer(json.dumps(meta, sort_keys=True).encode(), dtype=np.uint8)
        with open(path, "wb") as fh:
            np.savez_compressed(fh, **arrays)

    @classmethod
    def load(cls, path: str | Path | None = None) -> "TunedHead":
        """The shipped head (or the one at ``path``); :class:`LanguageError` naming the file
        if it is not one."""
        if path is None:
            ref = resources.files("bimnav") / "data" / TUNED_FILE
            where = str(ref)
            try:
                raw = ref.read_bytes()
            except OSError as exc:
                raise LanguageError(f"{where}: missing ({exc}); reinstall bimnav") from exc
        else:
            where = str(path)
            try:
                raw = Path(path).read_bytes()
            except OSError as exc:
                raise LanguageError(f"{where}: cannot read the tuned head ({exc})") from exc
        try:
            with np.load(io.BytesIO(raw)) as z:
                meta = json.loads(bytes(z["meta"]).decode())
                if meta.get("layout") != LAYOUT:
                    raise LanguageError(
                        f"{where}: tuned head layout {meta.get('layout')!r}, this bimnav needs "
                        f"{LAYOUT!r}; rebuild it with scripts/train_polarity_tuned.py")
                first = int(meta["first"])
                members = []
                for j in range(int(meta["members"])):
                    pre = f"m{j}/"
                    lora = {k[len(pre) + 7:]: (z[k].astype(np.float32),
                                               z[pre + "lora_b:" + k[len(pre) + 7:]]
                                               .astype(np.float32))
                            for k in z.files if k.startswith(pre + "lora_a:")}
                    full = {k[len(pre) + 5:]: z[k].astype(np.float32)
                            for k in z.files if k.startswith(pre + "full:")}
                    clf = HeadMember(*(z[pre + k].astype(np.float64) for k in _CLASSIFIER))
                    missing = [f"m{j} {i}.{t}" for i in range(first, N_LAYERS)
                               for t in LORA_TARGETS if f"{i}.{t}" not in lora]
                    missing += [f"m{j} {i}.{t}" for i in range(first, N_LAYERS)
                                for t in FULL_TARGETS if f"{i}.{t}" not in full]
                    if missing:
                        raise LanguageError(f"{where}: tuned head lacks {missing[:3]}; rebuild "
                                            "it with scripts/train_polarity_tuned.py")
                    if not clf.mu.shape == clf.sd.shape == (clf.w1.shape[0],):
                        raise LanguageError(f"{where}: member {j}'s classifier has "
                                            f"{clf.mu.shape} scales for {clf.w1.shape[0]} "
                                            "inputs; rebuild it with "
                                            "scripts/train_polarity_tuned.py")
                    members.append(Member(lora, full, clf))
        except (OSError, KeyError, ValueError, EOFError) as exc:
            raise LanguageError(f"{where}: not a tuned polarity head ({exc}); reinstall "
                                "bimnav or rebuild it with scripts/train_polarity_tuned.py"
                                ) from exc
        if not members:
            raise LanguageError(f"{where}: tuned head has no members")
        return cls(first, members, meta, hashlib.sha256(raw).hexdigest())
