"""The ``bimnav`` command line.

``bimnav demo`` runs the paper's experiment on the bundled sample; ``plan``, ``families``,
``field``, ``experiment`` and ``reliability`` work on any model. Every command has
``--help``, ``--json`` (machine-readable output on stdout) and ``--debug`` (tracebacks).
Errors print one line on stderr (and, with ``--json``, an ``{"error": ...}`` object on
stdout) and exit with the documented code (see ``bimnav --help``).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any, Sequence

from .._errors import GoalBlockedError, StartBlockedError
from ._common import (
    EXIT_CODES_HELP,
    EXIT_USAGE,
    add_model_options,
    add_output_options,
    add_prompt_options,
    emit_json,
    exit_code,
    one_line,
    point,
)

PLANNER_HELP = "astar (baseline shortest path), mha (SMHA* on the field, default), risk (A* optimal for the field cost)"


def _command(sub: Any, name: str, summary: str, description: str) -> argparse.ArgumentParser:
    """A subcommand whose --help ends with the exit codes."""
    return sub.add_parser(name, help=summary, description=description, epilog=EXIT_CODES_HELP,
                          formatter_class=argparse.RawDescriptionHelpFormatter)


def _add_endpoints(p: argparse.ArgumentParser) -> None:
    p.add_argument("--start", type=point, required=True, metavar="X,Y", help="start, world metres")
    p.add_argument("--goal", type=point, required=True, metavar="X,Y", help="goal, world metres")
    p.add_argument("--snap", type=float, metavar="M", help="move a blocked start/goal to a free cell within M metres")


def _add_paper_prompts(p: argparse.ArgumentParser) -> None:
    from ..experiment import DANGEROUS_PROMPT, SAFE_PROMPT

    p.add_argument("--safe-prompt", default=SAFE_PROMPT, metavar="TEXT", help=f"default: {SAFE_PROMPT!r}")
    p.add_argument("--dangerous-prompt", default=DANGEROUS_PROMPT, metavar="TEXT", help=f"default: {DANGEROUS_PROMPT!r}")


def _version() -> str:
    try:
        from .. import __version__

        return __version__
    except Exception:  # the CLI's --help must work even if the native module is broken
        return "unknown"


def build_parser() -> argparse.ArgumentParser:
    fmt = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(
        prog="bimnav", formatter_class=fmt,
        description="BIM model + plain-language safety prompts -> safe robot paths.",
        epilog=EXIT_CODES_HELP + "\n\nCoordinates are world metres in the storey's frame; write --start=-1,2 for a negative x.")
    parser.add_argument("--version", action="version", version=f"bimnav {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = _command(sub, "demo", "the paper's three-scenario experiment on the bundled sample",
                 "Run the paper's experiment (baseline A*, safe prompt, dangerous prompt) on the "
                 "bundled sample building with the offline embedded backend; print Tables 1-3 "
                 "and write Figures 3-6.")
    p.add_argument("--out", default="bimnav-demo", help="folder for the figures (default ./bimnav-demo)")
    p.add_argument("--force", action="store_true", help="write into --out even if it holds other files")
    p.add_argument("--backend", default="embedded", help="language backend (default embedded: offline, no key)")
    p.add_argument("--planner", choices=("mha", "risk"), default="mha", help="planner for the prompted scenarios")
    p.add_argument("--cache-dir", help="cache directory (default: the bimnav cache dir)")
    p.add_argument("--no-cache", action="store_true", help="do not read or write the prior cache")
    add_output_options(p)

    p = _command(sub, "plan", "plan one path, optionally after prompts",
                 "Plan a path from --start to --goal in one storey, after fusing the prompts.")
    add_model_options(p)
    _add_endpoints(p)
    p.add_argument("--planner", choices=("astar", "mha", "risk"), default="mha", help=PLANNER_HELP)
    add_prompt_options(p)
    p.add_argument("--plot", metavar="OUT.png", help="write a figure of the path over the field")
    p.add_argument("--export-nav2", metavar="DIR", help="write map.yaml/.pgm, costmap.yaml/.pgm, path.json/.csv")
    add_output_options(p)

    p = _command(sub, "families", "the families of a storey with counts and priors",
                 "List the storey's families with object counts, the backend's priors and, "
                 "after prompts, the current coefficients.")
    add_model_options(p)
    add_prompt_options(p)
    add_output_options(p)

    p = _command(sub, "field", "write the potential field (.npy + .json, or .png)",
                 "Compute the potential field after the prompts and write it as .npy (with a "
                 ".json sidecar: origin, resolution, frame) or as a .png heatmap.")
    add_model_options(p)
    p.add_argument("--out", required=True, metavar="FIELD.npy|FIELD.png", help="output file")
    add_prompt_options(p)
    add_output_options(p)

    p = _command(sub, "experiment", "the paper's evaluation on any model",
                 "Baseline A*, a safe prompt and a dangerous prompt, each alone on the priors: "
                 "Table 1 (length, MDO), Tables 2-3 (coefficients), Figures 3-6 with --out.")
    add_model_options(p)
    _add_endpoints(p)
    _add_paper_prompts(p)
    p.add_argument("--prompt-authority", type=int, metavar="N",
                   help="authority of the prompts' source (default: enough to relax coefficients)")
    p.add_argument("--planner", choices=("mha", "risk"), default="mha", help="planner for the prompted scenarios")
    p.add_argument("--out", metavar="DIR", help="folder for the figures")
    add_output_options(p)

    p = _command(sub, "reliability", "repeat prior and evidence queries (Table 5)",
                 "Ask the backend N times for the priors and for the evidence of a safe and a "
                 "dangerous prompt; print mean +- std per family (the paper's Table 5).")
    p.add_argument("model", metavar="MODEL", help="building model")
    p.add_argument("--storey", help="storey name or index")
    p.add_argument("--backend", default="embedded", help="language backend (embedded, openai:MODEL, ollama:MODEL)")
    p.add_argument("--n", type=int, default=100, help="repetitions (default 100)")
    _add_paper_prompts(p)
    p.add_argument("--slicing", choices=("plane", "band"), default="plane")
    p.add_argument("--height", type=float, default=0.3)
    add_output_options(p)
    return parser


def _run(args: argparse.Namespace) -> int:
    from . import _commands, _demo

    handlers = {"demo": _demo.cmd_demo, "plan": _commands.cmd_plan, "families": _commands.cmd_families,
                "field": _commands.cmd_field, "experiment": _commands.cmd_experiment,
                "reliability": _commands.cmd_reliability}
    if getattr(args, "n", 1) < 1:
        raise _demo.UsageError(f"--n must be >= 1, got {args.n}")
    return handlers[args.command](args)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``bimnav``; returns the exit code (see ``bimnav --help``)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help / --version (0) or a usage error (2)
        return int(exc.code or 0)
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    try:
        return _run(args)
    except KeyboardInterrupt:
        print("bimnav: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # one line, unless --debug
        if args.debug:
            raise
        code = exit_code(exc)
        message = one_line(exc)
        if isinstance(exc, (StartBlockedError, GoalBlockedError)):
            # the core's message names the Python keyword; on the command line it is a flag
            message = message.replace("pass snap=", "pass --snap M")
        print(f"bimnav {args.command}: error: {message}", file=sys.stderr)
        if args.json:
            emit_json({"error": {"type": exc.__class__.__name__, "message": message, "exit_code": code}})
        return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
