"""What an IFC element is to the floor plan (its role) and to the danger table (its family).

Roles by class (subclasses included; what each role does is :data:`bimnav.scene.ROLE_POLICY`):

=====================================================  ==========================================
IfcSpace                                               ``space`` (walkable floor area)
IfcSlab (FLOOR, BASESLAB, LANDING, unset)              ``slab`` (floor, and what carries it)
IfcStair, IfcStairFlight, IfcRamp, IfcRampFlight and   ``stair`` (an obstacle, tagged ``stair``)
anything aggregated into a stair or ramp
IfcRoof, IfcSlab ROOF, parts of an IfcRoof             ``roof`` (blocks where it comes into the band)
IfcCovering FLOORING                                   ``ignore`` (a floor finish, kept for identity)
every other IfcCovering (ceilings, cladding, ...)      ``covering`` (blocks where it is in the band)
IfcCurtainWall and its parts                           ``curtain_wall`` (glazing: blocks, drawn as window)
IfcRailing                                             ``railing``
IfcDoor                                                ``door`` (open unless its state says closed)
IfcWindow                                              ``window`` (never a passage)
every other physical element                           ``obstacle``
IfcOpeningElement without a filling, in a wall         ``opening`` (a passage at floor level; see
                                                       :mod:`bimnav.io.ifc`)
IfcOpeningElement in a slab                            ``void`` (a hole in the floor)
=====================================================  ==========================================

Spatial structure, annotations, grids, zones and virtual elements never become scene objects
(:data:`DEFAULT_EXCLUDED`); openings become ``opening`` / ``void`` objects only as above.

Families (:func:`family_of`): a Revit ``Family:Type:Id`` name, the type object's name, the
``ObjectType``, the ``PredefinedType``, the Name with trailing ids stripped, the class — the
first that says something; numbers alone never do.
"""

from __future__ import annotations

import re
from typing import Literal

import ifcopenshell
import ifcopenshell.util.element as ifc_element

from ..scene import Role

#: Classes that never become scene objects unless asked for with ``include_classes``.
DEFAULT_EXCLUDED: tuple[str, ...] = (
    "IfcOpeningElement", "IfcVirtualElement", "IfcAnnotation", "IfcGrid", "IfcSite", "IfcBuilding",
    "IfcBuildingStorey", "IfcSpatialZone", "IfcExternalSpatialElement", "IfcProject", "IfcPort",
)
#: The product classes considered by default: physical elements and spaces.
DEFAULT_INCLUDED: tuple[str, ...] = ("IfcElement", "IfcSpace")

STAIR_CLASSES = ("IfcStair", "IfcStairFlight", "IfcRamp", "IfcRampFlight")
#: Predefined types that say nothing about what an element is.
VAGUE_PREDEFINED = ("NOTDEFINED", "USERDEFINED", "")
_REVIT_ID = re.compile(r"^\d+$")
#: Trailing copy/instance ids: ``:123``, ``-123``, `` 123``, ``_123``, ``.001``, ``#4``, ``(2)``, ``[3]``.
_TRAILING_ID = re.compile(r"(?:\s*[:\-_.#]\s*\d+|\s+\d+|\s*\(\d+\)|\s*\[\d+\])$")


def _is_any(element: ifcopenshell.entity_instance, classes: tuple[str, ...]) -> bool:
    return any(_is_a(element, c) for c in classes)


def _is_a(element: ifcopenshell.entity_instance, ifc_class: str) -> bool:
    try:
        return bool(element.is_a(ifc_class))
    except RuntimeError:  # class not in this file's schema (e.g. IfcFurniture in IFC2X3)
        return False


def _aggregates(element: ifcopenshell.entity_instance):
    """The chain of wholes the element is a part of (IfcRelAggregates / IfcRelNests), nearest first."""
    seen = 0
    whole = ifc_element.get_aggregate(element)
    while whole is not None and seen < 10:
        yield whole
        seen += 1
        whole = ifc_element.get_aggregate(whole)


def role_of(element: ifcopenshell.entity_instance) -> tuple[Role, tuple[str, ...]]:
    """The floor-plan role and tags of an IFC element (openings: see :func:`opening_role`).

    Returns
    -------
    (role, tags)
        ``role`` is one of the :data:`bimnav.scene.ROLES`; ``tags`` is ``("stair",)`` for stairs
        and ramps and their parts, else empty.
    """
    if _is_a(element, "IfcSpace"):
        return "space", ()
    wholes = list(_aggregates(element))
    if _is_any(element, STAIR_CLASSES) or any(_is_any(w, STAIR_CLASSES) for w in wholes):
        return "stair", ("stair",)
    if _is_a(element, "IfcRoof") or any(_is_a(w, "IfcRoof") for w in wholes):
        return "roof", ()
    if _is_a(element, "IfcCovering"):
        return ("ignore", ()) if getattr(element, "PredefinedType", None) == "FLOORING" else ("covering", ())
    if _is_a(element, "IfcSlab"):
        return ("roof", ()) if getattr(element, "PredefinedType", None) == "ROOF" else ("slab", ())
    if _is_a(element, "IfcCurtainWall") or any(_is_a(w, "IfcCurtainWall") for w in wholes):
        return "curtain_wall", ()
    if _is_a(element, "IfcRailing"):
        return "railing", ()
    if _is_a(element, "IfcDoor"):
        return "door", ()
    if _is_a(element, "IfcWindow"):
        return "window", ()
    return "obstacle", ()


def opening_role(opening: ifcopenshell.entity_instance) -> Literal["opening", "void"] | None:
    """``"opening"`` for an unfilled opening through a wall-like element, ``"void"`` for an
    opening in a floor slab, None for the rest (filled openings: their door or window decides;
    openings in furniture, roofs, recesses)."""
    if getattr(opening, "PredefinedType", None) == "RECESS" or (getattr(opening, "HasFillings", None) or ()):
        return None
    hosts = [rel.RelatingBuildingElement for rel in getattr(opening, "VoidsElements", None) or ()]
    if not hosts:
        return None
    host = hosts[0]
    role, _ = role_of(host)
    if role == "slab":
        return "void"
    if role in ("obstacle", "curtain_wall") and not _is_any(host, ("IfcFurnishingElement", "IfcDistributionElement",
                                                                   "IfcFurniture", "IfcBeam", "IfcColumn")):
        return "opening"
    return None


def split_revit_name(name: str | None) -> tuple[str, str] | None:
    """``(family, type)`` from a Revit-style ``Family:Type[:Type]:Id`` name, else None.

    Examples
    --------
    >>> split_revit_name("M_Single-Flush:1250mm x 2010mm:1250mm x 2010mm:146596")
    ('M_Single-Flush:1250mm x 2010mm', '1250mm x 2010mm')
    >>> split_revit_name("Chair - Dining:Chair - Dining:289769")
    ('Chair - Dining:Chair - Dining', 'Chair - Dining')
    >>> split_revit_name("Wand-Int-ERDG-4") is None
    True
    """
    if not name or ":" not in name:
        return None
    parts = [p.strip() for p in name.split(":")]
    if not _REVIT_ID.match(parts[-1]):
        return None
    while parts and _REVIT_ID.match(parts[-1]):
        parts.pop()
    if len(parts) < 2 or not all(parts):
        return None
    family, type_name = parts[0], parts[1]
    return f"{family}:{type_name}", type_name


def strip_ids(name: str | None) -> str | None:
    """A name without trailing instance ids (None when nothing but ids is left).

    Examples
    --------
    >>> strip_ids("M_Toilet Paper Holder:9184:9184:247606")
    'M_Toilet Paper Holder'
    >>> [strip_ids(n) for n in ("Wand-Int-ERDG-4", "Stuhl (2)", "Chair.001", "W310X60", "4711")]
    ['Wand-Int-ERDG', 'Stuhl', 'Chair', 'W310X60', None]
    """
    text = (name or "").strip()
    while True:
        shorter = _TRAILING_ID.sub("", text).strip()
        if shorter == text:
            break
        text = shorter
    return text if text and not _REVIT_ID.match(text) else None


def _vague(value: str | None) -> bool:
    return value is None or value.strip().upper() in VAGUE_PREDEFINED


def predefined_type(element: ifcopenshell.entity_instance) -> str | None:
    """The element's PredefinedType (its type object's when it has none), NOTDEFINED/USERDEFINED dropped."""
    value = getattr(element, "PredefinedType", None)
    if _vague(value):
        element_type = ifc_element.get_type(element)
        value = getattr(element_type, "PredefinedType", None) if element_type is not None else None
    return None if _vague(value) else str(value)


def family_of(element: ifcopenshell.entity_instance) -> tuple[str, str | None]:
    """``(family, type_name)``: what the danger assessor groups the element by.

    The first of these that says something (numbers alone never do): a Revit-style
    ``Family:Type:Id`` name (family ``Family:Type``); the type object's name (IsTypedBy /
    IsDefinedBy); the ``ObjectType`` attribute (ids stripped); the ``PredefinedType`` as
    ``Class:TYPE``; the Name with trailing ids stripped (``Name-123``, ``Name (2)``,
    ``Name:4711``); the IFC class. Elements share a family only when they agree on it.
    """
    element_type = ifc_element.get_type(element)
    type_name = (element_type.Name or None) if element_type is not None else None
    name = getattr(element, "Name", None)
    revit = split_revit_name(name)
    if revit is not None:
        return revit[0], revit[1]
    if type_name and strip_ids(type_name):
        return type_name, type_name
    object_type = getattr(element, "ObjectType", None)
    if object_type:
        revit = split_revit_name(object_type)
        text = revit[0] if revit else strip_ids(object_type)
        if text:
            return text, type_name
    kind = predefined_type(element)
    if kind:
        return f"{element.is_a()}:{kind}", type_name
    stripped = strip_ids(name)
    if stripped:
        return stripped, type_name
    return element.is_a(), type_name


def classification_of(element: ifcopenshell.entity_instance) -> tuple[str, ...]:
    """``"System:Identification Name"`` for each IfcClassificationReference of the element or its type."""
    import ifcopenshell.util.classification as ifc_class

    try:
        refs = ifc_class.get_references(element, should_inherit=True)
    except Exception:
        return ()
    out = []
    for ref in refs:
        system = None
        try:
            source = ifc_class.get_classification(ref)
            system = getattr(source, "Name", None) if source is not None else None
        except Exception:
            system = None
        ident = getattr(ref, "Identification", None) or getattr(ref, "ItemReference", None) or ""
        label = " ".join(x for x in (str(ident), getattr(ref, "Name", None) or "") if x)
        if label:
            out.append(f"{system}:{label}" if system else label)
    return tuple(sorted(set(out)))


def storey_of(element: ifcopenshell.entity_instance) -> ifcopenshell.entity_instance | None:
    """The IfcBuildingStorey an element belongs to, walking up containment, aggregation,
    nesting, filling and voiding (furniture in a space, a flight in a stair, a door in an opening)."""
    node: ifcopenshell.entity_instance | None = element
    for _ in range(20):
        if node is None:
            return None
        if node.is_a("IfcBuildingStorey"):
            return node
        node = ifc_element.get_parent(node)
    return None
