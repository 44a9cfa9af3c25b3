"""Language to danger: backends that turn BIM family names and safety prompts into numbers.

Three backends share one protocol (:class:`Backend`): ``prior(families, context)`` gives a
danger coefficient in [0, 1] per family, and ``evidence(prompt, families, current, rooms)``
gives an :class:`Evidence` (0.5 = no information, above = more danger).

- :class:`Embedded` (the default): all-MiniLM-L6-v2 in numpy, offline, no key.
- :class:`OpenAI`: any OpenAI-compatible chat-completions server over httpx.
- :class:`Fixed`: a table of values, for scripted experiments.

:func:`get_backend` turns a spec string into one; :func:`reliability` runs the paper's
repeated-query study. :class:`bimnav.Belief` fuses the answers (see docs/language.md).

Example::

    >>> from bimnav.language import get_backend
    >>> get_backend("fixed").prior(["Wall"])
    {'Wall': 0.5}
"""

from __future__ import annotations

from typing import Any

from . import templates
from .protocol import LanguageError, LLMReplyError, LLMServerError, ModelNotInstalledError
from .fixed import Fixed
from .protocol import Backend, Evidence
from .reliability import PAPER_PROMPTS, ReliabilityResult, reliability


OLLAMA_BASE_URL = "http://127.0.0.1:11434/v1"
_LAZY = {"Embedded": "embedded", "OpenAI": "openai"}  # loaded on first use (tokenizers, httpx)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'bimnav.language' has no attribute {name!r}")


_DEFAULT: dict[str, Any] = {}


def get_backend(spec: Any = None, **kwargs: Any) -> Backend:
    """A backend from a spec.

    ``None`` or ``"embedded"`` -> :class:`Embedded` (shared per process); ``"fixed"`` ->
    ``Fixed()``; ``"openai:MODEL"`` -> :class:`OpenAI` (base URL and key from the
    environment); ``"ollama:MODEL"`` -> :class:`OpenAI` at Ollama's ``/v1`` on 127.0.0.1;
    a backend object is returned as it is. ``kwargs`` go to the constructor.
    """
    if spec is None or spec == "embedded":
        if kwargs:
            from .embedded import Embedded

            return Embedded(**kwargs)
        if "embedded" not in _DEFAULT:
            from .embedded import Embedded

            _DEFAULT["embedded"] = Embedded()
        return _DEFAULT["embedded"]
    if isinstance(spec, str):
        kind, _, model = spec.partition(":")
        if kind == "fixed" and not model:
            return Fixed(**kwargs)
        from .openai import OpenAI

        if kind == "openai":
            return OpenAI(model=model or None, **kwargs)
        if kind == "ollama":
            if not model:
                raise ValueError("'ollama:' needs a model name, e.g. 'ollama:llama3.1'")
            kwargs.setdefault("base_url", OLLAMA_BASE_URL)
            kwargs.setdefault("api_key", "ollama")
            llm = OpenAI(model=model, **kwargs)
            llm.name = f"ollama:{model}"
            return llm
        raise ValueError(f"unknown language backend {spec!r}: use 'embedded', 'fixed', "
                         "'openai:MODEL' or 'ollama:MODEL', or pass a backend object")
    if all(hasattr(spec, a) for a in ("prior", "evidence")):
        return spec  # type: ignore[no-any-return]
    raise TypeError(f"not a language backend: {spec!r} (it needs prior() and evidence())")


__all__ = ["Backend", "Evidence", "Embedded", "OpenAI", "Fixed", "get_backend", "reliability",
           "ReliabilityResult", "PAPER_PROMPTS", "templates", "LanguageError", "LLMServerError",
           "LLMReplyError", "ModelNotInstalledError"]
