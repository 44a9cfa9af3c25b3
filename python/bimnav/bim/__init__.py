"""Load BIM models into storeys of family-tagged 2D footprints and rooms.

>>> import bimnav
>>> b = bimnav.load(bimnav.bim.sample_path(), cache=False)
>>> s = b.storey("Level 1")
>>> sorted(s.families())
['Chainsaw', 'Chair', 'Grinder', 'Robot', 'Wall']

Formats: IFC (:mod:`.ifc`), glTF/GLB/OBJ/STL/PLY (:mod:`.mesh`), FBX (:mod:`.fbx`) and bimnav
scene JSON (:mod:`.scene_json`). Slicing methods: :mod:`.slicing`; family names:
:mod:`.families`; polygon repair: :mod:`.repair`; disk cache: :mod:`.cache`. All coordinates are
world metres in the model's frame, x/y in plan, z up.
"""

from __future__ import annotations

from .errors import BimWarning
from .families import apply_alias, family_from_ifc, family_from_node, normalise_family
from .loader import load
from .model import BimObject, Building, Room, Skipped, Storey
from .options import LoadOptions
from .sample import SAMPLE_GOAL, SAMPLE_START, sample_path
from .scene_json import from_dict, to_dict
from .slicing import SliceParams

__all__ = [
    "load",
    "Building",
    "Storey",
    "BimObject",
    "Room",
    "Skipped",
    "BimWarning",
    "SliceParams",
    "LoadOptions",
    "sample_path",
    "SAMPLE_START",
    "SAMPLE_GOAL",
    "normalise_family",
    "family_from_ifc",
    "family_from_node",
    "apply_alias",
    "to_dict",
    "from_dict",
]
