"""Errors of the language backends, all :class:`bimnav.LanguageError` subclasses.

Each message says what to fix: which server, which model, which reply, which command.
"""

from __future__ import annotations

from .._errors import LanguageError


class ModelNotInstalledError(LanguageError, ImportError):
    """The embedded backend's weights are missing or not the validated ones."""


class LLMServerError(LanguageError):
    """The LLM server failed (connection, timeout, HTTP error) after the last retry."""

    def __init__(self, message: str, status: int | None = None) -> None:
        super().__init__(message)
        self.status = status


class LLMReplyError(LanguageError, ValueError):
    """The LLM's reply stayed invalid (not JSON, not numbers) after the last retry."""


__all__ = ["LanguageError", "ModelNotInstalledError", "LLMServerError", "LLMReplyError"]
