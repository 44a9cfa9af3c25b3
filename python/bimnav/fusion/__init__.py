"""Bayesian fusion of danger evidence from many people of differing authority.

:class:`Belief` holds the state; :mod:`bimnav.fusion.rules` has the closed forms; the audit
trail is a list of :class:`AuditRecord`. The default rule is::

    logit(posterior) = logit(prior) + Σ_i r_i · logit(e_i)

with r_i the reliability of prompt i's source, plus the authority rule: evidence that would
lower a coefficient counts only from sources with authority >= ``relax_authority``.
See docs/language.md for the derivation and the room rule.
"""

from __future__ import annotations

from .belief import DEFAULT_ROLES, AuditRecord, Belief
from .rules import METHODS, fuse, fuse_beta, fuse_odds, fuse_paper, logit, sigmoid, with_authority

__all__ = ["Belief", "AuditRecord", "DEFAULT_ROLES", "METHODS", "fuse", "fuse_odds",
           "fuse_paper", "fuse_beta", "with_authority", "logit", "sigmoid"]
