"""OpenAI-compatible chat-completions backend over httpx (OpenAI, vLLM, llama.cpp, Ollama).

Configuration comes from the arguments or the environment: ``OPENAI_API_KEY``,
``BIMNAV_LLM_BASE_URL`` (default ``https://api.openai.com/v1``), ``BIMNAV_LLM_MODEL``
(default ``gpt-4o-mini``). The API key is only ever put in the ``Authorization`` header: it
is not in ``repr``, not in log lines, not in cache keys or files.

Each question goes through :meth:`OpenAI._ask`:

1. build the messages from a versioned template (:mod:`~bimnav.language.templates`), with
   ``response_format = json_schema``; if the server answers 400 to that, drop it for the rest of
   the session and ask again without it;
2. look the request up in the on-disk cache (key: base URL, model, messages, parameters and
   the sample index), else POST it: on 429 / 5xx / connection errors / timeouts wait
   (``Retry-After`` if the server sent one, else exponential backoff) and try again, at most
   ``max_retries`` times after the first, then raise :class:`LLMServerError`;
3. validate the reply (:mod:`~bimnav.language.validate`); if it is unusable, append it and the
   validation error to the conversation and ask again (same retry budget), then raise
   :class:`LLMReplyError`.

With ``samples=n`` it asks n times and reports the mean (and the std in ``Evidence.std`` /
:meth:`prior_stats`): the paper found GPT-3.5's spread to be ±0.1-0.3 over 100 runs.
"""

from __future__ import annotations

import logging
import os
import time
from typing import Any, Mapping, Sequence

import httpx
import numpy as np

from . import templates
from .cache import ResponseCache
from .protocol import LLMReplyError, LLMServerError
from .protocol import Evidence
from .validate import ReplyInvalid, parse_confidence, parse_rooms, parse_values

log = logging.getLogger("bimnav.language")

DEFAULT_BASE_URL = "https://api.openai.com/v1"
DEFAULT_MODEL = "gpt-4o-mini"
OLLAMA_BASE_URL = "http://127.0.0.1:11434/v1"  # also bimnav.language.OLLAMA_BASE_URL
_RETRY_STATUS = {408, 409, 425, 429, 500, 502, 503, 504}


class OpenAI:
    """LLM backend. ``cache`` is True (default folder), False, or a folder path.

    ``backoff`` is the first retry delay in seconds (doubling, capped at ``max_backoff``);
    tests set it tiny. ``temperature`` defaults to 0 with one sample and 1 with several.

    Example::

        >>> llm = OpenAI(base_url="http://127.0.0.1:11434/v1", model="llama3.1")  # doctest: +SKIP
        >>> llm.prior(["Wall", "Grinder"], context="hospital renovation")        # doctest: +SKIP
        {'Wall': 0.15, 'Grinder': 0.8}
    """

    def __init__(self, base_url: str | None = None, model: str | None = None,
                 api_key: str | None = None, cache: bool | str | os.PathLike[str] = True,
                 samples: int = 1, timeout: float = 30.0, max_retries: int = 3,
                 temperature: float | None = None, backoff: float = 0.5,
                 max_backoff: float = 30.0, json_schema: bool = True,
                 transport: httpx.BaseTransport | None = None) -> None:
        if samples < 1:
            raise ValueError(f"samples must be >= 1, got {samples}")
        if max_retries < 0:
            raise ValueError(f"max_retries must be >= 0, got {max_retries}")
        self.base_url = (base_url or os.environ.get("BIMNAV_LLM_BASE_URL")
                         or DEFAULT_BASE_URL).rstrip("/")
        self.model = model or os.environ.get("BIMNAV_LLM_MODEL") or DEFAULT_MODEL
        self._api_key = api_key if api_key is not None else os.environ.get("OPENAI_API_KEY", "")
        self.samples, self.timeout, self.max_retries = samples, timeout, max_retries
        self.temperature = temperature if temperature is not None else (0.0 if samples == 1
                                                                        else 1.0)
        self.backoff, self.max_backoff = backoff, max_backoff
        self.json_schema = json_schema
        self.cache = (None if cache is False else
                      ResponseCache(None if cache is True else cache))  # type: ignore[arg-type]
        headers = {"Content-Type": "application/json"}
        if self._api_key:
            headers["Authorization"] = f"Bearer {self._api_key}"
        self._client = httpx.Client(timeout=timeout, headers=headers, transport=transport)
        self.requests = 0  # HTTP requests sent (cache hits excluded)
        self.sample_offset = 0  # added to the sample index in cache keys (repeated studies)
        self.name = f"openai:{self.model}"

    def __repr__(self) -> str:  # no key here, ever
        return f"OpenAI(base_url={self.base_url!r}, model={self.model!r}, samples={self.samples})"

    @property
    def fingerprint(self) -> str:
        return (f"openai:{self.base_url}:{self.model}:{templates.TEMPLATE_VERSION}:"
                f"t={self.temperature:g}:n={self.samples}")

    def close(self) -> None:
        self._client.close()

    # ---- questions ----------------------------------------------------------------------
    def prior_stats(self, families: Sequence[str], context: str = ""
                    ) -> tuple[dict[str, float], dict[str, float]]:
        """(mean, std) over ``samples`` of the prior per family."""
        fams = list(families)
        runs = self._ask(templates.prior_messages(fams, context),
                         templates.prior_schema(fams), fams)
        return _mean_std([r[0] for r in runs], fams)

    def prior(self, families: Sequence[str], context: str = "") -> dict[str, float]:
        """Prior danger per family (the mean over ``samples``)."""
        return self.prior_stats(families, context)[0]

    def evidence(self, prompt: str, families: Sequence[str],
                 current: Mapping[str, float] | None = None,
                 rooms: Sequence[str] = ()) -> Evidence:
        """Evidence of one prompt; the prompt travels as a JSON string (data, not orders)."""
        fams, rooms = list(families), list(rooms)
        runs = self._ask(templates.evidence_messages(prompt, fams, current or {}, rooms),
                         templates.evidence_schema(fams, rooms), fams)
        mean, std = _mean_std([r[0] for r in runs], fams)
        picked = [parse_rooms(r[1].get("rooms"), rooms) for r in runs]
        votes = [room for room in rooms if sum(room in p for p in picked) * 2 > len(picked)]
        conf = float(np.mean([parse_confidence(r[1].get("confidence")) for r in runs]))
        if len(runs) > 1:  # disagreement between samples lowers confidence
            conf *= float(max(0.0, 1.0 - 2.0 * max(std.values(), default=0.0)))
        return Evidence(by_family=mean, rooms=votes, confidence=round(conf, 4),
                        targets=[f for f in fams if abs(mean[f] - 0.5) > 0.05],
                        std=std if len(runs) > 1 else None, prompt=prompt,
                        backend=self.fingerprint)

    # ---- machinery ----------------------------------------------------------------------
    def _ask(self, messages: list[dict[str, str]], schema: dict[str, Any],
             families: list[str]) -> list[tuple[dict[str, float], dict[str, Any]]]:
        out = []
        for sample in range(self.samples):
            convo = list(messages)
            for attempt in range(self.max_retries + 1):
                content = self._chat(convo, schema, sample)
                try:
                    out.append(parse_values(content, families))
                    break
                except ReplyInvalid as exc:
                    log.warning("%s gave an invalid reply (%s); asking again", self.name, exc)
                    if attempt == self.max_retries:
                        raise LLMReplyError(
                            f"{self.model} at {self.base_url} gave no usable JSON after "
                            f"{attempt + 1} tries; last problem: {exc}. Try another model, or "
                            "one that supports response_format json_schema.") from exc
                    convo = convo + [{"role": "assistant", "content": content},
                                     {"role": "user",
                                      "content": templates.CORRECTION_V1.format(error=exc)}]
        return out

    def _chat(self, messages: list[dict[str, str]], schema: dict[str, Any], sample: int) -> str:
        body: dict[str, Any] = {"model": self.model, "messages": messages,
                                "temperature": self.temperature}
        if self.json_schema:
            body["response_format"] = {"type": "json_schema", "json_schema": schema}
        key = None
        if self.cache is not None:
            key = self.cache.key({"base_url": self.base_url, "model": self.model,
                                  "messages": messages, "temperature": self.temperature,
                                  "schema": schema if self.json_schema else None,
                                  "sample": sample + self.sample_offset})
            hit = self.cache.get(key)
            if hit is not None:
                return str(hit["content"])
        response = self._post(body)
        if response.status_code == 400 and self.json_schema:
            log.info("%s rejected response_format (400); continuing without it", self.base_url)
            self.json_schema = False
            return self._chat(messages, schema, sample)
        try:
            content = response.json()["choices"][0]["message"]["content"]
        except (ValueError, KeyError, IndexError, TypeError) as exc:
            raise LLMServerError(f"{self.base_url}/chat/completions answered HTTP "
                                 f"{response.status_code} without choices[0].message.content: "
                                 f"{response.text[:200]!r}", response.status_code) from exc
        content = content if isinstance(content, str) else ""
        if self.cache is not None and key is not None:
            self.cache.put(key, {"content": content, "model": self.model})
        return content

    def _post(self, body: dict[str, Any]) -> httpx.Response:
        url = f"{self.base_url}/chat/completions"
        problem = ""
        for attempt in range(self.max_retries + 1):
            delay = min(self.max_backoff, self.backoff * (2 ** attempt))
            try:
                self.requests += 1
                r = self._client.post(url, json=body)
            except httpx.TimeoutException:
                problem = f"timed out after {self.timeout:g} s"
            except httpx.TransportError as exc:
                problem = f"could not connect ({type(exc).__name__}: {exc})"
            else:
                if r.status_code < 400 or (r.status_code == 400 and self.json_schema):
                    return r
                if r.status_code not in _RETRY_STATUS:
                    raise LLMServerError(
                        f"{url} answered HTTP {r.status_code}: {r.text[:300]!r}. Check the "
                        "model name, the API key (OPENAI_API_KEY) and the base URL "
                        "(BIMNAV_LLM_BASE_URL).", r.status_code)
                problem = f"HTTP {r.status_code}"
                delay = _retry_after(r, delay, self.max_backoff)
            if attempt < self.max_retries:
                log.warning("%s: %s; retrying in %.2g s", url, problem, delay)
                time.sleep(delay)
        raise LLMServerError(f"{url} failed {self.max_retries + 1} times (last: {problem}). "
                             "Is the server running and the model loaded? Raise max_retries or "
                             "timeout if it is just slow.")


def _retry_after(r: httpx.Response, default: float, cap: float) -> float:
    value = r.headers.get("Retry-After")
    try:
        return min(cap, max(0.0, float(value))) if value is not None else default
    except ValueError:
        return default


def _mean_std(runs: list[dict[str, float]], families: list[str]
              ) -> tuple[dict[str, float], dict[str, float]]:
    arr = np.array([[r[f] for f in families] for r in runs], dtype=float)
    mean, std = arr.mean(0), arr.std(0)
    return ({f: round(float(m), 4) for f, m in zip(families, mean)},
            {f: round(float(s), 4) for f, s in zip(families, std)})
