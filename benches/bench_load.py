#!/usr/bin/env python3
"""Benchmark: load and slice every shared BIM sample, cold (cache off) and cached.

    python benches/bench_load.py                 # all samples, writes benches/README.md
    python benches/bench_load.py --no-write      # print the table only
    python benches/bench_load.py --occ           # also time the plain Open CASCADE kernel
    BIMNAV_SAMPLES=/path/to/samples python benches/bench_load.py

Samples come from ``$BIMNAV_SAMPLES`` or ``<repo>/../shared/bim-samples`` (plus the bundled
sample building). For each file: *cold* is ``bimnav.load(path, cache=False)`` (open, triangulate
on every core, slice, repair), *cached* is a second load from a disk cache in a temporary
folder (hash the file, read the scene JSON entry). With ``--occ``, a third cold load uses
ifcopenshell's plain Open CASCADE kernel, what a user of ifcopenshell gets by default, for the
ratio to bimnav's hybrid kernel on the same file in the same run. The figures, with the machine
(nproc, CPU model) and the date, replace the "BIM load and slice" section of benches/README.md.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import re
import sys
import tempfile
import time
import warnings
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
README = REPO / "benches" / "README.md"
BEGIN, END = "<!-- section bim: begin -->", "<!-- section bim: end -->"


def samples() -> list[Path]:
    import bimnav.bim

    folder = Path(os.environ.get("BIMNAV_SAMPLES", REPO.parent / "shared" / "bim-samples"))
    found = sorted(p for p in folder.glob("*") if p.suffix.lower() in (".ifc", ".glb", ".gltf", ".obj", ".stl", ".ply", ".fbx"))
    if not found:
        print(f"no samples in {folder} (set BIMNAV_SAMPLES)", file=sys.stderr)
    return [*found, bimnav.bim.sample_path()]


def elements(path: Path) -> int:
    """Elements handed to the triangulator (IFC) or mesh nodes (other formats)."""
    if path.suffix.lower() == ".ifc":
        import ifcopenshell

        f = ifcopenshell.open(str(path))
        return sum(1 for e in f.by_type("IfcProduct") if e.Representation is not None)
    import trimesh

    return len(trimesh.load_scene(str(path)).graph.nodes_geometry)


def machine() -> str:
    cpu = platform.processor() or "unknown CPU"
    try:
        text = Path("/proc/cpuinfo").read_text()
        m = re.search(r"^model name\s*:\s*(.+)$", text, re.MULTILINE)
        cpu = m.group(1).strip() if m else cpu
    except OSError:
        pass
    load = ""
    if hasattr(os, "getloadavg"):
        load = f"; load average {os.getloadavg()[0]:.1f} at the start (the machine is shared, read the figures as upper bounds)"
    return f"{os.cpu_count()} cores (nproc), {cpu}, Python {platform.python_version()}{load}"


def run(occ: bool = False) -> list[dict]:
    import bimnav
    import bimnav.bim.ifc as ifc

    rows = []
    for path in samples():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t0 = time.perf_counter()
            b = bimnav.load(path, cache=False, progress=False)
            cold = time.perf_counter() - t0
            with tempfile.TemporaryDirectory() as tmp:
                bimnav.load(path, cache=tmp, progress=False)
                t0 = time.perf_counter()
                cached = bimnav.load(path, cache=tmp, progress=False)
                warm = time.perf_counter() - t0
                assert cached.from_cache
            plain = None
            if occ and path.suffix.lower() == ".ifc":
                kernel, ifc.GEOMETRY_LIBRARY = ifc.GEOMETRY_LIBRARY, "opencascade"
                try:
                    t0 = time.perf_counter()
                    bimnav.load(path, cache=False, progress=False)
                    plain = time.perf_counter() - t0
                finally:
                    ifc.GEOMETRY_LIBRARY = kernel
        row = {
            "occ": plain,
            "file": path.name,
            "elements": elements(path),
            "storeys": len(b.storeys),
            "rooms": sum(len(s.rooms) for s in b.storeys),
            "objects": len(b.objects),
            "families": len(b.families()),
            "repairs": b.repairs,
            "cold": cold,
            "cached": warm,
        }
        rows.append(row)
        print(f"{row['file']}: {cold:.2f} s cold, {warm:.3f} s cached", file=sys.stderr)
    return rows


def table(rows: list[dict]) -> str:
    occ = any(r["occ"] is not None for r in rows)
    head = "| file | elements | storeys | rooms | objects | families | repairs | cold s | cached s | cold / cached |"
    rule = "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
    if occ:
        head += " Open CASCADE cold s | OCC / bimnav cold |"
        rule += " ---: | ---: |"
    lines = [head, rule]
    for r in rows:
        line = (
            f"| {r['file']} | {r['elements']} | {r['storeys']} | {r['rooms']} | {r['objects']} | {r['families']} "
            f"| {r['repairs']} | {r['cold']:.2f} | {r['cached']:.3f} | {r['cold'] / r['cached']:.0f}x |"
        )
        if occ:
            line += f" {r['occ']:.2f} | {r['occ'] / r['cold']:.1f}x |" if r["occ"] is not None else " - | - |"
        lines.append(line)
    return "\n".join(lines)


def section(rows: list[dict]) -> str:
    today = datetime.date.today().isoformat()
    return "\n".join([
        BEGIN,
        "## BIM load and slice",
        "",
        f"`python benches/bench_load.py`, {today}, {machine()}.",
        "Cold: `bimnav.load(path, cache=False)` with the default plane cut at 0.3 m (open the file, "
        "triangulate with ifcopenshell on every core, slice, repair). Cached: the second load from the "
        "disk cache (SHA-256 of the file + reading the scene JSON entry). *elements*: IFC products with a "
        "representation (or mesh nodes); *objects*: obstacles found at slicing height. *Open CASCADE*: the "
        "same cold load with ifcopenshell's default kernel instead of bimnav's hybrid CGAL/Open CASCADE one "
        "(identical footprints, see `bimnav.bim.ifc`).",
        "",
        table(rows),
        END,
    ])


def write(text: str) -> None:
    old = README.read_text() if README.exists() else "# Benchmarks\n"
    if BEGIN in old and END in old:
        new = old[: old.index(BEGIN)] + text + old[old.index(END) + len(END):]
    else:
        new = old.rstrip("\n") + "\n\n" + text + "\n"
    README.write_text(new)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--no-write", action="store_true", help="print only; leave benches/README.md alone")
    parser.add_argument("--occ", action="store_true", help="also time IFC loads with the plain Open CASCADE kernel")
    args = parser.parse_args()
    rows = run(occ=args.occ)
    text = section(rows)
    print(text)
    if not args.no_write:
        write(text)
        print(f"updated {README}", file=sys.stderr)


if __name__ == "__main__":
    main()
