"""The audit trail of a :class:`~bimnav.fusion.Belief`: who moved which coefficient, by how much.

One :class:`AuditRecord` per (prompt, coefficient) whose evidence was not neutral. ``delta_logodds``
and ``delta_p`` are the change the record actually made to its coefficient when it arrived
(after the authority rule); ``raw_logodds`` is what it would have made without the rule.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any, Iterable

APPLIED = "applied"
IGNORED = "ignored: authority"


@dataclass(frozen=True)
class AuditRecord:
    """One piece of evidence on one coefficient.

    Attributes:
        index: the update's number (0, 1, ...); one update may write several records.
        prompt: the prompt text (None for evidence given directly).
        source, authority, reliability: who said it, their authority level, r in [0, 1].
        family, room: the coefficient (room None = the family-level one).
        evidence: e in [0, 1] from the backend (or given directly).
        before, after: the coefficient's posterior just before and after.
        delta_logodds, delta_p: ``logit(after) - logit(before)`` and ``after - before``.
        raw_logodds: the change without the authority rule.
        status: "applied", or "ignored: authority" (lowering evidence from a source below
            ``relax_authority``: it changed nothing).
        backend: the backend fingerprint, or "direct".
        confidence: the backend's confidence in the evidence.
    """

    index: int
    prompt: str | None
    source: str
    authority: int
    reliability: float
    family: str
    room: str | None
    evidence: float
    before: float
    after: float
    delta_logodds: float
    delta_p: float
    raw_logodds: float
    status: str
    backend: str
    confidence: float

    @property
    def ignored(self) -> bool:
        """True when the authority rule dropped this record."""
        return self.status == IGNORED

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    def __str__(self) -> str:
        where = f"{self.family}@{self.room}" if self.room else self.family
        said = repr(self.prompt) if self.prompt is not None else "direct evidence"
        return (f"#{self.index} {self.source} (authority {self.authority}, r={self.reliability:g}) "
                f"{said}: {where} e={self.evidence:.2f} {self.before:.3f} -> {self.after:.3f} "
                f"({self.delta_logodds:+.2f} log-odds, {self.delta_p:+.3f}) {self.status}")


def table(rows: Iterable[tuple[str, str, float, float, int, int]]) -> str:
    """Plain-text table: family, room, prior, posterior, records that moved it, ignored."""
    heads = ("family", "room", "prior", "posterior", "change", "prompts", "ignored")
    body = [(f, r, f"{p:.3f}", f"{q:.3f}", f"{q - p:+.3f}", str(n), str(i))
            for f, r, p, q, n, i in rows]
    widths = [max(len(x[c]) for x in [heads, *body]) for c in range(len(heads))]
    lines = [" | ".join(h.ljust(w) for h, w in zip(heads, widths)),
             "-+-".join("-" * w for w in widths)]
    lines += [" | ".join(c.ljust(w) for c, w in zip(row, widths)) for row in body]
    return "\n".join(line.rstrip() for line in lines)
