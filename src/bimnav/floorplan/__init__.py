"""Floor plans: a storey of a scene cut at the robot's height band and rasterised to a grid."""

from .build import Band, check_door_states, door_state, floorplan, plan_area
from .inflate import clearance_map, inflate
from .rasterize import MAX_CELLS, grid_frame, rasterize
from .storey import floor_height, select_storey

__all__ = ["Band", "check_door_states", "door_state", "plan_area", "floorplan", "clearance_map", "inflate", "MAX_CELLS", "grid_frame",
           "rasterize", "floor_height", "select_storey"]
