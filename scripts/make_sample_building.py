#!/usr/bin/env python3
"""Generate the bundled sample building ``python/bimnav/data/sample_building.ifc``.

The file is built with ``ifcopenshell.api`` (IFC4, metres), never written by hand:

    python scripts/make_sample_building.py            # writes the bundled file
    python scripts/make_sample_building.py out.ifc --units mm --origin 500000 4000000 0

Spatial tree: IfcProject > IfcSite > IfcBuilding > IfcBuildingStorey "Level 1" (Elevation 0)
> IfcSpace "Room A" (LongName "Workshop"). Walls, the door and the floor slab are contained in
the storey; the furniture and machines are contained in the space (as in real files, so a
reader must walk the decomposition recursively).

Layout, world metres (x east, y north, z up); the room's inner faces are x = 0..6, y = 0..4::

  y=4.225 +------------------------------- north wall --------------------------------+
          |                                                                          |
    y=3.0 |              +--------+                                                  |
          |  +-------+   | Robot  |  +---------+        free floor north of the row  |
    y=2.4 |  |Grinder|   |        |  |Chainsaw |                                     |
    y=2.0 |  S . . . . . . . . . . . . . . . . . . G        S = start, G = goal       |
          |                                                                          |
    y=0.9 |       +-----+                 +-----+                                    |
          |       |Chair|                 |Chair|       free corridor along the      |
    y=0.45|       +-----+                 +-----+       south wall (0.45 m)          |
    y=0   +--door--+---------------------------------- south wall -------------------+
          x=0.2..1.1 door gap (IfcDoor "Door", open by default)                   x=6

===========  ================================  ==============  ==============  ===========
family       IFC entity / type (name = family)  x range (m)     y range (m)     z range (m)
===========  ================================  ==============  ==============  ===========
Wall (x5)    IfcWall / IfcWallType             around the room, 0.225 m thick   0 - 2.7
Door         IfcDoor / IfcDoorType             0.2 - 1.1       -0.1375 - -0.0875  0 - 2.1
Grinder      IfcBuildingElementProxy(Type)     1.85 - 2.35     2.4 - 2.8       0 - 0.9
Robot        IfcBuildingElementProxy(Type)     2.70 - 3.30     2.4 - 3.0       0 - 1.2
Chainsaw     IfcBuildingElementProxy(Type)     3.55 - 4.15     2.4 - 2.7       0 - 0.6
Chair        IfcFurniture / IfcFurnitureType   2.00 - 2.45     0.45 - 0.9      0 - 0.9
Chair        IfcFurniture / IfcFurnitureType   3.40 - 3.85     0.45 - 0.9      0 - 0.9
(floor)      IfcSlab FLOOR / IfcSlabType       -0.225 - 6.225  -0.225 - 4.225  -0.2 - 0
(room)       IfcSpace "Room A" ("Workshop")    0 - 6           0 - 4           0 - 2.7
===========  ================================  ==============  ==============  ===========

The paper's experiment (reproduced elsewhere on this file): the robot goes from the start
S = (1.35, 2.0) to the goal G = (4.65, 2.0), 3.30 m apart (paper baseline: 3.286 m).

- The straight segment S-G is free and passes exactly 0.40 m from the grinder, the robot and
  the chainsaw (their south faces are at y = 2.4): the shortest path's minimum distance to
  obstacles is 0.40 m (paper baseline MDO 0.40 m).
- The chairs are 1.1 m south of the line, leaving a 1.5 m wide band of open floor between
  them and the machines, so a detour that keeps >= 0.6 m from every object exists (its centre
  line y = 1.65 is 0.75 m from both rows; every cell centre with 1.5 <= y <= 1.8 is >= 0.6 m
  from both), and paths that swing wider, up to the length of the
  paper's dangerous-prompt path (3.922 m, MDO 0.60 m), fit in it too.
- S and G are at least 0.6 m from every object and 1.35 m from every wall.
- Every object is 0.3-0.6 m in plan and 0.6-1.2 m tall, so a plane cut at 0.3 m and a band cut
  over 0.05-1.0 m both see all of them.
- The storey's bounds are (-0.225, -0.225, 6.225, 4.225), so ``Storey.grid(0.05, margin=0.5)``
  has cell centres exactly on S and G and on the line y = 2.0: an 8-connected A* on that grid
  finds the straight 3.30 m path with a clearance of exactly 0.40 m.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import ifcopenshell
import ifcopenshell.api as api
import ifcopenshell.api.aggregate
import ifcopenshell.api.attribute
import ifcopenshell.api.context
import ifcopenshell.api.geometry
import ifcopenshell.api.project
import ifcopenshell.api.root
import ifcopenshell.api.spatial
import ifcopenshell.api.type
import ifcopenshell.api.unit  # noqa: F401 - api.<module> needs the submodules imported

OUT = Path(__file__).resolve().parents[1] / "python" / "bimnav" / "data" / "sample_building.ifc"
WALL_HEIGHT = 2.7
WALL_THICKNESS = 0.225  # a 9-inch wall; it also puts 5 cm grid cell centres on S and G

# name, IFC class, type class, family (= type name), (xmin, ymin, zmin), (dx, dy, dz), container
T = WALL_THICKNESS
ELEMENTS = [
    ("Wall-South-West", "IfcWall", "IfcWallType", "Wall", (-T, -T, 0.0), (0.2 + T, T, WALL_HEIGHT), "storey"),
    ("Wall-South-East", "IfcWall", "IfcWallType", "Wall", (1.1, -T, 0.0), (4.9 + T, T, WALL_HEIGHT), "storey"),
    ("Wall-North", "IfcWall", "IfcWallType", "Wall", (-T, 4.0, 0.0), (6.0 + 2 * T, T, WALL_HEIGHT), "storey"),
    ("Wall-West", "IfcWall", "IfcWallType", "Wall", (-T, 0.0, 0.0), (T, 4.0, WALL_HEIGHT), "storey"),
    ("Wall-East", "IfcWall", "IfcWallType", "Wall", (6.0, 0.0, 0.0), (T, 4.0, WALL_HEIGHT), "storey"),
    ("Door-1", "IfcDoor", "IfcDoorType", "Door", (0.2, -T / 2 - 0.025, 0.0), (0.9, 0.05, 2.1), "storey"),
    ("Floor-1", "IfcSlab", "IfcSlabType", "Floor", (-T, -T, -0.2), (6.0 + 2 * T, 4.0 + 2 * T, 0.2), "storey"),
    ("Grinder-1", "IfcBuildingElementProxy", "IfcBuildingElementProxyType", "Grinder", (1.85, 2.4, 0.0), (0.5, 0.4, 0.9), "space"),
    ("Robot-1", "IfcBuildingElementProxy", "IfcBuildingElementProxyType", "Robot", (2.7, 2.4, 0.0), (0.6, 0.6, 1.2), "space"),
    ("Chainsaw-1", "IfcBuildingElementProxy", "IfcBuildingElementProxyType", "Chainsaw", (3.55, 2.4, 0.0), (0.6, 0.3, 0.6), "space"),
    ("Chair-1", "IfcFurniture", "IfcFurnitureType", "Chair", (2.0, 0.45, 0.0), (0.45, 0.45, 0.9), "space"),
    ("Chair-2", "IfcFurniture", "IfcFurnitureType", "Chair", (3.4, 0.45, 0.0), (0.45, 0.45, 0.9), "space"),
]
SPACE = ("Room A", "Workshop", (0.0, 0.0, 0.0), (6.0, 4.0, WALL_HEIGHT))
START, GOAL = (1.35, 2.0), (4.65, 2.0)


def _placement(origin: tuple[float, float, float], at: tuple[float, float, float]) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = np.add(origin, at)
    return m


def _box(f, body, product, origin, at, size) -> None:
    """Give ``product`` an extruded box of ``size`` (m) whose lowest corner is at ``at`` (m)."""
    dx, dy, dz = size
    rep = api.geometry.add_wall_representation(f, context=body, length=dx, height=dz, thickness=dy)
    api.geometry.assign_representation(f, product=product, representation=rep)
    api.geometry.edit_object_placement(f, product=product, matrix=_placement(origin, at), is_si=True)


def build(units: str = "m", origin: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> ifcopenshell.file:
    """The sample building as an in-memory IFC4 file.

    :param units: project length unit, "m" (the bundled file) or "mm" (for tests of unit scaling).
    :param origin: world offset of the whole building in metres (for far-from-origin tests).
    """
    f = api.project.create_file(version="IFC4")
    project = api.root.create_entity(f, ifc_class="IfcProject", name="bimnav sample")
    raw = {"m": "METERS", "mm": "MILLIMETERS"}[units]
    api.unit.assign_unit(f, length={"is_metric": True, "raw": raw})
    model = api.context.add_context(f, context_type="Model")
    body = api.context.add_context(f, context_type="Model", context_identifier="Body", target_view="MODEL_VIEW", parent=model)

    site = api.root.create_entity(f, ifc_class="IfcSite", name="Site")
    building = api.root.create_entity(f, ifc_class="IfcBuilding", name="Sample workshop")
    storey = api.root.create_entity(f, ifc_class="IfcBuildingStorey", name="Level 1")
    api.aggregate.assign_object(f, products=[site], relating_object=project)
    api.aggregate.assign_object(f, products=[building], relating_object=site)
    api.aggregate.assign_object(f, products=[storey], relating_object=building)
    for spatial in (site, building, storey):
        api.geometry.edit_object_placement(f, product=spatial, matrix=_placement(origin, (0, 0, 0)), is_si=True)
    api.attribute.edit_attributes(f, product=storey, attributes={"Elevation": 0.0})

    name, long_name, at, size = SPACE
    space = api.root.create_entity(f, ifc_class="IfcSpace", name=name)
    api.attribute.edit_attributes(f, product=space, attributes={"LongName": long_name})
    api.aggregate.assign_object(f, products=[space], relating_object=storey)
    _box(f, body, space, origin, at, size)

    types: dict[str, ifcopenshell.entity_instance] = {}
    for name, ifc_class, type_class, family, at, size, container in ELEMENTS:
        predefined = "FLOOR" if ifc_class == "IfcSlab" else None
        element = api.root.create_entity(f, ifc_class=ifc_class, name=name, predefined_type=predefined)
        if family not in types:
            types[family] = api.root.create_entity(f, ifc_class=type_class, name=family)
        api.type.assign_type(f, related_objects=[element], relating_type=types[family])
        api.spatial.assign_container(f, products=[element], relating_structure=storey if container == "storey" else space)
        _box(f, body, element, origin, at, size)
    return f


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", nargs="?", type=Path, default=OUT, help=f"output .ifc (default {OUT})")
    parser.add_argument("--units", choices=("m", "mm"), default="m")
    parser.add_argument("--origin", type=float, nargs=3, default=(0.0, 0.0, 0.0), metavar=("X", "Y", "Z"))
    args = parser.parse_args()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    build(args.units, tuple(args.origin)).write(str(args.out))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
