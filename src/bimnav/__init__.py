"""bimnav: safe, explainable robot paths from building models.

The pipeline, one plain function per step::

    scene = bimnav.load("model.ifc")                    # io/: IFC, JSON scene, ROS map, meshes
    grid = bimnav.floorplan(scene, storey="Level 1")    # floorplan/: cut at robot height, rasterise
    dangers = bimnav.assess(scene.families())           # semantics/: danger per family, with reasons
    plan = bimnav.plan(grid, (1.0, 2.0), (6.0, 3.5),    # fields/ + search/: APF and MHA*
                       dangers={d.family: d.danger for d in dangers})
    plan.metrics["ado_m"]                               # report/: metrics, figures, explanation
"""

from . import _jit  # noqa: F401  (numba cache directory, before anything compiles)

__version__ = "0.1.0"

from .errors import (  # noqa: E402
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
from .fields import FieldParams  # noqa: E402
from .floorplan import Band, floorplan  # noqa: E402
from .grid import Grid  # noqa: E402
from .io import load  # noqa: E402
from .pipeline import Plan, SearchParams, plan  # noqa: E402
from .scene import Family, Scene, SceneObject, Storey  # noqa: E402


def assess(families, assessor: str = "rules", **options):
    """Danger coefficients for families (see :func:`bimnav.semantics.assess`)."""
    from .semantics import assess as _assess

    return _assess(families, assessor, **options)


__all__ = [
    "AssessorError", "BimnavError", "InputError", "MissionError", "NoPathError", "OutputError",
    "ResourceLimitError", "StoreyError", "UnsupportedFormatError", "FieldParams", "Band", "floorplan", "Grid",
    "load", "Plan", "SearchParams", "plan", "Family", "Scene", "SceneObject", "Storey", "assess",
]
