"""``bimnav demo``: the paper's three-scenario experiment on the bundled sample building."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from ._common import UsageError, emit_json

MARKER = ".bimnav-demo"  # written into the output folder: later runs may overwrite it


def check_out_dir(out: Path, force: bool) -> None:
    """Refuse to write into a folder that holds files bimnav did not write."""
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out} exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not (out / MARKER).exists() and not force:
        raise UsageError(f"--out {out} already holds files that bimnav demo did not write; "
                         "choose another folder or pass --force")
    out.mkdir(parents=True, exist_ok=True)
    (out / MARKER).write_text("written by `bimnav demo`; its files here may be overwritten\n")


def cmd_demo(args: Any) -> int:
    from .. import bim
    from ..experiment import run_experiment
    from ..navigator import Navigator

    out = Path(args.out)
    check_out_dir(out, args.force)
    t0 = time.perf_counter()
    nav = Navigator(bim.sample_path(), backend=args.backend, cache_dir=False if args.no_cache else args.cache_dir)
    start, goal = bim.SAMPLE_START, bim.SAMPLE_GOAL  # documented by scripts/make_sample_building.py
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
    print(f"\n{len(result.figures) // 2} figures in {out}/ (each as .png and @2x.png); {seconds:.1f} s")
    return 0
