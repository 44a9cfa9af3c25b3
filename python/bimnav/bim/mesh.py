"""glTF/GLB, OBJ, STL and PLY through trimesh.

- **glTF/GLB**: every scene-graph node with a mesh is one object, with its world transform
  (the product of the node transforms) applied; the node name gives the family.
- **OBJ**: every ``o`` object (and ``g`` group) is one object, named after it.
- **STL** and **PLY** carry no names: the mesh is split into connected components, each one
  object with family "Unknown" and id ``component-<k>``.

Units, up axis and floor follow the rules in :mod:`bimnav.bim.nodes`.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from .errors import load_error
from .model import Building
from .nodes import Node, building_from_nodes
from .options import LoadOptions

__all__ = ["read_mesh", "UP_CONVENTIONS"]

UP_CONVENTIONS = {".glb": "y", ".gltf": "y", ".obj": "y", ".stl": "z", ".ply": "z"}
"""The up axis each format is assumed to use when the geometry cannot tell."""


def _scene(path: str):
    import trimesh

    suffix = os.path.splitext(path)[1].lower()
    kwargs: dict[str, Any] = {"split_objects": True, "split_groups": True, "group_material": False} if suffix == ".obj" else {}
    try:
        return trimesh.load_scene(path, **kwargs)
    except Exception as exc:  # noqa: BLE001 - trimesh raises many kinds of errors
        raise load_error(path, f"trimesh could not read it as {suffix[1:].upper()} ({type(exc).__name__}: {exc})") from None


def _nodes(scene) -> list[Node]:
    import trimesh

    out = []
    for node_name in scene.graph.nodes_geometry:
        transform, geom_name = scene.graph[node_name]
        geom = scene.geometry.get(geom_name)
        if not isinstance(geom, trimesh.Trimesh) or len(geom.faces) == 0:
            continue
        v = trimesh.transformations.transform_points(np.asarray(geom.vertices, dtype=np.float64), transform)
        out.append(Node(str(node_name), v, np.asarray(geom.faces, dtype=np.int64)))
    return out


def _labels(faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """Connected-component label per vertex (vertices joined by faces), without scipy."""
    labels = np.arange(n_vertices)
    while True:
        low = labels[faces].min(axis=1)
        new = labels.copy()
        for col in range(faces.shape[1]):
            np.minimum.at(new, faces[:, col], low)
        new = new[new]  # pointer jumping
        if np.array_equal(new, labels):
            return labels
        labels = new


def _components(nodes: list[Node]) -> list[Node]:
    """Split unnamed meshes into connected components (vertices merged first, as STL repeats them)."""
    import trimesh

    out = []
    for n in nodes:
        mesh = trimesh.Trimesh(vertices=n.vertices, faces=n.faces, process=True)
        v, f = np.asarray(mesh.vertices), np.asarray(mesh.faces)
        face_label = _labels(f, len(v))[f[:, 0]]
        for lab in np.unique(face_label):
            part = f[face_label == lab]
            used, inverse = np.unique(part, return_inverse=True)
            out.append(Node("", v[used], inverse.reshape(-1, 3)))
    for k, n in enumerate(out, start=1):
        n.name = f"component-{k}"
    return out


def read_mesh(path: str, opts: LoadOptions, progress: bool | None = None) -> Building:
    """Load a glTF/GLB/OBJ/STL/PLY file as one sliced storey (world metres, z up)."""
    suffix = os.path.splitext(path)[1].lower()
    scene = _scene(path)
    nodes = _nodes(scene)
    unnamed = suffix in (".stl", ".ply")
    if unnamed:
        nodes = _components(nodes)
    declared = 1.0 if suffix in (".glb", ".gltf") else None
    building = building_from_nodes(
        path, nodes, opts, declared_scale=declared, declared_name="glTF's metres" if declared else "metres",
        up_convention=UP_CONVENTIONS[suffix],
    )
    if unnamed:
        for obj in building.objects:
            obj.family, obj.original_family, obj.name = "Unknown", "", ""
    return building
