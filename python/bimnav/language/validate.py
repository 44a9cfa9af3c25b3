"""Parsing and validating LLM replies into ``{family: value}``.

Accepted, whatever schema was asked for:

- a bare JSON object ``{"Wall": 0.2, "Grinder": 0.8}`` (the authors' prototype format, and
  what servers that ignore ``response_format`` return), alone or fenced in ```` ``` ````
  markers, or embedded in prose (the first balanced ``{...}`` that parses);
- the evidence shape ``{"by_family": {...}, "rooms": [...], "confidence": x}``.

Rules: family names match case- and space-insensitively; unknown families are dropped with a
:class:`UnknownFamilyWarning`; a missing family is neutral (0.5); numbers (or numeric strings)
are clamped into [ε, 1−ε] with a warning when out of range. Anything else, no JSON, no
numbers, a non-numeric value, raises :class:`ReplyInvalid`, whose message is sent back to
the model on retry.

Example::

    >>> parse_values('```json\\n{"wall": 0.2, "Grinder": 1.4}\\n```', ["Wall", "Grinder"])[0]
    {'Wall': 0.2, 'Grinder': 0.999}
"""

from __future__ import annotations

import json
import math
import re
import warnings
from typing import Any, Sequence

from .protocol import EPS, clamp


class ReplyInvalid(ValueError):
    """A reply that cannot be used; the message says why (and is shown to the model)."""


class UnknownFamilyWarning(UserWarning):
    """The reply rated a family that was not asked for; it was dropped."""


class OutOfRangeWarning(UserWarning):
    """A value outside [0, 1] was clamped."""


_FENCE = re.compile(r"```(?:json|JSON)?\s*(.*?)```", re.S)


def extract_json(content: str) -> dict[str, Any]:
    """The JSON object in a reply: bare, fenced, or the first balanced ``{...}`` in prose."""
    if not isinstance(content, str) or not content.strip():
        raise ReplyInvalid("the reply was empty")
    candidates = [content.strip()] + [m.strip() for m in _FENCE.findall(content)]
    start = content.find("{")
    while start != -1:
        depth = 0
        for i in range(start, len(content)):
            depth += {"{": 1, "}": -1}.get(content[i], 0)
            if depth == 0:
                candidates.append(content[start:i + 1])
                break
        start = content.find("{", start + 1)
    for text in candidates:
        try:
            value = json.loads(text)
        except ValueError:
            continue
        if isinstance(value, dict):
            return value
    raise ReplyInvalid("the reply contained no JSON object")


def _key(name: str) -> str:
    return re.sub(r"[\s_\-]+", " ", name).strip().lower()


def _number(family: str, value: Any) -> float:
    if isinstance(value, bool):
        raise ReplyInvalid(f"the value for {family!r} is a boolean, not a number in [0, 1]")
    if isinstance(value, str):
        try:
            value = float(value.strip().rstrip("%")) / (100.0 if value.strip().endswith("%")
                                                        else 1.0)
        except ValueError:
            raise ReplyInvalid(f"the value for {family!r} is {value!r}, not a number") from None
    if not isinstance(value, (int, float)) or not math.isfinite(float(value)):
        raise ReplyInvalid(f"the value for {family!r} is {value!r}, not a finite number")
    v = float(value)
    if v < 0.0 or v > 1.0:
        warnings.warn(f"LLM gave {family!r} = {v}, outside [0, 1]; clamped",
                      OutOfRangeWarning, stacklevel=3)
    return clamp(v, EPS)


def parse_values(content: str, families: Sequence[str]) -> tuple[dict[str, float], dict[str, Any]]:
    """``({family: value} for every family, extra fields)`` from a reply, or ReplyInvalid.

    ``extra`` holds ``rooms`` and ``confidence`` when the reply had them.
    """
    obj = extract_json(content)
    extra: dict[str, Any] = {}
    table = obj
    for name in ("by_family", "families", "coefficients", "values", "evidence"):
        if isinstance(obj.get(name), dict):
            table = obj[name]
            extra = {k: v for k, v in obj.items() if k != name}
            break
    wanted = {_key(f): f for f in families}
    out: dict[str, float] = {}
    for name, value in table.items():
        fam = wanted.get(_key(str(name)))
        if fam is None:
            if table is obj and name in ("rooms", "confidence"):
                extra[name] = value
                continue
            warnings.warn(f"LLM rated unknown family {name!r}; dropped (asked for "
                          f"{list(families)})", UnknownFamilyWarning, stacklevel=2)
            continue
        out[fam] = _number(fam, value)
    if families and not out:
        raise ReplyInvalid(f"the reply rated none of the families {list(families)}")
    return {f: out.get(f, 0.5) for f in families}, extra


def parse_rooms(value: Any, rooms: Sequence[str]) -> list[str]:
    """Known rooms named in an evidence reply's ``rooms`` field (others are ignored)."""
    if not isinstance(value, list):
        return []
    known = {_key(r): r for r in rooms}
    return [known[_key(str(v))] for v in value if _key(str(v)) in known]


def parse_confidence(value: Any, default: float = 0.7) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        return default
    return min(1.0, max(0.0, v)) if math.isfinite(v) else default
