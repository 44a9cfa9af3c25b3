"""A deterministic backend from a table of values, for scripted experiments and tests.

Example::

    >>> b = Fixed({"Wall": 0.2, "Grinder": 0.8},
    ...           evidence={"dangerous": {"*": 0.8}, "grinders off": {"Grinder": 0.2}})
    >>> b.prior(["Wall", "Grinder", "Chair"])
    {'Wall': 0.2, 'Grinder': 0.8, 'Chair': 0.5}
    >>> b.evidence("The site is dangerous", ["Wall", "Grinder"]).by_family
    {'Wall': 0.8, 'Grinder': 0.8}
"""

from __future__ import annotations

import json
from typing import Mapping, Sequence

from .cache import canonical_key
from .protocol import Evidence, clamp


class Fixed:
    """Priors from ``priors`` (others: ``default``); evidence from ``evidence``.

    ``evidence`` maps a key to ``{family: e}``, where the family ``"*"`` stands for every
    family not listed. A prompt takes the entry whose key equals it (case-insensitively), else
    the first key it contains, else no information (0.5 everywhere). ``rooms`` maps keys to
    the rooms that prompt targets.
    """

    name = "fixed"

    def __init__(self, priors: Mapping[str, float] | None = None,
                 evidence: Mapping[str, Mapping[str, float]] | None = None,
                 rooms: Mapping[str, Sequence[str]] | None = None, default: float = 0.5,
                 confidence: float = 1.0) -> None:
        self.priors = {k: float(v) for k, v in (priors or {}).items()}
        self.table = {k.lower(): {f: float(v) for f, v in t.items()}
                      for k, t in (evidence or {}).items()}
        self.room_table = {k.lower(): list(v) for k, v in (rooms or {}).items()}
        self.default = default
        self.confidence = confidence

    @property
    def fingerprint(self) -> str:
        payload = {"p": self.priors, "e": self.table, "r": self.room_table, "d": self.default}
        return "fixed:" + canonical_key(json.loads(json.dumps(payload)))[:16]

    def prior(self, families: Sequence[str], context: str = "") -> dict[str, float]:
        return {f: clamp(self.priors.get(f, self.default)) for f in families}

    def _entry(self, table: Mapping[str, object], prompt: str) -> object | None:
        low = prompt.lower().strip()
        if low in table:
            return table[low]
        return next((v for k, v in table.items() if k and k in low), None)

    def evidence(self, prompt: str, families: Sequence[str],
                 current: Mapping[str, float] | None = None,
                 rooms: Sequence[str] = ()) -> Evidence:
        row = self._entry(self.table, prompt) or {}
        assert isinstance(row, dict)
        star = float(row.get("*", 0.5))
        by_family = {f: clamp(row.get(f, star)) for f in families}
        picked = self._entry(self.room_table, prompt) or []
        assert isinstance(picked, list)
        return Evidence(by_family=by_family, rooms=[r for r in picked if r in rooms or not rooms],
                        confidence=self.confidence,
                        targets=[f for f in families if f in row], prompt=prompt,
                        backend=self.fingerprint)
