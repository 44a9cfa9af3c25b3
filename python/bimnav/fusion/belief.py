"""The fusion state (priors, evidence from many sources, posteriors per family and room) and
its audit trail: one :class:`AuditRecord` per (prompt, coefficient) whose evidence was not
neutral. ``delta_logodds`` and ``delta_p`` are the change the record made to its coefficient
when it arrived (after the authority rule); ``raw_logodds`` is what it would have made
without the rule."""

from __future__ import annotations

import copy as _copy
from dataclasses import asdict, dataclass
from typing import Any, Iterable, Mapping, Sequence

from . import rules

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


#: Authority of common site roles, used when ``tell``/``update`` get a source but no authority.
DEFAULT_ROLES: dict[str, int] = {"visitor": 0, "worker": 0, "user": 0, "operator": 1,
                                 "engineer": 1, "foreman": 2, "supervisor": 2,
                                 "safety officer": 3, "site manager": 3}


@dataclass(frozen=True)
class _Obs:
    family: str
    room: str | None
    e: float
    r: float
    authorised: bool


class Belief:
    """Danger coefficients fused from a prior and any number of prompts.

    Args:
        priors: ``{family: p}`` in [0, 1], e.g. from ``backend.prior(...)``.
        relax_authority: evidence that lowers a coefficient (e < 0.5) counts only from
            sources whose authority is at least this; from others it is ignored and audited as
            such ("caution is free, relaxing needs authority"). See
            :func:`bimnav.fusion.rules.with_authority`.
        method: "odds" (default, closed form), "paper" (Eq. 5 with constant ``c``) or "beta"
            (pseudo-counts ``n0``, ``k``); see :mod:`bimnav.fusion.rules`.
        rooms: room names prompts may target (passed to the backend).
        backend: default backend for :meth:`tell`.
        roles: ``{source: authority}`` looked up when no authority is given.

    **Rooms.** A prompt that targets no room updates the family-level coefficient, which
    applies in every room. A prompt that targets rooms updates only the (family, room)
    coefficients of those rooms; a (family, room) coefficient is the family-level one plus its
    room's own evidence, i.e. ``logit(p[f, room]) = logit(prior[f]) + Σ family-level +
    Σ room-level`` (under ``odds``). :meth:`coefficient` returns the room's value where it has
    evidence of its own and the family-level value elsewhere.

    Example::

        >>> b = Belief({"Wall": 0.2, "Grinder": 0.8}, relax_authority=1)
        >>> _ = b.update({"Grinder": 0.9}, reliability=1.0)             # anyone may warn
        >>> round(b.posterior["Grinder"], 3)
        0.973
        >>> _ = b.update({"Grinder": 0.01}, source="worker", authority=0)   # may not relax
        >>> round(b.posterior["Grinder"], 3), b.audit[-1].status
        (0.973, 'ignored: authority')
    """

    def __init__(self, priors: Mapping[str, float], relax_authority: int = 1,
                 method: str = "odds", c: float | None = None, n0: float = 10.0,
                 k: float = 5.0, rooms: Sequence[str] = (), backend: Any = None,
                 roles: Mapping[str, int] | None = None) -> None:
        if method not in rules.METHODS:
            raise ValueError(f"unknown fusion method {method!r}: use one of {rules.METHODS}")
        self.prior: dict[str, float] = {}
        for f, p in priors.items():
            self._check_p(f, p)
            self.prior[f] = float(p)
        self.relax_authority = relax_authority
        self.method, self.c, self.n0, self.k = method, c, n0, k
        self.rooms = list(rooms)
        self.backend = backend
        self.roles = dict(DEFAULT_ROLES if roles is None else roles)
        self._obs: list[_Obs] = []
        self.audit: list[AuditRecord] = []
        self._updates = 0

    @staticmethod
    def _check_p(name: str, p: float) -> None:
        if not (0.0 <= float(p) <= 1.0):
            raise ValueError(f"prior of {name!r} is {p}; priors must be in [0, 1]")

    @property
    def families(self) -> list[str]:
        return list(self.prior)

    def add_family(self, name: str, prior: float | None = None, context: str = "") -> float:
        """Add a family seen at run time; its prior comes from the backend when not given."""
        if name in self.prior:
            return self.prior[name]
        if prior is None:
            prior = (self.backend.prior([name], context=context)[name]
                     if self.backend is not None else 0.5)
        self._check_p(name, prior)
        self.prior[name] = float(prior)
        return self.prior[name]

    def copy(self) -> "Belief":
        """An independent copy (same backend object, separate evidence and audit)."""
        new = _copy.copy(self)
        new.prior, new._obs, new.audit = dict(self.prior), list(self._obs), list(self.audit)
        new.rooms, new.roles = list(self.rooms), dict(self.roles)
        return new

    # ---- evidence -------------------------------------------------------------------------
    def tell(self, prompt: str, backend: Any = None, source: str = "user",
             reliability: float = 1.0, authority: int | None = None,
             rooms: Sequence[str] | None = None, context: str | None = None) -> Any:
        """Ask the backend for the prompt's evidence and fuse it; returns the Evidence."""
        backend = backend if backend is not None else self.backend
        if backend is None:
            from ..language import get_backend

            backend = self.backend = get_backend(None)
        ev = backend.evidence(prompt, self.families, current=self.posterior,
                              rooms=list(self.rooms if rooms is None else rooms))
        self.update(ev.by_family, reliability=reliability, authority=authority, source=source,
                    rooms=ev.rooms, prompt=prompt, backend=getattr(ev, "backend", ""),
                    confidence=getattr(ev, "confidence", 1.0))
        return ev

    def update(self, evidence: Mapping[str, float] | Any, reliability: float = 1.0,
               authority: int | None = None, source: str = "direct",
               rooms: Sequence[str] = (), prompt: str | None = None, backend: str = "direct",
               confidence: float = 1.0) -> list[AuditRecord]:
        """Fuse ``{family: e}`` (or an Evidence) given directly; returns the new audit records.

        Families not in the belief are added with a neutral prior of 0.5 (use
        :meth:`add_family` first for a better one). ``authority`` defaults to the source's
        role in ``roles``, else 0.
        """
        if hasattr(evidence, "by_family"):
            rooms = rooms or list(getattr(evidence, "rooms", []))
            evidence = evidence.by_family
        if not (0.0 <= reliability <= 1.0):
            raise ValueError(f"reliability is {reliability}; it must be in [0, 1]")
        if authority is None:
            authority = self.roles.get(source.lower(), 0)
        ok = authority >= self.relax_authority
        index, self._updates = self._updates, self._updates + 1
        records = []
        for fam, e in evidence.items():
            if not (0.0 <= float(e) <= 1.0):
                raise ValueError(f"evidence for {fam!r} is {e}; it must be in [0, 1]")
            self.add_family(fam, 0.5) if fam not in self.prior else None
            targets: list[str | None] = list(rooms) or [None]
            for room in targets:
                key_obs = [o for o in self._obs if o.family == fam and o.room in (None, room)]
                before = self._fold(fam, key_obs)
                raw_before = rules.fuse(self.method, self.prior[fam],
                                        [(o.e, o.r) for o in key_obs], **self._params())
                obs = _Obs(fam, room, float(e), float(reliability), ok)
                self._obs.append(obs)
                after = self._fold(fam, key_obs + [obs])
                raw_after = rules.fuse(self.method, self.prior[fam],
                                       [(o.e, o.r) for o in key_obs + [obs]], **self._params())
                if e == 0.5 and self.method != "beta" or reliability == 0.0:
                    continue  # no information: nothing to audit
                d, raw = rules.logit(after) - rules.logit(before), (
                    rules.logit(raw_after) - rules.logit(raw_before))
                status = IGNORED if not ok and e < 0.5 else APPLIED
                rec = AuditRecord(index, prompt, source, authority, reliability, fam, room,
                                  float(e), before, after, d, after - before, raw, status,
                                  backend, confidence)
                records.append(rec)
        self.audit.extend(records)
        return records

    # ---- posteriors -----------------------------------------------------------------------
    def _params(self) -> dict[str, Any]:
        return {"c": self.c} if self.method == "paper" else (
            {"n0": self.n0, "k": self.k} if self.method == "beta" else {})

    def _fold(self, family: str, obs: Sequence[_Obs]) -> float:
        return rules.with_authority(self.method, self.prior[family],
                                    [(o.e, o.r, o.authorised) for o in obs], **self._params())

    def coefficient(self, family: str, room: str | None = None) -> float:
        """The posterior of ``family`` in ``room`` (None: the family-level coefficient)."""
        if family not in self.prior:
            raise KeyError(f"unknown family {family!r}; known: {self.families} "
                           "(add it with add_family)")
        obs = [o for o in self._obs if o.family == family and o.room in (None, room)]
        return self._fold(family, obs)

    @property
    def posterior(self) -> dict[str, float]:
        """Family-level posteriors ``{family: p}`` (room-specific ones: :attr:`posterior_by_room`)."""
        return {f: self.coefficient(f) for f in self.prior}

    @property
    def targeted_rooms(self) -> list[str]:
        """Rooms that have evidence of their own, in the order they were first targeted."""
        return list(dict.fromkeys(o.room for o in self._obs if o.room is not None))

    @property
    def posterior_by_room(self) -> dict[str, dict[str, float]]:
        """``{room: {family: p}}`` for every known or targeted room."""
        rooms = list(dict.fromkeys(self.rooms + self.targeted_rooms))
        return {r: {f: self.coefficient(f, r) for f in self.prior} for r in rooms}

    def std(self, family: str, room: str | None = None) -> float | None:
        """Posterior standard deviation (``beta`` method only; None otherwise)."""
        if self.method != "beta":
            return None
        obs = [(o.e, o.r) for o in self._obs if o.family == family and o.room in (None, room)]
        return rules.beta_std(self.prior[family], obs, self.n0, self.k)

    def gains(self, base_gain: float = 1.0, mode: str = "k_rep", d_max_scale: float = 1.0,
              room: str | None = None) -> dict[str, float]:
        """Field parameters per family: ``k_rep = base_gain × posterior`` or
        ``d_max = posterior × d_max_scale`` (metres), in ``room`` if given."""
        if mode not in ("k_rep", "d_max"):
            raise ValueError(f"mode is {mode!r}; use 'k_rep' or 'd_max'")
        scale = base_gain if mode == "k_rep" else d_max_scale
        return {f: scale * self.coefficient(f, room) for f in self.prior}

    def explain(self) -> str:
        """A table of every coefficient (family-level and per targeted room), then the audit."""
        rows = []
        for room in [None, *self.targeted_rooms]:
            for f in self.prior:
                mine = [a for a in self.audit if a.family == f and a.room == room]
                if room is not None and not mine:
                    continue
                rows.append((f, room or "(all)", self.prior[f], self.coefficient(f, room),
                             len(mine), sum(a.ignored for a in mine)))
        lines = [f"Belief ({self.method}, relaxing needs authority >= {self.relax_authority})",
                 table(rows)]
        if self.audit:
            lines += ["", "audit:"] + [f"  {a}" for a in self.audit]
        return "\n".join(lines)

    def __repr__(self) -> str:
        post = ", ".join(f"{f}={p:.2f}" for f, p in self.posterior.items())
        return f"Belief({post}; {len(self.audit)} audit records, method={self.method!r})"
