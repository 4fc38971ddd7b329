"""What an IFC element is to the floor plan (its role) and to the danger table (its family).

Roles by class (subclasses included):

=====================================================  ==========================================
IfcSpace                                               ``space`` (walkable floor area)
IfcSlab (FLOOR, BASESLAB, LANDING, unset)              ``slab`` (floor where a storey has no spaces)
IfcSlab ROOF or part of an IfcRoof, IfcRoof,           ``ignore`` (kept for identity, never drawn)
IfcCovering (floor finishes, ceilings, cladding)
IfcDoor                                                ``door`` (open unless its state says closed)
IfcWindow                                              ``window`` (never a passage)
IfcStair, IfcStairFlight, IfcRamp, IfcRampFlight and   ``stair`` (an obstacle, tagged ``stair``)
anything aggregated into a stair or ramp
every other physical element                           ``obstacle``
=====================================================  ==========================================

Spatial structure, openings, annotations, grids, zones and virtual elements never become
scene objects (:data:`DEFAULT_EXCLUDED`).
"""

from __future__ import annotations

import re

import ifcopenshell
import ifcopenshell.util.element as ifc_element

#: Classes that never become scene objects unless asked for with ``include_classes``.
DEFAULT_EXCLUDED: tuple[str, ...] = (
    "IfcOpeningElement", "IfcVirtualElement", "IfcAnnotation", "IfcGrid", "IfcSite", "IfcBuilding",
    "IfcBuildingStorey", "IfcSpatialZone", "IfcExternalSpatialElement", "IfcProject", "IfcPort",
)
#: The product classes considered by default: physical elements and spaces.
DEFAULT_INCLUDED: tuple[str, ...] = ("IfcElement", "IfcSpace")

STAIR_CLASSES = ("IfcStair", "IfcStairFlight", "IfcRamp", "IfcRampFlight")
IGNORED_CLASSES = ("IfcCovering", "IfcRoof")
_REVIT_ID = re.compile(r"^\d+$")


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


def role_of(element: ifcopenshell.entity_instance) -> tuple[str, tuple[str, ...]]:
    """The floor-plan role and tags of an IFC element.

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
    if _is_any(element, IGNORED_CLASSES) or any(_is_a(w, "IfcRoof") for w in wholes):
        return "ignore", ()
    if _is_a(element, "IfcSlab"):
        kind = getattr(element, "PredefinedType", None)
        return ("ignore", ()) if kind == "ROOF" else ("slab", ())
    if _is_a(element, "IfcDoor"):
        return "door", ()
    if _is_a(element, "IfcWindow"):
        return "window", ()
    return "obstacle", ()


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


def family_of(element: ifcopenshell.entity_instance) -> tuple[str, str | None]:
    """``(family, type_name)``: what the danger assessor groups the element by.

    Order of preference: a Revit-style ``Family:Type:Id`` name (family ``Family:Type``), the
    type object (IsTypedBy / IsDefinedBy), the ``ObjectType`` attribute, the IFC class.
    """
    element_type = ifc_element.get_type(element)
    type_name = (element_type.Name or None) if element_type is not None else None
    revit = split_revit_name(getattr(element, "Name", None))
    if revit is not None:
        return revit[0], revit[1]
    if type_name:
        return type_name, type_name
    object_type = getattr(element, "ObjectType", None)
    if object_type:
        revit = split_revit_name(object_type)
        return (revit[0] if revit else object_type), type_name
    return element.is_a(), type_name


def storey_of(element: ifcopenshell.entity_instance) -> ifcopenshell.entity_instance | None:
    """The IfcBuildingStorey an element belongs to, walking up containment, aggregation,
    nesting, filling and voiding (furniture in a space, a flight in a stair, a door in an opening)."""
    node = element
    for _ in range(20):
        if node is None:
            return None
        if node.is_a("IfcBuildingStorey"):
            return node
        node = ifc_element.get_parent(node)
    return None
