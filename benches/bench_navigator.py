"""Navigator replanning latency: a prompt + replan, and one moved obstacle + replan.

Scene: a 1000 x 1000 grid at 0.05 m (50 m square) with 100 fixed-seed objects
(benches/maps.py, boxes and stars 0.2-2 m) in 10 families, planned corner to corner.
The language backend is :class:`bimnav.language.Fixed`, so the figures exclude the LLM's
own time (the embedded backend's is in the language section of benches/README.md).

    python benches/bench_navigator.py                  # full run, prints a markdown table
    python benches/bench_navigator.py --quick          # 300 x 300, a few repeats
    python benches/bench_navigator.py --json out.json

Each figure is the median over ``--repeats`` runs after one warm-up. "tell + replan"
alternates a dangerous and a safe prompt, so every run changes every coefficient;
"move + replan" alternates one observed object between two places on the route.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from datetime import date
from pathlib import Path
from types import SimpleNamespace

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import maps  # noqa: E402

import bimnav  # noqa: E402
from bimnav.language import Fixed  # noqa: E402

FAMILIES = [f"Family{k}" for k in range(10)]
DANGEROUS, SAFE = "The environment is incredibly dangerous", "The environment is incredibly safe"


def storey(n: int, n_objects: int) -> SimpleNamespace:
    """A storey-like object (what :class:`bimnav.Navigator` accepts besides a file)."""
    spec = maps.GridSpec(n)
    rings = maps.random_footprints(n_objects, spec, seed=7, keepout=1.0)
    objects = [SimpleNamespace(id=f"o{k}", family=FAMILIES[k % len(FAMILIES)], room=None, footprint=[r])
               for k, r in enumerate(rings)]
    grid = bimnav.Grid(origin=spec.origin, resolution=spec.resolution, shape=spec.shape)
    return SimpleNamespace(name=f"synthetic {n}x{n}", objects=objects, rooms=[], bounds=grid.bounds,
                           grid=lambda resolution, margin: grid, spec=spec)


def median_ms(times: list[float]) -> float:
    return 1000.0 * statistics.median(times)


def run(n: int, n_objects: int, repeats: int, planner: str) -> dict:
    st = storey(n, n_objects)
    backend = Fixed({f: 0.2 + 0.07 * k for k, f in enumerate(FAMILIES)},
                    evidence={DANGEROUS: {"*": 0.9}, SAFE: {"*": 0.1}})
    t0 = time.perf_counter()
    nav = bimnav.Navigator(st, backend=backend, cache_dir=False)
    build = time.perf_counter() - t0
    (sx, sy), (gx, gy) = st.spec.corner_points()
    start, goal = (sx, sy), (gx, gy)
    nav.plan(start, goal, planner=planner, snap=1.0)  # warm-up

    tell, snap, search, total, expansions = [], [], [], [], []
    for k in range(repeats + 1):
        t0 = time.perf_counter()
        nav.tell(DANGEROUS if k % 2 == 0 else SAFE, source="site manager")
        t1 = time.perf_counter()
        _ = nav.field  # the re-weight happens here (lazily, under the lock)
        t2 = time.perf_counter()
        plan = nav.plan(start, goal, planner=planner, snap=1.0)
        t3 = time.perf_counter()
        if k:  # the first run is a warm-up
            tell.append(t1 - t0), snap.append(t2 - t1), search.append(t3 - t2), total.append(t3 - t0)
            expansions.append(sum(plan.expansions))
    mid = maps.GridSpec(n).extent / 2
    boxes = [np.array([[x, y], [x + 0.8, y], [x + 0.8, y + 0.6], [x, y + 0.6]]) for x, y in ((mid, mid), (mid + 0.6, mid - 0.9))]
    nav.observe("Forklift", boxes[0], id="forklift")
    nav.plan(start, goal, planner=planner, snap=1.0)
    move, msnap, msearch, mtotal = [], [], [], []
    for k in range(repeats + 1):
        t0 = time.perf_counter()
        nav.move("forklift", boxes[(k + 1) % 2])
        t1 = time.perf_counter()
        _ = nav.field
        t2 = time.perf_counter()
        nav.plan(start, goal, planner=planner, snap=1.0)
        t3 = time.perf_counter()
        if k:
            move.append(t1 - t0), msnap.append(t2 - t1), msearch.append(t3 - t2), mtotal.append(t3 - t0)
    return {"n": n, "objects": n_objects, "families": len(FAMILIES), "planner": planner, "repeats": repeats,
            "build_ms": 1000 * build, "expansions": int(statistics.median(expansions)),
            "tell": {"total_ms": median_ms(total), "tell_ms": median_ms(tell), "reweight_ms": median_ms(snap),
                     "search_ms": median_ms(search)},
            "move": {"total_ms": median_ms(mtotal), "move_ms": median_ms(move), "snapshot_ms": median_ms(msnap),
                     "search_ms": median_ms(msearch)}}


def machine() -> str:
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return f"{date.today()}, {os.cpu_count()} cores (nproc), {cpu}, Python {platform.python_version()}, load average {load:.1f}"


def markdown(results: list[dict], where: str) -> str:
    rows = ["| planner | grid | objects | tell + replan | tell | re-weight | plan() | move + replan | move | "
            "snapshot | plan() | expansions |", "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        t, m = r["tell"], r["move"]
        rows.append(f"| {r['planner']} | {r['n']}² | {r['objects']} | **{t['total_ms']:.1f} ms** | {t['tell_ms']:.1f} | "
                    f"{t['reweight_ms']:.1f} | "
                    f"{t['search_ms']:.1f} | **{m['total_ms']:.1f} ms** | {m['move_ms']:.1f} | {m['snapshot_ms']:.1f} | "
                    f"{m['search_ms']:.1f} | {r['expansions']} |")
    return f"{where}\n\n" + "\n".join(rows) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="300x300 grid, 3 repeats")
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--planners", default="mha,risk")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args(argv)
    n, repeats = (300, 3) if args.quick else (1000, args.repeats)
    results = [run(n, 100, repeats, p) for p in args.planners.split(",")]
    where = machine()
    print(markdown(results, where))
    if args.json:
        Path(args.json).write_text(json.dumps({"machine": where, "results": results}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
