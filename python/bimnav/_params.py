"""The navigator's parameters: how coefficients become a field and the field a path."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._errors import InvalidParamsError


@dataclass(frozen=True)
class NavParams:
    """How coefficients become a field and the field becomes a path. Chosen once, from
    first principles and the paper (docs/navigator.md, "Defaults"), never per prompt.

    - ``mode``: ``"k_rep"`` (default) uses the coefficient p as the paper's k_rep (gain =
      ``base_gain``·p, reach ``d_max``); ``"d_max"`` uses it as D_max (gain =
      ``base_gain``, reach p·``d_max``).
    - ``base_gain`` = 1: the field equals the paper's EPF (dimensionless; G = p at an
      object's surface).
    - ``d_max`` = 2 m: the paper's cut-off, where ``exp(-D/λ)`` has fallen to e^-4 ≈ 2%
      (an "extremely small value", as the paper asks of it).
    - ``decay`` λ = 0.5 m: the length over which a danger fades, the scale of BIM-vs-site
      placement and localisation error that the paper's EPF is meant to absorb (λ = 1 m
      would make the paper's 2 m cut-off remove 13.5% of the peak).
    - ``gamma`` γ = 0.5: edge cost ``s·(1 + γ·G)``; a metre at the surface of a certainly
      dangerous object costs 1.5 m, and a route can grow at most by the factor
      ``1 + γ·Ḡ`` (Ḡ the mean field along its shortest version).
    - ``kappa`` κ: SMHA*'s inadmissible heuristic ``h0 + κ·G`` in metres; ``None`` = γ·λ,
      the extra cost of leaving a field of value G that decays over λ.
    - ``w1`` = 1.1, ``w2`` = 1: the field-aware queue never runs ahead of the anchor, and
      the cost stays within 10% (``w1·w2``) of the optimum, for a 10-30x smaller search
      on large maps than the exact ``risk`` planner.
    - ``cost``: ``"multiplicative"`` (resolution-independent) or ``"additive"``.
    """

    mode: str = "k_rep"
    base_gain: float = 1.0
    d_max: float = 2.0
    decay: float = 0.5
    gamma: float = 0.5
    kappa: float | None = None
    w1: float = 1.1
    w2: float = 1.0
    cost: str = "multiplicative"

    def __post_init__(self) -> None:
        if self.mode not in ("k_rep", "d_max"):
            raise InvalidParamsError(f"mode must be 'k_rep' or 'd_max', got {self.mode!r}")
        for name in ("base_gain", "d_max", "decay", "gamma"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v >= 0) or (name in ("d_max", "decay") and v <= 0):
                raise InvalidParamsError(f"{name} must be a finite number {'>' if name in ('d_max', 'decay') else '>='} 0, got {v}")

    @property
    def heuristic_weight(self) -> float:
        return self.gamma * self.decay if self.kappa is None else self.kappa
