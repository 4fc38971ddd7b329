"""IFC (IFC2X3, IFC4, IFC4X3) models to a :class:`~bimnav.scene.Scene` with IfcOpenShell.

Every physical element and every space with a body becomes a :class:`~bimnav.scene.SceneObject`
whose ``mesh`` is its tessellated body in world metres (openings already cut out of walls).
Identity comes from the model: GlobalId, class, family (see :func:`bimnav.io.ifc_roles.family_of`),
name, description, storey (walking up containment and aggregation), property sets flattened to
``"Pset.Property"``, ``ObjectType``, ``PredefinedType`` and classification references. Roles
are decided by class (:mod:`bimnav.io.ifc_roles`). A door also gets the plan ``footprint``
(and ``z_range``) of the opening it fills: that is the passage it opens between the rooms on
either side of the wall, whose spaces stop at the wall faces. An opening without a filling
becomes an object of its own: ``opening`` (through a wall: a passage when its bottom is at
floor level, see :func:`bimnav.floorplan.floorplan`) or ``void`` (in a slab: not floor).

Load health (:func:`load_health`): after the geometry is read, the elements of each class that
loaded, that have a body representation but gave no geometry (failed), and that have no body
at all are counted into ``scene.metadata["load_health"]``. When more than
:data:`MAX_FAILED_FRACTION` of the elements with a body failed (and at least
:data:`MIN_FAILED` of them), the model is refused with one :class:`UnsupportedFormatError`
line (a header schema that does not match the body does this); any failure below that is a
:class:`LoadWarning` with the counts.

Storey elevations: IFC gives two candidates, the ``Elevation`` attribute (file units, relative
to the building) and the storey's placement height (world). They agree in the usual case; when
they do not, the one nearer the storey's own floor geometry (lowest space bottom, else slab
top) is taken and the disagreement is noted in ``scene.metadata["storey_notes"]``. An unset
``Elevation`` stays ``None`` and the floor plan takes the floor height from the geometry.
"""

from __future__ import annotations

import math
import sys
import time
import warnings
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
import shapely

from ..errors import InputError, UnsupportedFormatError
from ..scene import Mesh, Scene, SceneObject, Storey
from . import ifc_cache
from .ifc_roles import (
    DEFAULT_EXCLUDED,
    DEFAULT_INCLUDED,
    classification_of,
    family_of,
    opening_role,
    predefined_type,
    role_of,
    storey_of,
)

if TYPE_CHECKING:
    from tqdm import tqdm

#: Schemas read (IfcOpenShell also opens IFC4X3_ADD2; its element classes map the same way).
SUPPORTED_SCHEMAS = ("IFC2X3", "IFC4", "IFC4X3")
#: Geometry settings; part of the cache key.
GEOMETRY_SETTINGS: dict[Literal["use-world-coords", "weld-vertices"], bool] = {"use-world-coords": True,
                                                                              "weld-vertices": True}
#: Version of what is tessellated (2: unfilled openings too); part of the cache key.
SELECTION_VERSION = 2
#: Refuse a model when more than this fraction of its elements with a body gave no geometry ...
MAX_FAILED_FRACTION = 0.5
#: ... and at least this many did.
MIN_FAILED = 3


class LoadWarning(UserWarning):
    """Some elements of a model gave no geometry (the counts are in the message)."""
_HEADER_BYTES = 8192
_TAIL_BYTES = 4096

ProgressArg = bool | Callable[[str], None] | None


def load_ifc(path: str | Path, *, progress: ProgressArg = None, cache: bool = True,
             include_classes: Iterable[str] | None = None,
             exclude_classes: Iterable[str] | None = None) -> Scene:
    """Read an IFC file into a scene of meshes in world metres.

    Parameters
    ----------
    path
        An ``.ifc`` (STEP physical file) in schema IFC2X3, IFC4 or IFC4X3.
    progress
        True: a progress bar on stderr; None: the same when stderr is a terminal; False: quiet;
        a callable: called with one-line messages.
    cache
        Reuse (and store) the tessellated geometry in the on-disk cache
        (see :mod:`bimnav.io.ifc_cache`).
    include_classes
        IFC classes (subclasses included) to read instead of the default
        (``IfcElement`` and ``IfcSpace``, minus :data:`~bimnav.io.ifc_roles.DEFAULT_EXCLUDED`).
    exclude_classes
        IFC classes to leave out in addition to the default exclusions.

    Returns
    -------
    Scene
        ``format="ifc"``, ``schema`` "IFC2X3" / "IFC4" / "IFC4X3", ``storeys`` sorted by elevation.

    Raises
    ------
    InputError, UnsupportedFormatError
        A missing, empty, truncated or corrupt file, a file that is not IFC, or a schema
        other than IFC2X3 / IFC4 / IFC4X3.
    """
    path = Path(path)
    schema = check_ifc_file(path)
    model = _open(path)
    report = _reporter(progress)
    include = _class_list(model, include_classes, "include_classes")
    exclude = _class_list(model, exclude_classes, "exclude_classes")
    products = select_products(model, include, exclude)
    openings = _door_openings(products)
    free_openings = _free_openings(model, products) if include is None else {}
    t0 = time.perf_counter()
    settings_key: dict[str, Any] = dict(GEOMETRY_SETTINGS.items())
    settings_key.update({"include": sorted(include or []), "exclude": sorted(exclude or []),
                         "selection": SELECTION_VERSION})
    extra = list({o.id(): o for o in [*openings.values(), *free_openings]}.values())
    meshes, cached = _meshes(path, model, products + extra, settings_key, cache, report)
    unit = _unit_scale(model)
    health = load_health(products, meshes)
    _check_health(path, health, schema)

    storey_entities = _storey_entities(model)
    storey_names = _unique_names(storey_entities)
    objects: list[SceneObject] = []
    without_geometry = 0
    for element in products:
        mesh = meshes.get(element.id())
        if mesh is None:
            without_geometry += 1
            continue
        objects.append(_scene_object(len(objects), element, mesh, storey_names, openings, meshes))
    for opening, role in free_openings.items():
        mesh = meshes.get(opening.id())
        if mesh is not None:
            objects.append(_opening_object(len(objects), opening, role, mesh, storey_names, meshes))
    storeys, notes = _storeys(storey_entities, storey_names, objects, unit)
    return Scene(
        objects=objects, storeys=storeys, source=str(path), format="ifc", schema=schema,
        metadata={"unit_scale": unit, "cache": cache, "geometry_cached": cached,
                  "geometry_seconds": round(time.perf_counter() - t0, 3),
                  "elements_without_geometry": without_geometry, "storey_notes": notes,
                  "load_health": health},
    )


# --- load health -------------------------------------------------------------------------


def _has_body(element) -> bool:
    rep = getattr(element, "Representation", None)
    if rep is None:
        return False
    for r in getattr(rep, "Representations", None) or ():
        if (r.RepresentationIdentifier or "Body") in ("Body", "Facetation", "") and r.Items:
            return True
    return False


def load_health(products: list, meshes: dict[int, Mesh]) -> dict[str, Any]:
    """Counts by IFC class of the elements that ``loaded`` (have geometry), ``failed`` (have a
    body representation but gave no geometry) and have ``no_geometry`` (no body at all).

    Returns ``{"loaded": {cls: n}, "failed": {cls: n}, "no_geometry": {cls: n}, "totals": {...},
    "failed_fraction": f}`` with classes sorted by name.
    """
    out: dict[str, dict[str, int]] = {"loaded": {}, "failed": {}, "no_geometry": {}}
    for e in products:
        kind = "loaded" if e.id() in meshes else ("failed" if _has_body(e) else "no_geometry")
        out[kind][e.is_a()] = out[kind].get(e.is_a(), 0) + 1
    counts = {k: dict(sorted(v.items())) for k, v in out.items()}
    totals = {k: sum(v.values()) for k, v in counts.items()}
    with_body = totals["loaded"] + totals["failed"]
    return {**counts, "totals": totals, "failed_fraction": round(totals["failed"] / with_body, 4) if with_body else 0.0}


def _check_health(path: Path, health: dict[str, Any], schema: str) -> None:
    failed = health["totals"]["failed"]
    if not failed:
        return
    worst = sorted(health["failed"].items(), key=lambda kv: (-kv[1], kv[0]))[:3]
    classes = ", ".join(f"{n} {c}" for c, n in worst)
    with_body = health["totals"]["loaded"] + failed
    line = f"{failed} of {with_body} elements with a body gave no geometry ({classes})"
    if failed >= MIN_FAILED and health["failed_fraction"] > MAX_FAILED_FRACTION:
        raise UnsupportedFormatError(
            f"{path.name}: {line}, so a floor plan would miss them",
            f"check that the header's schema {schema} matches the file's entities; export the model again")
    warnings.warn(f"{path.name}: {line}; they are left out of the floor plan", LoadWarning, stacklevel=3)


# --- file checks -------------------------------------------------------------------------


def check_ifc_file(path: Path) -> str:
    """The file's schema family ("IFC2X3", "IFC4", "IFC4X3"), or a clear error if it cannot be read."""
    if not path.exists():
        raise InputError(f"file not found: {path}", "check the path")
    if not path.is_file():
        raise InputError(f"{path} is not a file")
    size = path.stat().st_size
    if size == 0:
        raise InputError(f"{path.name} is empty", "export the model again")
    with open(path, "rb") as fh:
        head = fh.read(_HEADER_BYTES)
        fh.seek(max(0, size - _TAIL_BYTES))
        tail = fh.read()
    if head.startswith(b"PK"):
        raise UnsupportedFormatError(f"{path.name} is a compressed IFC (ifcZIP)", "unzip it and load the .ifc inside")
    text = head.lstrip(b"\xef\xbb\xbf \t\r\n").decode("latin-1")
    if text.startswith("<"):
        raise UnsupportedFormatError(f"{path.name} is XML (ifcXML), not an IFC STEP file",
                                     "export it as IFC (.ifc, STEP physical file)")
    if not text.upper().startswith("ISO-10303-21"):
        raise UnsupportedFormatError(f"{path.name} is not an IFC file (no ISO-10303-21 header)",
                                     "bimnav reads IFC STEP files exported from a BIM tool")
    schema = _header_schema(text)
    if schema is None:
        raise InputError(f"{path.name} has no FILE_SCHEMA in its header", "the file is damaged; export it again")
    family = next((s for s in ("IFC4X3", "IFC2X3", "IFC4") if schema.startswith(s)), None)
    if family is None or (family == "IFC4" and schema not in ("IFC4", "IFC4_ADD1", "IFC4_ADD2", "IFC4_ADD2_TC1")):
        raise UnsupportedFormatError(f"{path.name} uses schema {schema}, which bimnav does not read",
                                     f"export as {' or '.join(SUPPORTED_SCHEMAS[:2])}")
    if b"END-ISO-10303-21" not in tail.upper():
        raise InputError(f"{path.name} looks truncated (no END-ISO-10303-21 at the end)",
                         "download or export the file again")
    return family


def _header_schema(text: str) -> str | None:
    upper = text.upper()
    at = upper.find("FILE_SCHEMA")
    if at < 0:
        return None
    start = upper.find("'", at)
    end = upper.find("'", start + 1)
    if start < 0 or end < 0:
        return None
    return upper[start + 1:end].strip()


def _open(path: Path):
    import ifcopenshell

    try:
        return ifcopenshell.open(str(path))
    except ifcopenshell.SchemaError as exc:
        raise UnsupportedFormatError(f"{path.name}: {exc}", "export as IFC2X3 or IFC4") from None
    except (ifcopenshell.Error, OSError, RuntimeError, ValueError) as exc:
        reason = str(exc).split("\n")[0].rstrip(".") or type(exc).__name__
        raise InputError(f"{path.name} is not a readable IFC file ({reason})",
                         "the file is damaged or incomplete; export it again") from None


def _unit_scale(model) -> float:
    import ifcopenshell.util.unit

    try:
        return float(ifcopenshell.util.unit.calculate_unit_scale(model))
    except Exception:
        return 1.0


# --- selection ---------------------------------------------------------------------------


def _class_list(model, classes: Iterable[str] | None, option: str) -> list[str] | None:
    """Validated IFC class names (case as in the schema), or None."""
    if classes is None:
        return None
    if isinstance(classes, str):
        classes = [c for c in classes.replace(",", " ").split() if c]
    import ifcopenshell.ifcopenshell_wrapper as wrapper

    names = []
    for raw in classes:
        name = str(raw).strip()
        found = None
        for schema in (model.schema_identifier, "IFC4", "IFC2X3", "IFC4X3_ADD2"):
            try:
                found = wrapper.schema_by_name(schema).declaration_by_name(name).name()
                break
            except (RuntimeError, IndexError):
                continue
        if found is None:
            raise InputError(f"{option}: {name!r} is not an IFC class", "use names such as IfcWall, IfcFurniture")
        names.append(found)
    return names


def _instances_of(model, ifc_class: str) -> list:
    try:
        return list(model.by_type(ifc_class))
    except RuntimeError:  # class not in this file's schema
        return []


def select_products(model, include: list[str] | None = None, exclude: list[str] | None = None) -> list:
    """The products that become scene objects, in file order."""
    chosen: dict[int, Any] = {}
    for cls in include or DEFAULT_INCLUDED:
        for e in _instances_of(model, cls):
            chosen[e.id()] = e
    dropped = set(exclude or [])
    if include is None:
        dropped |= set(DEFAULT_EXCLUDED)
    for cls in dropped:
        for e in _instances_of(model, cls):
            chosen.pop(e.id(), None)
    return [chosen[k] for k in sorted(chosen)]


def _door_openings(products: list) -> dict[int, Any]:
    """Door STEP id -> the IfcOpeningElement it fills (IfcRelFillsElement)."""
    out = {}
    for e in products:
        if e.is_a("IfcDoor"):
            for rel in getattr(e, "FillsVoids", None) or ():
                out[e.id()] = rel.RelatingOpeningElement
                break
    return out


def _free_openings(model, products: list) -> dict[Any, Literal["opening", "void"]]:
    """IfcOpeningElements without a filling that become objects: opening -> "opening" | "void"."""
    hosts = {e.id() for e in products}
    out: dict[Any, Literal["opening", "void"]] = {}
    for o in _instances_of(model, "IfcOpeningElement"):
        role = opening_role(o)
        voided = [rel.RelatingBuildingElement.id() for rel in getattr(o, "VoidsElements", None) or ()]
        if role is not None and any(h in hosts for h in voided):
            out[o] = role
    return out


# --- geometry ----------------------------------------------------------------------------


def _meshes(path: Path, model, elements: list, settings_key: dict, use_cache: bool,
            report: Callable[[str], None] | None) -> tuple[dict[int, Mesh], bool]:
    # --no-cache replaces the entry: it is written, never read.
    key = ifc_cache.cache_key(ifc_cache.file_sha256(path), settings_key)
    if use_cache:
        cached = ifc_cache.load_meshes(key)
        if cached is not None:
            if report:
                report(f"geometry of {path.name} from the cache")
            return cached, True
    meshes = tessellate(model, elements, report=report, label=path.name)
    ifc_cache.save_meshes(key, meshes)
    return meshes, False


def tessellate(model, elements: list, *, report: Callable[[str], None] | None = None,
               label: str = "model") -> dict[int, Mesh]:
    """Bodies of ``elements`` as world-metre meshes by STEP id (one thread; elements without a body are absent)."""
    import ifcopenshell.geom

    if not elements:
        return {}
    settings = ifcopenshell.geom.settings()
    for name, value in GEOMETRY_SETTINGS.items():
        settings.set(name, value)
    out: dict[int, Mesh] = {}
    try:
        iterator = ifcopenshell.geom.iterator(settings, model, 1, include=elements)
        if not iterator.initialize():
            return out
        last = -10
        while True:
            shape = iterator.get()
            verts = np.asarray(shape.geometry.verts, dtype=np.float64).reshape(-1, 3)
            faces = np.asarray(shape.geometry.faces, dtype=np.int64).reshape(-1, 3)
            if len(faces) and np.isfinite(verts).all():
                out[int(shape.id)] = Mesh(verts, faces)
            if report:
                done = int(iterator.progress())
                if done >= last + 10:
                    report(f"tessellating {label}: {done}%")
                    last = done
            if not iterator.next():
                break
    except (RuntimeError, ValueError) as exc:
        raise InputError(f"the geometry of {label} could not be computed ({exc})",
                         "the model may be damaged; try exclude_classes for the failing class") from None
    if report:
        report(f"tessellating {label}: 100% ({len(out)} bodies)")
    return out


# --- objects -----------------------------------------------------------------------------


def _scene_object(index: int, element, mesh: Mesh, storey_names: dict[int, str],
                  openings: dict[int, Any], meshes: dict[int, Mesh]) -> SceneObject:
    role, tags = role_of(element)
    family, type_name = family_of(element)
    object_type = getattr(element, "ObjectType", None) or None
    storey = storey_of(element)
    description = getattr(element, "Description", None) or ""
    if not description and element.is_a("IfcSpace"):
        description = getattr(element, "LongName", None) or ""
    obj = SceneObject(
        id=index, family=family, role=role, name=getattr(element, "Name", None) or "",
        description=description, ifc_class=element.is_a(), global_id=element.GlobalId,
        type_name=type_name, storey=storey_names.get(storey.id()) if storey is not None else None,
        properties=element_properties(element), mesh=mesh, tags=tags,
        object_type=object_type, predefined_type=predefined_type(element),
        classification=classification_of(element),
    )
    opening = openings.get(element.id())
    opening_mesh = meshes.get(opening.id()) if opening is not None else None
    if opening_mesh is not None:
        obj.footprint = _passage_through_host(opening, opening_mesh, meshes)
        obj.z_range = opening_mesh.z_range
    return obj


def _opening_object(index: int, opening, role: Literal["opening", "void"], mesh: Mesh, storey_names: dict[int, str],
                    meshes: dict[int, Mesh]) -> SceneObject:
    """An unfilled opening as an object: its plan where it cuts its host, its heights."""
    from ..geometry.section import plan_footprint

    host = opening.VoidsElements[0].RelatingBuildingElement
    storey = storey_of(host)
    footprint = _passage_through_host(opening, mesh, meshes) if role == "opening" else plan_footprint(mesh)
    if role == "void" and footprint is not None and host.id() in meshes:
        host_plan = plan_footprint(meshes[host.id()])
        if host_plan is not None:  # the hole's outline: the part of the opening body over its slab's outline
            outline = shapely.Polygon(host_plan.exterior) if host_plan.geom_type == "Polygon" else host_plan.convex_hull
            cut = footprint.intersection(outline)
            footprint = cut if not cut.is_empty else footprint
    name = getattr(opening, "Name", None) or ""
    return SceneObject(
        id=index, family=f"opening in {host.is_a()}" if role == "opening" else f"void in {host.is_a()}",
        role=role, name=name, description=getattr(opening, "Description", None) or "",
        ifc_class=opening.is_a(), global_id=opening.GlobalId,
        storey=storey_names.get(storey.id()) if storey is not None else None,
        properties={"Host.GlobalId": host.GlobalId, "Host.Class": host.is_a(), "Host.Name": host.Name or ""},
        footprint=footprint, z_range=mesh.z_range, mesh=mesh, tags=(role,),
    )


def _passage_through_host(opening, opening_mesh: Mesh, meshes: dict[int, Mesh]):
    """The plan of an opening where it cuts its host wall: wall thickness x opening width.

    Opening bodies are often deeper than the wall (1 m boxes in some exporters); only the
    part inside the wall's plan is the passage.
    """
    from ..geometry.section import plan_footprint

    hole = plan_footprint(opening_mesh)
    hosts = [rel.RelatingBuildingElement for rel in getattr(opening, "VoidsElements", None) or ()]
    host_plans = [plan_footprint(meshes[h.id()]) for h in hosts if h.id() in meshes]
    host_plans = [p for p in host_plans if p is not None]
    if hole is None or not host_plans:
        return hole
    through = hole.intersection(host_plans[0] if len(host_plans) == 1 else shapely.union_all(host_plans))
    return through if not through.is_empty and through.area > 0.05 * hole.area else hole


def element_properties(element) -> dict[str, Any]:
    """Property and quantity sets flattened to ``{"Pset.Property": value}`` (JSON-ready, file units),
    plus a few attributes as ``"Attributes.Name"``."""
    import ifcopenshell.util.element as ifc_element

    out: dict[str, Any] = {}
    for attr in ("ObjectType", "PredefinedType", "Tag", "LongName"):
        value = getattr(element, attr, None)
        if value not in (None, ""):
            out[f"Attributes.{attr}"] = _jsonable(value)
    try:
        psets = ifc_element.get_psets(element)
    except Exception:
        psets = {}
    for pset, props in psets.items():
        for prop, value in props.items():
            if prop != "id":
                out[f"{pset}.{prop}"] = _jsonable(value)
    return out


def _jsonable(value: Any) -> Any:
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if hasattr(value, "is_a"):
        name = getattr(value, "Name", None)
        return f"{value.is_a()}:{name}" if name else value.is_a()
    return str(value)


# --- storeys -----------------------------------------------------------------------------


def _storey_entities(model) -> list:
    return list(model.by_type("IfcBuildingStorey"))


def _unique_names(storeys: list) -> dict[int, str]:
    names: dict[int, str] = {}
    used: dict[str, int] = {}
    for s in storeys:
        base = (s.Name or s.LongName or "").strip() or f"storey #{s.id()}"
        used[base] = used.get(base, 0) + 1
        names[s.id()] = base if used[base] == 1 else f"{base} ({used[base]})"
    return names


def _placement_z(storey, unit: float) -> float | None:
    import ifcopenshell.util.placement

    if storey.ObjectPlacement is None:
        return None
    try:
        return float(ifcopenshell.util.placement.get_local_placement(storey.ObjectPlacement)[2, 3]) * unit
    except Exception:
        return None


def _geometric_floor(objects: list[SceneObject], storey_name: str) -> float | None:
    spaces = [o.mesh.z_range[0] for o in objects if o.storey == storey_name and o.role == "space" and o.mesh is not None]
    if spaces:
        return min(spaces)
    slabs = [o.mesh.z_range[1] for o in objects if o.storey == storey_name and o.role == "slab" and o.mesh is not None]
    return min(slabs) if slabs else None


def _storeys(entities: list, names: dict[int, str], objects: list[SceneObject],
             unit: float) -> tuple[list[Storey], list[str]]:
    storeys, notes = [], []
    for s in entities:
        name = names[s.id()]
        attribute = float(s.Elevation) * unit if s.Elevation is not None else None
        placed = _placement_z(s, unit)
        elevation = attribute
        if attribute is not None and placed is not None and abs(attribute - placed) > 0.01:
            floor = _geometric_floor(objects, name)
            elevation = placed if floor is None or abs(placed - floor) <= abs(attribute - floor) else attribute
            notes.append(f"storey {name!r}: Elevation {attribute:.3f} m and placement height {placed:.3f} m "
                         f"disagree; using {elevation:.3f} m")
        if elevation is None:
            notes.append(f"storey {name!r} has no Elevation; its floor height comes from its geometry")
        storeys.append(Storey(name=name, elevation_m=None if elevation is None else round(elevation, 6),
                              global_id=s.GlobalId))
    storeys.sort(key=lambda st: (st.elevation_m is None, st.elevation_m or 0.0))
    return storeys, notes


# --- progress ----------------------------------------------------------------------------


def _reporter(progress: ProgressArg) -> Callable[[str], None] | None:
    """A message sink for ``progress`` (see :func:`load_ifc`): a tqdm bar on a terminal, else lines."""
    if callable(progress):
        return progress
    tty = sys.stderr.isatty()
    if progress is False or (progress is None and not tty):
        return None
    if tty:
        return _TqdmReporter()

    def to_stderr(message: str) -> None:
        print(f"bimnav: {message}", file=sys.stderr, flush=True)

    return to_stderr


class _TqdmReporter:
    """Turns ``"tessellating NAME: P%"`` messages into a tqdm bar on stderr; other messages are printed."""

    def __init__(self) -> None:
        self.bar: tqdm | None = None

    def __call__(self, message: str) -> None:
        from tqdm import tqdm

        head, _, tail = message.rpartition(": ")
        percent = tail.split("%")[0]
        if head.startswith("tessellating") and percent.isdigit():
            if self.bar is None:
                self.bar = tqdm(total=100, desc=head, unit="%", file=sys.stderr, leave=False)
            self.bar.update(int(percent) - self.bar.n)
            if int(percent) >= 100:
                self.bar.close()
                self.bar = None
        else:
            print(f"bimnav: {message}", file=sys.stderr, flush=True)
