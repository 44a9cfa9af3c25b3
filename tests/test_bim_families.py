"""Family names: Revit-style names, type/ObjectType/class fallbacks, suffixes, aliases."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from bimnav.bim.families import apply_alias, family_from_ifc, family_from_node, normalise_family


@pytest.mark.parametrize(
    "raw, family",
    [
        ("Chair.001", "Chair"),
        ("Chair [123456]", "Chair"),
        ("Chair_12", "Chair"),
        ("Chair_1.003", "Chair"),
        ("  Chair  ", "Chair"),
        ("M_Tall Cabinet-Single Door(2)", "M_Tall Cabinet-Single Door(2)"),  # not a uniqueness suffix
        ("Pipe 1.5", "Pipe 1.5"),  # Blender suffixes have three digits
        ("_12", "_12"),  # never empty
        (".001", ".001"),
        ("Wall", "Wall"),
    ],
)
def test_normalise(raw, family):
    assert normalise_family(raw) == family


@pytest.mark.parametrize(
    "name, type_name, object_type, ifc_class, family",
    [
        ("M_Sofa:1830mm:1830mm:167283", "1830mm", "1830mm", "IfcFurnishingElement", "M_Sofa"),
        ("M_Chair-Breuer:M_Chair-Breuer:165478", "M_Chair-Breuer:M_Chair-Breuer", None, "IfcFurnishingElement", "M_Chair-Breuer"),
        ("Basic Wall:Exterior - Brick on Block:138062", None, "x", "IfcWallStandardCase", "Basic Wall"),
        ("Wand-Ext-ERDG-1", "Leichtbeton 102890359 300", None, "IfcWallStandardCase", "Leichtbeton 102890359 300"),
        ("Haustuer", None, "Eingangstür", "IfcDoor", "Eingangstür"),
        ("Sparren-1", None, None, "IfcMember", "IfcMember"),
        (None, "  ", "", "IfcBeam", "IfcBeam"),
        ("Grinder-1", "Grinder", None, "IfcBuildingElementProxy", "Grinder"),
        ("x", "Curtain Wall:Curtain_Wall-Exterior_Glazing", None, "IfcCurtainWall", "Curtain Wall"),
        ("x", "Furniture_Bed_1", None, "IfcFurniture", "Furniture_Bed"),
        (":leading colon", "Desk", None, "IfcFurniture", "Desk"),
    ],
)
def test_family_from_ifc(name, type_name, object_type, ifc_class, family):
    got, original = family_from_ifc(name, type_name, object_type, ifc_class)
    assert got == family
    assert normalise_family(original) == got or original == got


def test_family_from_node_keeps_the_original():
    assert family_from_node("Grinder.002") == ("Grinder", "Grinder.002")
    assert family_from_node("M_Sofa:1830mm:167283") == ("M_Sofa", "M_Sofa:1830mm:167283")
    assert family_from_node("Robot [42]") == ("Robot", "Robot [42]")
    assert family_from_node(None) == ("Unknown", "")


def test_aliases():
    aliases = {"M_Chair-Breuer": "Chair", "grinder.001": "Grinder", "Basic Wall": "Wall"}
    assert apply_alias("M_Chair-Breuer", "M_Chair-Breuer:M_Chair-Breuer", aliases) == "Chair"
    assert apply_alias("m_chair-breuer", "x", aliases) == "Chair"  # case-insensitive fallback
    assert apply_alias("Grinder", "Grinder.001", aliases) == "Grinder"  # the original matches too
    assert apply_alias("Desk", "Desk", aliases) == "Desk"
    assert apply_alias("Desk", "Desk", None) == "Desk"


names = st.text(alphabet=st.characters(blacklist_categories=("Cs",)), min_size=1, max_size=30)
suffixes = st.sampled_from([".001", ".042", " [123456]", "_12", "_3", " [7]"])
base = st.text(alphabet="ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz- ", min_size=1, max_size=20).map(str.strip).filter(bool)


@given(names)
def test_normalise_is_idempotent_and_never_empty(raw):
    once = normalise_family(raw)
    assert normalise_family(once) == once
    if raw.strip():
        assert once


@given(base, st.lists(suffixes, max_size=3))
def test_suffixes_are_stripped(stem, tail):
    assert normalise_family(stem + "".join(tail)) == stem


@given(base, st.text(max_size=20), st.text(max_size=20))
def test_revit_names_give_the_part_before_the_first_colon(stem, typ, rest):
    family, original = family_from_ifc(f"{stem}:{typ}:{rest}", "Other", "Other", "IfcWall")
    assert original == stem and family == normalise_family(stem)


def test_docstring_examples_run():
    import doctest

    import bimnav.bim
    import bimnav.bim.families

    for module in (bimnav.bim.families, bimnav.bim):
        assert doctest.testmod(module).failed == 0
