#!/usr/bin/env python
"""End-to-end benchmark of bimnav's core (field + search) against what a Python user would
write instead, side by side in one run, on the fixed-seed maps of benches/maps.py.

    python benches/bench_core.py                     # full run (~1-3 min on 2 cores)
    python benches/bench_core.py --quick             # small sizes, a few seconds
    python benches/bench_core.py --sizes 500,1000 --json out.json --markdown table.md

Every figure is the median of repeated ``time.perf_counter`` timings after warm-up runs.
bimnav runs with its default rayon pool (all cores) in this process; a subprocess repeats
the bimnav field figures with ``RAYON_NUM_THREADS=1``, since the competitors are single
threaded. The search is single threaded in bimnav as in the competitors. Peak memory is
measured in a separate subprocess (``VmHWM`` from /proc/self/status).

Sections: field (bimnav.potential vs windowed scipy EDT, full-grid EDT, shapely), re-weighting
(FieldModel.evaluate vs recomputing), occupancy, shortest path (astar / mha / dijkstra vs
pyastar2d, networkx, pure-Python heapq A*), the paper prototype's scale, memory.
Targets from the core issue are printed next to the figures; they are not asserted.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import gc
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from typing import Any, Callable

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import baselines as B  # noqa: E402
import maps  # noqa: E402

D_MAX = 2.0
DECAY = 1.0
GAMMA = 5.0
W1, W2 = 1.5, 2.0
ROBOT_RADIUS = 0.15
N_FAMILIES = 10


# --------------------------------------------------------------------------------------------
# Timing
# --------------------------------------------------------------------------------------------
class NotReady(Exception):
    """bimnav raised 'not implemented yet' (the core is still being written)."""


def _call(fn: Callable[[], Any]) -> Any:
    try:
        return fn()
    except Exception as exc:  # noqa: BLE001 - turned into a table entry
        if "not implemented" in str(exc):
            raise NotReady(str(exc)) from exc
        raise


#: --smoke: one timing per measurement, no warm-up (only proves that everything runs).
SMOKE = False


def measure(fn: Callable[[], Any], *, warmup: int = 2, repeats: int | None = None, budget: float = 1.0,
            min_repeats: int = 3, max_repeats: int = 15) -> dict[str, Any]:
    """Median of repeated timings. Without ``repeats``, as many as fit in ``budget`` seconds
    (between ``min_repeats`` and ``max_repeats``), judged from the fastest warm-up run."""
    if SMOKE:
        warmup, repeats = 0, 1
    first = None
    result = None
    for k in range(max(warmup, 0)):
        t0 = time.perf_counter()
        result = _call(fn)
        dt = time.perf_counter() - t0
        first = dt if first is None else min(first, dt)
    if repeats is None:
        repeats = min_repeats if first is None else int(min(max_repeats, max(min_repeats, budget / max(first, 1e-9))))
    times = []
    gc_was = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        for _ in range(repeats):
            t0 = time.perf_counter()
            result = _call(fn)
            times.append(time.perf_counter() - t0)
    finally:
        if gc_was:
            gc.enable()
    return {"median": statistics.median(times), "min": min(times), "n": len(times), "result": result}


def bimnav_grid(spec: "maps.GridSpec"):
    """The bimnav.Grid for ``spec``; NotReady if the native module is missing or stale."""
    try:
        from bimnav.grid import Footprints  # noqa: F401
    except (ImportError, AttributeError) as exc:
        raise NotReady(f"bimnav native module not ready: {exc}") from exc
    return spec.grid()


def strip(m: dict[str, Any] | None) -> dict[str, Any] | None:
    return None if m is None else {k: v for k, v in m.items() if k != "result"}


# --------------------------------------------------------------------------------------------
# Formatting
# --------------------------------------------------------------------------------------------
def ms(t: float | None, digits: int | None = None) -> str:
    if t is None or (isinstance(t, float) and math.isnan(t)):
        return "n/a"
    v = t * 1e3
    if digits is None:
        digits = 2 if v < 10 else 1 if v < 100 else 0
    return f"{v:.{digits}f}"


def msu(t: float | None, digits: int | None = None) -> str:
    """Milliseconds with the unit, or n/a."""
    v = ms(t, digits)
    return v if v == "n/a" else f"{v} ms"


def ratio(a: float | None, b: float | None) -> str:
    """``a / b`` as '12.3×' (how many times faster b is than a)."""
    if a is None or b is None or b <= 0:
        return "n/a"
    r = a / b
    return f"{r:.2f}×" if r < 1 else f"{r:.1f}×" if r < 100 else f"{r:.0f}×"


def rate(n: int | None, t: float | None) -> str:
    if n is None or t is None or t <= 0:
        return "n/a"
    return f"{n / t / 1e6:.2f} M/s"


def table(title: str, header: list[str], rows: list[list[str]], notes: list[str] = ()) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(header)]
    out = [f"### {title}", ""]
    out.append("| " + " | ".join(h.ljust(w) for h, w in zip(header, widths)) + " |")
    out.append("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        out.append("| " + " | ".join(c.ljust(w) for c, w in zip(r, widths)) + " |")
    if notes:
        out.append("")
        out.extend(f"- {n}" for n in notes)
    out.append("")
    return "\n".join(out)


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------------------------
# Cases
# --------------------------------------------------------------------------------------------
def field_case(n: int, n_obj: int):
    spec = maps.GridSpec(n)
    fps = maps.random_footprints(n_obj, spec, seed=10007 * n + n_obj)
    return spec, fps, maps.gains_for(n_obj, seed=n_obj)


def bimnav_field_timings(sizes, counts, quick: bool) -> dict[str, Any]:
    """bimnav-only field, model and occupancy timings (run in-process and in the 1-thread worker)."""

    out: dict[str, Any] = {"threads_env": os.environ.get("RAYON_NUM_THREADS")}
    try:
        bimnav_grid(maps.GridSpec(1))
    except NotReady as exc:
        return dict(out, error=str(exc), paper={"error": str(exc)})
    budget = 0.3 if quick else 1.0
    for n in sizes:
        for n_obj in counts:
            spec, fps, gains = field_case(n, n_obj)
            from bimnav.grid import Footprints

            grid = spec.grid()
            t0 = time.perf_counter()
            F = Footprints(fps)
            out[f"footprints/{n}/{n_obj}"] = time.perf_counter() - t0
            try:
                m = measure(lambda: grid.potential(F, gains, D_MAX, DECAY), budget=budget)
                out[f"field/{n}/{n_obj}"] = strip(m)
            except NotReady as exc:
                out[f"field/{n}/{n_obj}"] = {"error": str(exc)}
            if n == reweight_size(sizes):
                fam = maps.families_for(n_obj, N_FAMILIES)
                try:
                    tb = time.perf_counter()
                    model = _call(lambda: grid.field_model(F, fam, d_max=D_MAX, decay=DECAY))
                    build = time.perf_counter() - tb
                    fg = {f"F{k}": float(0.2 + 0.08 * k) for k in range(min(N_FAMILIES, n_obj))}
                    m = measure(lambda: model.evaluate(fg), budget=budget)
                    out[f"model/{n}/{n_obj}"] = dict(strip(m), build=build)
                except NotReady as exc:
                    out[f"model/{n}/{n_obj}"] = {"error": str(exc)}
                try:
                    m = measure(lambda: grid.occupancy(F, ROBOT_RADIUS), budget=budget)
                    out[f"occupancy/{n}/{n_obj}"] = strip(m)
                except NotReady as exc:
                    out[f"occupancy/{n}/{n_obj}"] = {"error": str(exc)}
    out["paper"] = paper_timings(quick)
    return out


def reweight_size(sizes) -> int:
    return 1000 if 1000 in sizes else max(sizes)


def paper_timings(quick: bool) -> dict[str, Any]:
    spec, fps = maps.paper_scale()
    try:
        grid = bimnav_grid(spec)
    except NotReady as exc:
        return {"error": str(exc)}
    from bimnav.grid import Footprints

    F = Footprints(fps)
    gains = maps.gains_for(len(fps), seed=16)
    s, g = spec.corner_points()
    res: dict[str, Any] = {"cells": spec.n * spec.n, "objects": len(fps)}

    def field():
        return grid.potential(F, gains, D_MAX, DECAY)

    def occ():
        return grid.occupancy(F, ROBOT_RADIUS)

    budget = 0.3 if quick else 1.0
    try:
        fld = _call(field)
        blk = _call(occ)
        res["field"] = strip(measure(field, warmup=3, budget=budget, max_repeats=50))
        res["occupancy"] = strip(measure(occ, warmup=3, budget=budget, max_repeats=50))
        for planner in ("astar", "mha"):
            m = measure(lambda: grid.plan(s, g, blocked=blk, field=fld, planner=planner, gamma=GAMMA, w1=W1, w2=W2),
                        warmup=3, budget=budget, max_repeats=50)
            res[planner] = dict(strip(m), expansions=int(m["result"].total_expansions), cost=m["result"].cost)

        def everything():
            f = grid.potential(F, gains, D_MAX, DECAY)
            b = grid.occupancy(F, ROBOT_RADIUS)
            return grid.plan(s, g, blocked=b, field=f, planner="mha", gamma=GAMMA, w1=W1, w2=W2)

        res["field+occupancy+mha"] = strip(measure(everything, warmup=3, budget=budget, max_repeats=50))
    except NotReady as exc:
        res["error"] = str(exc)
    return res


def run_field(sizes, counts, quick: bool, bim: dict, bim1: dict | None, results: dict) -> str:
    rows = []
    budget = 0.5 if quick else 1.5
    errors: dict[str, Any] = {}
    full_at = 1000 if 1000 in sizes else sizes[0]
    for n in sizes:
        for n_obj in counts:
            spec, fps, gains = field_case(n, n_obj)
            objs = B.prepare(fps)
            args = (objs, gains, spec.origin, spec.resolution, spec.shape, D_MAX, DECAY)
            log(f"field {n}² × {n_obj}: windowed EDT")
            win = measure(lambda: B.field_windowed_edt(*args), warmup=1, budget=budget, min_repeats=3, max_repeats=7)
            full = shp = None
            if n == full_at and n_obj <= 100:
                log(f"field {n}² × {n_obj}: full-grid EDT")
                full = measure(lambda: B.field_full_edt(*args), warmup=0, repeats=1 if n_obj > 10 and not quick else 3)
            if n == full_at and n_obj == (100 if 100 in counts else counts[-1]):
                log(f"field {n}² × {n_obj}: shapely")
                shp = measure(lambda: B.field_shapely(*args), warmup=0, repeats=3)
                exact = shp["result"]
                errors["case"] = f"{n}² × {n_obj} objects"
                errors["edt_field_max_abs"] = float(np.abs(win["result"] - exact).max())
                errors["edt_field_p99_abs"] = float(np.quantile(np.abs(win["result"] - exact)[exact > 0], 0.99))
                errors["edt_dist_max_abs_m"] = B.edt_distance_error(objs, spec.origin, spec.resolution, spec.shape, D_MAX)
                try:
                    mine = _call(lambda: bimnav_grid(spec).potential(fps, gains, D_MAX, DECAY))
                    errors["bimnav_field_max_abs"] = float(np.abs(mine - exact).max())
                except NotReady:
                    errors["bimnav_field_max_abs"] = None
            b = bim.get(f"field/{n}/{n_obj}", {})
            b1 = (bim1 or {}).get(f"field/{n}/{n_obj}", {})
            tb, tb1 = b.get("median"), b1.get("median")
            results.setdefault("field", {})[f"{n}/{n_obj}"] = {
                "bimnav": b, "bimnav_1t": b1 or None, "windowed_edt": strip(win), "full_edt": strip(full), "shapely": strip(shp),
                "footprints_s": bim.get(f"footprints/{n}/{n_obj}"),
            }
            target = ""
            if n == 1000 and n_obj == 100:
                target = "≤ 10 ms, ≥ 8×"
            elif n == 1000 and n_obj == 500:
                target = "≤ 35 ms, ≥ 8×"
            elif n == 1000:
                target = "≥ 8×"
            rows.append([
                f"{n}²", str(n_obj), ms(tb), ms(tb1), ms(win["median"]), ratio(win["median"], tb), ratio(win["median"], tb1),
                ms(full["median"] if full else None), ratio(full["median"], tb) if full else "",
                ms(shp["median"] if shp else None), ratio(shp["median"], tb) if shp else "",
                ms(bim.get(f"footprints/{n}/{n_obj}")), target,
            ])
    results["field_errors"] = errors
    notes = [
        f"d_max {D_MAX} m, decay λ = {DECAY} m, 0.05 m cells; objects: boxes and non-convex stars 0.2–2 m across, gains in [0.2, 1].",
        "bimnav = default rayon pool (all cores of this machine); 1T = RAYON_NUM_THREADS=1 subprocess. ×win = windowed EDT time / bimnav time.",
        "Windowed and full-grid EDT are pixel-quantised (object rasterised with Pillow's polygon fill, distance between cell centres): "
        "approximate. Windowed EDT vs exact ("
        + (errors.get("case", "n/a")) + f"): max |ΔG| = {errors.get('edt_field_max_abs', float('nan')):.3f}, "
        f"99th pct |ΔG| = {errors.get('edt_field_p99_abs', float('nan')):.3f}, max |ΔD| = {errors.get('edt_dist_max_abs_m', float('nan')):.3f} m "
        "(thin star spikes narrower than a cell vanish from the raster; cells flip across the d_max cut).",
        "shapely = exact shapely.distance from every cell centre of each object's window (bbox + d_max): the reference; "
        + (f"bimnav vs shapely max |ΔG| = {errors['bimnav_field_max_abs']:.2e}." if errors.get("bimnav_field_max_abs") is not None else "bimnav vs shapely: n/a."),
        "Footprints = one-off bimnav.grid.Footprints(list) validation/conversion, not included in the bimnav column "
        "(the competitors' shapely polygons are also prepared outside the timing).",
    ]
    header = ["grid", "objects", "bimnav ms", "bimnav 1T ms", "win EDT ms", "×win", "×win 1T", "full EDT ms", "×full", "shapely ms", "×shapely", "Footprints ms", "target"]
    return table("Field: bimnav.potential vs scipy EDT and shapely", header, rows, notes)


def run_reweight(sizes, counts, bim: dict, bim1: dict | None, results: dict) -> str:
    n = reweight_size(sizes)
    rows = []
    for n_obj in counts:
        m = bim.get(f"model/{n}/{n_obj}", {})
        m1 = (bim1 or {}).get(f"model/{n}/{n_obj}", {})
        p = bim.get(f"field/{n}/{n_obj}", {})
        p1 = (bim1 or {}).get(f"field/{n}/{n_obj}", {})
        o = bim.get(f"occupancy/{n}/{n_obj}", {})
        o1 = (bim1 or {}).get(f"occupancy/{n}/{n_obj}", {})
        rows.append([
            f"{n}²", str(n_obj), str(N_FAMILIES), ms(m.get("median")), ms(m1.get("median")), ms(p.get("median")),
            ratio(p.get("median"), m.get("median")), ms(m.get("build")), ms(o.get("median")), ms(o1.get("median")),
            "≤ 3 ms" if n == 1000 else "",
        ])
    results["reweight"] = {f"{n}/{c}": {"model": bim.get(f"model/{n}/{c}"), "model_1t": (bim1 or {}).get(f"model/{n}/{c}"),
                                        "occupancy": bim.get(f"occupancy/{n}/{c}"), "occupancy_1t": (bim1 or {}).get(f"occupancy/{n}/{c}")}
                           for c in counts}
    header = ["grid", "objects", "families", "evaluate ms", "evaluate 1T ms", "potential ms", "×", "model build ms", "occupancy ms", "occupancy 1T ms", "target"]
    notes = ["evaluate = FieldModel.evaluate(gains per family) on the cached distances; potential = recomputing grid.potential from the geometry.",
             f"occupancy = grid.occupancy(robot_radius={ROBOT_RADIUS} m) on the same objects."]
    return table("Re-weighting (FieldModel.evaluate) and occupancy", header, rows, notes)


def _plan(grid, s, g, blocked, field, planner):
    return grid.plan(s, g, blocked=blocked, field=field, planner=planner, gamma=GAMMA, w1=W1, w2=W2)


def run_search(sizes, quick: bool, results: dict) -> str:
    try:
        import pyastar2d  # noqa: F401
        have_pa2d = True
    except ImportError:
        have_pa2d = False
    try:
        import networkx  # noqa: F401
        have_nx = True
    except ImportError:
        have_nx = False
    slow_max = min(sizes) if quick else 500  # networkx and heapq A* only up to this size
    rows = []
    checks: list[str] = []
    budget = 0.5 if quick else 1.5
    for n in sizes:
        spec = maps.GridSpec(n)
        blocked = maps.random_occupancy(n, seed=n)
        smooth = maps.smooth_field(n, seed=n)
        try:
            grid = bimnav_grid(spec)
        except NotReady:
            grid = None
        s_pt, g_pt = spec.corner_points()
        s_cell, g_cell = spec.corners()
        G = None
        for kind, field in (("uniform", None), ("weighted", smooth)):
            gamma = GAMMA if field is not None else 0.0
            rec: dict[str, Any] = {}
            log(f"search {n}² {kind}")
            for planner in ("astar", "mha", "dijkstra"):
                try:
                    if grid is None:
                        raise NotReady("bimnav native module not ready")
                    m = measure(lambda: _plan(grid, s_pt, g_pt, blocked, field, planner), warmup=1, budget=budget, max_repeats=9)
                    p = m["result"]
                    rec[planner] = dict(strip(m), expansions=p.total_expansions, per_queue=list(p.expansions), cost=p.cost, length=p.length)
                except NotReady as exc:
                    rec[planner] = {"error": str(exc)}
            if have_pa2d:
                w = B.pyastar2d_weights(blocked, field, gamma)
                m = measure(lambda: B.pyastar2d_path(w, s_cell, g_cell), warmup=1, budget=budget, max_repeats=9)
                cnt = B.pyastar2d_count(w, s_cell, g_cell)
                path = m["result"]
                entry = dict(strip(m), cells=len(path))
                if cnt is not None and cnt[2] is not None and np.array_equal(cnt[2], path):
                    entry.update(expansions=cnt[0], distinct=cnt[1], counted=True)
                else:
                    entry.update(expansions=None, counted=False)
                rec["pyastar2d"] = entry
            if n <= slow_max:
                log(f"search {n}² {kind}: heapq A*")
                m = measure(lambda: B.heapq_astar(blocked, s_cell, g_cell, spec.resolution, field, gamma), warmup=0, repeats=1 if not quick else 2)
                cost, exp, _cells = m["result"]
                rec["heapq"] = dict(strip(m), expansions=exp, cost=cost)
                if have_nx:
                    if G is None:
                        log(f"search {n}² {kind}: building the networkx graph")
                        tb = time.perf_counter()
                        G = B.nx_grid_graph(blocked)
                        rec["nx_build_s"] = time.perf_counter() - tb
                    log(f"search {n}² {kind}: networkx")
                    m = measure(lambda: B.nx_astar(G, blocked.shape, s_cell, g_cell, spec.resolution, field, gamma), warmup=0, repeats=1 if not quick else 2)
                    rec["networkx"] = dict(strip(m), cost=m["result"][0])
                    if not SMOKE:  # expansions: a separate, untimed run with a counting weight callback
                        rec["networkx"]["expansions"] = B.nx_astar_expansions(G, blocked.shape, s_cell, g_cell, spec.resolution, field, gamma)
            # correctness cross-checks (exact optimal costs on the same graph)
            a = rec.get("astar", {})
            if "cost" in a:
                for other in ("dijkstra", "heapq", "networkx"):
                    c = rec.get(other, {}).get("cost")
                    if c is not None and not math.isclose(c, a["cost"], rel_tol=1e-9, abs_tol=1e-9):
                        checks.append(f"MISMATCH {n}² {kind}: astar cost {a['cost']:.9f} vs {other} {c:.9f}")
                mc = rec.get("mha", {}).get("cost")
                if mc is not None and mc > W1 * W2 * a["cost"] * (1 + 1e-9):
                    checks.append(f"BOUND VIOLATED {n}² {kind}: mha cost {mc:.6f} > w1·w2·astar {W1 * W2 * a['cost']:.6f}")
            results.setdefault("search", {})[f"{n}/{kind}"] = rec
            rows.extend(search_rows(n, kind, rec))
    results["search_checks"] = checks
    header = ["grid", "cost", "planner", "ms", "expansions", "exp/s", "× vs bimnav astar (time)", "cost", "note"]
    notes = [
        f"20 % random obstacle cells, corner to corner, 0.05 m cells; weighted = smooth field in [0, 1] with γ = {GAMMA}, edge cost s·(1 + γ·G[v]).",
        "bimnav, heapq A* and networkx search the same graph (8-connected, no corner cutting, Euclidean heuristic); their optimal costs are cross-checked: "
        + ("all agree." if not checks else "; ".join(checks)),
        "pyastar2d (C++) searches a different graph: entering a cell costs its weight (1 + γ·G, float32) whatever the direction, so diagonals cost the same as "
        "straight moves; Chebyshev heuristic; corner cutting allowed; no closed set (stale queue entries are expanded again). Its expansions are counted "
        "with a C++ re-implementation of the same loop, checked to return the identical path; they include stale re-expansions. "
        "Its 'cost' column is n/a (different cost model).",
        f"mha = shared multi-heuristic A* (w1 = {W1}, w2 = {W2}, default κ); expansions summed over its queues; bound cost ≤ w1·w2·optimal is checked.",
        "× column: that planner's time / bimnav astar's time on the same map (> 1 = slower than bimnav astar).",
        "heapq A* and networkx only at 500² and below (they are slow); the networkx graph build is not timed; one run each. "
        "networkx's expansions are counted in a separate untimed run (distinct nodes whose neighbours it scanned).",
    ]
    return table("Shortest path: bimnav vs pyastar2d, networkx, pure-Python A*", header, rows, notes)


def search_rows(n: int, kind: str, rec: dict) -> list[list[str]]:
    a = rec.get("astar", {})
    ta, ea = a.get("median"), a.get("expansions")
    rows = []
    for name, label in (("astar", "bimnav astar"), ("mha", "bimnav mha"), ("dijkstra", "bimnav dijkstra"), ("pyastar2d", "pyastar2d"),
                        ("networkx", "networkx astar"), ("heapq", "heapq A* (Python)")):
        r = rec.get(name)
        if r is None:
            continue
        if "error" in r:
            rows.append([f"{n}²", kind, label, "n/a", "", "", "", "", r["error"][:40]])
            continue
        t, e = r.get("median"), r.get("expansions")
        note = ""
        if name == "astar":
            note = "target ≥ 15 M/s, ≥ 2× pyastar2d" if n == 1000 else ""
        elif name == "mha" and ta and ea and e:
            per = (t / e) / (ta / ea)
            note = f"time/expansion {per:.2f}× astar's (target ≤ 1.5×); cost {r['cost'] / a['cost']:.3f}× optimal"
        elif name == "pyastar2d":
            if e is not None:
                note = f"{r['distinct']:,} distinct cells; path {r['cells']} cells"
            else:
                note = "expansions n/a (no C++ compiler or path mismatch)"
        elif name == "networkx" and "nx_build_s" in rec:
            note = f"graph build {rec['nx_build_s']:.1f} s (untimed)"
        cost = r.get("cost")
        rows.append([f"{n}²", kind, label, ms(t), f"{e:,}" if e else "n/a", rate(e, t), ratio(t, ta) if name != "astar" else "1.0×",
                     f"{cost:.3f}" if cost is not None else "n/a", note])
    return rows


def _get(d: Any, *keys: str) -> Any:
    for k in keys:
        if not isinstance(d, dict) or k not in d or d[k] is None:
            return None
        d = d[k]
    return d


def run_targets(results: dict) -> str:
    """The issue's targets next to this run's figures (not asserted). 'met' judges the
    medians; the 'best run' column repeats the figure with the fastest run of each side
    (less sensitive to other jobs on a shared machine)."""
    rows: list[list[str]] = []

    def row(what: str, fig: Callable[[str], tuple[str, bool | None]], target: str) -> None:
        med, ok = fig("median")
        best, _ = fig("min")
        met = "—" if target.startswith("(") else "n/a" if ok is None else "✓" if ok else "✗"
        rows.append([what, med, best, target, met])

    f = results.get("field", {})
    for n_obj, limit in ((100, 0.010), (500, 0.035)):
        def fig(st, n_obj=n_obj, limit=limit):
            b = _get(f, f"1000/{n_obj}", "bimnav", st)
            b1 = _get(f, f"1000/{n_obj}", "bimnav_1t", st)
            return f"{msu(b)} (1T {msu(b1)})", None if b is None else b <= limit
        row(f"field 1000² × {n_obj} objects", fig, f"≤ {limit * 1e3:.0f} ms")
    for n_obj in (10, 100, 500):
        if _get(f, f"1000/{n_obj}", "windowed_edt") is None:
            continue

        def fig(st, n_obj=n_obj):
            b = _get(f, f"1000/{n_obj}", "bimnav", st)
            b1 = _get(f, f"1000/{n_obj}", "bimnav_1t", st)
            w = _get(f, f"1000/{n_obj}", "windowed_edt", st)
            return f"{ratio(w, b)} (1T {ratio(w, b1)})", None if b is None else w / b >= 8
        row(f"field 1000² × {n_obj}: windowed EDT time / bimnav time", fig, "≥ 8×")
    for n_obj in (100, 500):
        if f"1000/{n_obj}" not in results.get("reweight", {}):
            continue

        def fig(st, n_obj=n_obj):
            m = _get(results, "reweight", f"1000/{n_obj}", "model", st)
            m1 = _get(results, "reweight", f"1000/{n_obj}", "model_1t", st)
            return f"{msu(m)} (1T {msu(m1)})", None if m is None else m <= 0.003
        row(f"re-weight 1000² × {n_obj} objects, {N_FAMILIES} families", fig, "≤ 3 ms")
    for kind in ("uniform", "weighted"):
        a = _get(results, "search", f"1000/{kind}", "astar")
        pa = _get(results, "search", f"1000/{kind}", "pyastar2d")
        mh = _get(results, "search", f"1000/{kind}", "mha")
        if not a or "median" not in a:
            continue
        row(f"astar 1000² {kind}: expansions/s",
            lambda st, a=a: (f"{a['expansions'] / a[st] / 1e6:.1f} M/s", a["expansions"] / a[st] >= 15e6), "≥ 15 M/s")
        if pa and pa.get("median"):
            row(f"astar 1000² {kind}: pyastar2d time / astar time",
                lambda st, a=a, pa=pa: (ratio(pa[st], a[st]), pa[st] / a[st] >= 2), "≥ 2×")
            if pa.get("expansions"):
                def fig(st, a=a, pa=pa):
                    mine, theirs = a["expansions"] / a[st], pa["expansions"] / pa[st]
                    return f"{mine / theirs:.2f}× ({mine / 1e6:.1f} vs {theirs / 1e6:.1f} M/s)", None
                row(f"astar 1000² {kind}: expansions/s / pyastar2d's (different graphs)", fig, "(information)")
        if mh and mh.get("median") and mh.get("expansions"):
            def fig(st, a=a, mh=mh):
                per = (mh[st] / mh["expansions"]) / (a[st] / a["expansions"])
                return f"{per:.2f}×", per <= 1.5
            row(f"mha 1000² {kind}: time per expansion / astar's", fig, "≤ 1.5×")

    def paper(st):
        p = _get(results, "paper", "default", "field+occupancy+mha", st)
        p1 = _get(results, "paper", "single_thread", "field+occupancy+mha", st)
        return f"{msu(p, 2)} (1T {msu(p1, 2)})", None if p is None else p < 0.010
    row("paper scale (25k cells, 16 objects): field + occupancy + mha", paper, "< 10 ms")
    mem = results.get("memory", {})
    if "hwm" in mem:
        row(f"memory {int(math.isqrt(mem['cells']))}² × {mem['objects']:,} objects: potential + occupancy peak RSS",
            lambda st: (f"{mem['hwm'] / (1 << 20):.0f} MB", mem["hwm"] < (1 << 30)), "< 1024 MB")
    checks = results.get("search_checks")
    if checks is not None:
        row("search oracles (astar = dijkstra = heapq = networkx cost; mha ≤ w1·w2·opt)",
            lambda st: ("all agree" if not checks else "; ".join(checks), not checks), "agree")
    fe = _get(results, "field_errors", "bimnav_field_max_abs")
    if fe is not None:
        row("field vs shapely exact, max |ΔG|", lambda st: (f"{fe:.1e}", fe < 1e-9), "≈ 0")
    header = ["what", "measured (medians)", "best run", "target", "met"]
    results["targets"] = [dict(zip(header, r)) for r in rows]
    return table("Targets of the core issue (not asserted)", header, rows,
                 ["1T = RAYON_NUM_THREADS=1; the other figures use the default pool (all cores). 'met' judges the medians."])


def run_paper(bim: dict, bim1: dict | None, results: dict) -> str:
    rows = []
    for label, src in (("default pool", bim), ("RAYON_NUM_THREADS=1", bim1 or {})):
        p = src.get("paper")
        if not p:
            continue
        if "error" in p:
            rows.append([label, "n/a", "n/a", "n/a", "n/a", "n/a", p["error"][:40]])
            continue
        tot = p["field+occupancy+mha"]["median"]
        rows.append([label, ms(p["field"]["median"], 3), ms(p["occupancy"]["median"], 3), ms(p["astar"]["median"], 3),
                     ms(p["mha"]["median"], 3) + f" ({p['mha']['expansions']:,} exp)", ms(tot, 3), "< 10 ms " + ("✓" if tot < 0.010 else "✗")])
    results["paper"] = {"default": bim.get("paper"), "single_thread": (bim1 or {}).get("paper")}
    spec, fps = maps.paper_scale()
    header = ["bimnav", "field ms", "occupancy ms", "astar ms", "mha ms", "field+occ+mha ms", "target"]
    notes = [f"{spec.n}×{spec.n} = {spec.n * spec.n:,} cells at 0.05 m, {len(fps)} objects, γ = {GAMMA}, corner to corner, mha w1 = {W1}, w2 = {W2}.",
             "The paper authors' Python prototype took about 1.8 s for the field and 4.5–7 s for its MHA* on its own 25k-cell lab map "
             "(figures from the issue, not re-measured here; different map)."]
    return table("The paper prototype's scale", header, rows, notes)


# --------------------------------------------------------------------------------------------
# Memory worker
# --------------------------------------------------------------------------------------------
def _vm(key: str) -> int:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith(key + ":"):
                return int(line.split()[1]) * 1024
    return -1


def memory_worker(n: int, n_obj: int) -> dict[str, Any]:
    spec = maps.GridSpec(n)
    try:
        grid = bimnav_grid(spec)
    except NotReady as exc:
        return {"error": str(exc)}
    from bimnav.grid import Footprints

    fps = maps.random_footprints(n_obj, spec, seed=4242)
    gains = maps.gains_for(n_obj, seed=4242)
    F = Footprints(fps)
    del fps
    gc.collect()
    base = _vm("VmRSS")
    hwm0 = _vm("VmHWM")
    out: dict[str, Any] = {"cells": n * n, "objects": n_obj, "rss_before": base, "hwm_before": hwm0}
    try:
        t0 = time.perf_counter()
        field = _call(lambda: grid.potential(F, gains, D_MAX, DECAY))
        out["potential_s"] = time.perf_counter() - t0
        out["hwm_after_potential"] = _vm("VmHWM")
        t0 = time.perf_counter()
        blocked = _call(lambda: grid.occupancy(F, ROBOT_RADIUS))
        out["occupancy_s"] = time.perf_counter() - t0
        out["field_bytes"] = int(field.nbytes)
        out["blocked_bytes"] = int(blocked.nbytes)
    except NotReady as exc:
        out["error"] = str(exc)
    out["hwm"] = _vm("VmHWM")
    return out


def run_memory(quick: bool, results: dict) -> str:
    n, n_obj = (1000, 200) if quick else (4000, 2000)
    log(f"memory {n}² × {n_obj} (subprocess)")
    res = _worker(["--worker", "memory", "--mem-size", str(n), "--mem-objects", str(n_obj)], {})
    try:
        import resource

        res["children_maxrss"] = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024
    except (ImportError, OSError):
        pass
    results["memory"] = res
    if "error" in res or "hwm" not in res:
        rows = [[f"{n}²", str(n_obj), "n/a", "n/a", "n/a", "n/a", "n/a", str(res.get("error", ""))[:40]]]
    else:
        mb = 1 << 20
        rows = [[f"{n}²", f"{n_obj:,}", f"{res['rss_before'] / mb:.0f}", f"{res['hwm'] / mb:.0f}", f"{(res['hwm'] - res['rss_before']) / mb:.0f}",
                 f"{res['potential_s']:.2f}", f"{res['occupancy_s']:.2f}", "< 1024 MB " + ("✓" if res["hwm"] < 1 << 30 else "✗")]]
    header = ["grid", "objects", "RSS before MB", "peak RSS MB", "peak − before MB", "potential s", "occupancy s", "target"]
    notes = ["Measured in a fresh subprocess: peak = VmHWM from /proc/self/status after grid.potential and grid.occupancy "
             "(default rayon pool); 'before' = VmRSS after importing numpy/scipy/bimnav and building the Footprints. "
             "The float64 field alone is 8 bytes × cells (128 MB at 4000²), the bool occupancy 16 MB."]
    return table("Memory", header, rows, notes)


def _worker(args: list[str], env_extra: dict[str, str]) -> dict[str, Any]:
    env = dict(os.environ, **env_extra)
    proc = subprocess.run([sys.executable, os.path.abspath(__file__), *args], capture_output=True, text=True, env=env, timeout=900)
    if proc.returncode != 0:
        return {"error": f"worker {args[1]} failed (rc {proc.returncode}): {proc.stderr.strip().splitlines()[-1:] }"}
    return json.loads(proc.stdout.strip().splitlines()[-1])


# --------------------------------------------------------------------------------------------
# Machine
# --------------------------------------------------------------------------------------------
def machine() -> dict[str, Any]:
    info: dict[str, Any] = {"nproc": os.cpu_count(), "python": platform.python_version(), "platform": platform.platform()}
    try:
        info["affinity"] = len(os.sched_getaffinity(0))
    except AttributeError:
        pass
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    info["cpu"] = line.split(":", 1)[1].strip()
                    break
        with open("/proc/meminfo") as fh:
            info["ram_gb"] = round(int(fh.readline().split()[1]) / (1 << 20), 1)
        info["loadavg_start"] = os.getloadavg()
    except OSError:
        pass
    from importlib import metadata

    for mod in ("numpy", "scipy", "shapely", "pyastar2d", "networkx", "bimnav"):
        try:
            info[mod] = metadata.version(mod)
        except metadata.PackageNotFoundError:
            info[mod] = None
    try:
        from bimnav import _bimnav

        so = _bimnav.__file__
        info["native_module_built_utc"] = _dt.datetime.fromtimestamp(os.path.getmtime(so), _dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    except (ImportError, AttributeError, OSError):
        pass
    try:
        info["git_head"] = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=HERE, capture_output=True, text=True, timeout=10).stdout.strip() or None
    except (OSError, subprocess.SubprocessError):
        info["git_head"] = None
    info["date_utc"] = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    return info


# --------------------------------------------------------------------------------------------
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small sizes and few repeats (a few seconds)")
    ap.add_argument("--sizes", default=None, help="comma-separated grid sides in cells (default 500,1000,2000; quick: 200)")
    ap.add_argument("--objects", default=None, help="comma-separated object counts (default 10,100,500; quick: 10,50)")
    ap.add_argument("--json", default=None, help="write every figure to this JSON file")
    ap.add_argument("--markdown", default=None, help="write the tables (markdown) to this file")
    ap.add_argument("--only", default="field,reweight,search,paper,memory", help="sections to run")
    ap.add_argument("--smoke", action="store_true", help="one run per measurement, no warm-up (CI smoke test)")
    ap.add_argument("--no-single-thread", action="store_true", help="skip the RAYON_NUM_THREADS=1 subprocess")
    ap.add_argument("--worker", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--mem-size", type=int, default=4000, help=argparse.SUPPRESS)
    ap.add_argument("--mem-objects", type=int, default=2000, help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    sizes = [int(s) for s in (a.sizes or ("200" if a.quick else "500,1000,2000")).split(",")]
    counts = [int(s) for s in (a.objects or ("10,50" if a.quick else "10,100,500")).split(",")]
    only = set(a.only.split(","))
    global SMOKE
    SMOKE = SMOKE or a.smoke

    if a.worker == "memory":
        print(json.dumps(memory_worker(a.mem_size, a.mem_objects)))
        return 0
    if a.worker == "field":
        print(json.dumps(bimnav_field_timings(sizes, counts, a.quick)))
        return 0

    info = machine()
    log(f"machine: {info}")
    results: dict[str, Any] = {"machine": info, "sizes": sizes, "objects": counts, "quick": a.quick}
    t_start = time.perf_counter()
    bim = bim1 = None
    if only & {"field", "reweight", "paper"}:
        log("bimnav field timings (default pool)")
        bim = bimnav_field_timings(sizes, counts, a.quick)
        if not a.no_single_thread:
            log("bimnav field timings (RAYON_NUM_THREADS=1 subprocess)")
            wargs = ["--worker", "field", "--sizes", ",".join(map(str, sizes)), "--objects", ",".join(map(str, counts))]
            bim1 = _worker(wargs + (["--quick"] if a.quick else []) + (["--smoke"] if SMOKE else []), {"RAYON_NUM_THREADS": "1"})
            if "error" in bim1 and len(bim1) == 1:
                log(bim1["error"])
                bim1 = None
    sections = []
    if "field" in only:
        sections.append(run_field(sizes, counts, a.quick, bim, bim1, results))
    if "reweight" in only:
        sections.append(run_reweight(sizes, counts, bim, bim1, results))
    if "search" in only:
        sections.append(run_search(sizes, a.quick, results))
    if "paper" in only:
        sections.append(run_paper(bim, bim1, results))
    if "memory" in only:
        sections.append(run_memory(a.quick, results))
    sections.insert(0, run_targets(results))
    info["loadavg_end"] = os.getloadavg()
    info["wall_s"] = round(time.perf_counter() - t_start, 1)
    head = (f"Machine: {info.get('cpu', '?')}, nproc {info['nproc']}, {info.get('ram_gb', '?')} GB RAM; Python {info['python']}, "
            f"numpy {info['numpy']}, scipy {info['scipy']}, shapely {info['shapely']}, pyastar2d {info['pyastar2d']}, networkx {info['networkx']}, "
            f"bimnav {info['bimnav']} (git {info.get('git_head')}, native module built {info.get('native_module_built_utc', '?')}). Date: {info['date_utc']}. Load average at start {tuple(round(x, 2) for x in info.get('loadavg_start', ()))}, "
            f"at end {tuple(round(x, 2) for x in info['loadavg_end'])}; wall time {info['wall_s']} s.\n")
    text = head + "\n" + "\n".join(sections)
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as fh:
            fh.write(text)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(results, fh, indent=1, default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o))
    return 0


if __name__ == "__main__":
    sys.exit(main())
