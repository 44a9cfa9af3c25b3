"""``bimnav plan``, ``families``, ``field``, ``experiment`` and ``reliability``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ._common import UsageError, emit_json, jsonable, navigator, storey_arg


def cmd_plan(args: Any) -> int:
    nav = navigator(args)
    plan = nav.plan(args.start, args.goal, planner=args.planner, snap=args.snap)
    out: dict[str, Any] = plan.to_dict()
    out["seconds"] = plan.seconds
    if args.plot:
        from .. import plots

        label = "baseline A*" if args.planner == "astar" else args.planner
        out["figures"] = [str(p) for p in plots.save(plots.navigator_plan_figure(nav, [(label, plan)]), args.plot)]
    if args.export_nav2:
        from ..export import export_nav2

        out["nav2"] = {k: str(v) if k != "field_ref" else v for k, v in export_nav2(nav, args.export_nav2, plan).items()}
    if args.json:
        emit_json(out)
    else:
        print(plan.explain())
        for key in ("figures",):
            for f in out.get(key, []):
                print(f"wrote {f}")
        for f in out.get("nav2", {}).values():
            if isinstance(f, str):
                print(f"wrote {f}")
    return 0


def cmd_families(args: Any) -> int:
    nav = navigator(args)
    counts = nav.scene.counts()
    rows = [{"family": f, "count": counts.get(f, 0), "prior": nav.priors[f], "coefficient": nav.coefficients[f]}
            for f in nav.families]
    if args.json:
        emit_json({"model": args.model, "storey": nav.scene.name, "backend": args.backend, "families": rows})
        return 0
    print(f"{args.model}, storey {nav.scene.name!r} ({len(nav.scene.footprints)} objects), backend {args.backend}")
    head = f"{'family':<28}{'count':>6}{'prior':>8}" + (f"{'now':>8}" if args.prompts else "")
    print(head)
    print("-" * len(head))
    for r in rows:
        print(f"{r['family'][:27]:<28}{r['count']:>6}{r['prior']:>8.2f}" + (f"{r['coefficient']:>8.2f}" if args.prompts else ""))
    return 0


def cmd_field(args: Any) -> int:
    out = Path(args.out)
    if out.suffix.lower() not in (".npy", ".png"):
        raise UsageError(f"--out must end in .npy or .png, got {args.out!r}")
    nav = navigator(args)
    g = nav.grid
    meta = {"origin": list(g.origin), "resolution": g.resolution, "shape": list(g.shape),
            "frame": "storey world frame, metres; array [row, col] = [y, x], row 0 at the bottom (min y)",
            "params": nav.params.__dict__, "coefficients": nav.coefficients, "max": float(np.max(nav.field))}
    if out.suffix.lower() == ".npy":
        out.parent.mkdir(parents=True, exist_ok=True)
        np.save(out, np.asarray(nav.field))
        side = out.with_suffix(".json")
        side.write_text(json.dumps(jsonable(meta), indent=1) + "\n")
        files = [out, side]
    else:
        from .. import plots

        title = "potential field" + (f" after {len(args.prompts)} prompt(s)" if args.prompts else " (priors only)")
        files = plots.save(plots.navigator_field_figure(nav, title), out)
    if args.json:
        emit_json({**meta, "files": [str(f) for f in files]})
    else:
        for f in files:
            print(f"wrote {f}")
    return 0


def cmd_experiment(args: Any) -> int:
    from ..experiment import run_experiment

    nav = navigator(args)
    result = run_experiment(nav, args.start, args.goal, safe_prompt=args.safe_prompt,
                            dangerous_prompt=args.dangerous_prompt, planner=args.planner, out_dir=args.out,
                            authority=args.prompt_authority, snap=args.snap)
    if args.json:
        emit_json(result.to_dict())
        return 0
    print(result.report())
    print()
    for name, ok in result.checks().items():
        print(f"{'PASS' if ok else 'FAIL'}  {name}")
    for f in result.figures:
        print(f"wrote {f}")
    return 0


def cmd_reliability(args: Any) -> int:
    from .. import bim, language
    from .._scene import _pick_storey

    building = bim.load(args.model, slicing=args.slicing, height=args.height)
    storey = _pick_storey(building, storey_arg(args.storey))
    families = list(dict.fromkeys(str(o.family) for o in storey.objects))
    if not families:
        raise UsageError(f"{args.model}: storey {storey.name!r} has no objects, so no families to rate")
    backend = language.get_backend(args.backend)
    prompts = {"safe": args.safe_prompt, "dangerous": args.dangerous_prompt}
    study = language.reliability(backend, families, prompts=prompts, n=args.n, progress=not args.json)
    if args.json:
        stats = {c: {f: {"mean": study.mean(c, f), "std": study.std(c, f)} for f in families} for c in study.conditions}
        emit_json({"model": args.model, "storey": storey.name, "backend": args.backend, "n": args.n,
                   "prompts": prompts, "families": families, "conditions": stats})
    else:
        print(study.table())
    return 0
