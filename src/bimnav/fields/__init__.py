"""Artificial potential fields over a grid: which cells emit, repulsive per object, attractive to
the goal, smoothing, and the MHA* guides made from them."""

from .attractive import attractive_field, goal_distance, walking_distance
from .emitters import (
           BOUNDARY_FAMILY,
           EMITTING_ROLES,
           boundary_id,
           emitter_labels,
           object_coefficients,
)
from .guides import mha_guides
from .potential import FieldParams, PotentialFields, build_fields, repulsive_potential
from .repulsive import repulsive_field, repulsive_reach
from .smoothing import smooth

__all__ = [
           "BOUNDARY_FAMILY",
           "EMITTING_ROLES",
           "FieldParams",
           "PotentialFields",
           "attractive_field",
           "boundary_id",
           "build_fields",
           "emitter_labels",
           "goal_distance",
           "mha_guides",
           "object_coefficients",
           "repulsive_field",
           "repulsive_potential",
           "repulsive_reach",
           "smooth",
           "walking_distance",
]
