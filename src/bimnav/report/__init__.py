"""Reporting: metrics, figures, explanations and the files a run writes."""

from .explain import explain
from .metrics import average_distance_to_obstacle, closest_approaches, path_length_cells, path_metrics

__all__ = ["explain", "average_distance_to_obstacle", "closest_approaches", "path_length_cells", "path_metrics"]
