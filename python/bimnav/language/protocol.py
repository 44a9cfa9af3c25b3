"""What every language backend answers (a prior per family, evidence per prompt) and how it
fails (:class:`bimnav.LanguageError` subclasses whose messages say what to fix).

Values are probabilities of "this family is dangerous here" in [0, 1]. Evidence follows the
paper's reading of P(E|H): above 0.5 means the prompt alone makes the family more dangerous,
below 0.5 less, and exactly 0.5 that the prompt says nothing about it. :class:`bimnav.Belief`
fuses priors and evidence.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Protocol, Sequence, runtime_checkable

from .._errors import LanguageError

#: Values are clamped into [EPS, 1 - EPS] so that log-odds stay finite.
EPS = 1e-3
#: An :class:`Evidence` whose confidence is below this is flagged ``low_confidence``.
LOW_CONFIDENCE = 0.5


def clamp(p: float, eps: float = EPS) -> float:
    """``p`` clamped into ``[eps, 1 - eps]`` (NaN becomes the neutral 0.5)."""
    if p != p:  # NaN
        return 0.5
    return min(1.0 - eps, max(eps, float(p)))


@dataclass
class Evidence:
    """One prompt's evidence.

    Attributes:
        by_family: ``{family: e}``, e in [0, 1]; 0.5 = no information about that family.
        rooms: the rooms the prompt targets (names from the ``rooms`` argument); empty when
            it targets none, i.e. it applies everywhere.
        confidence: how sure the backend is of these values, in [0, 1].
        targets: the families the prompt names (or paraphrases); empty for a general prompt.
        std: per-family standard deviation over ``samples`` (LLM self-consistency), if any.
        danger: the prompt's overall direction in [-1, 1] (+ more danger), where known.
        notes: human-readable reasons (matched cues, targeting), for the audit trail.
        prompt: the text it came from.
        backend: the backend's fingerprint.
    """

    by_family: dict[str, float]
    rooms: list[str] = field(default_factory=list)
    confidence: float = 1.0
    targets: list[str] = field(default_factory=list)
    std: dict[str, float] | None = None
    danger: float | None = None
    notes: list[str] = field(default_factory=list)
    prompt: str = ""
    backend: str = ""

    @property
    def low_confidence(self) -> bool:
        """True when :attr:`confidence` is below :data:`LOW_CONFIDENCE`."""
        return self.confidence < LOW_CONFIDENCE


@runtime_checkable
class Backend(Protocol):
    """A language backend (embedded, OpenAI-compatible, fixed, or your own).

    ``name`` is human-readable; ``fingerprint`` changes whenever answers could change (model,
    weights, template or anchor version) and is safe to use as a cache key.
    """

    name: str

    @property
    def fingerprint(self) -> str: ...

    def prior(self, families: Sequence[str], context: str = "") -> dict[str, float]:
        """Prior danger per family, from the family names in the model's context."""
        ...

    def evidence(self, prompt: str, families: Sequence[str],
                 current: Mapping[str, float] | None = None,
                 rooms: Sequence[str] = ()) -> Evidence:
        """How far ``prompt`` alone moves each family's danger, and which rooms it targets."""
        ...


class ModelNotInstalledError(LanguageError, ImportError):
    """The embedded backend's weights are missing or not the validated ones."""


class LLMServerError(LanguageError):
    """The LLM server failed (connection, timeout, HTTP error) after the last retry."""

    def __init__(self, message: str, status: int | None = None) -> None:
        super().__init__(message)
        self.status = status


class LLMReplyError(LanguageError, ValueError):
    """The LLM's reply stayed invalid (not JSON, not numbers) after the last retry."""
