#!/usr/bin/env python
"""Latency of the embedded language backend (numpy all-MiniLM-L6-v2), printed as a table.

    python benches/bench_language.py                 # full run (~1 min on 2 cores)
    python benches/bench_language.py --quick         # fewer repeats
    python benches/bench_language.py --markdown out.md --readme   # also rewrite the section
                                                     # "Language backends" of benches/README.md

Cold start is timed in fresh subprocesses: ``import bimnav.language`` + ``Embedded()`` with an
empty cache folder (first run ever: sha256 check of the 91 MB weights, anchor vectors
encoded) and with a warm one (what every later run pays). Warm figures are medians of
``time.perf_counter`` timings after a warm-up. "evidence" is the full per-prompt path: encoder,
cue rules, situation banks, the polarity head, targeting against 14 families and 9 rooms. There is no torch here,
so no sentence-transformers column: the encoder's parity with it is a test, not a benchmark.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
FAMILIES = ["Wall", "Grinder", "Chainsaw", "Robot", "Chair", "Forklift", "Scaffold",
            "Welding machine", "Excavator", "Ladder", "Door", "Column", "Window", "Table"]
ROOMS = ["A", "B", "C", "Kitchen", "Cafeteria", "Bathroom", "Garden", "Corridor", "Lobby"]
PROMPTS = [json.loads(x)["prompt"] for x in
           (HERE.parent / "tests" / "data" / "prompts_heldout.jsonl").read_text().splitlines()]

COLD = """
import time, json
t = time.perf_counter()
import bimnav.language
from bimnav.language import Embedded
ti = time.perf_counter()
b = Embedded()
t1 = time.perf_counter()
b.evidence("The environment is incredibly dangerous", {fams})
t2 = time.perf_counter()
print(json.dumps({{"load": t1 - t, "import": ti - t, "first": t2 - t1}}))
"""


def cold(cache_dir: str) -> dict[str, float]:
    env = dict(os.environ, BIMNAV_CACHE_DIR=cache_dir)
    out = subprocess.run([sys.executable, "-c", COLD.format(fams=FAMILIES)], env=env,
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def median_ms(fn, repeats: int) -> float:
    fn()
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1000 * statistics.median(times)


def machine() -> str:
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{os.cpu_count()} cores (nproc), {cpu}, Python {platform.python_version()}"


def run(quick: bool) -> list[tuple[str, float, str]]:
    reps = 5 if quick else 20
    rows: list[tuple[str, float, str]] = []
    with tempfile.TemporaryDirectory() as empty:
        c = cold(empty)
        rows.append(("cold start, first run (hash check + anchors + banks)", 1000 * c["load"],
                     "import + Embedded(), empty cache"))
    warm_dir = tempfile.mkdtemp()
    cold(warm_dir)
    c = [cold(warm_dir) for _ in range(2 if quick else 3)]
    rows.append(("cold start, later runs", 1000 * min(x["load"] for x in c),
                 "import + Embedded(), warm cache (best of runs)"))
    rows.append(("  of which import bimnav.language", 1000 * min(x["import"] for x in c),
                 "numpy and the native module"))
    rows.append(("first evidence() after start", 1000 * min(x["first"] for x in c),
                 "includes family-name embeddings"))

    from bimnav.language import Embedded

    b = Embedded()
    enc = b.encoder
    rows.append(("encoder, 1 short sentence", median_ms(lambda: enc.encode(
        ["watch out for the grinders"]), reps), "tokenise + 6 layers + pool"))
    rows.append(("encoder with word vectors, 1 sentence", median_ms(lambda: enc.encode_words(
        ["watch out for the grinders"]), reps), "encode_words: the prompt path"))
    rows.append(("encoder, batch of 20", median_ms(lambda: enc.encode(PROMPTS[:20]), reps),
                 "padded to the longest"))
    b.evidence(PROMPTS[0], FAMILIES)
    rows.append(("situation scoring, 1 prompt", median_ms(lambda: b.situation(PROMPTS[0]),
                                                          reps),
                 f"word votes against {len(b.situations.hazard_texts)} bank pairs, encoded"))
    i = iter(range(10 ** 9))
    rows.append(("evidence(), per prompt", median_ms(
        lambda: b.evidence(f"{PROMPTS[next(i) % len(PROMPTS)]} {next(i)}", FAMILIES,
                           rooms=ROOMS), reps),
        f"{len(FAMILIES)} families, {len(ROOMS)} rooms, new text each time"))
    rows.append(("evidence_batch(), 20 prompts", median_ms(
        lambda: b.evidence_batch([f"{p} {next(i)}" for p in PROMPTS[:20]], FAMILIES,
                                 rooms=ROOMS), max(3, reps // 4)),
        "one encoder batch, new texts each time"))
    rows.append(("prior(), 14 families", median_ms(lambda: b.prior(FAMILIES), reps),
                 "memoised names"))
    return rows


def markdown(rows: list[tuple[str, float, str]]) -> str:
    lines = ["| what | ms | note |", "| --- | ---: | --- |"]
    lines += [f"| {w} | {ms:.1f} | {n} |" for w, ms, n in rows]
    return "\n".join(lines)


def write_readme(table: str, load: str, note: str = "") -> None:
    path = HERE / "README.md"
    text = path.read_text()
    body = (f"<!-- section language: begin -->\n## Language backends\n\n"
            f"Embedded backend (numpy all-MiniLM-L6-v2, `python benches/bench_language.py`), "
            f"{_dt.date.today().isoformat()}, {machine()}; load average {load} (the machine "
            "is shared with other jobs, so read the figures as upper bounds). BLAS runs "
            "single-threaded inside the encoder (see `bimnav.language.encoder`). The first "
            "run also encodes the situation banks once into the cache; per prompt the encoder "
            "returns word vectors from the same forward pass. Since scorer-v5, evidence() "
            "also runs the tuned polarity head: MiniLM's top two layers with their low-rank "
            "updates, from the frozen layers' output kept from that pass, and a 774-64-3 "
            "classifier (a family's clause that is not the whole prompt costs one more "
            "encoder pass)."
            f"{' ' + note if note else ''}\n\n{table}\n<!-- section language: end -->")
    pat = re.compile(r"<!-- section language: begin -->.*?<!-- section language: end -->", re.S)
    text = pat.sub(body, text) if pat.search(text) else text.rstrip() + "\n\n" + body + "\n"
    path.write_text(text)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--markdown", help="write the table to this file")
    ap.add_argument("--readme", action="store_true", help="rewrite our section of README.md")
    ap.add_argument("--note", default="", help="a sentence to add to the README section")
    args = ap.parse_args()
    before = os.getloadavg()[0]
    rows = run(args.quick)
    load = f"{before:.1f} -> {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores"
    table = markdown(rows)
    print(machine(), "| load average", load)
    print(table)
    if args.markdown:
        Path(args.markdown).write_text(table + "\n")
    if args.readme:
        write_readme(table, load, args.note)


if __name__ == "__main__":
    main()
