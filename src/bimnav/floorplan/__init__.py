"""Floor plans: a storey of a scene cut at the robot's height band and rasterised to a grid."""

from .build import Band, check_door_states, door_state, floorplan, plan_area
from .cspace import clearance_map, configuration_space, mission_cells
from .storey import floor_height, select_storey

__all__ = ["Band", "check_door_states", "door_state", "plan_area", "floorplan", "clearance_map",
           "configuration_space", "mission_cells", "floor_height", "select_storey"]
