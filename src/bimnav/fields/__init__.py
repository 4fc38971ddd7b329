"""Artificial potential fields over a grid: repulsive per object, attractive to the goal, smoothing."""

from .attractive import attractive_field, goal_distance, walking_distance
from .potential import FieldParams, PotentialFields, build_fields
from .repulsive import repulsive_field, repulsive_reach
from .smoothing import smooth

__all__ = ["attractive_field", "FieldParams", "PotentialFields", "build_fields", "goal_distance", "repulsive_field",
           "repulsive_reach", "smooth", "walking_distance"]
