"""Sign accuracy and neutral movement of the embedded backend on labelled prompt sets.

    python scripts/eval_language.py                 # dev, held-out, fresh, dev-extra
    python scripts/eval_language.py --misses        # also print every miss
    python scripts/eval_language.py --sets tests/data/prompts_blind.jsonl
    python scripts/eval_language.py --head rules      # scorer-v3, the rules alone

Uses the same rule as tests/test_language_embedded.py: a prompt's value is its target
family's evidence (or the mean over the families when it targets none), and its sign must
match the label; neutral prompts may move a 0.5 prior by less than 0.1.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from bimnav.fusion import Belief
from bimnav.language import get_backend

ROOT = Path(__file__).resolve().parent.parent
FAMILIES = ["Wall", "Grinder", "Chainsaw", "Robot", "Chair", "Forklift", "Scaffold",
            "Welding machine", "Excavator", "Ladder", "Door", "Column", "Window", "Table"]
ROOMS = ["A", "B", "C", "Kitchen", "Cafeteria", "Bathroom", "Garden", "Corridor", "Lobby"]
DEFAULT_SETS = [ROOT.parent / "shared" / "nlp" / "prompts_dev.jsonl",
                ROOT / "tests" / "data" / "prompts_heldout.jsonl",
                ROOT / "tests" / "data" / "prompts_fresh.jsonl",
                ROOT / "tests" / "data" / "prompts_dev_extra.jsonl"]


def load(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def families_for(data: list[dict]) -> list[str]:
    """The standard families plus any other family a set names as a target."""
    extra = [r["target"] for r in data if r.get("target") and r["target"] not in FAMILIES]
    return FAMILIES + list(dict.fromkeys(extra))


def evaluate(backend, data: list[dict]) -> dict:
    polar, misses, low_wrong, low = 0, [], 0, 0
    worst = 0.0
    fams = families_for(data)
    for rec in data:
        ev = backend.evidence(rec["prompt"], fams, rooms=ROOMS)
        vals = ev.by_family
        v = vals[rec["target"]] if rec.get("target") else float(np.mean(list(vals.values())))
        if rec["direction"] in (1, -1):
            polar += 1
            ok = v > 0.5 if rec["direction"] == 1 else v < 0.5
            low += ev.low_confidence
            if not ok:
                misses.append((rec["prompt"], rec["direction"], round(v, 3), ev.confidence,
                               ev.notes[-1]))
                low_wrong += ev.low_confidence
        else:
            b = Belief({f: 0.5 for f in fams})
            b.tell(rec["prompt"], backend=backend, authority=5)
            move = max(abs(p - 0.5) for p in b.posterior.values())
            if move > worst:
                worst = move
            if move >= 0.1:
                misses.append((rec["prompt"], 0, round(move, 3), ev.confidence, ev.notes[-1]))
    right = polar - sum(1 for m in misses if m[1] != 0)
    return {"polar": polar, "right": right, "acc": right / max(polar, 1), "neutral": worst,
            "misses": misses, "low": low, "low_wrong": low_wrong}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sets", nargs="*", type=Path, default=None)
    ap.add_argument("--misses", action="store_true")
    ap.add_argument("--head", default=None,
                    help="'rules' (scorer-v3), a tuned head .npz, or a frozen-feature head .npz")
    args = ap.parse_args()
    t0 = time.perf_counter()
    if args.head is None:
        backend = get_backend("embedded")
    else:
        from bimnav.language.embedded import Embedded
        from bimnav.language.head import PolarityHead
        from bimnav.language.tuned import TunedHead

        if args.head == "rules":
            backend = Embedded(head=False)
        else:
            try:
                backend = Embedded(head=TunedHead.load(args.head))
            except Exception:
                backend = Embedded(head=PolarityHead.load(args.head))
    print(f"backend {backend.fingerprint} loaded in {time.perf_counter() - t0:.2f} s")
    for path in args.sets or DEFAULT_SETS:
        if not path.exists():
            print(f"{path.name}: missing")
            continue
        t0 = time.perf_counter()
        r = evaluate(backend, load(path))
        dt = time.perf_counter() - t0
        print(f"{path.name}: {r['right']}/{r['polar']} = {r['acc']:.1%} sign right; "
              f"neutral max move {r['neutral']:.3f}; low-confidence {r['low']} "
              f"(of misses {r['low_wrong']}); {dt:.1f} s")
        if args.misses:
            for m in r["misses"]:
                print("   MISS", m)
    return 0


if __name__ == "__main__":
    sys.exit(main())
