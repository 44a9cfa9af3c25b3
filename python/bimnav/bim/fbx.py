"""FBX (the paper's format) through Assimp, with pyassimp.

Why Assimp: it is the maintained open-source FBX reader (binary and ASCII FBX 6.1-7.7),
packaged by Debian as ``libassimp5``; pyassimp 5.2.5 is its official ctypes binding. The
Autodesk FBX SDK is proprietary, and Blender's importer needs Blender. Install with
``apt-get install -y libassimp5`` and ``pip install "bimnav[fbx]"``.

- Every node with meshes is one object named after the node (Revit and Unity exports name
  nodes "Family:Type [id]", so families follow :mod:`bimnav.bim.families`). Its world transform
  is the product of the node transforms from the root; all meshes of a node are merged.
- Units and up axis follow :mod:`bimnav.bim.nodes`, with the file's ``UnitScaleFactor``
  (centimetres per unit) and ``UpAxis`` metadata as the declared values.
- Assimp 5.2's own *binary* FBX exporter writes files that Assimp cannot read back
  ("block offset is out of range"); its ASCII exporter (``fbxa``) round-trips, and the tests use
  it. Binary FBX from Revit, Unity or Blender reads fine.
"""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np

from .errors import load_error
from .model import Building
from .nodes import Node, building_from_nodes
from .options import LoadOptions

__all__ = ["read_fbx", "INSTALL_HINT"]

INSTALL_HINT = "reading FBX needs the Assimp library: apt-get install -y libassimp5, and pip install pyassimp==5.2.5"


def _pyassimp(path: str):
    try:
        import pyassimp
        import pyassimp.errors
        import pyassimp.postprocess
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as exc:  # noqa: BLE001 - a missing library raises AssimpError, a BaseException
        raise load_error(path, f"{INSTALL_HINT} ({exc})") from None
    return pyassimp


def _assimp_error(pyassimp) -> str:
    """Assimp's last error message ("FBX-Tokenize ... out of range"), or ""."""
    try:
        fn = pyassimp.core._assimp_lib.dll.aiGetErrorString
        fn.restype = ctypes.c_char_p
        return (fn() or b"").decode("utf-8", "replace")
    except Exception:  # noqa: BLE001 - only a nicer message
        return ""


def _metadata(scene) -> dict:
    """Integer and float entries of the scene's metadata (UpAxis, UnitScaleFactor, ...)."""
    out: dict = {}
    ptr = getattr(scene, "mMetadata", None)
    if not ptr:
        return out
    md = ptr.contents
    kinds: dict[int, Any] = {1: ctypes.c_int32, 3: ctypes.c_float, 4: ctypes.c_double}
    for i in range(md.mNumProperties):
        entry = md.mValues[i]
        kind = kinds.get(entry.mType)
        if kind is None or not entry.mData:
            continue
        key = md.mKeys[i].data.decode("utf-8", "replace")
        out[key] = ctypes.cast(entry.mData, ctypes.POINTER(kind)).contents.value
    return out


def _walk(node, parent: np.ndarray, out: list[Node]) -> None:
    world = parent @ np.asarray(node.transformation, dtype=np.float64).reshape(4, 4)
    verts, faces, offset = [], [], 0
    for mesh in node.meshes:
        v = np.asarray(mesh.vertices, dtype=np.float64).reshape(-1, 3)
        f = [face for face in mesh.faces if len(face) == 3]
        if len(v) == 0 or not f:
            continue
        verts.append(v @ world[:3, :3].T + world[:3, 3])
        faces.append(np.asarray(f, dtype=np.int64).reshape(-1, 3) + offset)
        offset += len(v)
    if verts:
        out.append(Node(str(node.name), np.concatenate(verts), np.concatenate(faces)))
    for child in node.children:
        _walk(child, world, out)


def read_fbx(path: str, opts: LoadOptions, progress: bool | None = None) -> Building:
    """Load an FBX file as one sliced storey (world metres, z up)."""
    pyassimp = _pyassimp(path)
    flags = pyassimp.postprocess.aiProcess_Triangulate | pyassimp.postprocess.aiProcess_JoinIdenticalVertices
    try:
        ctx = pyassimp.load(path, processing=flags)
        scene = ctx.__enter__()
    except (Exception, pyassimp.errors.AssimpError) as exc:  # AssimpError derives from BaseException
        raise load_error(path, f"Assimp could not read it as FBX ({_assimp_error(pyassimp) or exc})") from None
    try:
        meta = _metadata(scene)
        nodes: list[Node] = []
        _walk(scene.rootnode, np.eye(4), nodes)
    finally:
        ctx.__exit__(None, None, None)
    unit_cm = meta.get("UnitScaleFactor")
    declared = float(unit_cm) / 100.0 if unit_cm else None
    up_axis = {1: "y", 2: "z"}.get(int(meta.get("UpAxis", 1)), "y")
    return building_from_nodes(
        path, nodes, opts, declared_scale=declared,
        declared_name=f"the FBX UnitScaleFactor ({unit_cm:g} cm per unit)" if unit_cm else "metres",
        up_convention=up_axis,
    )
