"""Shared pieces of the command line: exit codes, error messages, argument types, output."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

import numpy as np

from .._errors import (
    BimLoadError,
    GoalOutOfBoundsError,
    InvalidParamsError,
    PlanningError,
    StartOutOfBoundsError,
)

EXIT_OK = 0
EXIT_OTHER = 1
EXIT_USAGE = 2
EXIT_INPUT = 3
EXIT_NO_PATH = 4

EXIT_CODES_HELP = """exit codes:
  0  success
  1  any other failure (e.g. a language backend error)
  2  bad arguments (including a start or goal outside the model)
  3  bad input file (missing, unreadable, corrupt, unsupported)
  4  no path (start or goal blocked, goal unreachable, expansion limit)"""


class UsageError(Exception):
    """A bad argument found after parsing (exit code 2)."""


def exit_code(exc: BaseException) -> int:
    """The documented exit code for an exception."""
    if isinstance(exc, (StartOutOfBoundsError, GoalOutOfBoundsError, UsageError, InvalidParamsError)):
        return EXIT_USAGE
    if isinstance(exc, PlanningError):
        return EXIT_NO_PATH
    if isinstance(exc, (BimLoadError, FileNotFoundError, IsADirectoryError, PermissionError)):
        return EXIT_INPUT
    return EXIT_OTHER


def one_line(exc: BaseException) -> str:
    """``Kind: message`` on one line."""
    text = " ".join(str(exc).split()) or exc.__class__.__name__
    if isinstance(exc, (FileNotFoundError, IsADirectoryError, PermissionError)) and getattr(exc, "filename", None):
        text = f"{exc.filename}: {exc.strerror or text}"
    kind = exc.__class__.__name__
    return text if kind in ("UsageError",) else f"{kind}: {text}"


def point(text: str) -> tuple[float, float]:
    """argparse type: ``X,Y`` in metres (write ``--start=-1.5,2`` for a negative x)."""
    try:
        x, y = (float(v) for v in text.replace(" ", "").split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y in metres (e.g. 0.8,2.0), got {text!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise argparse.ArgumentTypeError(f"coordinates must be finite, got {text!r}")
    return (x, y)


def positive(text: str) -> float:
    """argparse type: a finite number > 0."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}")
    return v


def unit_interval(text: str) -> float:
    """argparse type: a number in [0, 1]."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number in [0, 1], got {text!r}") from None
    if not 0.0 <= v <= 1.0:
        raise argparse.ArgumentTypeError(f"expected a number in [0, 1], got {text!r}")
    return v


class _PromptAction(argparse.Action):
    """``--prompt TEXT`` starts a prompt; ``--source/--authority/--reliability`` that
    follow it apply to it."""

    def __call__(self, parser: Any, namespace: Any, values: Any, option_string: str | None = None) -> None:
        prompts = list(getattr(namespace, "prompts", None) or [])
        if self.dest == "prompt":
            prompts.append({"prompt": values, "source": None, "authority": None, "reliability": 1.0})
        elif not prompts:
            parser.error(f"{option_string} must follow a --prompt")
        else:
            prompts[-1][self.dest] = values
        namespace.prompts = prompts


def add_prompt_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("prompts (repeatable; options after a --prompt apply to it)")
    g.add_argument("--prompt", action=_PromptAction, metavar="TEXT", help="a plain-language safety prompt")
    g.add_argument("--source", action=_PromptAction, metavar="NAME", help="who said it (e.g. foreman)")
    g.add_argument("--authority", action=_PromptAction, type=int, metavar="N",
                   help="the source's authority level (default: its role, e.g. foreman 2, else 0; "
                        "lowering a coefficient below its prior needs >= 1)")
    g.add_argument("--reliability", action=_PromptAction, type=unit_interval, metavar="R",
                   help="the source's reliability in [0, 1] (default 1)")
    p.set_defaults(prompts=[])


def add_output_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print machine-readable JSON on stdout")
    p.add_argument("--debug", action="store_true", help="show the full traceback on errors")


def add_model_options(p: argparse.ArgumentParser, model: bool = True) -> None:
    if model:
        p.add_argument("model", metavar="MODEL", help="building model: .ifc, .glb/.gltf, .obj/.stl/.ply, .fbx or scene .json")
    g = p.add_argument_group("model and planning")
    g.add_argument("--storey", help="storey name or index (default: the storey with objects nearest elevation 0)")
    g.add_argument("--backend", default="embedded",
                   help="language backend: embedded (offline, default), openai:MODEL, ollama:MODEL")
    g.add_argument("--resolution", type=positive, default=0.05, help="grid cell size in metres (default 0.05)")
    g.add_argument("--robot-radius", type=float, default=0.2, help="robot radius in metres (default 0.2)")
    g.add_argument("--slicing", choices=("plane", "band"), default="plane", help="footprint slicing (default plane)")
    g.add_argument("--height", type=float, default=0.3, help="slicing height above the floor in metres (default 0.3)")
    g.add_argument("--cache-dir", help="cache directory (default: the bimnav cache dir)")
    g.add_argument("--no-cache", action="store_true", help="do not read or write the prior cache")


def storey_arg(text: str | None) -> str | int | None:
    if text is None:
        return None
    return int(text) if text.lstrip("-").isdigit() else text


def navigator(args: Any, model: Any = None) -> Any:
    """A Navigator from the model options, with the prompts told."""
    from ..navigator import Navigator

    nav = Navigator(model if model is not None else args.model, storey=storey_arg(args.storey), backend=args.backend,
                    resolution=args.resolution, robot_radius=args.robot_radius, slicing=args.slicing,
                    height=args.height, cache_dir=False if args.no_cache else args.cache_dir)
    for p in getattr(args, "prompts", []):
        nav.tell(p["prompt"], source=p["source"], authority=p["authority"], reliability=p["reliability"])
    return nav


def jsonable(obj: Any) -> Any:
    """Plain JSON types; non-finite floats become null, tuple keys ``"family@room"``."""
    if isinstance(obj, dict):
        return {("@".join("" if k is None else str(k) for k in key) if isinstance(key, tuple) else str(key)): jsonable(v)
                for key, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if hasattr(obj, "__fspath__"):
        return str(obj)
    return obj


def emit_json(obj: Any) -> None:
    sys.stdout.write(json.dumps(jsonable(obj), indent=2, allow_nan=False) + "\n")
