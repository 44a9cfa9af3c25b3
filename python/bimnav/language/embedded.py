"""The embedded backend: offline scoring with all-MiniLM-L6-v2 (numpy), no key, no network.

**Direction** of a prompt, ``danger`` in [-1, 1], from three signals:

- *cue sum* ``L`` of :mod:`~bimnav.language.polarity`: a danger/safety lexicon with negation,
  prohibitions, intensifiers and hedges;
- *situation evidence* ``u`` of :mod:`~bimnav.language.situational`: the prompt's words
  compared with banks of hazardous situations (OSHA's Focus Four and other common causes),
  their safe mirror states and neutral remarks (:mod:`~bimnav.language.situations`), in units
  of what neutral remarks score (the noise level); it is what carries "A pallet is hanging over the
  path" or "The saws have been packed away", which have no danger *word*;
- *anchor axis* ``A``: the prompt's embedding minus the mean of
  :data:`~bimnav.language.anchors.NEUTRAL_INSTRUCTIONS`, projected on the mean difference of the
  :data:`~bimnav.language.anchors.POLARITY_PAIRS`, scaled to +1/-1 at the anchors.

With cues: ``danger = tanh(1.1·L + CUE_BANK·u + 0.3·A·min(1, |L|))``: the lexicon leads, the
situation evidence can outvote a weak cue. Without cues, a plain task instruction ("Count the
tables", "Note the serial number on the excavator") gets 0 unless its situation evidence
exceeds :data:`INSTRUCTION_BAR` units; a statement gets the bounded
``WEAK_CAP·tanh(BANK_SLOPE·u') + STRONG_GAIN·tanh(max(0, |u'| - STRONG_AT))`` (signed, with
``u' = u + AXIS_MIX·A``): within the range neutral remarks reach, it moves a coefficient by
less than 0.08, because the banks alone are right only about 4 times in 5 on statements they
have not seen; only evidence beyond :data:`STRONG_AT` noise units moves it further. A dead zone
(:data:`DEAD_ZONE`) then maps small values to exactly "no information".

**Scorer-v5, the tuned head** (:mod:`~bimnav.language.tuned`): for a family that the prompt
names, or for all of them when it names none, ``danger`` is the head's ``p_danger - p_safe``
on the text that family takes its evidence from. The head is MiniLM with its top two layers
adapted (low-rank updates learned from a labelled corpus of safety prompts) and the signals
above among its inputs. The rules stay as guards (:meth:`Embedded.combine`): a strong cue
sum (:data:`CUE_FLOOR`) decides the sign and the head may only strengthen it, a weaker cue
("nobody", "off", "careful") does not overrule the head, a plain instruction without cues
stays exactly neutral, and without any cue or strong situation evidence the value is
clipped to :data:`HEAD_WEAK_CAP`. ``Embedded(head=False)`` scores with the rules alone
(scorer-v3); ``Embedded(head=PolarityHead.load(path))`` with scorer-v4's
frozen-feature head (:mod:`~bimnav.language.head`).

**Evidence** per family: ``e = 0.5 + 0.48·danger·w``. A family named in a clause takes that
clause's cues and situation evidence (``w`` = the match strength); a family not named takes
those of the clauses that name no family, with ``w = 0.55 + 0.45·hazard`` when the prompt
names no family at all (a general warning matters most for hazards), or :data:`SPILL` when it
names others.

**Priors**: ``hazard`` = logistic of (mean of the top-2 cosines of "a {family}" to
:data:`~bimnav.language.anchors.HAZARD_DESCRIPTIONS`) minus (the same for
:data:`~bimnav.language.anchors.STATIC_DESCRIPTIONS`); ``prior = 0.1 + 0.8·hazard``. The
``context`` argument is recorded but not used: the encoder has no way to condition on it.

**Confidence**: high when cues are strong and the axis and situation evidence agree with
them, low when they disagree; situation evidence alone gives 0.3-0.6 (beyond one noise unit),
so such scores are flagged ``low_confidence``.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from . import anchors, situations
from .cache import cached_array
from .encoder import Encoder
from .encoder import Words
from .head import PolarityHead, feature_row, scalar_features
from .polarity import Cue, clause_context, clause_cues, clause_spans, is_instruction, split_clauses
from .protocol import Evidence, clamp
from .situational import SituationBank, SituationScore, affirm, word_split
from .targeting import Match, Targeter, humanise, phrases, words
from .tuned import TunedHead

SCORER_VERSION = "scorer-v5"
DEAD_ZONE = 0.2
SPILL = 0.25
#: Texts whose frozen-layer states are memoised for the tuned head (~25 KB each).
_LOWER_MEMO = 256
_GAIN = 0.48
#: Situation evidence alone (noise units u): danger = WEAK_CAP·tanh(BANK_SLOPE·u)
#: + STRONG_GAIN·tanh(u - STRONG_AT) beyond STRONG_AT.
WEAK_CAP = 0.33
BANK_SLOPE = 4.0
STRONG_AT = 2.0
STRONG_GAIN = 0.45
#: Weight of situation evidence (noise units) next to lexicon cues.
CUE_BANK = 0.6
#: Noise units a plain task instruction's situation evidence must exceed to count at all.
INSTRUCTION_BAR = 3.0
#: Weight of the polarity axis (in noise units per axis unit) in uncued statements.
AXIS_MIX = 0.05
#: The head's ``danger`` without any cue and with situation evidence within STRONG_AT noise
#: units is clipped to this: world knowledge alone moves a coefficient by less than 0.1.
HEAD_WEAK_CAP = 0.36
#: ... and such a score's confidence is at most this (flagged low-confidence).
HEAD_WEAK_CONFIDENCE = 0.45
#: A cue sum below this is no cue for the head's clip (see Embedded.weak).
WEAK_CUE = 0.5
#: A cue sum of at least this decides the sign over the head (a learned model must not
#: turn "The environment is incredibly safe" into a warning); the head may only strengthen
#: it.
CUE_FLOOR = 1.0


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
                 memo_size: int = 4096, head: TunedHead | PolarityHead | bool = True
                 ) -> None:
        self.encoder = encoder or Encoder.load()
        #: The learned polarity head: the tuned encoder layers (:mod:`~bimnav.language.tuned`,
        #: the default), a frozen-feature head (:mod:`~bimnav.language.head`), or None for the
        #: scorer-v3 rules alone (``head=False``).
        self.head: TunedHead | PolarityHead | None = (
            TunedHead.load() if head is True
            else head if isinstance(head, (TunedHead, PolarityHead)) else None)
        if isinstance(self.head, TunedHead):
            # keep the frozen layers' output of each prompt: the head starts from it (this
            # sets the attribute on a caller's encoder too; it only adds Words.lower)
            self.encoder.keep_layer = self.head.first
        self._memo: OrderedDict[str, np.ndarray] = OrderedDict()
        self._words: OrderedDict[str, Words] = OrderedDict()
        self._lower: OrderedDict[str, np.ndarray] = OrderedDict()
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
        self.situations = SituationBank(self.encoder, cache_dir)

    @property
    def fingerprint(self) -> str:
        head = ("rules" if self.head is None else
                f"{'tuned' if isinstance(self.head, TunedHead) else 'head'}@"
                f"{self.head.sha256[:12]}")
        return (f"embedded:{self.encoder.name}:{anchors.ANCHORS_VERSION}:"
                f"{situations.BANK_VERSION}:{SCORER_VERSION}:{head}")

    def embed(self, texts: Sequence[str]) -> np.ndarray:
        """Embeddings of ``texts``, memoised (phrases and family names recur)."""
        missing = [t for t in dict.fromkeys(texts) if t not in self._memo]
        if missing:
            for t, v in zip(missing, self.encoder.encode(missing)):
                self._memo[t] = v
        out = np.array([self._memo[t] for t in texts], dtype=np.float32).reshape(
            len(texts), self.encoder.dim)
        # evict only after reading: a batch may need entries older than what it just added
        while len(self._memo) > self._memo_size:
            self._memo.popitem(last=False)
        return out

    def embed_words(self, prompts: Sequence[str]) -> list[Words]:
        """Contextual word vectors of ``prompts`` (memoised; the sentence embeddings of the
        same forward pass go to the :meth:`embed` memo)."""
        missing = [t for t in dict.fromkeys(prompts) if t not in self._words]
        if missing:
            vecs, words = self.encoder.encode_words(missing)
            for t, v, w in zip(missing, vecs, words):
                self._memo[t] = v
                if w.lower is not None:  # kept apart, for the recent texts only
                    self._lower[t], w.lower = w.lower, None
                self._words[t] = w
            for memo, size in ((self._memo, self._memo_size), (self._words, self._memo_size),
                               (self._lower, _LOWER_MEMO)):
                while len(memo) > size:
                    memo.popitem(last=False)
        return [self._words[t] for t in prompts]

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
    def bank_direction(bank: float) -> float:
        """``danger`` from situation evidence alone (``bank`` in noise units), bounded: up to
        :data:`WEAK_CAP` for evidence within what neutral remarks can score, more only
        beyond :data:`STRONG_AT` units (see the module docstring)."""
        u = abs(bank)
        mag = WEAK_CAP * math.tanh(BANK_SLOPE * u) + STRONG_GAIN * math.tanh(
            max(0.0, u - STRONG_AT))
        return math.copysign(mag, bank) if u > 0 else 0.0

    @classmethod
    def direction(cls, cue_sum: float, axis: float, instruction: bool = False,
                  bank: float = 0.0) -> float:
        """Combine the cue sum, the situation evidence (noise units) and the axis score into
        ``danger`` in [-1, 1] (see the module docstring)."""
        a = float(np.clip(axis, -2.0, 2.0))
        if cue_sum == 0.0:
            if instruction and abs(bank) < INSTRUCTION_BAR:
                return 0.0
            return cls.bank_direction(bank + AXIS_MIX * a)
        return math.tanh(1.1 * cue_sum + CUE_BANK * bank + 0.3 * a * min(1.0, abs(cue_sum)))

    @staticmethod
    def _dead_zone(d: float) -> float:
        return math.copysign(max(0.0, abs(d) - DEAD_ZONE) / (1.0 - DEAD_ZONE), d)

    @classmethod
    def confidence(cls, cue_sum: float, axis: float, instruction: bool = False,
                   bank: float = 0.0) -> float:
        """In [0, 1]: how strong the cues and the situation evidence are, and whether they
        and the axis agree (see the module docstring)."""
        if cue_sum == 0.0:
            if instruction and abs(bank) < INSTRUCTION_BAR:
                return 0.7
            if bank == 0.0:
                return 0.7 if instruction else 0.3
            # the situation banks alone: reliable only well beyond the neutral remarks' noise
            return round(0.3 + 0.3 * math.tanh(max(0.0, abs(bank) - 1.0)), 3)
        agree = math.copysign(1.0, cue_sum) == math.copysign(1.0, axis) or abs(axis) < 0.2
        if abs(bank) > 1.0 and math.copysign(1.0, bank) != math.copysign(1.0, cue_sum):
            agree = False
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
        prompts = list(prompts)
        words = self.embed_words(prompts)  # prompts: sentence and word vectors in one pass
        # One encoder batch for everything the scoring will look up (then memo hits).
        grams = [g for p in prompts for g in phrases(p)]
        pieces = [[c for c, _ in split_clauses(p)] for p in prompts]
        multi = [c for cs in pieces if len(cs) > 1 for c in cs]
        multi += [a for cs in pieces for c in cs if (a := affirm(c)).lower() != c.lower()]
        self.embed(multi + [f"a {g}" for g in grams] + (grams if rooms else [])
                   + [f"a {humanise(f)}" for f in families])
        axes = self.axis_score(prompts) if prompts else np.zeros(0)
        hazard = self.hazard(families)
        return [self._one(p, w, float(a), families, hazard, list(rooms))
                for p, w, a in zip(prompts, words, axes)]

    def situation(self, prompt: str, clauses: list[tuple[str, list[Cue]]] | None = None
                  ) -> SituationScore:
        """The situation evidence of ``prompt`` per clause (see
        :mod:`~bimnav.language.situational`)."""
        if clauses is None:
            clauses = [(c, clause_cues(c, ex)) for c, ex in split_clauses(prompt)]
        words = self.embed_words([prompt])[0]
        spans = clause_spans(prompt)
        contexts = [clause_context(c) for c, _ in clauses]
        skip = [{w for cue in cues for w in word_split(cue.text)} for _, cues in clauses]
        texts = [c for c, _ in clauses]
        ce = self.embed(texts) if len(texts) > 1 else None
        aff = {i: affirm(t) for i, t in enumerate(texts)}
        aff = {i: t for i, t in aff.items() if t.lower() != texts[i].lower()}
        vecs = dict(zip(aff, self.embed(list(aff.values())))) if aff else {}
        return self.situations.score(self.embed([prompt])[0], words, spans, contexts, skip, ce,
                                     vecs)

    def analyse(self, prompt: str, families: Sequence[str], axis: float | None = None,
                hazard: dict[str, float] | None = None) -> Analysis:
        """The hand-built signals of ``prompt`` per family (what :meth:`evidence` combines):
        cue sums, situation evidence, the clauses each family takes its evidence from."""
        families = list(families)
        if axis is None:
            axis = float(self.axis_score([prompt])[0])
        if hazard is None:
            hazard = self.hazard(families)
        clauses = [(c, clause_cues(c, ex)) for c, ex in split_clauses(prompt)]
        sit = self.situation(prompt, clauses)
        total = sum(c.weight for _, cues in clauses for c in cues)
        matches = self.targeter.families(prompt, families)
        own = _attribute(matches, clauses)
        named = set().union(*own.values()) if own else set()
        general = sum(c.weight for i, (_, cues) in enumerate(clauses) if i not in named
                      for c in cues)
        general_bank = sum(b for i, b in enumerate(sit.clause_sums) if i not in named)
        instr = is_instruction(prompt)
        per: dict[str, Signals] = {}
        for fam in families:
            m = next((x for x in matches if x.name == fam), None)
            if m is not None:
                mine = own[fam]
                cues = sum(c.weight for i in mine for c in clauses[i][1]) + general
                bank = sum(sit.clause_sums[i] for i in mine) + general_bank
                keep = [i for i in range(len(clauses)) if i in mine or i not in named]
                segment = (prompt if len(keep) == len(clauses)
                           else ", ".join(clauses[i][0] for i in keep))
                per[fam] = Signals(cues, bank, m.strength, segment, "named")
            elif matches:
                per[fam] = Signals(general, general_bank, SPILL, prompt, "spill")
            else:
                per[fam] = Signals(total, sit.total, 0.55 + 0.45 * hazard[fam], prompt,
                                   "general")
        return Analysis(prompt, axis, instr, total, sit.total, clauses, sit, matches, per)

    def gated(self, a: Analysis, fam: str) -> bool:
        """A plain task instruction without cues and without strong situation evidence
        ("Note the serial number on the excavator") carries no information: exactly 0.5."""
        s = a.per_family[fam]
        return a.instruction and s.cues == 0.0 and abs(s.bank) < INSTRUCTION_BAR

    def scalars(self, a: Analysis, fam: str) -> np.ndarray:
        """The six hand-built signals of ``fam`` in the analysed prompt ``a``
        (:func:`~bimnav.language.head.scalar_features`)."""
        s = a.per_family[fam]
        d = self.direction(s.cues, a.axis, a.instruction, s.bank)
        return scalar_features(d, s.cues, s.bank, a.axis, a.instruction,
                               a.situation.sentence_z)

    def features(self, a: Analysis, fam: str) -> np.ndarray:
        """The frozen-feature head's row for ``fam`` in the analysed prompt ``a`` (the same
        function builds its training rows: scripts/train_polarity_head.py)."""
        s = a.per_family[fam]
        wv = self.embed_words([s.segment])[0].vectors
        return feature_row(self.embed([s.segment])[0], wv, self.scalars(a, fam))

    def head_proba(self, a: Analysis, families: Sequence[str]) -> dict[str, np.ndarray]:
        """The head's class probabilities (safe, neutral, danger) per segment that some
        family takes its evidence from (named and general families, not spill-over, not
        gated instructions)."""
        rows: dict[str, str] = {}
        for fam in families:
            s = a.per_family[fam]
            if s.how != "spill" and not self.gated(a, fam) and s.segment not in rows:
                rows[s.segment] = fam
        if not rows or self.head is None:
            return {}
        segs = list(rows)
        if isinstance(self.head, TunedHead):
            sc = np.stack([self.scalars(a, rows[t]) for t in segs])
            lower = ([self._lower.get(t) for t in segs]
                     if self.encoder.keep_layer == self.head.first else None)
            p = self.head.proba(self.encoder, segs, sc, lower)
        else:
            p = self.head.proba(np.stack([self.features(a, rows[t]) for t in segs]))
        return dict(zip(segs, p))

    def _head_directions(self, a: Analysis, families: list[str]
                         ) -> tuple[dict[str, float], dict[str, np.ndarray]]:
        """``danger`` per family from the head (named and general families; a family the
        prompt does not name while naming others keeps the rules' spill-over), and the head's
        class probabilities per segment."""
        out: dict[str, float] = {}
        if self.head is None:
            return out, {}
        probs = self.head_proba(a, families)
        for fam in families:
            s = a.per_family[fam]
            if s.how == "spill":
                continue
            if self.gated(a, fam):
                out[fam] = 0.0
                continue
            p = probs[s.segment]
            out[fam] = self.combine(float(p[2] - p[0]), s.cues, a.axis, a.instruction, s.bank)
        return out, probs

    @classmethod
    def combine(cls, head: float, cues: float, axis: float, instruction: bool,
                bank: float) -> float:
        """The head's ``danger`` with the rules' guards. A strong cue sum (at least
        :data:`CUE_FLOOR`: an explicit "dangerous", "safe" or "hazard", two weaker cue
        words, or an intensified one) decides the sign: the head may make it stronger, not
        weaker or opposite. Without a cue (:meth:`weak`) or strong situation evidence the
        head is clipped to :data:`HEAD_WEAK_CAP`. Otherwise the head decides: it sees the cue
        sum among its inputs and reads the sentence, so a weaker cue read the wrong way
        ("Nobody has fenced off the shaft": "nobody" reassures a lexicon, -0.8) does not
        overrule it."""
        rules = cls.direction(cues, axis, instruction, bank)
        if abs(cues) >= CUE_FLOOR:
            return math.copysign(max(abs(rules), abs(head)), rules) if rules * head > 0 \
                else rules
        if cls.weak(cues, bank):
            return max(-HEAD_WEAK_CAP, min(HEAD_WEAK_CAP, head))
        return head

    @staticmethod
    def weak(cues: float, bank: float) -> bool:
        """No cue word worth the name (|cue sum| < :data:`WEAK_CUE`: a hedge, "closed") and
        situation evidence within :data:`STRONG_AT` noise units: the head's reading is world
        knowledge alone, and is clipped to :data:`HEAD_WEAK_CAP`."""
        return abs(cues) < WEAK_CUE and abs(bank) <= STRONG_AT

    def _one(self, prompt: str, words: Words, axis: float, families: list[str],
             hazard: dict[str, float], rooms: list[str]) -> Evidence:
        a = self.analyse(prompt, families, axis, hazard)
        rules = self.direction(a.cues, axis, a.instruction, a.bank)
        learned, probs = self._head_directions(a, families)
        by_family = {}
        for fam in families:
            s = a.per_family[fam]
            d = learned.get(fam)
            if d is None:
                d = self.direction(s.cues, axis, a.instruction, s.bank)
            by_family[fam] = round(clamp(0.5 + _GAIN * self._dead_zone(d) * s.weight, 0.02), 4)
        room_hits = self.targeter.rooms(prompt, rooms)
        sit = a.situation
        notes = [_cue_note(c) for _, cues in a.clauses for c in cues]
        notes += [f"situation '{v.word}' ~ '{v.match}' {v.weight:+.2f}"
                  + (" (negated)" if v.negated else "") for v in sit.votes]
        notes += [f"targets {m.name} via {m.how} '{m.phrase}'" for m in a.matches + room_hits]
        notes.append(f"nearest hazard: {sit.nearest_hazard!r} / safe: {sit.nearest_safe!r}")
        for seg, p in probs.items():
            notes.append(f"head on {seg!r}: safe {p[0]:.2f} neutral {p[1]:.2f} "
                         f"danger {p[2]:.2f}")
        danger, confidence = rules, self.confidence(a.cues, axis, a.instruction, a.bank)
        if prompt in probs:
            p = probs[prompt]
            danger = self.combine(float(p[2] - p[0]), a.cues, axis, a.instruction, a.bank)
            confidence = round(float(p.max()), 3)
            if self.weak(a.cues, a.bank):
                confidence = min(confidence, HEAD_WEAK_CONFIDENCE)
        elif probs:  # every family takes a part of the prompt: the least sure part decides
            confidence = round(float(min(p.max() for p in probs.values())), 3)
        notes.append(f"axis={axis:+.2f} cues={a.cues:+.2f} situation={a.bank:+.2f} "
                     f"sentence_z={sit.sentence_z:+.2f} rules={rules:+.2f} danger={danger:+.2f}")
        return Evidence(by_family=by_family, rooms=[m.name for m in room_hits],
                        confidence=confidence, targets=[m.name for m in a.matches],
                        danger=round(danger, 4), notes=notes, prompt=prompt,
                        backend=self.fingerprint)


@dataclass
class Signals:
    """One family's share of a prompt: cue sum, situation evidence (noise units), the weight
    of the prompt for it, the text it takes its evidence from, and how (named / spill /
    general)."""

    cues: float
    bank: float
    weight: float
    segment: str
    how: str


@dataclass
class Analysis:
    """What :meth:`Embedded.analyse` finds in a prompt."""

    prompt: str
    axis: float
    instruction: bool
    cues: float
    bank: float
    clauses: list
    situation: SituationScore
    matches: list
    per_family: dict[str, Signals]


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
