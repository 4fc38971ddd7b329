"""bimnav: safe, explainable robot paths from building models.

The pipeline, one plain function per step::

    scene = bimnav.load("model.ifc")                    # io/: IFC, JSON scene, ROS map, meshes
    grid = bimnav.floorplan(scene, storey="Level 1")    # floorplan/: cut at robot height, rasterise
    dangers = bimnav.assess(scene.families())           # semantics/: danger per family, with reasons
    plan = bimnav.plan(grid, (1.0, 2.0), (6.0, 3.5),    # fields/ + search/: APF and MHA*
                       dangers={d.family: d.danger for d in dangers})
    plan.metrics["ado_m"]                               # metrics.py

or the whole mission in one call, as every command runs it::

    result = bimnav.run_mission("model.ifc", bimnav.MissionConfig(planners=("mha",)),
                                start=(1.0, 2.0), goal=(6.0, 3.5))
"""

from . import _jit  # noqa: F401  (numba cache directory, before anything compiles)
from ._version import __version__
from .errors import (
    AssessorError,
    BimnavError,
    InputError,
    MissionError,
    NoPathError,
    OutputError,
    ResourceLimitError,
    StoreyError,
    UnsupportedFormatError,
)
from .fields import FieldParams
from .floorplan import Band, floorplan
from .grid import Grid
from .io import load
from .mission import Floor, LiveMap, MissionConfig, MissionResult, Plan, SearchParams, plan, prepare_floor, run_mission
from .mission.route import RouteResult, run_route
from .scene import Family, Scene, SceneObject, Storey


def assess(families, assessor: str = "rules", **options):
    """Danger coefficients for families (see :func:`bimnav.semantics.assess`)."""
    from .semantics import assess as _assess

    return _assess(families, assessor, **options)


__all__ = [
    "__version__",
    "RouteResult", "run_route", "AssessorError", "BimnavError", "InputError", "MissionError", "NoPathError", "OutputError",
    "ResourceLimitError", "StoreyError", "UnsupportedFormatError", "FieldParams", "Band", "floorplan", "Grid",
    "load", "Floor", "LiveMap", "MissionConfig", "MissionResult", "Plan", "SearchParams", "plan", "prepare_floor", "run_mission", "Family", "Scene", "SceneObject", "Storey", "assess",
]
