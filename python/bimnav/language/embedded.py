"""The embedded backend: offline scoring with all-MiniLM-L6-v2 (numpy), no key, no network.

**Direction** of a prompt, ``danger`` in [-1, 1]:

- *anchor axis* ``A``: the prompt's embedding minus the mean of
  :data:`~bimnav.language.anchors.NEUTRAL_INSTRUCTIONS`, projected on the mean difference of the
  :data:`~bimnav.language.anchors.POLARITY_PAIRS` (dangerous minus safe), scaled so that the
  dangerous anchors project to +1 and the safe ones to -1;
- *cue sum* ``L`` of :mod:`~bimnav.language.polarity` (lexicon, negation, intensifiers);
- ``danger = tanh(1.1·L + 0.3·A·min(1, |L|))`` when the prompt has cues. Without cues, a plain
  task instruction ("Count the tables") gets 0; a statement ("The grinders are unplugged")
  gets a weak nudge from the axis alone, ``0.35·tanh(1.5·A)``, bounded so that it moves a
  coefficient by less than the neutral-prompt bar, and flagged low-confidence: the encoder
  by itself is right on the direction of such statements only about 4 times in 5. A dead zone
  (:data:`DEAD_ZONE`) then maps small values to exactly "no information".

**Evidence** per family: ``e = 0.5 + 0.48·danger·w``. A family named in a clause takes that
clause's cues (``w`` = the match strength); a family not named takes the cues of the clauses
that name no family, with ``w = 0.55 + 0.45·hazard`` when the prompt names no family at all
(a general warning matters most for hazards), or :data:`SPILL` when it names others.

**Priors**: ``hazard`` = logistic of (mean of the top-2 cosines of "a {family}" to
:data:`~bimnav.language.anchors.HAZARD_DESCRIPTIONS`) minus (the same for
:data:`~bimnav.language.anchors.STATIC_DESCRIPTIONS`); ``prior = 0.1 + 0.8·hazard``. The
``context`` argument is recorded but not used: the encoder has no way to condition on it.

**Confidence**: high when cues are strong and the axis agrees with them, low when they
disagree or when only the axis spoke; below 0.5 the evidence is flagged ``low_confidence``.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from typing import Mapping, Sequence

import numpy as np

from . import anchors
from .cache import cached_array
from .encoder import Encoder
from .polarity import Cue, clause_cues, is_instruction, split_clauses
from .protocol import Evidence, clamp
from .targeting import Match, Targeter, humanise, phrases, words

SCORER_VERSION = "scorer-v1"
DEAD_ZONE = 0.2
SPILL = 0.25
_GAIN = 0.48


class Embedded:
    """Offline backend: ``Embedded()`` loads the encoder (tens of ms memory-mapped; the first
    run also checks the weights' sha256 and caches the anchor vectors).

    Example::

        >>> b = Embedded()                                               # doctest: +SKIP
        >>> b.evidence("watch out for the grinders", ["Grinder", "Wall"]).by_family  # doctest: +SKIP
        {'Grinder': 0.93, 'Wall': 0.56}
    """

    name = "embedded"

    def __init__(self, encoder: Encoder | None = None, cache_dir: str | None = None,
                 memo_size: int = 4096) -> None:
        self.encoder = encoder or Encoder.load()
        self._memo: OrderedDict[str, np.ndarray] = OrderedDict()
        self._memo_size = memo_size
        pairs = anchors.POLARITY_PAIRS
        texts = ([a for a, _ in pairs] + [b for _, b in pairs] + anchors.NEUTRAL_INSTRUCTIONS
                 + anchors.HAZARD_DESCRIPTIONS + anchors.STATIC_DESCRIPTIONS)
        key = {"encoder": self.encoder.name, "anchors": anchors.ANCHORS_VERSION, "texts": texts}
        vecs = cached_array("anchors", key, lambda: self.encoder.encode(texts), cache_dir)
        n, k = len(pairs), len(anchors.NEUTRAL_INSTRUCTIONS)
        dang, safe, neutral = vecs[:n], vecs[n:2 * n], vecs[2 * n:2 * n + k]
        self._hazard_vecs = vecs[2 * n + k:2 * n + k + len(anchors.HAZARD_DESCRIPTIONS)]
        self._static_vecs = vecs[2 * n + k + len(anchors.HAZARD_DESCRIPTIONS):]
        self._origin = neutral.mean(0)
        axis = (dang - safe).mean(0)
        self._axis = axis / np.linalg.norm(axis)
        self._pos = float(((dang - self._origin) @ self._axis).mean())
        self._neg = float(-((safe - self._origin) @ self._axis).mean())
        self.targeter = Targeter(self.embed)

    @property
    def fingerprint(self) -> str:
        return f"embedded:{self.encoder.name}:{anchors.ANCHORS_VERSION}:{SCORER_VERSION}"

    def embed(self, texts: Sequence[str]) -> np.ndarray:
        """Embeddings of ``texts``, memoised (phrases and family names recur)."""
        missing = [t for t in dict.fromkeys(texts) if t not in self._memo]
        if missing:
            for t, v in zip(missing, self.encoder.encode(missing)):
                self._memo[t] = v
            while len(self._memo) > self._memo_size:
                self._memo.popitem(last=False)
        return np.array([self._memo[t] for t in texts], dtype=np.float32).reshape(
            len(texts), self.encoder.dim)

    # ---- priors -------------------------------------------------------------------------
    def hazard(self, families: Sequence[str]) -> dict[str, float]:
        """How much each family looks like a hazard rather than static fabric, in (0, 1)."""
        if not families:
            return {}
        v = self.embed([f"a {humanise(f)}" for f in families])

        def top2(m: np.ndarray) -> np.ndarray:
            return np.sort(v @ m.T, axis=1)[:, -2:].mean(1)

        score = top2(self._hazard_vecs) - top2(self._static_vecs)
        return {f: float(1.0 / (1.0 + math.exp(-s / 0.04))) for f, s in zip(families, score)}

    def prior(self, families: Sequence[str], context: str = "") -> dict[str, float]:
        """Prior danger per family: ``0.1 + 0.8·hazard`` (see the module docstring)."""
        return {f: round(0.1 + 0.8 * h, 4) for f, h in self.hazard(list(families)).items()}

    # ---- evidence -----------------------------------------------------------------------
    def axis_score(self, texts: Sequence[str]) -> np.ndarray:
        """Anchor-axis projections, +1 at the dangerous anchors, -1 at the safe ones."""
        r = (self.embed(texts) - self._origin) @ self._axis
        return np.where(r > 0, r / self._pos, r / self._neg)

    @staticmethod
    def direction(cue_sum: float, axis: float, instruction: bool = False) -> float:
        """Combine the cue sum and the axis score into ``danger`` in [-1, 1]."""
        a = float(np.clip(axis, -2.0, 2.0))
        if cue_sum == 0.0:
            return 0.0 if instruction else 0.35 * math.tanh(1.5 * a)
        return math.tanh(1.1 * cue_sum + 0.3 * a * min(1.0, abs(cue_sum)))

    @staticmethod
    def _dead_zone(d: float) -> float:
        return math.copysign(max(0.0, abs(d) - DEAD_ZONE) / (1.0 - DEAD_ZONE), d)

    @staticmethod
    def confidence(cue_sum: float, axis: float, instruction: bool = False) -> float:
        """In [0, 1]: cue strength, and whether the axis agrees (see the module docstring)."""
        if cue_sum == 0.0:
            return 0.7 if instruction else 0.35
        agree = math.copysign(1.0, cue_sum) == math.copysign(1.0, axis) or abs(axis) < 0.2
        return round((0.55 if agree else 0.3) + 0.4 * math.tanh(abs(cue_sum)), 3)

    def evidence(self, prompt: str, families: Sequence[str],
                 current: Mapping[str, float] | None = None,
                 rooms: Sequence[str] = ()) -> Evidence:
        """Evidence per family for one prompt (``current`` is not needed: the embedded scorer
        never restates a prior, so it cannot count one twice)."""
        return self.evidence_batch([prompt], families, current, rooms)[0]

    def evidence_batch(self, prompts: Sequence[str], families: Sequence[str],
                       current: Mapping[str, float] | None = None,
                       rooms: Sequence[str] = ()) -> list[Evidence]:
        """:meth:`evidence` for many prompts, encoding them in one batch."""
        families = list(families)
        # One encoder batch for everything the scoring will look up (then memo hits).
        grams = [g for p in prompts for g in phrases(p)]
        self.embed(list(prompts) + [f"a {g}" for g in grams] + (grams if rooms else [])
                   + [f"a {humanise(f)}" for f in families])
        axes = self.axis_score(list(prompts)) if prompts else np.zeros(0)
        hazard = self.hazard(families)
        return [self._one(p, float(a), families, hazard, list(rooms))
                for p, a in zip(prompts, axes)]

    def _one(self, prompt: str, axis: float, families: list[str], hazard: dict[str, float],
             rooms: list[str]) -> Evidence:
        clauses = [(c, clause_cues(c, ex)) for c, ex in split_clauses(prompt)]
        total = sum(c.weight for _, cues in clauses for c in cues)
        matches = self.targeter.families(prompt, families)
        own = _attribute(matches, clauses)
        general = sum(c.weight for i, (_, cues) in enumerate(clauses)
                      if not any(i in own_i for own_i in own.values()) for c in cues)
        instr = is_instruction(prompt)
        danger = self.direction(total, axis, instr)
        by_family = {}
        for fam in families:
            m = next((x for x in matches if x.name == fam), None)
            if m is not None:
                mine = sum(c.weight for i in own[fam] for c in clauses[i][1])
                d = self.direction(mine + general, axis, instr)
                w = m.strength
            else:
                d = self.direction(general, axis, instr) if matches else danger
                w = SPILL if matches else 0.55 + 0.45 * hazard[fam]
            by_family[fam] = round(clamp(0.5 + _GAIN * self._dead_zone(d) * w, 0.02), 4)
        room_hits = self.targeter.rooms(prompt, rooms)
        notes = [_cue_note(c) for _, cues in clauses for c in cues]
        notes += [f"targets {m.name} via {m.how} '{m.phrase}'" for m in matches + room_hits]
        notes.append(f"axis={axis:+.2f} cues={total:+.2f} danger={danger:+.2f}")
        return Evidence(by_family=by_family, rooms=[m.name for m in room_hits],
                        confidence=self.confidence(total, axis, instr),
                        targets=[m.name for m in matches], danger=round(danger, 4),
                        notes=notes, prompt=prompt, backend=self.fingerprint)


def _attribute(matches: list[Match], clauses: list[tuple[str, list[Cue]]]) -> dict[str, set[int]]:
    """For each matched family, the clauses whose words contain the phrase that named it."""
    out: dict[str, set[int]] = {}
    for m in matches:
        target = words(m.phrase)
        out[m.name] = set()
        for i, (text, _) in enumerate(clauses):
            ws = words(text)
            if any(ws[k:k + len(target)] == target for k in range(len(ws))):
                out[m.name].add(i)
    return out


def _cue_note(c: Cue) -> str:
    extra = f" ({', '.join(c.notes)})" if c.notes else ""
    return f"cue '{c.text}' {c.weight:+.2f}{extra}"
