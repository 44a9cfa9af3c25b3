"""The paper's reliability study (its Table 5): ask the same questions N times, report mean ± std.

For each family it reports the prior ("no prompt") and, for each named prompt, the evidence
the backend gives for that prompt (the paper's "danger levels ... with a prompt implying a
safe / dangerous environment"), each as mean ± standard deviation over ``n`` runs. The
embedded and fixed backends are deterministic (std 0); an LLM backend is asked afresh each
run (its cache keys carry the run index, so repeated studies still replay from the cache).

Example::

    >>> from bimnav.language import Fixed, reliability
    >>> r = reliability(Fixed({"Wall": 0.2}), ["Wall"], n=3, progress=False)
    >>> print(r.table())                                    # doctest: +NORMALIZE_WHITESPACE
    BIM family | Original Value | Safe Prompt | Dangerous Prompt
    ---------- | -------------- | ----------- | ----------------
    Wall       | 0.20 ± 0.00    | 0.50 ± 0.00 | 0.50 ± 0.00
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from .protocol import Backend

PAPER_PROMPTS = {"safe": "The environment is incredibly safe",
                 "dangerous": "The environment is incredibly dangerous"}


@dataclass
class ReliabilityResult:
    """``runs[condition][family]`` lists every value; ``mean`` / ``std`` summarise them."""

    families: list[str]
    prompts: dict[str, str]
    runs: dict[str, dict[str, list[float]]] = field(default_factory=dict)

    @property
    def conditions(self) -> list[str]:
        return ["none", *self.prompts]

    def mean(self, condition: str, family: str) -> float:
        return float(np.mean(self.runs[condition][family]))

    def std(self, condition: str, family: str) -> float:
        return float(np.std(self.runs[condition][family]))

    def table(self, digits: int = 2) -> str:
        """The paper's Table 5 layout: one row per family, ``mean ± std`` per condition."""
        heads = ["BIM family", "Original Value"] + [f"{k.capitalize()} Prompt"
                                                    for k in self.prompts]
        rows = [[f] + [f"{self.mean(c, f):.{digits}f} ± {self.std(c, f):.{digits}f}"
                       for c in self.conditions] for f in self.families]
        widths = [max(len(r[i]) for r in [heads] + rows) for i in range(len(heads))]

        def line(cells: list[str]) -> str:
            return " | ".join(c.ljust(w) for c, w in zip(cells, widths)).rstrip()

        return "\n".join([line(heads), line(["-" * w for w in widths])] + [line(r) for r in rows])

    def __str__(self) -> str:
        return self.table()


def reliability(backend: Backend, families: Sequence[str],
                prompts: Mapping[str, str] | None = None, n: int = 100,
                progress: bool = True, context: str = "") -> ReliabilityResult:
    """Repeat prior and evidence queries ``n`` times (tqdm progress bar when ``progress``)."""
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    fams = list(families)
    prompts = dict(prompts or PAPER_PROMPTS)
    result = ReliabilityResult(fams, prompts,
                               {c: {f: [] for f in fams} for c in ["none", *prompts]})
    steps = range(n)
    if progress:
        from tqdm import tqdm

        steps = tqdm(steps, desc=f"reliability ({getattr(backend, 'name', 'backend')})",
                     unit="run")
    had_offset = hasattr(backend, "sample_offset")
    old = getattr(backend, "sample_offset", 0)
    try:
        for i in steps:
            if had_offset:
                backend.sample_offset = i * 1000  # type: ignore[attr-defined]
            prior = backend.prior(fams, context=context)
            for f in fams:
                result.runs["none"][f].append(float(prior[f]))
            for name, text in prompts.items():
                ev = backend.evidence(text, fams, current=prior)
                for f in fams:
                    result.runs[name][f].append(float(ev.by_family[f]))
    finally:
        if had_offset:
            backend.sample_offset = old  # type: ignore[attr-defined]
    return result
