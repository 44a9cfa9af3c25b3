"""Which families and rooms a prompt names, literally or by paraphrase.

A family is targeted by, in order of strength:

1. **its own words** ("grinders" names ``Grinder``; plurals and BIM-style names such as
   ``"Basic Wall: Generic 200mm"`` or ``"M_Welding-Machine"`` are normalised first);
2. **a thesaurus entry** (:data:`~bimnav.language.anchors.FAMILY_SYNONYMS`: "pillars" for a
   column, "digger" for an excavator);
3. **the encoder**: a one- or two-word phrase of the prompt whose embedding is near the
   family name's (cosine > :data:`SIM_MIN`, clearly above the phrase's similarity to the other
   families, and nearer to the family than to any place/time word of
   :data:`~bimnav.language.anchors.BACKGROUND_WORDS`).

A room is targeted when its name appears ("kitchen"), when a one-letter or numeric name
follows a place word ("room A", "zone B", "bay 2"), or when a phrase embeds close to it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from .anchors import BACKGROUND_WORDS, FAMILY_SYNONYMS

SIM_MIN = 0.65         # encoder similarity a paraphrase needs (lower admits "holes" -> Wall)
MARGIN_MIN = 0.12      # ... above its mean similarity to all the families
ROOM_SIM_MIN = 0.75    # encoder similarity a paraphrased room name needs
_GENERIC = {"basic", "generic", "type", "standard", "unit", "model", "family", "default",
            "equipment", "machine", "system", "element", "object", "component", "m", "mm",
            "cm", "x", "new", "existing", "temp", "temporary"}
_STOP = set("a an the is are be to of in on at for with and or by from this that there here "
            "some someone over near next other been have has was were it its you your being "
            "all any they them their our we i my me please can could should would will just "
            "only very so not no do don t".split())
_PLACE = r"(?:room|zone|area|bay|hall|corridor|wing|level|floor|storey|block|sector|unit)"


def humanise(name: str) -> str:
    """BIM family name -> lower-case words: ``"M_WeldingMachine-01"`` -> ``"welding machine"``."""
    text = re.sub(r"([a-z])([A-Z])", r"\1 \2", name)
    text = re.sub(r"[_\-:./,()\[\]]+", " ", text).lower()
    words = [w for w in re.findall(r"[a-z]+", text) if w not in {"m", "mm", "cm", "x"}]
    return " ".join(words) or name.lower()


def singular(word: str) -> str:
    """A crude English singular, enough for matching ("ladders" -> "ladder", "boxes" -> "box")."""
    if len(word) > 4 and word.endswith("ies"):
        return word[:-3] + "y"
    if len(word) > 4 and word.endswith(("ches", "shes", "xes", "sses")):
        return word[:-2]
    if len(word) > 3 and word.endswith("s") and not word.endswith("ss"):
        return word[:-1]
    return word


def words(text: str) -> list[str]:
    return [singular(w) for w in re.findall(r"[a-z0-9]+", text.lower())]


def key_words(family: str) -> set[str]:
    """The words of a family name that can name it on their own (not "basic", "machine")."""
    ws = [w for w in words(humanise(family)) if w not in _GENERIC]
    return set(ws) or set(words(humanise(family)))


def synonyms(family: str) -> list[str]:
    """Thesaurus phrases (singular words) for a family, from every key word it contains."""
    out: list[str] = []
    for w in key_words(family):
        for s in FAMILY_SYNONYMS.get(w, []):
            out.append(" ".join(words(s)))
    return out


def phrases(prompt: str) -> list[str]:
    """One- and two-word phrases of a prompt that do not start or end with a stop word."""
    ws = re.findall(r"[a-z]+", prompt.lower())
    out = []
    for n in (1, 2):
        for i in range(len(ws) - n + 1):
            g = ws[i:i + n]
            if g[0] not in _STOP and g[-1] not in _STOP and len(g[-1]) > 2:
                out.append(" ".join(g))
    return list(dict.fromkeys(out))


@dataclass
class Match:
    """A targeted family or room, the phrase that named it, how, and a strength in (0, 1]."""

    name: str
    phrase: str
    how: str
    strength: float


class Targeter:
    """Finds targets with an ``embed(list[str]) -> (n, d) unit vectors`` function."""

    def __init__(self, embed: Callable[[Sequence[str]], np.ndarray]) -> None:
        self.embed = embed
        self._background = embed([f"a {w}" for w in BACKGROUND_WORDS])

    def families(self, prompt: str, families: Sequence[str]) -> list[Match]:
        toks = words(prompt)
        text = " " + " ".join(toks) + " "
        found: dict[str, Match] = {}
        for fam in families:
            hit = next((w for w in key_words(fam) if f" {w} " in text), None)
            if hit:
                found[fam] = Match(fam, hit, "name", 1.0)
                continue
            syn = next((s for s in synonyms(fam) if f" {s} " in text), None)
            if syn:
                found[fam] = Match(fam, syn, "thesaurus", 0.9)
        rest = [f for f in families if f not in found]
        grams = phrases(prompt)
        if rest and grams and len(families) > 1:
            found.update(self._by_encoder(grams, list(families), set(rest)))
        return [found[f] for f in families if f in found]

    def _by_encoder(self, grams: list[str], families: list[str], rest: set[str]
                    ) -> dict[str, Match]:
        g = self.embed([f"a {x}" for x in grams])
        f = self.embed([f"a {humanise(x)}" for x in families])
        sim = g @ f.T
        margin = sim - sim.mean(1, keepdims=True)
        place = (g @ self._background.T).max(1)
        out: dict[str, Match] = {}
        for i, gram in enumerate(grams):
            j = int(sim[i].argmax())
            fam = families[j]
            s = float(sim[i, j])
            if fam in rest and s > SIM_MIN and margin[i, j] > MARGIN_MIN and s > place[i]:
                strength = float(np.clip((s - SIM_MIN) / 0.2 + 0.6, 0.6, 0.85))
                if fam not in out or strength > out[fam].strength:
                    out[fam] = Match(fam, gram, f"encoder cos={s:.2f}", strength)
        return out

    def rooms(self, prompt: str, rooms: Sequence[str]) -> list[Match]:
        low = " " + " ".join(re.findall(r"[a-z0-9]+", prompt.lower())) + " "
        out = []
        for room in rooms:
            name = " ".join(re.findall(r"[a-z0-9]+", room.lower()))
            if not name:
                continue
            short = len(name) <= 2 or name.isdigit()
            if short:
                if re.search(rf" {_PLACE} {re.escape(name)} ", low):
                    out.append(Match(room, name, "name", 1.0))
            elif f" {name} " in low or f" {' '.join(words(name))} " in " ".join(
                    [""] + words(prompt) + [""]):
                out.append(Match(room, name, "name", 1.0))
        named = {m.name for m in out}
        # Names that differ only by a short code ("Room A" / "Room B", "Bay 2") embed almost
        # identically: they are matched by name only, never by paraphrase.
        coded = re.compile(rf"^(?:{_PLACE} )?[a-z0-9]{{1,3}}$|\b[a-z]\b|\d")
        long_rooms = [r for r in rooms if r not in named and len(r.strip()) > 2
                      and not coded.search(" ".join(re.findall(r"[a-z0-9]+", r.lower())))]
        grams = phrases(prompt)
        if long_rooms and grams:
            sim = self.embed(grams) @ self.embed([r.lower() for r in long_rooms]).T
            for j, room in enumerate(long_rooms):
                i = int(sim[:, j].argmax())
                if sim[i, j] > ROOM_SIM_MIN:
                    out.append(Match(room, grams[i], f"encoder cos={sim[i, j]:.2f}", 0.8))
        return out
