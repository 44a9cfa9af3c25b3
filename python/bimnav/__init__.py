"""bimnav: BIM models plus plain-language safety prompts, turned into safe robot paths.

The pipeline (see ARCHITECTURE.md):

1. :func:`load` a building model (IFC, glTF/GLB, OBJ/STL/PLY, FBX, scene JSON) into storeys
   of family-tagged 2D footprints and rooms (:mod:`bimnav.bim`).
2. A language backend (:mod:`bimnav.language`) rates each family's danger (the prior) and turns
   each prompt into evidence; :class:`Belief` fuses them with Bayes' rule.
3. :class:`Grid` computes the exponential potential field scaled by the posterior, the
   occupancy for a round robot, and plans with A* or shared Multi-Heuristic A*.
4. :class:`Navigator` does all of it in one object; ``bimnav`` is the command line.

World coordinates are metres; grid arrays are indexed ``[row, col] = [y, x]``.
"""

from __future__ import annotations

import importlib
from typing import Any

from . import _bimnav
from ._errors import (
    BimLoadError,
    BimnavError,
    CancelledError,
    DTypeError,
    ExpansionLimitError,
    GeometryError,
    GoalBlockedError,
    GoalOutOfBoundsError,
    GridTooLargeError,
    InvalidParamsError,
    LanguageError,
    NoPathError,
    PlanningError,
    ShapeError,
    StartBlockedError,
    StartOutOfBoundsError,
    StoreyNotFoundError,
)

__version__: str = _bimnav.__version__

# Heavy modules (ifcopenshell, tokenizers, matplotlib) load on first use, so that
# `import bimnav` and the CLI's --help stay fast.
_LAZY = {
    "Grid": "bimnav.grid",
    "Path": "bimnav.grid",
    "FieldModel": "bimnav.grid",
    "clearance": "bimnav.grid",
    "vertex_clearances": "bimnav.grid",
    "field_integral": "bimnav.grid",
    "load": "bimnav.bim",
    "Building": "bimnav.bim",
    "Storey": "bimnav.bim",
    "BimObject": "bimnav.bim",
    "Room": "bimnav.bim",
    "Belief": "bimnav.fusion",
    "Navigator": "bimnav.navigator",
    "NavParams": "bimnav.navigator",
    "Plan": "bimnav.navigator",
    "export": "bimnav.export",
    "plots": "bimnav.plots",
    "experiment": "bimnav.experiment",
    "language": "bimnav.language",
    "bim": "bimnav.bim",
    "fusion": "bimnav.fusion",
}


def __getattr__(name: str) -> Any:
    target = _LAZY.get(name)
    if target is None:
        raise AttributeError(f"module 'bimnav' has no attribute {name!r}")
    module = importlib.import_module(target)
    value = module if target.rsplit(".", 1)[-1] == name else getattr(module, name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "__version__",
    *_LAZY,
    "BimnavError",
    "InvalidParamsError",
    "GeometryError",
    "ShapeError",
    "DTypeError",
    "GridTooLargeError",
    "PlanningError",
    "StartOutOfBoundsError",
    "GoalOutOfBoundsError",
    "StartBlockedError",
    "GoalBlockedError",
    "NoPathError",
    "ExpansionLimitError",
    "CancelledError",
    "BimLoadError",
    "StoreyNotFoundError",
    "LanguageError",
]
