"""``bimnav demo``: the paper's three-scenario experiment on the bundled sample building."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from ._common import UsageError, emit_json

MARKER = ".bimnav-demo"  # written into the output folder: later runs may overwrite it
#: Start and goal in the sample room's own coordinates (metres from its lower-left corner),
#: as documented by scripts/make_sample_building.py.
SAMPLE_START = (0.8, 2.0)
SAMPLE_GOAL = (5.2, 2.0)


def check_out_dir(out: Path, force: bool) -> None:
    """Refuse to write into a folder that holds files bimnav did not write."""
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out} exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not (out / MARKER).exists() and not force:
        raise UsageError(f"--out {out} already holds files that bimnav demo did not write; "
                         "choose another folder or pass --force")
    out.mkdir(parents=True, exist_ok=True)
    (out / MARKER).write_text("written by `bimnav demo`; its files here may be overwritten\n")


def sample_endpoints(nav: Any) -> tuple[tuple[float, float], tuple[float, float]]:
    """World start and goal: the documented room-relative points, offset to the room."""
    from .. import bim

    start = getattr(bim, "SAMPLE_START", None)
    goal = getattr(bim, "SAMPLE_GOAL", None)
    if start is not None and goal is not None:
        return tuple(start), tuple(goal)  # type: ignore[return-value]
    rooms = dict(nav.scene.rooms)
    ring = np.vstack(rooms["Room A"]) if "Room A" in rooms else np.vstack([np.vstack(f) for f in nav.scene.footprints])
    x0, y0 = ring.min(axis=0)
    return (x0 + SAMPLE_START[0], y0 + SAMPLE_START[1]), (x0 + SAMPLE_GOAL[0], y0 + SAMPLE_GOAL[1])


def cmd_demo(args: Any) -> int:
    from .. import bim
    from ..experiment import run_experiment
    from ..navigator import Navigator

    out = Path(args.out)
    check_out_dir(out, args.force)
    t0 = time.perf_counter()
    nav = Navigator(bim.sample_path(), backend=args.backend, cache_dir=False if args.no_cache else args.cache_dir)
    start, goal = sample_endpoints(nav)
    result = run_experiment(nav, start, goal, planner=args.planner, out_dir=out)
    seconds = time.perf_counter() - t0
    if args.json:
        doc = result.to_dict()
        doc.update({"model": str(bim.sample_path()), "start": list(start), "goal": list(goal), "seconds": seconds})
        emit_json(doc)
        return 0
    print(f"bimnav demo: the paper's three scenarios on the bundled sample ({nav.scene.name}, "
          f"{len(nav.scene.footprints)} objects), backend {args.backend}, start {start} -> goal {goal}\n")
    print(result.report(paper=True))
    print()
    for name, ok in result.checks().items():
        print(f"{'PASS' if ok else 'FAIL'}  {name}")
    print(f"\nfigures in {out}/ ({len(result.figures)} files, each at 1x and @2x); {seconds:.1f} s")
    return 0
