"""The fusion rules in closed form: pure functions of a prior and a list of evidence.

All three take ``(prior, [(e_i, r_i), ...])`` and return the posterior probability.

``odds`` (the default). The paper's Eq. 5 with P(E|¬H) = 1 − P(E|H), chained over prompts
under conditional independence (its final equation), with each prompt tempered by the
reliability ``r_i`` of its source::

    logit(posterior) = logit(prior) + Σ_i r_i · logit(e_i)

so e = 0.5 and r = 0 change nothing, and the order of prompts does not matter.

``paper``. Eq. 5 literally, with the denominator's P(E|¬H)P(¬H) a tunable constant ``c``::

    p ← e·p / (e·p + c)          (applied prompt after prompt)

With ``c=None`` it uses c = (1 − e)(1 − p) and equals ``odds``. With a constant c the result
depends on the order of prompts, and even neutral evidence moves p (towards e/(e + c) ... ):
that is the paper's form, kept for comparison. Reliability tempers e the same way as in
``odds``: ``logit(e_r) = r·logit(e)``.

``beta``. A Beta(α, β) pseudo-count form, bimnav's reading of the authors' follow-up
(arXiv 2509.20709): the prior p becomes α0 = p·n0, β0 = (1 − p)·n0 (``n0`` pseudo-observations
of prior strength); evidence e with reliability r adds ``r·k·e`` to α and ``r·k·(1 − e)`` to β
(``k`` pseudo-observations per fully reliable prompt); the posterior is the mean α/(α + β),
with standard deviation sqrt(αβ / ((α + β)²(α + β + 1))). Unlike ``odds``, neutral evidence
is not free here: it adds certainty and pulls the mean towards 0.5, and no number of
prompts pushes the mean past the evidence values themselves.

Example::

    >>> round(fuse_odds(0.5, [(0.9, 1.0)]), 3)
    0.9
    >>> round(fuse_odds(0.2, [(0.9, 1.0), (0.1, 1.0)]), 3)
    0.2
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

EPS = 1e-6
METHODS = ("odds", "paper", "beta")


def logit(p: float) -> float:
    p = min(1.0 - EPS, max(EPS, p))
    return math.log(p / (1.0 - p))


def sigmoid(x: float) -> float:
    if x >= 0:
        return 1.0 / (1.0 + math.exp(-x))
    z = math.exp(x)
    return z / (1.0 + z)


def temper(e: float, r: float) -> float:
    """Evidence ``e`` weakened by reliability ``r``: ``logit(e_r) = r·logit(e)``."""
    return sigmoid(r * logit(e))


def fuse_odds(prior: float, evidence: Iterable[tuple[float, float]]) -> float:
    """``sigmoid(logit(prior) + Σ r·logit(e))``."""
    return sigmoid(logit(prior) + sum(r * logit(e) for e, r in evidence))


def fuse_paper(prior: float, evidence: Iterable[tuple[float, float]],
               c: float | None = None) -> float:
    """The paper's Eq. 5 applied in order; ``c`` = P(E|¬H)P(¬H) (None: 1 − P(E|H) form)."""
    tiny = 1e-12
    p = min(1.0 - tiny, max(tiny, prior))
    for e, r in evidence:
        er = temper(e, r)
        denom_rest = (1.0 - er) * (1.0 - p) if c is None else c
        p = min(1.0 - tiny, max(tiny, er * p / (er * p + denom_rest)))
    return p


def beta_params(prior: float, evidence: Iterable[tuple[float, float]], n0: float = 10.0,
                k: float = 5.0) -> tuple[float, float]:
    """(α, β) after the pseudo-count updates (see the module docstring)."""
    a, b = prior * n0, (1.0 - prior) * n0
    for e, r in evidence:
        a += r * k * e
        b += r * k * (1.0 - e)
    return max(a, EPS), max(b, EPS)


def fuse_beta(prior: float, evidence: Iterable[tuple[float, float]], n0: float = 10.0,
              k: float = 5.0) -> float:
    a, b = beta_params(prior, evidence, n0, k)
    return a / (a + b)


def beta_std(prior: float, evidence: Iterable[tuple[float, float]], n0: float = 10.0,
             k: float = 5.0) -> float:
    a, b = beta_params(prior, evidence, n0, k)
    return math.sqrt(a * b / ((a + b) ** 2 * (a + b + 1.0)))


def fuse(method: str, prior: float, evidence: Sequence[tuple[float, float]],
         c: float | None = None, n0: float = 10.0, k: float = 5.0) -> float:
    """Dispatch on ``method`` ("odds", "paper" or "beta")."""
    if method == "odds":
        return fuse_odds(prior, evidence)
    if method == "paper":
        return fuse_paper(prior, evidence, c)
    if method == "beta":
        return fuse_beta(prior, evidence, n0, k)
    raise ValueError(f"unknown fusion method {method!r}: use one of {METHODS}")


def with_authority(method: str, prior: float, evidence: Sequence[tuple[float, float, bool]],
                   **params: float | None) -> float:
    """Posterior under "caution is free, relaxing needs authority".

    ``evidence`` items are ``(e, r, authorised)``. An unauthorised item counts only if it
    raises danger (e > 0.5); one that would lower it is dropped. For ``odds`` this is
    ``logit(prior) + A + U⁺``, with A the sum over authorised items and U⁺ over unauthorised
    raising ones, so no low-authority source can bring a coefficient below what authorised
    sources alone give (and so not below the prior unless someone with authority relaxed it).
    Dropping, rather than letting low-authority relaxations cancel low-authority warnings,
    keeps the rule order-independent and means a flood of "everything is fine" from one
    source cannot pre-empt the next person's warning.
    """
    kept = [(e, r) for e, r, ok in evidence if ok or e > 0.5]
    return fuse(method, prior, kept, **params)  # type: ignore[arg-type]
