"""Labelled rows of the polarity corpus, shared by the training scripts.

A record gives one row per family it speaks about: its target, or, when it has none, the
prompt as a whole (or each family it names). A row is the text that family takes its
evidence from (``Signals.segment``), the six hand-built signals of
:func:`bimnav.language.head.scalar_features`, and the label (0 safe, 1 neutral, 2 danger).
Rows of plain task instructions that the scorer gates to "no information" are left out,
like at run time. Records within cosine :data:`NEAR` of any evaluation prompt (the issue's
dev set, the held-out set, the blind sets 3 and later) are left out: the corpus writers
never saw those sets, but alike writers write alike sentences ("Go to the kitchen.").
Rows are memoised per file (name, sha256, scorer fingerprint, evaluation sets).
"""

from __future__ import annotations

import hashlib
import json
import pickle
import sys
import time
from pathlib import Path

import numpy as np

from bimnav.language.embedded import Analysis, Embedded

ROOT = Path(__file__).resolve().parent.parent
CORPUS = sorted((ROOT / "training" / "polarity").glob("train_*.jsonl"))
#: Sets the rules were tuned on before the head existed: training data too.
TUNED = [ROOT / "tests" / "data" / f"prompts_{n}.jsonl"
         for n in ("fresh", "dev_extra", "blind", "blind2")]
FAMILIES = ["Wall", "Grinder", "Chainsaw", "Robot", "Chair", "Forklift", "Scaffold",
            "Welding machine", "Excavator", "Ladder", "Door", "Column", "Window", "Table"]
LABEL = {-1: 0, 0: 1, 1: 2}
NEAR = 0.9


def evaluation_files() -> list[Path]:
    """The sets no head may be trained on."""
    data = ROOT / "tests" / "data"
    return [p for p in [ROOT.parent / "shared" / "nlp" / "prompts_dev.jsonl",
                        data / "prompts_heldout.jsonl",
                        *sorted(data.glob("prompts_blind[3-9].jsonl"))] if p.exists()]


def load(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def row_families(backend: Embedded, rec: dict) -> tuple[Analysis, list[str]]:
    """The analysed prompt of one labelled record and the families that give it a row (see
    the module docstring): one per distinct segment, gated instructions left out."""
    fams = FAMILIES + ([rec["target"]] if rec.get("target") and rec["target"] not in FAMILIES
                       else [])
    a = backend.analyse(rec["prompt"], fams)
    if rec.get("target"):
        chosen = [rec["target"]]
    else:
        named = [f for f in fams if a.per_family[f].how == "named"]
        chosen = named or [fams[0]]
    seen, out = set(), []
    for fam in chosen:
        seg = a.per_family[fam].segment
        if seg in seen or backend.gated(a, fam):
            continue
        seen.add(seg)
        out.append(fam)
    return a, out


def rows_of(backend: Embedded, rec: dict) -> list[tuple[str, np.ndarray]]:
    """``(segment, scalars)`` of one labelled record."""
    a, fams = row_families(backend, rec)
    return [(a.per_family[f].segment, backend.scalars(a, f)) for f in fams]


def corpus_rows(backend: Embedded, files: list[Path], cache: Path | None) -> dict:
    """``{file: (segments, scalars (n, 6), labels, record index per row)}``, memoised."""
    memo = pickle.loads(cache.read_bytes()) if cache and cache.exists() else {}
    out = {}
    t0 = time.perf_counter()
    held = evaluation_files()
    held_key = tuple(sha256(p) for p in held)
    held_vecs = backend.embed([r["prompt"] for p in held for r in load(p)])
    for path in files:
        key = (path.name, sha256(path), backend.fingerprint.rsplit(":", 1)[0], held_key)
        if key not in memo:
            segs, xs, ys, idx = [], [], [], []
            recs = load(path)
            near = (backend.embed([r["prompt"] for r in recs]) @ held_vecs.T).max(1) >= NEAR
            if near.any():
                print(f"  {path.name}: {int(near.sum())} records near an evaluation prompt "
                      "left out", file=sys.stderr)
            for i, rec in enumerate(recs):
                if near[i]:
                    continue
                for seg, row in rows_of(backend, rec):
                    segs.append(seg)
                    xs.append(row)
                    ys.append(LABEL[rec["direction"]])
                    idx.append(i)
            memo[key] = (segs, np.array(xs).reshape(-1, 6), np.array(ys), np.array(idx))
            print(f"  rows of {path.name}: {len(xs)} ({time.perf_counter() - t0:.0f} s)",
                  file=sys.stderr, flush=True)
            if cache:
                cache.parent.mkdir(parents=True, exist_ok=True)
                cache.write_bytes(pickle.dumps(memo))
        out[path] = memo[key]
    return out


if __name__ == "__main__":
    extra = [Path(p) for p in sys.argv[1:]]
    corpus_rows(Embedded(head=False), CORPUS + TUNED + extra, ROOT / "build" / "polarity-rows.pkl")
