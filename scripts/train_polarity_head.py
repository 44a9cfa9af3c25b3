"""Train the frozen-feature polarity head, scorer-v4's, now a baseline (build/polarity_head.npz).

Scorer-v5 ships the tuned head instead (scripts/train_polarity_tuned.py). Compare the two
with ``python scripts/eval_language.py --head build/polarity_head.npz --sets ...``.

    python scripts/train_polarity_head.py            # train on the corpus, write the head
    python scripts/train_polarity_head.py --cv       # also leave-one-file-out figures
    python scripts/train_polarity_head.py --cv --no-write --hidden 0   # softmax regression

The corpus is every ``training/polarity/train_*.jsonl`` (4,391 prompts written for training
by eleven writers with different briefs: danger-heavy, safe-heavy, narrative and
neutral-heavy, radio and slang, formal and permit language, everyday speech, minimal contrast
triples, conversational and reported speech, several objects in different states, terse and
non-native English, a day on site trade by trade) plus
the prompt sets the rules were already tuned on (``tests/data/prompts_{fresh,dev_extra,blind,
blind2}.jsonl``). Never trained on: ``shared/nlp/prompts_dev.jsonl`` (the issue's dev set),
``tests/data/prompts_heldout.jsonl``, ``tests/data/prompts_blind3.jsonl`` and
``tests/data/prompts_blind4.jsonl`` (measured once, after training).

A record gives one feature row per family it speaks about: its target, or, when it has none,
the prompt as a whole (or each family it names). Features come from
:meth:`bimnav.language.Embedded.features`, the function the scorer uses at run time. Rows
of plain task instructions that the scorer gates to "no information" are left out, like at
run time. Needs scipy (``pip install '.[test]'``).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import pickle
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from polarity_rows import CORPUS, LABEL, ROOT, TUNED, load, row_families, sha256  # noqa: E402

from bimnav.language.embedded import Embedded  # noqa: E402
from bimnav.language.head import CLASSES, PolarityHead, fit  # noqa: E402

OUT = ROOT / "build" / "polarity_head.npz"


def rows_of(backend: Embedded, rec: dict) -> list[np.ndarray]:
    """Feature rows of one labelled record (see the module docstring)."""
    a, fams = row_families(backend, rec)
    return [backend.features(a, f) for f in fams]


def featurise(backend: Embedded, files: list[Path], cache: Path | None) -> dict:
    """``{file: (rows, labels, record index per row)}``, memoised in ``cache``."""
    memo = pickle.loads(cache.read_bytes()) if cache and cache.exists() else {}
    out = {}
    t0 = time.perf_counter()
    for path in files:
        key = (path.name, sha256(path), backend.fingerprint.rsplit(":", 1)[0])
        if key not in memo:
            xs, ys, idx = [], [], []
            for i, rec in enumerate(load(path)):
                for row in rows_of(backend, rec):
                    xs.append(row)
                    ys.append(LABEL[rec["direction"]])
                    idx.append(i)
            memo[key] = (np.array(xs), np.array(ys), np.array(idx))
            print(f"  features of {path.name}: {len(xs)} rows "
                  f"({time.perf_counter() - t0:.0f} s)", file=sys.stderr)
        out[path] = memo[key]
    if cache:
        cache.parent.mkdir(parents=True, exist_ok=True)
        cache.write_bytes(pickle.dumps(memo))
    return out


def sign_accuracy(head: PolarityHead, x: np.ndarray, y: np.ndarray) -> tuple[float, int, int]:
    """Sign right on polar rows (after the scorer's dead zone), and how many neutral rows
    would move a 0.5 prior by 0.1 or more (at full weight), of how many."""
    d = head.danger(x)
    dz = np.sign(d) * np.maximum(0.0, np.abs(d) - 0.2) / 0.8
    polar = y != 1
    want = np.where(y == 2, 1.0, -1.0)
    acc = float((np.sign(dz[polar]) == want[polar]).mean()) if polar.any() else 1.0
    moved = int((0.48 * np.abs(dz[~polar]) >= 0.1).sum())
    return acc, moved, int((~polar).sum())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cv", action="store_true", help="leave-one-file-out figures")
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--hidden", type=int, default=64, help="hidden units (0: linear)")
    ap.add_argument("--l2", type=float, default=1e-3)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--cache", type=Path,
                    default=ROOT / "build" / "polarity-features.pkl")
    args = ap.parse_args()
    backend = Embedded(head=False)
    files = CORPUS + [p for p in TUNED if p.exists()]
    if not CORPUS:
        print("no training/polarity/train_*.jsonl found", file=sys.stderr)
        return 2
    data = featurise(backend, files, args.cache)
    seeds = tuple(range(args.seeds))

    def train(paths: list[Path]) -> PolarityHead:
        x = np.concatenate([data[p][0] for p in paths])
        y = np.concatenate([data[p][1] for p in paths])
        return PolarityHead(fit(x, y, args.hidden, args.l2, seeds))

    cv = {}
    if args.cv:
        print(f"leave-one-file-out, hidden={args.hidden} l2={args.l2} seeds={args.seeds}")
        for held in files:
            head = train([p for p in files if p != held])
            acc, moved, n0 = sign_accuracy(head, data[held][0], data[held][1])
            cv[held.name] = {"sign_right": round(acc, 4), "neutral_moved": moved,
                             "neutral": n0}
            print(f"  {held.name:28s} sign right {acc:6.1%}   neutral moving >= 0.1: "
                  f"{moved}/{n0}", flush=True)
        mean = float(np.mean([v["sign_right"] for v in cv.values()]))
        print(f"  mean sign right {mean:.1%}")
    if args.no_write:
        return 0
    head = train(files)
    counts = {p.name: {c: int((data[p][1] == i).sum()) for i, c in enumerate(CLASSES)}
              for p in files}
    head.meta = {
        "trained": _dt.date.today().isoformat(),
        "files": {p.name: sha256(p) for p in files},
        "rows": counts,
        "hidden": args.hidden, "l2": args.l2, "seeds": list(seeds),
        "features_from": backend.fingerprint,
        "cv_leave_one_file_out": cv,
    }
    OUT.parent.mkdir(parents=True, exist_ok=True)
    head.save(OUT)
    print(f"wrote {OUT.relative_to(ROOT)} ({OUT.stat().st_size // 1024} KiB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
