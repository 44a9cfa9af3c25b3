"""BIM family names: where they come from and how they are normalised.

The planner rates danger per *family* (Wall, Chair, Grinder, ...), so every element needs one
short, stable family string. The rules, in order:

1. **Revit-style names.** Revit exports ``Family:Type:ElementId`` ("M_Sofa:1830mm:167283"), so a
   name containing a colon gives the family before the first colon ("M_Sofa"). This is tried on
   the element's Name first, then on each fallback below.
2. **Otherwise** the element type's Name (IfcTypeObject), then the element's ObjectType, then its
   IFC class ("IfcWall"). An element Name without a colon names the *instance*
   ("Wand-Ext-ERDG-1"), not the family, so it is not used for IFC. Mesh formats have only node
   names, which are used as they are.
3. **Suffixes** that tools append to make names unique are removed, repeatedly: Blender's
   ".001", Revit's " [123456]" and numbered copies "_12". The result is never empty: a name that
   is nothing but a suffix is kept as it is.
4. **Aliases.** A user map such as ``{"M_Chair-Breuer": "Chair"}`` renames families; keys match
   the normalised family or the original string, exactly first, then ignoring case.

The original strings are kept on every object (``original_name``, ``original_family``).
"""

from __future__ import annotations

import re
from collections.abc import Mapping

__all__ = ["normalise_family", "family_from_ifc", "family_from_node", "apply_alias"]

# One trailing uniqueness suffix; applied until nothing changes.
_SUFFIXES = (
    re.compile(r"\.\d{3}$"),  # Blender / glTF duplicates: "Chair.001"
    re.compile(r"\s*\[\d+\]$"),  # Revit element ids: "Chair [123456]"
    re.compile(r"_\d+$"),  # numbered copies: "Chair_12"
)


def normalise_family(raw: str) -> str:
    """Strip uniqueness suffixes and surrounding blanks from one family string.

    >>> normalise_family("Chair.001"), normalise_family("M_Sofa [167283]"), normalise_family("Robot_12")
    ('Chair', 'M_Sofa', 'Robot')
    >>> normalise_family("Chair_1.003")
    'Chair'
    """
    name = raw.strip()
    changed = True
    while changed:
        changed = False
        for pattern in _SUFFIXES:
            stripped = pattern.sub("", name).strip()
            if stripped and stripped != name:
                name, changed = stripped, True
    return name


def _revit_family(name: str | None) -> str | None:
    """The part before the first colon of a Revit-style "Family:Type:Id", if there is one."""
    if name and ":" in name:
        head = name.split(":", 1)[0].strip()
        if head:
            return head
    return None


def family_from_ifc(
    name: str | None, type_name: str | None, object_type: str | None, ifc_class: str
) -> tuple[str, str]:
    """Family of an IFC element: ``(family, original_family)``.

    ``original_family`` is the string the family was taken from, before normalisation.

    >>> family_from_ifc("M_Sofa:1830mm:1830mm:167283", "1830mm", "1830mm", "IfcFurnishingElement")
    ('M_Sofa', 'M_Sofa')
    >>> family_from_ifc("Wand-Ext-ERDG-1", "Leichtbeton 102890359 300", None, "IfcWallStandardCase")
    ('Leichtbeton 102890359 300', 'Leichtbeton 102890359 300')
    >>> family_from_ifc("Sparren-1", None, None, "IfcMember")
    ('IfcMember', 'IfcMember')
    """
    revit = _revit_family(name)
    if revit:
        return normalise_family(revit) or revit, revit
    for candidate in (type_name, object_type):
        if candidate and candidate.strip():
            raw = _revit_family(candidate) or candidate.strip()
            return normalise_family(raw) or raw, raw
    return ifc_class, ifc_class


def family_from_node(node_name: str | None, default: str = "Unknown") -> tuple[str, str]:
    """Family of a mesh node (glTF/OBJ/FBX): ``(family, original_family)``.

    >>> family_from_node("Grinder.002")
    ('Grinder', 'Grinder.002')
    >>> family_from_node("M_Sofa:1830mm:167283")
    ('M_Sofa', 'M_Sofa:1830mm:167283')
    >>> family_from_node("")
    ('Unknown', '')
    """
    raw = (node_name or "").strip()
    if not raw:
        return default, raw
    base = _revit_family(raw) or raw
    return normalise_family(base) or base, raw


def apply_alias(family: str, original: str, aliases: Mapping[str, str] | None) -> str:
    """Rename ``family`` through the user's alias map (exact match first, then ignoring case).

    >>> apply_alias("M_Chair-Breuer", "M_Chair-Breuer", {"m_chair-breuer": "Chair"})
    'Chair'
    >>> apply_alias("Desk", "Desk", {"Chair": "Seat"})
    'Desk'
    """
    if not aliases:
        return family
    for key in (family, original):
        if key in aliases:
            return aliases[key]
    folded = {k.casefold(): v for k, v in aliases.items()}
    for key in (family, original):
        if key.casefold() in folded:
            return folded[key.casefold()]
    return family
