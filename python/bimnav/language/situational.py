"""Situation scoring: how much a prompt's words sound like a hazard, or like its absence.

The banks of :mod:`~bimnav.language.situations` hold hazardous situations, each paired with
the same subject in a safe state, and neutral remarks. A prompt is compared with them **word
by word**, using the encoder's contextual word vectors (one forward pass gives the sentence
embedding and these):

- each content word of the prompt finds its nearest word in the hazard bank (cosine ``h``),
  in the safe bank (``s``) and in the neutral bank (``n``);
- it votes ``h - s`` when it sits nearer the hazard or safe bank than any neutral word does
  by :data:`GATE` (``max(h, s) - n >= GATE``), else nothing: a word that ordinary remarks use
  just as well ("metres", "yellow", "delivered") says nothing about danger;
- because each hazard is paired with a safe state of the same subject, topic words
  ("forklift", "trench", "grinder") match both banks about equally and cancel; what is left
  is the state: "faulty", "dark", "dangling", "hoisted" against "unplugged", "locked",
  "dismantled";
- a vote inside the scope of a negation ("hasn't been fenced", "nobody is welding",
  "nothing is moving": the next :data:`NEG_SCOPE` words) is flipped, as the lexicon does,
  except in a prohibition ("don't go near the trench"), and hedged clauses are scaled;
- words the cue lexicon already scored are skipped, so nothing counts twice.

The votes are summed per clause. The sum is then put in units of what neutral remarks score:
:class:`SituationBank` scores every neutral remark against the banks (leaving that remark's
own words out) and takes the 95th percentile of the absolute sums as the **noise level**; the
scorer treats sums below it as no information and measures the rest in multiples of it.

A sentence-level view is kept for the notes and the confidence: the nearest hazard and safe
situations of the whole prompt (mean of the top-3 cosines, hazard minus safe), z-scored
against the same statistic for the neutral remarks.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from . import situations
from .cache import cached_array
from .encoder import Words

#: Minimum lead of a word's best hazard/safe match over its best neutral match, to vote.
GATE = 0.05
#: ... and a word's vote grows from nothing to full over a further SOFT of lead.
SOFT = 0.1
#: Words after a negator whose votes flip.
NEG_SCOPE = 5
#: Percentile of the neutral remarks' |sum| taken as the noise level.
NOISE_PERCENTILE = 95.0
_TOPK = 3
#: Weight of the sentence-level z in a clause's situation evidence (noise units per z).
SENTENCE_WEIGHT = 0.2

NEGATION_WORDS = {"no", "not", "never", "nothing", "nobody", "none", "without", "cannot",
                  "neither", "nor", "nowhere"}
STOPWORDS = set("""a an the is are be to of in on at for with and or by from this that these
those there here it its was were has have had been being am i you he she they we his her their
our my your me him them us all just right so very some any each every one two as if then than
into onto over under up down out off about again also too only own same such can could will
would shall should may might must do does did doing get got yet still already now today
isn aren wasn weren hasn haven hadn don doesn didn won wouldn couldn shouldn mustn re ll ve
""".split())


@dataclass
class WordVote:
    """One word's vote: ``weight`` > 0 sounds hazardous, < 0 safe; ``match`` is the bank word."""

    word: str
    weight: float
    match: str
    clause: int
    negated: bool = False


@dataclass
class SituationScore:
    """A prompt's situation evidence: per-clause vote sums, in noise units (see module doc)."""

    clause_sums: list[float]
    votes: list[WordVote] = field(default_factory=list)
    sentence_z: float = 0.0
    nearest_hazard: str = ""
    nearest_safe: str = ""

    @property
    def total(self) -> float:
        return float(sum(self.clause_sums))


def _content(word: str) -> bool:
    return word.isalpha() and word not in STOPWORDS and len(word) > 1


class SituationBank:
    """The situation banks, encoded once (and cached on disk keyed by weights and version)."""

    def __init__(self, encoder: Any, cache_dir: str | None = None) -> None:
        hazard, safe = situations.hazard_texts(), situations.safe_texts()
        neutral = list(situations.NEUTRAL_REMARKS)
        self.hazard_texts, self.safe_texts = hazard, safe
        texts = hazard + safe + neutral
        key = {"encoder": encoder.name, "bank": situations.BANK_VERSION, "texts": texts}

        def compute() -> np.ndarray:
            sent, words = encoder.encode_words(texts)
            return np.concatenate([sent] + [w.vectors for w in words])

        arr = cached_array("situations", key, compute, cache_dir)
        n_h, n_s, n_n = len(hazard), len(safe), len(neutral)
        sent = arr[:len(texts)]
        self._sent_h, self._sent_s = sent[:n_h], sent[n_h:n_h + n_s]
        sent_n = sent[n_h + n_s:]
        word_lists = encoder.word_texts(texts)
        owner = np.repeat(np.arange(len(texts)), [len(w) for w in word_lists])
        flat = [w for ws in word_lists for w in ws]
        wvec = arr[len(texts):]
        keep = np.array([_content(w) for w in flat], dtype=bool)
        side = np.where(owner < n_h, 0, np.where(owner < n_h + n_s, 1, 2))
        self._words = {k: [flat[i] for i in np.flatnonzero(keep & (side == k))] for k in range(3)}
        self._vecs = {k: wvec[keep & (side == k)] for k in range(3)}
        self._neutral_owner = owner[keep & (side == 2)] - (n_h + n_s)
        self._noise = 1.0
        self._sent_mu, self._sent_sd = 0.0, 1.0
        # Calibration on the neutral remarks, each scored without its own words.
        _, nwords = _words_from(sent_n, self._vecs[2], self._neutral_owner, word_lists[n_h + n_s:])
        sums = [abs(self._votes_total(w, exclude=j)) for j, w in enumerate(nwords)]
        self._noise = max(float(np.percentile(sums, NOISE_PERCENTILE)), 1e-3)
        raw = self._sentence_raw(sent_n)
        self._sent_mu, self._sent_sd = float(raw.mean()), max(float(raw.std()), 1e-6)

    @property
    def noise(self) -> float:
        """The neutral remarks' 95th-percentile |vote sum|: one unit of situation evidence."""
        return self._noise

    def _sentence_raw(self, emb: np.ndarray) -> np.ndarray:
        def top(m: np.ndarray) -> np.ndarray:
            return np.sort(emb @ m.T, axis=1)[:, -_TOPK:].mean(1)

        return top(self._sent_h) - top(self._sent_s)

    def _vote(self, vec: np.ndarray, exclude: int | None = None) -> tuple[float, str]:
        sh, ss, sn = vec @ self._vecs[0].T, vec @ self._vecs[1].T, vec @ self._vecs[2].T
        if exclude is not None:
            sn = np.where(self._neutral_owner == exclude, -1.0, sn)
        ih, is_ = int(sh.argmax()), int(ss.argmax())
        h, s, n = float(sh[ih]), float(ss[is_]), float(sn.max()) if len(sn) else -1.0
        lead = max(h, s) - n - GATE
        if lead <= 0.0:
            return 0.0, ""
        return (h - s) * min(1.0, lead / SOFT), (self._words[0][ih] if h >= s
                                                 else self._words[1][is_])

    def _votes_total(self, words: Words, exclude: int | None = None) -> float:
        return sum(v.weight for v in self._word_votes(words, [(0, 10 ** 9, False)],
                                                      [(False, 1.0)], set(), exclude))

    def _word_votes(self, words: Words, spans: Sequence[tuple[int, int, bool]],
                    contexts: Sequence[tuple[bool, float]], skip: set[str],
                    exclude: int | None = None) -> list[WordVote]:
        votes: list[WordVote] = []
        neg_until, neg_clause = -1, -1
        for i, (w, (lo, _)) in enumerate(zip(words.text, words.spans)):
            c = next((k for k, (a, b, _) in enumerate(spans) if a <= lo < b), None)
            if c is None:
                continue
            if c != neg_clause:
                neg_until = -1
            neg = w in NEGATION_WORDS or (w == "t" and i > 0 and words.text[i - 1] == "'")
            if neg:
                neg_until, neg_clause = i + NEG_SCOPE, c
                continue
            if not _content(w) or w in skip:
                continue
            weight, match = self._vote(words.vectors[i], exclude)
            if weight == 0.0:
                continue
            prohibition, hedge = contexts[c]
            flipped = i <= neg_until and not prohibition
            weight = (-weight if flipped else weight) * hedge
            votes.append(WordVote(w, weight, match, c, flipped))
        return votes

    @staticmethod
    def _negated_clauses(words: Words, spans: Sequence[tuple[int, int, bool]]) -> set[int]:
        out: set[int] = set()
        for i, (w, (lo, _)) in enumerate(zip(words.text, words.spans)):
            if w in NEGATION_WORDS or (w == "t" and i > 0 and words.text[i - 1] == "'"):
                out.update(k for k, (a, b, _) in enumerate(spans) if a <= lo < b)
        return out

    def sentence_z(self, embeddings: np.ndarray) -> np.ndarray:
        """Sentence-level view, z-scored against the neutral remarks: > 0 nearer hazards."""
        return (self._sentence_raw(embeddings) - self._sent_mu) / self._sent_sd

    def score(self, embedding: np.ndarray, words: Words,
              spans: Sequence[tuple[int, int, bool]], contexts: Sequence[tuple[bool, float]],
              skip: Sequence[set[str]] | None = None,
              clause_embeddings: np.ndarray | None = None,
              affirmed: dict[int, np.ndarray] | None = None) -> SituationScore:
        """Score one prompt: its sentence ``embedding``, its :class:`Words`, its clause
        ``spans`` and ``(prohibition, hedge)`` per clause; ``skip[c]`` = words of clause c that
        the lexicon already scored; ``clause_embeddings`` (one row per clause) for the
        sentence-level term of multi-clause prompts; ``affirmed[c]``: the embedding of
        :func:`affirm` of negated clause c."""
        skip_all = set().union(*skip) if skip else set()
        votes = self._word_votes(words, spans, contexts, skip_all)
        sums = [0.0] * len(spans)
        for v in votes:
            v.weight /= self._noise
            sums[v.clause] += v.weight
        z = float(self.sentence_z(embedding[None])[0])
        if SENTENCE_WEIGHT:
            ce = embedding[None] if len(spans) <= 1 or clause_embeddings is None \
                else clause_embeddings
            zc = self.sentence_z(ce)
            negated = self._negated_clauses(words, spans)
            affirmed = affirmed or {}
            for c in range(len(spans)):
                prohibition, hedge = contexts[c]
                if prohibition:
                    continue
                if c in negated:
                    if c in affirmed:  # "no guard is fitted": score "some guard ...", flip
                        zf = float(self.sentence_z(affirmed[c][None])[0])
                        sums[c] -= SENTENCE_WEIGHT * zf * hedge
                    continue
                sums[c] += SENTENCE_WEIGHT * float(zc[min(c, len(zc) - 1)]) * hedge
        ih = int((self._sent_h @ embedding).argmax())
        is_ = int((self._sent_s @ embedding).argmax())
        return SituationScore(sums, votes, z, self.hazard_texts[ih], self.safe_texts[is_])


def _words_from(sent: np.ndarray, vecs: np.ndarray, owner: np.ndarray,
                lists: list[list[str]]) -> tuple[np.ndarray, list[Words]]:
    """Rebuild :class:`Words` of the neutral remarks from the bank arrays (content words only,
    which is all that voting looks at)."""
    out = []
    for j, ws in enumerate(lists):
        content = [w for w in ws if _content(w)]
        v = vecs[owner == j]
        out.append(Words(content, [(0, 1)] * len(content), v))
    return sent, out


_AFFIRM = [(r"\b(can)(?:'|’)t\b|\bcannot\b", "can"), (r"\bwon(?:'|’)t\b", "will"),
           (r"\b(\w+)n(?:'|’)t\b", r"\1"), (r"\bnot\s+", ""), (r"\bnever\s+", ""),
           (r"\bnothing\b", "something"), (r"\bnobody\b|\bno one\b", "someone"),
           (r"\bnone\b", "some"), (r"\bwithout\b", "with"), (r"\bno\b", "some"),
           (r"\bneither\b|\bnor\b", "and"), (r"\bnowhere\b", "somewhere")]


def affirm(text: str) -> str:
    """``text`` with its negations removed: "the trench hasn't been fenced" -> "the trench has
    been fenced", "nobody is welding" -> "someone is welding", "no handrail" -> "a handrail".
    Sentence embeddings barely register "not", so a negated clause is scored as its
    affirmative and the result flipped."""
    out = text
    for pat, rep in _AFFIRM:
        out = re.sub(pat, rep, out, flags=re.IGNORECASE)
    return re.sub(r"\s+", " ", out).strip()


def word_split(text: str) -> list[str]:
    """Lower-case alphabetic words, for matching lexicon cue texts against encoder words."""
    return re.findall(r"[a-z]+", text.lower())
